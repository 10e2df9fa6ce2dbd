// BubbleFlow: geometric checks on closed loops. See LoopChecks.h.
#include "LoopChecks.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

namespace bubbleflow
{

namespace
{
/// Sign of the turn a -> b -> c: > 0 left, < 0 right, 0 collinear.
inline double Orient(Vec2 a, Vec2 b, Vec2 c)
{
  return Cross(b - a, c - a);
}

inline int Sign(double v)
{
  return (v > 0.0) - (v < 0.0);
}

/// For c collinear with segment ab: is c within its bounding box?
inline bool OnSegment(Vec2 a, Vec2 b, Vec2 c)
{
  return std::min(a.x, b.x) <= c.x && c.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= c.y &&
    c.y <= std::max(a.y, b.y);
}

/// Closed segments ab and cd share a point; `at` receives one.
bool SegmentsTouch(Vec2 a, Vec2 b, Vec2 c, Vec2 d, Vec2& at)
{
  const double o1 = Orient(a, b, c), o2 = Orient(a, b, d);
  const double o3 = Orient(c, d, a), o4 = Orient(c, d, b);
  const int s1 = Sign(o1), s2 = Sign(o2), s3 = Sign(o3), s4 = Sign(o4);
  if (s1 * s2 < 0 && s3 * s4 < 0)
  {
    const double t = o3 / (o3 - o4);
    at = a + t * (b - a);
    return true;
  }
  if (s1 == 0 && OnSegment(a, b, c))
  {
    at = c;
    return true;
  }
  if (s2 == 0 && OnSegment(a, b, d))
  {
    at = d;
    return true;
  }
  if (s3 == 0 && OnSegment(c, d, a))
  {
    at = a;
    return true;
  }
  if (s4 == 0 && OnSegment(c, d, b))
  {
    at = b;
    return true;
  }
  return false;
}

/// Edges k (p -> q) and k + 1 (q -> r) share q; they overlap beyond it when
/// the loop turns back exactly along itself (a zero-width spike).
bool AdjacentEdgesOverlap(Vec2 p, Vec2 q, Vec2 r)
{
  if (Orient(p, q, r) != 0.0)
  {
    return false;
  }
  return Dot(p - q, r - q) > 0.0; // both neighbours on the same side of q
}

inline std::uint64_t CellKey(std::int64_t i, std::int64_t j)
{
  return (static_cast<std::uint64_t>(i) << 32) ^ (static_cast<std::uint64_t>(j) & 0xffffffffu);
}
} // namespace

bool LoopSelfIntersects(const std::vector<Vec2>& input, LoopIntersection* where)
{
  const std::size_t n = input.size();
  if (n < 3)
  {
    return false;
  }
  double lo[2] = { input[0].x, input[0].y };
  double hi[2] = { input[0].x, input[0].y };
  for (const Vec2& p : input)
  {
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
    {
      return false;
    }
    lo[0] = std::min(lo[0], p.x);
    lo[1] = std::min(lo[1], p.y);
    hi[0] = std::max(hi[0], p.x);
    hi[1] = std::max(hi[1], p.y);
  }
  // Work relative to the lower corner, scaled so that differences and the
  // perimeter stay finite even for coordinates near DBL_MAX. Scaling by a
  // power of two keeps every orientation sign.
  const double extent = std::max(hi[0] - lo[0], hi[1] - lo[1]);
  int exponent = 0;
  if (std::isfinite(extent) && extent > 0.0)
  {
    std::frexp(extent, &exponent);
  }
  else if (!std::isfinite(extent))
  {
    std::frexp(std::max({ std::abs(lo[0]), std::abs(lo[1]), std::abs(hi[0]), std::abs(hi[1]) }), &exponent);
    ++exponent;
  }
  std::vector<Vec2> x(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    x[i] = { std::ldexp(input[i].x, -exponent) - std::ldexp(lo[0], -exponent),
      std::ldexp(input[i].y, -exponent) - std::ldexp(lo[1], -exponent) };
  }

  auto report = [&](std::size_t a, std::size_t b, Vec2 at) {
    if (where)
    {
      where->EdgeA = std::min(a, b);
      where->EdgeB = std::max(a, b);
      where->Point = { std::ldexp(at.x + std::ldexp(lo[0], -exponent), exponent),
        std::ldexp(at.y + std::ldexp(lo[1], -exponent), exponent) };
    }
    return true;
  };

  // Doubling back at a vertex.
  for (std::size_t k = 0; k < n; ++k)
  {
    const Vec2 p = x[(k + n - 1) % n], q = x[k], r = x[(k + 1) % n];
    if (AdjacentEdgesOverlap(p, q, r))
    {
      return report((k + n - 1) % n, k, q);
    }
  }
  if (n == 3)
  {
    return false; // every pair of edges is adjacent
  }

  double perimeter = 0.0;
  for (std::size_t k = 0; k < n; ++k)
  {
    const Vec2 d = x[(k + 1) % n] - x[k];
    perimeter += std::sqrt(Dot(d, d));
  }
  // Cell size: the mean edge length, but never so small that the grid would
  // need more than about 4 n cells along the loop, nor zero.
  double cell = perimeter / static_cast<double>(n);
  if (!(cell > 0.0))
  {
    cell = 1.0;
  }

  // (cell, edge) pairs: each edge enters the cells its segment passes
  // through, column by column (a conservative supercover). Sorting the pairs
  // groups the edges of each cell (cache-friendly, no per-cell allocation).
  std::vector<std::pair<std::uint64_t, std::size_t>> entries;
  entries.reserve(4 * n);
  const double pad = 1e-9;
  for (std::size_t k = 0; k < n; ++k)
  {
    const Vec2 a = x[k], b = x[(k + 1) % n];
    const double ax = a.x / cell, ay = a.y / cell, bx = b.x / cell, by = b.y / cell;
    const double x0 = std::min(ax, bx), x1 = std::max(ax, bx);
    const auto c0 = static_cast<std::int64_t>(std::floor(x0 - pad));
    const auto c1 = static_cast<std::int64_t>(std::floor(x1 + pad));
    for (std::int64_t c = c0; c <= c1; ++c)
    {
      // The part of the segment within column c: x in [xa, xb].
      const double xa = std::max(x0, static_cast<double>(c));
      const double xb = std::min(x1, static_cast<double>(c + 1));
      double ya = ay, yb = by;
      if (bx != ax)
      {
        const double slope = (by - ay) / (bx - ax);
        ya = ay + slope * (xa - ax);
        yb = ay + slope * (xb - ax);
      }
      const auto r0 = static_cast<std::int64_t>(std::floor(std::min(ya, yb) - pad));
      const auto r1 = static_cast<std::int64_t>(std::floor(std::max(ya, yb) + pad));
      for (std::int64_t r = r0; r <= r1; ++r)
      {
        entries.emplace_back(CellKey(c, r), k);
      }
    }
  }
  std::sort(entries.begin(), entries.end());

  for (std::size_t begin = 0; begin < entries.size();)
  {
    std::size_t end = begin + 1;
    while (end < entries.size() && entries[end].first == entries[begin].first)
    {
      ++end;
    }
    for (std::size_t i = begin; i < end; ++i)
    {
      for (std::size_t j = i + 1; j < end; ++j)
      {
        const std::size_t e = entries[i].second, f = entries[j].second;
        if (e == f || (e + 1) % n == f || (f + 1) % n == e)
        {
          continue; // same edge, or adjacent (checked above)
        }
        Vec2 at;
        if (SegmentsTouch(x[e], x[(e + 1) % n], x[f], x[(f + 1) % n], at))
        {
          return report(e, f, at);
        }
      }
    }
    begin = end;
  }
  return false;
}

} // namespace bubbleflow
