#include "SeedPlacement.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace bubbleflow
{

bool PlaceSeed(const Grid2D& grid, const std::uint8_t* mask, SeedPlacement& seed, std::string& error)
{
  if (grid.nx <= 0 || grid.ny <= 0 || !mask)
  {
    error = "the target image is empty";
    return false;
  }
  double sx = 0.0, sy = 0.0;
  std::size_t count = 0;
  for (int j = 0; j < grid.ny; ++j)
  {
    for (int i = 0; i < grid.nx; ++i)
    {
      if (mask[static_cast<std::size_t>(j) * grid.nx + i])
      {
        sx += i;
        sy += j;
        ++count;
      }
    }
  }
  if (count == 0)
  {
    error = "the target mask has no inside pixels; check the reader's Threshold and InvertMask";
    return false;
  }
  const double ci = sx / count, cj = sy / count;
  const int ii = static_cast<int>(std::lround(ci)), jj = static_cast<int>(std::lround(cj));
  seed.CentroidInside = mask[static_cast<std::size_t>(jj) * grid.nx + ii] != 0;
  // Distance to the nearest outside pixel, with the image border counted as
  // outside: the radius of the largest circle inside the shape at each pixel.
  cv::Mat m(grid.ny + 2, grid.nx + 2, CV_8U, cv::Scalar(0));
  for (int j = 0; j < grid.ny; ++j)
  {
    for (int i = 0; i < grid.nx; ++i)
    {
      m.at<std::uint8_t>(j + 1, i + 1) = mask[static_cast<std::size_t>(j) * grid.nx + i] ? 255 : 0;
    }
  }
  cv::Mat dist;
  cv::distanceTransform(m, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  double pi = ci, pj = cj;
  if (!seed.CentroidInside)
  {
    cv::Point best;
    cv::minMaxLoc(dist, nullptr, nullptr, nullptr, &best);
    pi = best.x - 1;
    pj = best.y - 1;
  }
  // The pixel-centre distance overstates the room by half a pixel (the
  // outline lies half-way between pixel centres).
  const int qi = static_cast<int>(std::lround(pi)), qj = static_cast<int>(std::lround(pj));
  seed.InscribedRadius = std::max(0.5, dist.at<float>(qj + 1, qi + 1) - 0.5) *
    std::min(std::abs(grid.spacing[0]), std::abs(grid.spacing[1]));
  seed.Center = { grid.origin[0] + pi * grid.spacing[0], grid.origin[1] + pj * grid.spacing[1] };
  seed.AreaRadius = std::sqrt(count * grid.PixelArea() / 3.14159265358979323846);
  seed.Radius = std::min(seed.AreaRadius, seed.InscribedRadius);
  return true;
}

} // namespace bubbleflow
