/**
 * @file InsetSeed.cxx
 * @brief Marching squares on the inside distance, loop resampling, and the
 * split of a mask into its connected components.
 */
#include "InsetSeed.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace bubbleflow
{
namespace
{

double LoopArea(const std::vector<Vec2>& x)
{
  double a = 0.0;
  for (std::size_t i = 0, n = x.size(); i < n; ++i)
  {
    const Vec2& p = x[i];
    const Vec2& q = x[(i + 1) % n];
    a += p.x * q.y - q.x * p.y;
  }
  return 0.5 * a;
}

/// Inside distance (pixels) at every pixel centre of the mask padded by one
/// outside pixel all round: 0 outside, >= 1 inside.
cv::Mat PaddedDistance(const Grid2D& grid, const std::uint8_t* mask)
{
  cv::Mat m(grid.ny + 2, grid.nx + 2, CV_8U, cv::Scalar(0));
  for (int j = 0; j < grid.ny; ++j)
  {
    const std::uint8_t* row = mask + static_cast<std::size_t>(j) * grid.nx;
    for (int i = 0; i < grid.nx; ++i)
    {
      m.at<std::uint8_t>(j + 1, i + 1) = row[i] ? 255 : 0;
    }
  }
  cv::Mat dist;
  cv::distanceTransform(m, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  return dist;
}

/// One contour piece inside a cell: from the crossing on edge `from` to the
/// crossing on edge `to`, inside on the left. Edges are named by a global id.
struct Segment
{
  long long From;
  long long To;
};

/// Marching squares over the padded distance `f` at `level`. Cell (i, j)
/// has corners c0 = (i, j), c1 = (i+1, j), c2 = (i+1, j+1), c3 = (i, j+1)
/// (counter-clockwise with rows going up) and edge k from c_k to c_k+1.
/// Walking the cell boundary counter-clockwise, an edge leaving the inside
/// starts a segment and an edge entering it ends one; a saddle pairs them by
/// the cell-centre average (inside connected across the cell or not).
void TraceCells(const cv::Mat& f, float level, std::vector<Segment>& segments,
  std::unordered_map<long long, Vec2>& points)
{
  const int w = f.cols, h = f.rows;
  auto edgeId = [w](int i, int j, int k) -> long long
  {
    // Horizontal edges (c0-c1 of cell (i, j), c3-c2 of cell (i, j-1)) and vertical ones.
    switch (k)
    {
      case 0: return 2LL * (static_cast<long long>(j) * w + i);
      case 1: return 2LL * (static_cast<long long>(j) * w + i + 1) + 1;
      case 2: return 2LL * (static_cast<long long>(j + 1) * w + i);
      default: return 2LL * (static_cast<long long>(j) * w + i) + 1;
    }
  };
  const int ci[4] = { 0, 1, 1, 0 }, cj[4] = { 0, 0, 1, 1 };
  for (int j = 0; j + 1 < h; ++j)
  {
    for (int i = 0; i + 1 < w; ++i)
    {
      float v[4];
      bool in[4];
      int insideCount = 0;
      for (int k = 0; k < 4; ++k)
      {
        v[k] = f.at<float>(j + cj[k], i + ci[k]);
        in[k] = v[k] > level;
        insideCount += in[k];
      }
      if (insideCount == 0 || insideCount == 4)
      {
        continue;
      }
      for (int k = 0; k < 4; ++k)
      {
        const int n = (k + 1) % 4;
        if (in[k] != in[n])
        {
          // Kept off the corners so neighbouring crossings never coincide.
          const double t = std::clamp((level - v[k]) / static_cast<double>(v[n] - v[k]), 1e-3, 1.0 - 1e-3);
          points.emplace(edgeId(i, j, k), Vec2{ i + ci[k] + t * (ci[n] - ci[k]), j + cj[k] + t * (cj[n] - cj[k]) });
        }
      }
      const bool saddle = insideCount == 2 && in[0] == in[2];
      if (!saddle)
      {
        int start = 0, end = 0;
        for (int k = 0; k < 4; ++k)
        {
          start = in[k] && !in[(k + 1) % 4] ? k : start;
          end = !in[k] && in[(k + 1) % 4] ? k : end;
        }
        segments.push_back({ edgeId(i, j, start), edgeId(i, j, end) });
        continue;
      }
      const bool joined = 0.25f * (v[0] + v[1] + v[2] + v[3]) > level;
      for (int k = 0; k < 4; ++k)
      {
        const int prev = (k + 3) % 4;
        if (in[k] && !joined)
        {
          segments.push_back({ edgeId(i, j, k), edgeId(i, j, prev) }); // cut off inside corner k
        }
        else if (!in[k] && joined)
        {
          segments.push_back({ edgeId(i, j, prev), edgeId(i, j, k) }); // cut off outside corner k
        }
      }
    }
  }
}

} // namespace

//------------------------------------------------------------------------------
std::vector<std::vector<Vec2>> InsetOutlines(const Grid2D& grid, const std::uint8_t* mask, double depth)
{
  std::vector<std::vector<Vec2>> loops;
  if (grid.nx <= 0 || grid.ny <= 0 || !mask || !(depth >= 0.0) || !std::isfinite(depth))
  {
    return loops;
  }
  const double pixel = std::min(std::abs(grid.spacing[0]), std::abs(grid.spacing[1]));
  // The outline lies half a pixel beyond the last inside pixel centre.
  const float level = static_cast<float>(depth / pixel + 0.5);
  const cv::Mat dist = PaddedDistance(grid, mask);
  std::vector<Segment> segments;
  std::unordered_map<long long, Vec2> points;
  TraceCells(dist, level, segments, points);
  std::unordered_map<long long, std::size_t> startingAt;
  for (std::size_t s = 0; s < segments.size(); ++s)
  {
    startingAt[segments[s].From] = s;
  }
  std::vector<bool> used(segments.size(), false);
  for (std::size_t s0 = 0; s0 < segments.size(); ++s0)
  {
    std::vector<Vec2> loop;
    for (std::size_t s = s0; !used[s];)
    {
      used[s] = true;
      const Vec2 p = points[segments[s].From];
      // Padded index -> world (pixel centre i of the grid is padded index i + 1).
      loop.push_back({ grid.origin[0] + (p.x - 1.0) * grid.spacing[0], grid.origin[1] + (p.y - 1.0) * grid.spacing[1] });
      auto next = startingAt.find(segments[s].To);
      if (next == startingAt.end())
      {
        break; // cannot happen on a padded grid; a broken chain is dropped below
      }
      s = next->second;
    }
    if (loop.size() >= 3)
    {
      if (grid.spacing[0] * grid.spacing[1] < 0.0) // a mirrored grid turns index orientation round
      {
        std::reverse(loop.begin(), loop.end());
      }
      loops.push_back(std::move(loop));
    }
  }
  return loops;
}

//------------------------------------------------------------------------------
std::vector<Vec2> ResampleLoop(const std::vector<Vec2>& loop, std::size_t count)
{
  const std::size_t n = loop.size();
  if (n < 3 || count < 3)
  {
    return loop;
  }
  std::vector<double> s(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i)
  {
    const Vec2& p = loop[i];
    const Vec2& q = loop[(i + 1) % n];
    s[i + 1] = s[i] + std::hypot(q.x - p.x, q.y - p.y);
  }
  const double length = s[n];
  std::vector<Vec2> out;
  out.reserve(count);
  std::size_t seg = 0;
  for (std::size_t k = 0; k < count; ++k)
  {
    const double target = length * static_cast<double>(k) / static_cast<double>(count);
    while (seg + 1 < n && s[seg + 1] <= target)
    {
      ++seg;
    }
    const double span = s[seg + 1] - s[seg];
    const double t = span > 0.0 ? (target - s[seg]) / span : 0.0;
    const Vec2& p = loop[seg];
    const Vec2& q = loop[(seg + 1) % n];
    out.push_back({ p.x + t * (q.x - p.x), p.y + t * (q.y - p.y) });
  }
  return out;
}

//------------------------------------------------------------------------------
bool PlaceInsetSeed(const Grid2D& grid, const std::uint8_t* mask, double depth, InsetSeed& seed, std::string& error)
{
  seed = InsetSeed();
  if (grid.nx <= 0 || grid.ny <= 0 || !mask)
  {
    error = "the target image is empty";
    return false;
  }
  if (!std::isfinite(depth) || depth < 0.0)
  {
    error = "the inset depth must be finite and >= 0";
    return false;
  }
  if (std::none_of(mask, mask + grid.Size(), [](std::uint8_t m) { return m != 0; }))
  {
    error = "the target mask has no inside pixels; check the reader's Threshold and InvertMask";
    return false;
  }
  const double pixel = std::min(std::abs(grid.spacing[0]), std::abs(grid.spacing[1]));
  const double shallowest = std::min(depth, MinimumInsetDepthPixels * pixel);
  std::vector<std::vector<Vec2>> loops;
  std::size_t outer = 0;
  for (double d = depth;; d *= 0.5)
  {
    d = std::max(d, shallowest);
    loops = InsetOutlines(grid, mask, d);
    outer = static_cast<std::size_t>(std::count_if(
      loops.begin(), loops.end(), [](const std::vector<Vec2>& l) { return LoopArea(l) > 0.0; }));
    seed.Depth = d;
    if (outer == 1 || d <= shallowest)
    {
      break;
    }
  }
  if (outer == 0)
  {
    error = "the target has no part deep enough for a seed loop";
    return false;
  }
  // Several outer loops even at the shallowest depth: parts joined only
  // through a diagonal pixel step. One bubble takes the largest.
  seed.Split = outer > 1;
  seed.Holes = loops.size() - outer;
  auto largest = std::max_element(loops.begin(), loops.end(),
    [](const std::vector<Vec2>& a, const std::vector<Vec2>& b) { return LoopArea(a) < LoopArea(b); });
  seed.Loop = std::move(*largest);
  return true;
}

//------------------------------------------------------------------------------
std::vector<MaskComponent> SplitComponents(const Grid2D& grid, const std::uint8_t* mask, std::size_t* dropped)
{
  std::vector<MaskComponent> parts;
  if (dropped)
  {
    *dropped = 0;
  }
  if (grid.nx <= 0 || grid.ny <= 0 || !mask)
  {
    return parts;
  }
  cv::Mat m(grid.ny, grid.nx, CV_8U);
  for (int j = 0; j < grid.ny; ++j)
  {
    for (int i = 0; i < grid.nx; ++i)
    {
      m.at<std::uint8_t>(j, i) = mask[static_cast<std::size_t>(j) * grid.nx + i] ? 1 : 0;
    }
  }
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(m, labels, stats, centroids, 8, CV_32S);
  int biggest = 0;
  for (int l = 1; l < n; ++l)
  {
    biggest = std::max(biggest, stats.at<int>(l, cv::CC_STAT_AREA));
  }
  std::vector<int> kept;
  for (int l = 1; l < n; ++l)
  {
    if (stats.at<int>(l, cv::CC_STAT_AREA) >= MinimumComponentFraction * biggest)
    {
      kept.push_back(l);
    }
    else if (dropped)
    {
      ++*dropped;
    }
  }
  // Labels are numbered in row-major scan order; reading order is by column.
  std::sort(kept.begin(), kept.end(), [&stats](int a, int b)
    {
      const int xa = stats.at<int>(a, cv::CC_STAT_LEFT), xb = stats.at<int>(b, cv::CC_STAT_LEFT);
      return xa != xb ? xa < xb : a < b;
    });
  for (int l : kept)
  {
    const int x0 = stats.at<int>(l, cv::CC_STAT_LEFT) - 1, y0 = stats.at<int>(l, cv::CC_STAT_TOP) - 1;
    const int w = stats.at<int>(l, cv::CC_STAT_WIDTH) + 2, h = stats.at<int>(l, cv::CC_STAT_HEIGHT) + 2;
    MaskComponent c;
    c.Grid.nx = w;
    c.Grid.ny = h;
    for (int a = 0; a < 2; ++a)
    {
      c.Grid.spacing[a] = grid.spacing[a];
    }
    c.Grid.origin[0] = grid.origin[0] + x0 * grid.spacing[0];
    c.Grid.origin[1] = grid.origin[1] + y0 * grid.spacing[1];
    c.Mask.assign(static_cast<std::size_t>(w) * h, 0);
    for (int j = 0; j < h; ++j)
    {
      for (int i = 0; i < w; ++i)
      {
        const int gi = x0 + i, gj = y0 + j;
        if (gi >= 0 && gj >= 0 && gi < grid.nx && gj < grid.ny && labels.at<int>(gj, gi) == l)
        {
          c.Mask[static_cast<std::size_t>(j) * w + i] = 1;
        }
      }
    }
    c.PixelCount = static_cast<std::size_t>(stats.at<int>(l, cv::CC_STAT_AREA));
    c.Area = static_cast<double>(c.PixelCount) * std::abs(grid.PixelArea());
    parts.push_back(std::move(c));
  }
  return parts;
}

} // namespace bubbleflow
