// BubbleFlow: a target image moved by a pose. See MovedImage.h.
#include "MovedImage.h"

#include <algorithm>
#include <cmath>

namespace bubbleflow
{

namespace
{
/// The still image's fractional pixel index of world point x at pose p.
struct PoseToPixels
{
  // index = M x + b (the inverse pose composed with world -> pixel)
  double M[4];
  double b[2];
  PoseToPixels(const RigidMotionTrack& track, const Pose& p, const Grid2D& grid)
  {
    const Vec2 o = track.Invert(p, { 0.0, 0.0 });
    const Vec2 ex = track.Invert(p, { 1.0, 0.0 }) - o;
    const Vec2 ey = track.Invert(p, { 0.0, 1.0 }) - o;
    const double isx = 1.0 / grid.spacing[0], isy = 1.0 / grid.spacing[1];
    this->M[0] = ex.x * isx;
    this->M[1] = ey.x * isx;
    this->M[2] = ex.y * isy;
    this->M[3] = ey.y * isy;
    this->b[0] = (o.x - grid.origin[0]) * isx;
    this->b[1] = (o.y - grid.origin[1]) * isy;
  }
  void Map(const Grid2D& grid, int i, int j, double& fx, double& fy) const
  {
    const double x = grid.origin[0] + i * grid.spacing[0];
    const double y = grid.origin[1] + j * grid.spacing[1];
    fx = this->M[0] * x + this->M[1] * y + this->b[0];
    fy = this->M[2] * x + this->M[3] * y + this->b[1];
  }
};

/// Bilinear sample of `value(i, j)` at fractional index (fx, fy); indices
/// beyond the lattice are given to `value` as they are (it decides).
template <class F>
double Bilinear(double fx, double fy, F value)
{
  const double x0 = std::floor(fx), y0 = std::floor(fy);
  const double tx = fx - x0, ty = fy - y0;
  const int i = static_cast<int>(x0), j = static_cast<int>(y0);
  return (1.0 - ty) * ((1.0 - tx) * value(i, j) + tx * value(i + 1, j)) +
    ty * ((1.0 - tx) * value(i, j + 1) + tx * value(i + 1, j + 1));
}

/// A fractional index far beyond the lattice is clamped before it is cast.
inline double ClampIndex(double f, int n)
{
  return std::isfinite(f) ? std::max(-2.0, std::min(static_cast<double>(n) + 1.0, f)) : -2.0;
}
} // namespace

bool MaskCentroid(const Grid2D& grid, const std::uint8_t* mask, Vec2& centroid)
{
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
    return false;
  }
  const double n = static_cast<double>(count);
  centroid = { grid.origin[0] + sx / n * grid.spacing[0], grid.origin[1] + sy / n * grid.spacing[1] };
  return true;
}

void MoveMask(const RigidMotionTrack& track, const Pose& p, const Grid2D& grid,
  const std::uint8_t* mask, std::vector<std::uint8_t>& out)
{
  const PoseToPixels map(track, p, grid);
  const int nx = grid.nx, ny = grid.ny;
  auto inside = [&](int i, int j) {
    return (i >= 0 && j >= 0 && i < nx && j < ny && mask[static_cast<std::size_t>(j) * nx + i]) ? 1.0 : 0.0;
  };
  out.assign(grid.Size(), 0);
  for (int j = 0; j < ny; ++j)
  {
    for (int i = 0; i < nx; ++i)
    {
      double fx, fy;
      map.Map(grid, i, j, fx, fy);
      const double coverage = Bilinear(ClampIndex(fx, nx), ClampIndex(fy, ny), inside);
      out[static_cast<std::size_t>(j) * nx + i] = coverage > 0.5 ? 1 : 0;
    }
  }
}

void MoveValues(const RigidMotionTrack& track, const Pose& p, const Grid2D& grid,
  const std::vector<double>& values, std::vector<double>& out)
{
  const PoseToPixels map(track, p, grid);
  const int nx = grid.nx, ny = grid.ny;
  auto value = [&](int i, int j) {
    i = std::max(0, std::min(nx - 1, i));
    j = std::max(0, std::min(ny - 1, j));
    return values[static_cast<std::size_t>(j) * nx + i];
  };
  out.assign(grid.Size(), 0.0);
  for (int j = 0; j < ny; ++j)
  {
    for (int i = 0; i < nx; ++i)
    {
      double fx, fy;
      map.Map(grid, i, j, fx, fy);
      out[static_cast<std::size_t>(j) * nx + i] = Bilinear(ClampIndex(fx, nx), ClampIndex(fy, ny), value);
    }
  }
}

std::size_t CountClippedPixels(
  const RigidMotionTrack& track, const Pose& p, const Grid2D& grid, const std::uint8_t* mask)
{
  std::size_t clipped = 0;
  const double lo[2] = { grid.origin[0] - 0.5 * grid.spacing[0], grid.origin[1] - 0.5 * grid.spacing[1] };
  const double hi[2] = { grid.origin[0] + (grid.nx - 0.5) * grid.spacing[0],
    grid.origin[1] + (grid.ny - 0.5) * grid.spacing[1] };
  for (int j = 0; j < grid.ny; ++j)
  {
    for (int i = 0; i < grid.nx; ++i)
    {
      if (!mask[static_cast<std::size_t>(j) * grid.nx + i])
      {
        continue;
      }
      const Vec2 x = track.Apply(
        p, { grid.origin[0] + i * grid.spacing[0], grid.origin[1] + j * grid.spacing[1] });
      if (!(x.x >= lo[0] && x.x <= hi[0] && x.y >= lo[1] && x.y <= hi[1]))
      {
        ++clipped;
      }
    }
  }
  return clipped;
}

} // namespace bubbleflow
