// BubbleFlow: geometric checks on closed loops. See LoopChecks.h.
#include "LoopChecks.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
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
      // The padded columns can lie just outside the segment (xb < xa), where
      // a steep slope would extrapolate far beyond it; the rows are therefore
      // clamped to the segment's own y range, which keeps the entries within
      // about |dx| + |dy| cells per edge whatever the slope.
      const double ylo = std::min(ay, by), yhi = std::max(ay, by);
      double ya = ylo, yb = yhi;
      const double slope = bx != ax && xb > xa ? (by - ay) / (bx - ax) : 0.0;
      // An x difference of a few ulps gives an infinite slope, and inf x 0
      // a NaN row: such a segment is vertical within its column.
      if (bx != ax && xb > xa && std::isfinite(slope))
      {
        ya = std::clamp(ay + slope * (xa - ax), ylo, yhi);
        yb = std::clamp(ay + slope * (xb - ax), ylo, yhi);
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

bool LoopCrossesItselfFast(const std::vector<Vec2>& x)
{
  const std::size_t n = x.size();
  if (n < 4)
  {
    return n == 3 && (AdjacentEdgesOverlap(x[2], x[0], x[1]) || AdjacentEdgesOverlap(x[0], x[1], x[2]) ||
                       AdjacentEdgesOverlap(x[1], x[2], x[0]));
  }
  double lox = x[0].x, loy = x[0].y, hix = lox, hiy = loy, perimeter = 0.0;
  for (std::size_t k = 0; k < n; ++k)
  {
    const Vec2 p = x[k];
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
    {
      return false;
    }
    lox = std::min(lox, p.x);
    loy = std::min(loy, p.y);
    hix = std::max(hix, p.x);
    hiy = std::max(hiy, p.y);
    const Vec2 d = x[k + 1 == n ? 0 : k + 1] - p;
    perimeter += std::sqrt(Dot(d, d));
  }
  const double extent = std::max(hix - lox, hiy - loy);
  if (!std::isfinite(extent) || !std::isfinite(perimeter) || !(perimeter > 0.0) ||
    extent > 1e150 || extent < 1e-150)
  {
    return LoopSelfIntersects(x); // extreme scales: the careful check
  }
  for (std::size_t k = 0; k < n; ++k)
  {
    if (AdjacentEdgesOverlap(x[k == 0 ? n - 1 : k - 1], x[k], x[k + 1 == n ? 0 : k + 1]))
    {
      return true;
    }
  }
  const double cell = 2.0 * perimeter / static_cast<double>(n);
  const double inv = 1.0 / cell;
  const double maxCells = 4.0 * static_cast<double>(n);
  thread_local std::vector<std::uint32_t> counts;
  thread_local std::vector<std::uint32_t> items;
  thread_local std::vector<std::int64_t> boxes; // per edge: i0, i1, j0, j1
  std::size_t buckets = 1;
  while (buckets < 2 * n)
  {
    buckets <<= 1;
  }
  const std::uint64_t mask = buckets - 1;
  boxes.resize(4 * n);
  counts.assign(buckets + 1, 0);
  auto hash = [mask](std::int64_t i, std::int64_t j) {
    return static_cast<std::size_t>(
      (static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4Full) >> 20 & mask);
  };
  std::size_t total = 0;
  for (std::size_t k = 0; k < n; ++k)
  {
    const Vec2 a = x[k], b = x[k + 1 == n ? 0 : k + 1];
    const double fx0 = (std::min(a.x, b.x) - lox) * inv, fx1 = (std::max(a.x, b.x) - lox) * inv;
    const double fy0 = (std::min(a.y, b.y) - loy) * inv, fy1 = (std::max(a.y, b.y) - loy) * inv;
    if (fx1 - fx0 > maxCells || fy1 - fy0 > maxCells)
    {
      return LoopSelfIntersects(x); // an edge far longer than the rest: the careful check
    }
    const auto i0 = static_cast<std::int64_t>(std::floor(fx0)), i1 = static_cast<std::int64_t>(std::floor(fx1));
    const auto j0 = static_cast<std::int64_t>(std::floor(fy0)), j1 = static_cast<std::int64_t>(std::floor(fy1));
    std::int64_t* box = &boxes[4 * k];
    box[0] = i0;
    box[1] = i1;
    box[2] = j0;
    box[3] = j1;
    for (std::int64_t i = i0; i <= i1; ++i)
    {
      for (std::int64_t j = j0; j <= j1; ++j)
      {
        ++counts[hash(i, j) + 1];
        ++total;
      }
    }
    if (total > 64 * n)
    {
      return LoopSelfIntersects(x);
    }
  }
  for (std::size_t b = 0; b < buckets; ++b)
  {
    counts[b + 1] += counts[b];
  }
  items.resize(total);
  for (std::size_t k = 0; k < n; ++k)
  {
    const std::int64_t* box = &boxes[4 * k];
    for (std::int64_t i = box[0]; i <= box[1]; ++i)
    {
      for (std::int64_t j = box[2]; j <= box[3]; ++j)
      {
        items[counts[hash(i, j)]++] = static_cast<std::uint32_t>(k);
      }
    }
  }
  // counts[b] is now the end of bucket b (and the start of bucket b + 1).
  std::size_t begin = 0;
  for (std::size_t b = 0; b < buckets; ++b)
  {
    const std::size_t end = counts[b];
    for (std::size_t p = begin; p < end; ++p)
    {
      const std::size_t e = items[p];
      const std::int64_t* be = &boxes[4 * e];
      for (std::size_t q = p + 1; q < end; ++q)
      {
        const std::size_t f = items[q];
        if (e == f || (e + 1) % n == f || (f + 1) % n == e)
        {
          continue;
        }
        const std::int64_t* bf = &boxes[4 * f];
        if (be[1] < bf[0] || bf[1] < be[0] || be[3] < bf[2] || bf[3] < be[2])
        {
          continue; // boxes in different cells that share a bucket
        }
        Vec2 at;
        if (SegmentsTouch(x[e], x[(e + 1) % n], x[f], x[(f + 1) % n], at))
        {
          return true;
        }
      }
    }
    begin = end;
  }
  return false;
}

namespace
{
double PieceArea(const std::vector<Vec2>& x)
{
  const std::size_t n = x.size();
  if (n < 3)
  {
    return 0.0;
  }
  const Vec2 o = x[0];
  double a = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i)
  {
    a += Cross(x[i] - o, x[i + 1] - o);
  }
  return 0.5 * a;
}

/// Drops consecutive repeated points (and a repeated closing point).
void DropRepeats(LoopPiece& p)
{
  const bool hasV = !p.V.empty();
  std::vector<Vec2> x, v;
  x.reserve(p.X.size());
  v.reserve(p.V.size());
  for (std::size_t i = 0; i < p.X.size(); ++i)
  {
    if (x.empty() || !(p.X[i].x == x.back().x && p.X[i].y == x.back().y))
    {
      x.push_back(p.X[i]);
      if (hasV)
      {
        v.push_back(p.V[i]);
      }
    }
  }
  while (x.size() > 1 && x.back().x == x.front().x && x.back().y == x.front().y)
  {
    x.pop_back();
    if (hasV)
    {
      v.pop_back();
    }
  }
  p.X.swap(x);
  p.V.swap(v);
}

/// Parameter of point q along segment ab (clamped to [0, 1]).
double AlongSegment(Vec2 a, Vec2 b, Vec2 q)
{
  const Vec2 d = b - a;
  const double l2 = Dot(d, d);
  if (!(l2 > 0.0))
  {
    return 0.0;
  }
  return std::min(1.0, std::max(0.0, Dot(q - a, d) / l2));
}
} // namespace

std::vector<LoopPiece> SplitAtSelfCrossings(
  const std::vector<Vec2>& x, const std::vector<Vec2>& v, std::size_t maxCuts)
{
  std::vector<LoopPiece> done;
  std::vector<LoopPiece> work(1);
  work[0].X = x;
  if (v.size() == x.size())
  {
    work[0].V = v;
  }
  DropRepeats(work[0]);
  std::size_t cuts = 0;
  while (!work.empty())
  {
    LoopPiece p = std::move(work.back());
    work.pop_back();
    const std::size_t n = p.X.size();
    if (n < 3)
    {
      continue;
    }
    LoopIntersection at;
    if (cuts >= maxCuts || !LoopSelfIntersects(p.X, &at))
    {
      p.Area = PieceArea(p.X);
      done.push_back(std::move(p));
      continue;
    }
    ++cuts;
    const bool hasV = !p.V.empty();
    const std::size_t a = at.EdgeA, b = at.EdgeB;
    if (b == a + 1 || (a == 0 && b == n - 1))
    {
      // Adjacent edges folding back on each other: drop the spike's tip.
      const std::size_t tip = b == a + 1 ? b : 0;
      p.X.erase(p.X.begin() + static_cast<std::ptrdiff_t>(tip));
      if (hasV)
      {
        p.V.erase(p.V.begin() + static_cast<std::ptrdiff_t>(tip));
      }
      DropRepeats(p);
      work.push_back(std::move(p));
      continue;
    }
    // The crossing point P on edges a and b; its value interpolated on both.
    const Vec2 P = at.Point;
    Vec2 vP{};
    if (hasV)
    {
      const double ta = AlongSegment(p.X[a], p.X[(a + 1) % n], P);
      const double tb = AlongSegment(p.X[b], p.X[(b + 1) % n], P);
      const Vec2 va = (1.0 - ta) * p.V[a] + ta * p.V[(a + 1) % n];
      const Vec2 vb = (1.0 - tb) * p.V[b] + tb * p.V[(b + 1) % n];
      vP = 0.5 * (va + vb);
    }
    // Piece 1: P, x[a+1..b]; piece 2: P, x[b+1..n-1], x[0..a].
    LoopPiece p1, p2;
    p1.X.push_back(P);
    p1.X.insert(p1.X.end(), p.X.begin() + static_cast<std::ptrdiff_t>(a + 1),
      p.X.begin() + static_cast<std::ptrdiff_t>(b + 1));
    p2.X.push_back(P);
    p2.X.insert(p2.X.end(), p.X.begin() + static_cast<std::ptrdiff_t>(b + 1), p.X.end());
    p2.X.insert(p2.X.end(), p.X.begin(), p.X.begin() + static_cast<std::ptrdiff_t>(a + 1));
    if (hasV)
    {
      p1.V.push_back(vP);
      p1.V.insert(p1.V.end(), p.V.begin() + static_cast<std::ptrdiff_t>(a + 1),
        p.V.begin() + static_cast<std::ptrdiff_t>(b + 1));
      p2.V.push_back(vP);
      p2.V.insert(p2.V.end(), p.V.begin() + static_cast<std::ptrdiff_t>(b + 1), p.V.end());
      p2.V.insert(p2.V.end(), p.V.begin(), p.V.begin() + static_cast<std::ptrdiff_t>(a + 1));
    }
    DropRepeats(p1);
    DropRepeats(p2);
    work.push_back(std::move(p1));
    work.push_back(std::move(p2));
  }
  return done;
}

} // namespace bubbleflow
