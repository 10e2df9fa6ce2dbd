/**
 * @file ShapeMetrics.cxx
 * @brief Rasterisation, mask outlines, corners and curve distances.
 *
 * Everything internal works in pixel index coordinates (u, v) =
 * ((x - origin) / spacing): pixel (i, j) has its centre at (i, j), and the
 * boundary between pixels lies on half-integer lines. Results are mapped back
 * to world coordinates at the interface.
 */
#include "ShapeMetrics.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <utility>

namespace bubbleflow
{
namespace
{

using Loops = std::vector<std::vector<Vec2>>;

constexpr double Pi = 3.14159265358979323846;
constexpr double NaN = std::numeric_limits<double>::quiet_NaN();

/// Spacing of the curve samples for the distance metrics, pixels.
constexpr double SampleSpacingPixels = 0.5;
/// Spacing of the vertices the nearest-point search indexes, pixels. The
/// search is exact to within sqrt(d^2 + h^2/4) - d, i.e. h/2 at contact.
constexpr double SearchSpacingPixels = 0.25;
/// Spacing of the outline resampling used to measure turning, pixels.
constexpr double CornerSampleSpacing = 0.25;
/// How far a corner may be moved from the outline toward where its sides meet.
constexpr double MaxCornerExtrapolationPixels = 0.75;

double Length(Vec2 a) { return std::sqrt(Dot(a, a)); }

Vec2 ToIndex(const Grid2D& g, Vec2 p)
{
  return { (p.x - g.origin[0]) / g.spacing[0], (p.y - g.origin[1]) / g.spacing[1] };
}

Vec2 ToWorld(const Grid2D& g, Vec2 p)
{
  return { g.origin[0] + p.x * g.spacing[0], g.origin[1] + p.y * g.spacing[1] };
}

bool GridIsValid(const Grid2D& g)
{
  return g.nx > 0 && g.ny > 0 && std::isfinite(g.spacing[0]) && std::isfinite(g.spacing[1]) &&
    g.spacing[0] > 0.0 && g.spacing[1] > 0.0 && std::isfinite(g.origin[0]) && std::isfinite(g.origin[1]);
}

/// Loops usable as closed polygons: finite points, no repeated closing
/// point, at least 3 vertices. Anything else is dropped, not guessed at.
Loops CleanLoops(const Loops& loops)
{
  Loops out;
  for (const auto& loop : loops)
  {
    bool finite = std::all_of(loop.begin(), loop.end(),
      [](const Vec2& p) { return std::isfinite(p.x) && std::isfinite(p.y); });
    if (!finite)
    {
      continue;
    }
    std::vector<Vec2> l = loop;
    while (l.size() > 1 && l.front().x == l.back().x && l.front().y == l.back().y)
    {
      l.pop_back();
    }
    if (l.size() >= 3)
    {
      out.push_back(std::move(l));
    }
  }
  return out;
}

double SignedArea(const std::vector<Vec2>& loop)
{
  double twice = 0.0;
  for (std::size_t k = 0, n = loop.size(); k < n; ++k)
  {
    twice += Cross(loop[k], loop[(k + 1) % n]);
  }
  return 0.5 * twice;
}

/// Closed polyline with every segment split into pieces no longer than `h`.
/// `weights` (optional) receives the arc length each point stands for.
std::vector<Vec2> Densify(const std::vector<Vec2>& loop, double h, std::vector<double>* weights = nullptr)
{
  std::vector<Vec2> out;
  std::vector<double> seg;
  const std::size_t n = loop.size();
  for (std::size_t k = 0; k < n; ++k)
  {
    Vec2 a = loop[k];
    Vec2 b = loop[(k + 1) % n];
    double len = Length(b - a);
    int pieces = std::max(1, static_cast<int>(std::ceil(len / h - 1e-9)));
    for (int s = 0; s < pieces; ++s)
    {
      out.push_back(a + (static_cast<double>(s) / pieces) * (b - a));
      seg.push_back(len / pieces);
    }
  }
  if (weights)
  {
    weights->assign(out.size(), 0.0);
    for (std::size_t k = 0, m = out.size(); k < m; ++k)
    {
      (*weights)[k] = 0.5 * (seg[k] + seg[(k + m - 1) % m]);
    }
  }
  return out;
}

/// `count` points equally spaced by arc length along a closed polyline.
std::vector<Vec2> ResampleUniform(const std::vector<Vec2>& loop, std::size_t count)
{
  const std::size_t n = loop.size();
  std::vector<double> cum(n + 1, 0.0);
  for (std::size_t k = 0; k < n; ++k)
  {
    cum[k + 1] = cum[k] + Length(loop[(k + 1) % n] - loop[k]);
  }
  const double total = cum[n];
  std::vector<Vec2> out;
  out.reserve(count);
  std::size_t seg = 0;
  for (std::size_t s = 0; s < count; ++s)
  {
    double at = total * static_cast<double>(s) / static_cast<double>(count);
    while (seg + 1 < n && cum[seg + 1] <= at)
    {
      ++seg;
    }
    double len = cum[seg + 1] - cum[seg];
    double t = len > 0.0 ? (at - cum[seg]) / len : 0.0;
    out.push_back(loop[seg] + t * (loop[(seg + 1) % n] - loop[seg]));
  }
  return out;
}

double PointSegmentDistance2(Vec2 p, Vec2 a, Vec2 b)
{
  Vec2 ab = b - a;
  double len2 = Dot(ab, ab);
  double t = len2 > 0.0 ? std::clamp(Dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  Vec2 d = p - (a + t * ab);
  return Dot(d, d);
}

/// Nearest-point queries against closed polylines: a 2D k-d tree over densely
/// resampled vertices, refined with the two segments at the nearest vertex.
class PolylineDistance
{
public:
  PolylineDistance(const Loops& loops, double spacing)
  {
    for (const auto& loop : loops)
    {
      std::vector<Vec2> dense = Densify(loop, spacing);
      const int first = static_cast<int>(this->Points.size());
      const int m = static_cast<int>(dense.size());
      for (int k = 0; k < m; ++k)
      {
        this->Points.push_back(dense[k]);
        this->Prev.push_back(first + (k + m - 1) % m);
        this->Next.push_back(first + (k + 1) % m);
      }
    }
    this->Order.resize(this->Points.size());
    std::iota(this->Order.begin(), this->Order.end(), 0);
    this->Build(0, this->Order.size(), 0);
  }

  bool Empty() const { return this->Points.empty(); }

  /// Distance from `p` to the polylines (NaN when there are none).
  double Distance(Vec2 p) const
  {
    if (this->Points.empty())
    {
      return NaN;
    }
    int best = -1;
    double best2 = std::numeric_limits<double>::infinity();
    this->Nearest(p, 0, this->Order.size(), 0, best, best2);
    const Vec2 v = this->Points[best];
    double d2 = std::min(PointSegmentDistance2(p, v, this->Points[this->Next[best]]),
      PointSegmentDistance2(p, this->Points[this->Prev[best]], v));
    return std::sqrt(std::min(d2, best2));
  }

private:
  static double Coord(Vec2 p, int axis) { return axis == 0 ? p.x : p.y; }

  void Build(std::size_t lo, std::size_t hi, int axis)
  {
    if (hi - lo <= 1)
    {
      return;
    }
    std::size_t mid = lo + (hi - lo) / 2;
    std::nth_element(this->Order.begin() + lo, this->Order.begin() + mid, this->Order.begin() + hi,
      [&](int a, int b) { return Coord(this->Points[a], axis) < Coord(this->Points[b], axis); });
    this->Build(lo, mid, 1 - axis);
    this->Build(mid + 1, hi, 1 - axis);
  }

  void Nearest(Vec2 p, std::size_t lo, std::size_t hi, int axis, int& best, double& best2) const
  {
    if (lo >= hi)
    {
      return;
    }
    std::size_t mid = lo + (hi - lo) / 2;
    const int id = this->Order[mid];
    const Vec2 q = this->Points[id];
    Vec2 d = p - q;
    double d2 = Dot(d, d);
    if (d2 < best2)
    {
      best2 = d2;
      best = id;
    }
    double diff = Coord(p, axis) - Coord(q, axis);
    if (diff < 0.0)
    {
      this->Nearest(p, lo, mid, 1 - axis, best, best2);
      if (diff * diff < best2)
      {
        this->Nearest(p, mid + 1, hi, 1 - axis, best, best2);
      }
    }
    else
    {
      this->Nearest(p, mid + 1, hi, 1 - axis, best, best2);
      if (diff * diff < best2)
      {
        this->Nearest(p, lo, mid, 1 - axis, best, best2);
      }
    }
  }

  std::vector<Vec2> Points;
  std::vector<int> Prev;
  std::vector<int> Next;
  std::vector<int> Order;
};

/// Directed distances from arc-length weighted samples to `target`:
/// maximum and weighted mean, world units.
std::pair<double, double> DirectedDistance(
  const Loops& from, double spacing, const PolylineDistance& target)
{
  double maxD = 0.0;
  double sum = 0.0;
  double weight = 0.0;
  for (const auto& loop : from)
  {
    std::vector<double> w;
    std::vector<Vec2> samples = Densify(loop, spacing, &w);
    for (std::size_t k = 0; k < samples.size(); ++k)
    {
      double d = target.Distance(samples[k]);
      maxD = std::max(maxD, d);
      sum += w[k] * d;
      weight += w[k];
    }
  }
  return { maxD, weight > 0.0 ? sum / weight : NaN };
}

/// Marching squares on the mask's pixel centres at level 1/2, in index
/// coordinates. Every vertex is the midpoint of a lattice edge joining an
/// inside and an outside pixel centre, so it lies on the pixel-edge boundary
/// between them. Loops keep the inside on their left: outer boundaries run
/// counter-clockwise, holes clockwise. Diagonal pixel pairs count as
/// connected (8-connected regions). O(pixels + outline).
Loops OutlinesIndex(const Grid2D& g, const std::uint8_t* mask)
{
  Loops loops;
  if (!GridIsValid(g) || !mask)
  {
    return loops;
  }
  const long long nx = g.nx;
  const long long ny = g.ny;
  // Lattice edges of the padded node lattice i in [-1, nx], j in [-1, ny]:
  // horizontal (i,j)-(i+1,j) and vertical (i,j)-(i,j+1).
  const long long nH = (nx + 1) * (ny + 2);
  auto hEdge = [&](long long i, long long j) { return (j + 1) * (nx + 1) + (i + 1); };
  auto vEdge = [&](long long i, long long j) { return nH + (j + 1) * (nx + 2) + (i + 1); };
  auto edgePoint = [&](long long id) -> Vec2
  {
    if (id < nH)
    {
      return { static_cast<double>(id % (nx + 1) - 1) + 0.5, static_cast<double>(id / (nx + 1) - 1) };
    }
    id -= nH;
    return { static_cast<double>(id % (nx + 2) - 1), static_cast<double>(id / (nx + 2) - 1) + 0.5 };
  };
  auto inside = [&](long long i, long long j)
  { return i >= 0 && j >= 0 && i < nx && j < ny && mask[j * nx + i] != 0; };

  // Directed segments start edge -> end edge, one per crossing edge.
  std::vector<std::pair<long long, long long>> segments;
  for (long long j = -1; j < ny; ++j)
  {
    for (long long i = -1; i < nx; ++i)
    {
      // Corners counter-clockwise from the lower left, and the edge that
      // leaves each corner toward the next one.
      const bool in[4] = { inside(i, j), inside(i + 1, j), inside(i + 1, j + 1), inside(i, j + 1) };
      if (in[0] == in[1] && in[1] == in[2] && in[2] == in[3])
      {
        continue;
      }
      const long long edge[4] = { hEdge(i, j), vEdge(i + 1, j), hEdge(i, j + 1), vEdge(i, j) };
      for (int k = 0; k < 4; ++k)
      {
        if (!in[k] || in[(k + 1) % 4])
        {
          continue;
        }
        // The contour leaves the cell at the next outside-to-inside edge
        // counter-clockwise; in a saddle this cuts off the lone outside
        // corner, keeping the two inside corners connected.
        for (int s = 1; s < 4; ++s)
        {
          int m = (k + s) % 4;
          if (!in[m] && in[(m + 1) % 4])
          {
            segments.emplace_back(edge[k], edge[m]);
            break;
          }
        }
      }
    }
  }
  std::sort(segments.begin(), segments.end());
  std::vector<bool> used(segments.size(), false);
  auto find = [&](long long start) -> std::size_t
  {
    auto it = std::lower_bound(segments.begin(), segments.end(), std::make_pair(start, (long long)-1));
    return (it != segments.end() && it->first == start) ? static_cast<std::size_t>(it - segments.begin())
                                                        : segments.size();
  };
  for (std::size_t s0 = 0; s0 < segments.size(); ++s0)
  {
    if (used[s0])
    {
      continue;
    }
    std::vector<Vec2> loop;
    std::size_t s = s0;
    while (s < segments.size() && !used[s])
    {
      used[s] = true;
      loop.push_back(edgePoint(segments[s].first));
      s = find(segments[s].second);
    }
    if (loop.size() >= 3)
    {
      loops.push_back(std::move(loop));
    }
  }
  return loops;
}

/// Least-squares line through pts[from .. to] (circular indices): centroid and
/// unit direction; false if the points are not close to a line.
bool FitLine(const std::vector<Vec2>& pts, long long from, long long to, Vec2& c, Vec2& dir)
{
  const long long n = static_cast<long long>(pts.size());
  Vec2 sum{};
  long long count = 0;
  for (long long k = from; k <= to; ++k, ++count)
  {
    sum = sum + pts[((k % n) + n) % n];
  }
  if (count < 2)
  {
    return false;
  }
  c = (1.0 / static_cast<double>(count)) * sum;
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (long long k = from; k <= to; ++k)
  {
    Vec2 d = pts[((k % n) + n) % n] - c;
    sxx += d.x * d.x;
    sxy += d.x * d.y;
    syy += d.y * d.y;
  }
  double angle = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  dir = { std::cos(angle), std::sin(angle) };
  // Residual variance across the line: the smaller eigenvalue.
  double tr = sxx + syy;
  double det = sxx * syy - sxy * sxy;
  double small = 0.5 * tr - std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
  return small / static_cast<double>(count) < 0.2 * 0.2; // RMS across the line below 0.2 px
}

/// Corners along one outline loop (index coordinates), `sign` +1 for convex
/// (turning toward the inside, i.e. left), -1 for concave.
void LoopCorners(const std::vector<Vec2>& loop, double minTurn, int sign, std::vector<Vec2>& out)
{
  double length = 0.0;
  for (std::size_t k = 0; k < loop.size(); ++k)
  {
    length += Length(loop[(k + 1) % loop.size()] - loop[k]);
  }
  const long long n = static_cast<long long>(std::ceil(length / CornerSampleSpacing));
  if (n < 8)
  {
    return;
  }
  std::vector<Vec2> p = ResampleUniform(loop, static_cast<std::size_t>(n));
  const double h = length / static_cast<double>(n);
  // Chord in samples, limited so tiny loops still see distinct neighbours.
  const long long k = std::max(1LL, std::min(static_cast<long long>(std::lround(CornerChordPixels / h)), n / 4));
  auto at = [&](long long i) -> const Vec2& { return p[((i % n) + n) % n]; };
  std::vector<double> turn(n);
  for (long long i = 0; i < n; ++i)
  {
    Vec2 a = at(i) - at(i - k);
    Vec2 b = at(i + k) - at(i);
    turn[i] = sign * std::atan2(Cross(a, b), Dot(a, b));
  }
  const long long w = std::min(2 * k, (n - 1) / 2);
  for (long long i = 0; i < n; ++i)
  {
    if (turn[i] <= minTurn)
    {
      continue;
    }
    bool peak = true;
    for (long long s = 1; s <= w && peak; ++s)
    {
      peak = turn[i] > turn[((i - s) % n + n) % n] && turn[i] >= turn[(i + s) % n];
    }
    if (!peak)
    {
      continue;
    }
    // Place the corner where the straight sides meet, if they are straight:
    // the outline cuts a pixel corner diagonally, so the peak sample sits
    // about 0.35 px inside a sharp corner. Only within the pixel that holds
    // the peak (0.75 px): a rasterised acute tip (a star's) is truncated by
    // the pixels themselves, and the mask's corner is where its pixels end,
    // not where the ideal sides would meet outside the mask.
    Vec2 corner = p[i];
    Vec2 c1, d1, c2, d2;
    const long long lo = k / 2;
    const long long hi = std::min(5 * k / 2, n / 2 - 1);
    if (hi > lo + 2 && FitLine(p, i - hi, i - lo, c1, d1) && FitLine(p, i + lo, i + hi, c2, d2))
    {
      double den = Cross(d1, d2);
      if (std::abs(den) > std::sin(10.0 * Pi / 180.0))
      {
        double t = Cross(c2 - c1, d2) / den;
        Vec2 q = c1 + t * d1;
        if (Length(q - p[i]) < MaxCornerExtrapolationPixels)
        {
          corner = q;
        }
      }
    }
    out.push_back(corner);
  }
}

std::vector<Vec2> Corners(const Grid2D& grid, const std::uint8_t* mask, double minTurnDegrees, int sign)
{
  std::vector<Vec2> corners;
  const double minTurn = minTurnDegrees * Pi / 180.0;
  for (const auto& loop : OutlinesIndex(grid, mask))
  {
    LoopCorners(loop, minTurn, sign, corners);
  }
  for (auto& c : corners)
  {
    c = ToWorld(grid, c);
  }
  return corners;
}

} // namespace

std::vector<std::uint8_t> RasterizeLoops(const Grid2D& grid, const std::vector<std::vector<Vec2>>& loops)
{
  if (!GridIsValid(grid))
  {
    return {};
  }
  std::vector<std::uint8_t> out(grid.Size(), 0);
  const int nx = grid.nx;
  const int ny = grid.ny;
  // Crossings of every edge with the rows of pixel centres v = j. An edge
  // counts for row j when its endpoints lie on different sides of v = j with
  // the half-open rule (v > j), so shared vertices are counted once.
  std::vector<std::vector<double>> rows(ny);
  for (const auto& world : CleanLoops(loops))
  {
    const std::size_t n = world.size();
    for (std::size_t k = 0; k < n; ++k)
    {
      Vec2 a = ToIndex(grid, world[k]);
      Vec2 b = ToIndex(grid, world[(k + 1) % n]);
      if (a.y == b.y)
      {
        continue;
      }
      double lo = std::min(a.y, b.y);
      double hi = std::max(a.y, b.y);
      // Rows with lo <= j < hi, clipped to the grid.
      double first = std::max(0.0, std::ceil(lo));
      double last = std::min(static_cast<double>(ny - 1), std::ceil(hi) - 1.0);
      double slope = (b.x - a.x) / (b.y - a.y);
      for (double j = first; j <= last; j += 1.0)
      {
        rows[static_cast<int>(j)].push_back(a.x + (j - a.y) * slope);
      }
    }
  }
  for (int j = 0; j < ny; ++j)
  {
    auto& xs = rows[j];
    std::sort(xs.begin(), xs.end());
    std::uint8_t* row = out.data() + static_cast<std::size_t>(j) * nx;
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2)
    {
      // Pixel centres i with xs[k] <= i < xs[k + 1].
      double i0 = std::max(0.0, std::ceil(xs[k]));
      double i1 = std::min(static_cast<double>(nx), std::ceil(xs[k + 1]));
      if (i1 > i0)
      {
        std::fill(row + static_cast<int>(i0), row + static_cast<int>(i1), std::uint8_t{ 1 });
      }
    }
  }
  return out;
}

std::vector<std::vector<Vec2>> MaskOutlines(const Grid2D& grid, const std::uint8_t* mask)
{
  std::vector<std::vector<Vec2>> out;
  for (const auto& loop : OutlinesIndex(grid, mask))
  {
    std::vector<Vec2> dense = Densify(loop, SampleSpacingPixels);
    for (auto& p : dense)
    {
      p = ToWorld(grid, p);
    }
    out.push_back(std::move(dense));
  }
  return out;
}

std::vector<Vec2> ConvexCorners(const Grid2D& grid, const std::uint8_t* mask, double minTurnDegrees)
{
  return Corners(grid, mask, minTurnDegrees, +1);
}

std::vector<Vec2> ConcaveCorners(const Grid2D& grid, const std::uint8_t* mask, double minTurnDegrees)
{
  return Corners(grid, mask, minTurnDegrees, -1);
}

std::vector<std::vector<Vec2>> UnionBoundary(const std::vector<std::vector<Vec2>>& loops)
{
  // Directed edges keyed by their end points' exact coordinates: a wall of
  // two bubbles is the same points walked both ways (Bubble Flow's Bubbles
  // output copies them from one film).
  using Key = std::pair<double, double>;
  auto key = [](Vec2 p) { return Key{ p.x, p.y }; };
  std::map<std::pair<Key, Key>, int> edges;
  for (const auto& loop : loops)
  {
    for (std::size_t k = 0, n = loop.size(); k < n; ++k)
    {
      ++edges[{ key(loop[k]), key(loop[(k + 1) % n]) }];
    }
  }
  std::multimap<Key, Key> outer; // start -> end of the edges no other loop walks back
  for (const auto& e : edges)
  {
    const auto back = edges.find({ e.first.second, e.first.first });
    if (back == edges.end())
    {
      for (int c = 0; c < e.second; ++c)
      {
        outer.insert({ e.first.first, e.first.second });
      }
    }
  }
  std::size_t total = 0;
  for (const auto& loop : loops)
  {
    total += loop.size();
  }
  if (outer.size() == total)
  {
    return loops; // no shared walls
  }
  std::vector<std::vector<Vec2>> out;
  while (!outer.empty())
  {
    std::vector<Vec2> loop;
    const Key start = outer.begin()->first;
    Key at = start;
    while (true)
    {
      const auto it = outer.find(at);
      if (it == outer.end())
      {
        return loops; // the walls do not partition cleanly: measure all curves
      }
      loop.push_back({ at.first, at.second });
      at = it->second;
      outer.erase(it);
      if (at == start)
      {
        break;
      }
    }
    if (loop.size() >= 3)
    {
      out.push_back(std::move(loop));
    }
  }
  return out;
}

double LoopsArea(const std::vector<std::vector<Vec2>>& loops)
{
  double sum = 0.0;
  for (const auto& loop : CleanLoops(loops))
  {
    sum += SignedArea(loop);
  }
  return std::abs(sum);
}

double DistanceToLoops(Vec2 p, const std::vector<std::vector<Vec2>>& loops)
{
  double best2 = std::numeric_limits<double>::infinity();
  for (const auto& loop : loops)
  {
    const std::size_t n = loop.size();
    for (std::size_t k = 0; k < n; ++k)
    {
      best2 = std::min(best2, PointSegmentDistance2(p, loop[k], loop[(k + 1) % n]));
    }
  }
  return std::isinf(best2) ? NaN : std::sqrt(best2);
}

ShapeMetricsResult ComputeShapeMetrics(const Grid2D& grid, const std::uint8_t* mask,
  const std::vector<std::vector<Vec2>>& loops, double minTurnDegrees)
{
  ShapeMetricsResult r;
  if (!GridIsValid(grid) || !mask)
  {
    r.Hausdorff = r.MeanDistance = r.AreaError = r.MaxCornerGap = NaN;
    return r;
  }
  const Loops curve = CleanLoops(loops);

  // Overlap of the pixel-centre rasterisations.
  const std::vector<std::uint8_t> raster = RasterizeLoops(grid, curve);
  std::size_t inter = 0, uni = 0, maskCount = 0;
  for (std::size_t k = 0, n = grid.Size(); k < n; ++k)
  {
    const bool m = mask[k] != 0;
    const bool c = raster[k] != 0;
    inter += (m && c);
    uni += (m || c);
    maskCount += m;
  }
  r.IoU = uni > 0 ? static_cast<double>(inter) / static_cast<double>(uni) : 0.0;

  const double maskArea = static_cast<double>(maskCount) * grid.PixelArea();
  r.AreaError = maskArea > 0.0 ? std::abs(LoopsArea(curve) - maskArea) / maskArea : NaN;

  // Boundary <-> outline distances, in pixels along x. The boundary of the
  // union: a foam's inner walls are not part of the shape it takes.
  const double toPixels = 1.0 / grid.spacing[0];
  const double pixel = std::min(grid.spacing[0], grid.spacing[1]);
  const Loops outline = MaskOutlines(grid, mask);
  const Loops boundary = UnionBoundary(curve);
  if (!boundary.empty() && !outline.empty())
  {
    PolylineDistance toOutline(outline, SearchSpacingPixels * pixel);
    PolylineDistance toCurve(boundary, SearchSpacingPixels * pixel);
    auto [maxA, meanA] = DirectedDistance(boundary, SampleSpacingPixels * pixel, toOutline);
    auto [maxB, meanB] = DirectedDistance(outline, SampleSpacingPixels * pixel, toCurve);
    r.Hausdorff = std::max(maxA, maxB) * toPixels;
    r.MeanDistance = 0.5 * (meanA + meanB) * toPixels;
  }
  else
  {
    r.Hausdorff = r.MeanDistance = NaN;
  }

  // Convex corners of the target and how close the curve comes to each.
  const std::vector<Vec2> corners = ConvexCorners(grid, mask, minTurnDegrees);
  r.CornerCount = static_cast<int>(corners.size());
  r.MaxCornerGap = curve.empty() && !corners.empty() ? NaN : 0.0;
  if (!curve.empty())
  {
    for (const Vec2& c : corners)
    {
      r.MaxCornerGap = std::max(r.MaxCornerGap, DistanceToLoops(c, boundary) * toPixels);
    }
  }
  return r;
}

} // namespace bubbleflow
