/**
 * @file FoamSurfaceContact.cxx
 * @brief FindFoamContacts (outer-film vertices against the other bubbles'
 * outer triangles through a uniform grid) and MergeFoamContacts (relabel
 * with LabelFoamVoxels' ray casting, FoamSurfaceVoxels.cxx; close the thin
 * gaps; extract again).
 *
 * Merging goes through voxels rather than cutting and stitching the two
 * films: the labels already know which bubble every point belongs to, and
 * ExtractLabelSurface turns any labelling into films that share one sheet
 * between two bubbles, with the borders where they belong, so every
 * contact shape (a disk, an annulus, several at once) is handled the same
 * way and the result passes ValidateFoam by construction.
 */
#include "FoamSurfaceContact.h"

#include "FoamSurfaceBuild.h"
#include "FoamSurfaceContactInternal.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <utility>

namespace bubbleflow
{
namespace
{
/// Point grids: at most this many cells per point (then coarser cells).
constexpr std::size_t MaximumCellsPerPoint = 4;
/// Velocity lookup: rings of cells searched before falling back to all points.
constexpr int NearestMaximumRings = 6;

double Component(Vec3 v, int axis) { return axis == 0 ? v.x : (axis == 1 ? v.y : v.z); }

/// -1 when neither side of a triangle is the outside, else the bubble it bounds.
int OuterBubble(const RegionPair& r)
{
  if (r[0] == -1)
    return r[1];
  return r[1] == -1 ? r[0] : -1;
}

// ---------------------------------------------------------------------------
// Point grids.

/// Points binned into cubic cells of a dense grid over their bounding box
/// (compressed rows: the points of each cell in index order). Cells are
/// made coarser than asked when there would be more than a few per point,
/// so memory follows the points, not the box.
class PointGrid
{
public:
  void Build(const std::vector<Vec3>& X, const std::vector<std::size_t>& points, double cell)
  {
    this->Lo = points.empty() ? Vec3{} : X[points[0]];
    Vec3 hi = this->Lo;
    for (const std::size_t p : points)
    {
      this->Lo = { std::min(this->Lo.x, X[p].x), std::min(this->Lo.y, X[p].y), std::min(this->Lo.z, X[p].z) };
      hi = { std::max(hi.x, X[p].x), std::max(hi.y, X[p].y), std::max(hi.z, X[p].z) };
    }
    this->Cell = cell > 0.0 && std::isfinite(cell) ? cell : 1.0;
    const double budget = double(MaximumCellsPerPoint * points.size() + 64);
    for (;;)
    {
      double cells = 1.0;
      for (int a = 0; a < 3; ++a)
      {
        const double span = std::floor((Component(hi, a) - Component(this->Lo, a)) / this->Cell);
        this->N[a] = std::isfinite(span) ? 1 + static_cast<long long>(span) : 1; // non-finite points: one cell
        cells *= double(this->N[a]);
      }
      if (cells <= budget)
        break;
      this->Cell *= 1.25;
    }
    this->Start.assign(std::size_t(this->N[0] * this->N[1] * this->N[2]) + 1, 0);
    std::vector<std::size_t> cellOf(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
    {
      auto c = this->CellOf(X[points[i]]);
      for (int a = 0; a < 3; ++a)
        c[std::size_t(a)] = std::clamp(c[std::size_t(a)], 0LL, this->N[a] - 1);
      cellOf[i] = std::size_t((c[2] * this->N[1] + c[1]) * this->N[0] + c[0]);
      ++this->Start[cellOf[i] + 1];
    }
    for (std::size_t c = 1; c < this->Start.size(); ++c)
      this->Start[c] += this->Start[c - 1];
    this->Items.resize(points.size());
    std::vector<std::size_t> fill(this->Start.begin(), this->Start.end() - 1);
    for (std::size_t i = 0; i < points.size(); ++i)
      this->Items[fill[cellOf[i]]++] = points[i];
  }

  /// The cell of p; -1 or N below or beyond the box (cells that hold nothing).
  std::array<long long, 3> CellOf(Vec3 p) const
  {
    std::array<long long, 3> c;
    for (int a = 0; a < 3; ++a)
    {
      const double cell = std::floor((Component(p, a) - Component(this->Lo, a)) / this->Cell);
      // NaN compares false: cell -1.
      c[std::size_t(a)] = cell >= 0.0 ? static_cast<long long>(std::min(cell, double(this->N[a]))) : -1;
    }
    return c;
  }

  /// Calls f(point) for every point in cell (i, j, k).
  template <typename F>
  void ForCell(long long i, long long j, long long k, F&& f) const
  {
    if (i < 0 || j < 0 || k < 0 || i >= this->N[0] || j >= this->N[1] || k >= this->N[2])
      return;
    const std::size_t c = std::size_t((k * this->N[1] + j) * this->N[0] + i);
    for (std::size_t e = this->Start[c]; e < this->Start[c + 1]; ++e)
      f(this->Items[e]);
  }

  double CellSize() const { return this->Cell; }
  std::size_t CellCount() const { return this->Start.size() - 1; }
  /// The index of cell (i, j, k); CellCount() outside the grid.
  std::size_t CellIndex(long long i, long long j, long long k) const
  {
    if (i < 0 || j < 0 || k < 0 || i >= this->N[0] || j >= this->N[1] || k >= this->N[2])
      return this->CellCount();
    return std::size_t((k * this->N[1] + j) * this->N[0] + i);
  }
  /// Calls f(point) for every point in the cell of that index.
  template <typename F>
  void ForIndex(std::size_t c, F&& f) const
  {
    for (std::size_t e = this->Start[c]; e < this->Start[c + 1]; ++e)
      f(this->Items[e]);
  }

private:
  Vec3 Lo;
  double Cell{ 1.0 };
  long long N[3]{ 1, 1, 1 };
  std::vector<std::size_t> Start, Items;
};

double PointSegmentDistance2(Vec3 p, Vec3 a, Vec3 b)
{
  const Vec3 ab = b - a;
  const double l2 = Dot(ab, ab);
  const double t = l2 > 0.0 ? std::clamp(Dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
  const Vec3 d = p - (a + t * ab);
  return Dot(d, d);
}

/// Distance from p to the closed triangle abc: to its plane when p projects
/// inside it, else to the nearest of its edges.
double PointTriangleDistance(Vec3 p, Vec3 a, Vec3 b, Vec3 c)
{
  const Vec3 n = Cross(b - a, c - a);
  const double nn = Dot(n, n);
  if (nn > 0.0)
  {
    const double h = Dot(p - a, n) / nn;
    const Vec3 q = p - h * n;
    if (Dot(Cross(b - a, q - a), n) >= 0.0 && Dot(Cross(c - b, q - b), n) >= 0.0 && Dot(Cross(a - c, q - c), n) >= 0.0)
      return std::abs(h) * std::sqrt(nn);
  }
  return std::sqrt(
    std::min({ PointSegmentDistance2(p, a, b), PointSegmentDistance2(p, b, c), PointSegmentDistance2(p, c, a) }));
}

/// Per-vertex sorted lists in compressed rows.
struct VertexLists
{
  std::vector<std::size_t> Start;
  std::vector<int> Items;
  std::pair<const int*, const int*> Of(std::size_t v) const
  {
    return { this->Items.data() + this->Start[v], this->Items.data() + this->Start[v + 1] };
  }
};

/// The bubbles (ids >= 0) on either side of the triangles at each vertex;
/// with outerOnly, only those whose outer film ({bubble, -1}) reaches it.
VertexLists VertexBubbles(const FoamSurface& foam, bool outerOnly)
{
  // Two passes over the triangles (count, fill), then each vertex's short
  // list sorted and made unique in place.
  const std::size_t nv = foam.X.size();
  auto each = [&](auto&& f) {
    for (std::size_t t = 0; t < foam.Triangles.size(); ++t)
    {
      const RegionPair& r = foam.Regions[t];
      for (const std::size_t v : foam.Triangles[t])
        if (outerOnly)
        {
          if (OuterBubble(r) >= 0)
            f(v, OuterBubble(r));
        }
        else
          for (const int b : r)
            if (b >= 0)
              f(v, b);
    }
  };
  std::vector<std::size_t> start(nv + 1, 0);
  each([&](std::size_t v, int) { ++start[v + 1]; });
  for (std::size_t v = 0; v < nv; ++v)
    start[v + 1] += start[v];
  std::vector<int> items(start[nv]);
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  each([&](std::size_t v, int b) { items[fill[v]++] = b; });

  VertexLists lists;
  lists.Start.assign(nv + 1, 0);
  lists.Items.reserve(items.size());
  for (std::size_t v = 0; v < nv; ++v)
  {
    int* b = items.data() + start[v];
    int* e = items.data() + start[v + 1];
    std::sort(b, e);
    lists.Items.insert(lists.Items.end(), b, std::unique(b, e));
    lists.Start[v + 1] = lists.Items.size();
  }
  return lists;
}

std::uint64_t PairKey(int a, int b)
{
  return (std::uint64_t(std::uint32_t(std::min(a, b))) << 32) | std::uint32_t(std::max(a, b));
}

/// True if vertex v lies within kContactBorderRings edges of a border vertex
/// whose triangles touch both bubbles p and q (where their films already
/// meet). Asked only of the few vertices found facing another bubble within
/// the gap: a search from there instead of one from every border vertex
/// (which cost 13 % of a step of the 1000-bubble packing).
bool NearSharedBorder(const FoamSurface& foam, const FoamConnectivity& c, std::size_t v, int p, int q)
{
  std::vector<std::size_t> reached{ v }, frontier{ v }, grown;
  for (int ring = 0; ring < kContactBorderRings; ++ring)
  {
    grown.clear();
    for (const std::size_t u : frontier)
      for (std::size_t i = c.VertexStart[u]; i < c.VertexStart[u + 1]; ++i)
        for (const std::size_t w : foam.Triangles[c.VertexTriangles[i]])
          if (std::find(reached.begin(), reached.end(), w) == reached.end())
          {
            reached.push_back(w);
            grown.push_back(w);
          }
    frontier.swap(grown);
  }
  for (const std::size_t s : reached)
  {
    if (c.BorderDegree[s] == 0)
      continue;
    bool touchesP = false, touchesQ = false;
    for (std::size_t i = c.VertexStart[s]; i < c.VertexStart[s + 1]; ++i)
      for (const int b : foam.Regions[c.VertexTriangles[i]])
      {
        touchesP = touchesP || b == p;
        touchesQ = touchesQ || b == q;
      }
    if (touchesP && touchesQ)
      return true;
  }
  return false;
}

/// Mean length of the outer films' edges (each counted per triangle).
double MeanOuterEdgeLength(const FoamSurface& foam)
{
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t t = 0; t < foam.Triangles.size(); ++t)
    if (OuterBubble(foam.Regions[t]) >= 0)
    {
      const Triangle& tri = foam.Triangles[t];
      sum += Norm(foam.X[tri[1]] - foam.X[tri[0]]) + Norm(foam.X[tri[2]] - foam.X[tri[1]]) +
        Norm(foam.X[tri[0]] - foam.X[tri[2]]);
      count += 3;
    }
  return count ? sum / double(count) : 0.0;
}

/// A vertex within the gap of another bubble's outer triangle.
struct ContactHit
{
  std::uint64_t Pair;
  std::size_t Vertex;
  double Distance;
  bool operator<(const ContactHit& o) const
  {
    if (this->Pair != o.Pair)
      return this->Pair < o.Pair;
    return this->Vertex != o.Vertex ? this->Vertex < o.Vertex : this->Distance < o.Distance;
  }
};

/// One contact per pair: the smallest distance and the distinct vertices.
std::vector<FoamContact> GatherContacts(std::vector<ContactHit>& hits)
{
  std::sort(hits.begin(), hits.end());
  std::vector<FoamContact> contacts;
  for (std::size_t s = 0; s < hits.size(); ++s)
  {
    const bool newPair = s == 0 || hits[s].Pair != hits[s - 1].Pair;
    if (newPair)
    {
      FoamContact contact;
      contact.A = int(hits[s].Pair >> 32);
      contact.B = int(hits[s].Pair & 0xffffffffu);
      contact.Distance = hits[s].Distance;
      contacts.push_back(contact);
    }
    FoamContact& contact = contacts.back();
    contact.Distance = std::min(contact.Distance, hits[s].Distance);
    if (newPair || hits[s].Vertex != hits[s - 1].Vertex)
      ++contact.Vertices;
  }
  return contacts;
}

// ---------------------------------------------------------------------------
// Merging.

std::size_t VoxelIndex(const Grid3D& g, long long i, long long j, long long k)
{
  return std::size_t((k * g.ny + j) * g.nx + i);
}

/// The grid of spacing h around the foam's bounding box, kMergePaddingVoxels
/// of outside on every side, centred on the box.
bool MergeGrid(const FoamSurface& foam, double h, Grid3D& g, std::string& error)
{
  Vec3 lo = foam.X[0], hi = foam.X[0];
  for (const Vec3& p : foam.X)
  {
    lo = { std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z) };
    hi = { std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z) };
  }
  double voxels = 1.0;
  for (int a = 0; a < 3; ++a)
  {
    const double extent = Component(hi, a) - Component(lo, a);
    const double sides = std::ceil(extent / h) + 1.0 + 2.0 * kMergePaddingVoxels;
    voxels *= sides;
    if (!(voxels <= double(kDefaultMaximumVoxels)))
    {
      std::ostringstream msg;
      msg << "merging contacts at edge length " << h * kMergeVoxelsPerEdge << " needs more than "
          << kDefaultMaximumVoxels << " voxels for the foam's extent (" << extent << " along " << "xyz"[a]
          << "); give a larger edge length";
      error = msg.str();
      return false;
    }
    const int n = int(sides);
    (a == 0 ? g.nx : (a == 1 ? g.ny : g.nz)) = n;
    g.spacing[a] = h;
    g.origin[a] = 0.5 * (Component(lo, a) + Component(hi, a)) - 0.5 * double(n - 1) * h;
  }
  return true;
}

/// The outside voxels of thin gaps between two different bubbles, given to
/// the nearer one (see MergeFoamContacts). Reads `labels`, writes the result.
std::size_t CloseThinGaps(const Grid3D& g, double gap, std::vector<int>& labels)
{
  const int span = int(std::floor(gap / g.spacing[0] + 1e-9)) + 2; // bubble voxels at most this far apart
  const std::vector<int> before = labels;
  const long long n[3] = { g.nx, g.ny, g.nz };
  std::size_t closed = 0;
  for (long long k = 0; k < n[2]; ++k)
    for (long long j = 0; j < n[1]; ++j)
      for (long long i = 0; i < n[0]; ++i)
      {
        const std::size_t v = VoxelIndex(g, i, j, k);
        if (before[v] != -1)
          continue;
        int bestSpan = span + 1, bestLabel = -1;
        for (int a = 0; a < 3; ++a)
        {
          // The nearest bubble voxel on each side along axis a.
          int found[2] = { -1, -1 }, offset[2] = { 0, 0 };
          for (int side = 0; side < 2; ++side)
            for (int d = 1; d < span; ++d)
            {
              long long q[3] = { i, j, k };
              q[a] += side == 0 ? -d : d;
              if (q[a] < 0 || q[a] >= n[a])
                break;
              const int l = before[VoxelIndex(g, q[0], q[1], q[2])];
              if (l >= 0)
              {
                found[side] = l;
                offset[side] = d;
                break;
              }
            }
          if (found[0] < 0 || found[1] < 0 || found[0] == found[1] || offset[0] + offset[1] > span)
            continue;
          const int label = offset[0] != offset[1] ? (offset[0] < offset[1] ? found[0] : found[1])
                                                   : std::min(found[0], found[1]);
          if (offset[0] + offset[1] < bestSpan)
          {
            bestSpan = offset[0] + offset[1];
            bestLabel = label;
          }
        }
        if (bestLabel >= 0)
        {
          labels[v] = bestLabel;
          ++closed;
        }
      }
  return closed;
}

/// Outside voxels that no face-connected path of outside voxels joins to the
/// grid's boundary (trapped by the closing) go to a neighbouring bubble: the
/// smallest id among their labelled neighbours, layer by layer inward.
std::size_t FillTrappedOutside(const Grid3D& g, std::vector<int>& labels)
{
  const long long n[3] = { g.nx, g.ny, g.nz };
  std::vector<char> open(labels.size(), 0);
  std::vector<std::size_t> stack;
  for (long long k = 0; k < n[2]; ++k)
    for (long long j = 0; j < n[1]; ++j)
      for (long long i = 0; i < n[0]; ++i)
      {
        const bool boundary = i == 0 || j == 0 || k == 0 || i == n[0] - 1 || j == n[1] - 1 || k == n[2] - 1;
        const std::size_t v = VoxelIndex(g, i, j, k);
        if (boundary && labels[v] == -1)
        {
          open[v] = 1;
          stack.push_back(v);
        }
      }
  const long long stride[3] = { 1, n[0], n[0] * n[1] };
  auto neighbours = [&](std::size_t v, auto&& f) {
    const long long i = (long long)v;
    const long long c[3] = { i % n[0], (i / n[0]) % n[1], i / (n[0] * n[1]) };
    for (int a = 0; a < 3; ++a)
    {
      if (c[a] > 0)
        f(std::size_t((long long)v - stride[a]));
      if (c[a] < n[a] - 1)
        f(std::size_t((long long)v + stride[a]));
    }
  };
  while (!stack.empty())
  {
    const std::size_t v = stack.back();
    stack.pop_back();
    neighbours(v, [&](std::size_t w) {
      if (!open[w] && labels[w] == -1)
      {
        open[w] = 1;
        stack.push_back(w);
      }
    });
  }
  std::vector<std::size_t> trapped;
  for (std::size_t v = 0; v < labels.size(); ++v)
    if (labels[v] == -1 && !open[v])
      trapped.push_back(v);
  const std::size_t count = trapped.size();
  while (!trapped.empty())
  {
    std::vector<std::pair<std::size_t, int>> layer;
    std::vector<std::size_t> rest;
    for (const std::size_t v : trapped)
    {
      int best = -1;
      neighbours(v, [&](std::size_t w) {
        if (labels[w] >= 0 && (best < 0 || labels[w] < best))
          best = labels[w];
      });
      if (best >= 0)
        layer.push_back({ v, best });
      else
        rest.push_back(v);
    }
    if (layer.empty())
      break; // cannot happen: a trapped region is bounded by bubble voxels
    for (const auto& [v, l] : layer)
      labels[v] = l;
    trapped.swap(rest);
  }
  return count;
}

/// For each new vertex, the mean over the bubbles around it of the value
/// (velocity, film thickness) of the nearest old vertex of that bubble.
template <class T>
std::vector<T> CarryVelocities(
  const FoamSurface& before, const std::vector<T>& values, const FoamSurface& after, double cell)
{
  const VertexLists oldBubbles = VertexBubbles(before, false), newBubbles = VertexBubbles(after, false);
  std::vector<std::size_t> all(before.X.size());
  for (std::size_t v = 0; v < all.size(); ++v)
    all[v] = v;
  PointGrid grid;
  grid.Build(before.X, all, cell);
  auto touches = [&](std::size_t v, int bubble) {
    const auto [b, e] = oldBubbles.Of(v);
    return std::binary_search(b, e, bubble);
  };
  std::vector<T> V(after.X.size());
  for (std::size_t v = 0; v < after.X.size(); ++v)
  {
    const Vec3 p = after.X[v];
    const auto [b, e] = newBubbles.Of(v);
    T sum{};
    int count = 0;
    for (const int* bubble = b; bubble != e; ++bubble)
    {
      std::size_t best = before.X.size();
      double bestD2 = HUGE_VAL;
      auto consider = [&](std::size_t w) {
        const Vec3 d = before.X[w] - p;
        const double d2 = Dot(d, d);
        if (touches(w, *bubble) && (d2 < bestD2 || (d2 == bestD2 && w < best)))
        {
          bestD2 = d2;
          best = w;
        }
      };
      const auto c = grid.CellOf(p);
      // Ring r of cells around p's: everything beyond it is at least
      // r cells away, so a point found within that is the nearest.
      for (int r = 0; r <= NearestMaximumRings; ++r)
      {
        for (long long dk = -r; dk <= r; ++dk)
          for (long long dj = -r; dj <= r; ++dj)
            for (long long di = -r; di <= r; ++di)
              if (std::max({ std::abs(di), std::abs(dj), std::abs(dk) }) == r)
                grid.ForCell(c[0] + di, c[1] + dj, c[2] + dk, consider);
        if (best < before.X.size() && std::sqrt(bestD2) <= r * grid.CellSize())
          break;
      }
      if (!(best < before.X.size() && std::sqrt(bestD2) <= NearestMaximumRings * grid.CellSize()))
        for (std::size_t w = 0; w < before.X.size(); ++w)
          consider(w);
      if (best < before.X.size())
      {
        sum += values[best];
        ++count;
      }
    }
    V[v] = count > 0 ? (1.0 / count) * sum : T{};
  }
  return V;
}

/// Unit normal of bubble b's outer film at triangle t, pointing out of b.
Vec3 OuterNormal(const FoamSurface& foam, std::size_t t, int b)
{
  const Triangle& tri = foam.Triangles[t];
  Vec3 n = Cross(foam.X[tri[1]] - foam.X[tri[0]], foam.X[tri[2]] - foam.X[tri[0]]);
  if (foam.Regions[t][1] == b)
  {
    n = -1.0 * n;
  }
  const double len = Norm(n);
  return len > 0.0 ? (1.0 / len) * n : Vec3{};
}

/// facing(v, p, nt) is true when bubble p's outer film at vertex v faces
/// bubble q's outer triangle t (nt its unit normal out of q): their outward
/// normals more than 120 degrees apart (the outside between them narrower
/// than 60 degrees). Where two bubbles already meet along a border at
/// Plateau's 120 degrees the outside between their films is 120 degrees
/// wide (normals 60 degrees apart), so a film next to its own border is
/// never taken for a contact; films pressed together just beyond a fresh
/// wall's border, nearly tangent, are. The film normals at the vertices are
/// computed once each, when first asked.
class FacingTest
{
public:
  FacingTest(const FoamSurface& foam, const FoamConnectivity& c, const VertexLists& outer)
    : Foam(foam)
    , C(c)
    , Outer(outer)
    , Normal(outer.Items.size())
    , Known(outer.Items.size(), 0)
  {
  }

  /// `p` points into Outer's list of v; `nt` is OuterNormal(foam, t, q).
  bool operator()(std::size_t v, const int* p, Vec3 nt)
  {
    const std::size_t k = std::size_t(p - this->Outer.Items.data());
    if (!this->Known[k])
    {
      // p's film normal at v, once per (vertex, bubble), summed over v's
      // triangles in order as the test needs it.
      Vec3 nv{};
      for (std::size_t i = this->C.VertexStart[v]; i < this->C.VertexStart[v + 1]; ++i)
      {
        const std::size_t u = this->C.VertexTriangles[i];
        if (OuterBubble(this->Foam.Regions[u]) == *p)
        {
          nv += OuterNormal(this->Foam, u, *p);
        }
      }
      const double len = Norm(nv);
      this->Known[k] = len > 0.0 ? 1 : 2;
      this->Normal[k] = len > 0.0 ? (1.0 / len) * nv : Vec3{};
    }
    return this->Known[k] == 1 && Dot(this->Normal[k], nt) < kContactFacingCosine;
  }

private:
  const FoamSurface& Foam;
  const FoamConnectivity& C;
  const VertexLists& Outer;
  std::vector<Vec3> Normal;
  std::vector<char> Known; ///< per (vertex, bubble): 0 not yet, 1 a normal, 2 none
};
} // namespace

std::vector<FoamContact> FindFoamContacts(const FoamSurface& foam, const FoamConnectivity& c, double gap)
{
  if (!(gap > 0.0) || !std::isfinite(gap) || foam.Triangles.empty())
    return {};
  const VertexLists outer = VertexBubbles(foam, true);
  std::vector<std::size_t> outerVertices;
  for (std::size_t v = 0; v < foam.X.size(); ++v)
    if (outer.Start[v + 1] > outer.Start[v])
      outerVertices.push_back(v);
  // Cells of at least an edge: a triangle's box grown by the gap spans a
  // few cells, not hundreds when the gap is a small fraction of an edge.
  PointGrid grid;
  grid.Build(foam.X, outerVertices, std::max(gap, MeanOuterEdgeLength(foam)));

  // Per cell, the least and the largest bubble of its points' outer films:
  // an outer triangle with only its own bubble's vertices around (away from
  // the borders) is skipped without visiting them (measured: 7.8 -> 6.8 ms
  // a search at 100 bubbles; in a dense packing most triangles are near a
  // border).
  std::vector<int> cellLo(grid.CellCount() + 1, std::numeric_limits<int>::max()), cellHi(grid.CellCount() + 1, -1);
  for (std::size_t cell = 0; cell < grid.CellCount(); ++cell)
    grid.ForIndex(cell, [&](std::size_t v) {
      const auto [pb, pe] = outer.Of(v);
      for (const int* p = pb; p != pe; ++p)
      {
        cellLo[cell] = std::min(cellLo[cell], *p);
        cellHi[cell] = std::max(cellHi[cell], *p);
      }
    });
  const auto othersNear = [&](const std::array<long long, 3>& c0, const std::array<long long, 3>& c1, int q) {
    for (long long k = c0[2]; k <= c1[2]; ++k)
      for (long long j = c0[1]; j <= c1[1]; ++j)
        for (long long i = c0[0]; i <= c1[0]; ++i)
        {
          const std::size_t cell = grid.CellIndex(i, j, k);
          if (cellHi[cell] >= 0 && (cellLo[cell] != q || cellHi[cell] != q))
            return true;
        }
    return false;
  };
  std::vector<ContactHit> hits;
  FacingTest facing(foam, c, outer);
  for (std::size_t t = 0; t < foam.Triangles.size(); ++t)
  {
    const int q = OuterBubble(foam.Regions[t]);
    if (q < 0)
      continue;
    const Triangle& tri = foam.Triangles[t];
    const Vec3 a = foam.X[tri[0]], b = foam.X[tri[1]], cc = foam.X[tri[2]];
    const Vec3 lo{ std::min({ a.x, b.x, cc.x }) - gap, std::min({ a.y, b.y, cc.y }) - gap,
      std::min({ a.z, b.z, cc.z }) - gap };
    const Vec3 hi{ std::max({ a.x, b.x, cc.x }) + gap, std::max({ a.y, b.y, cc.y }) + gap,
      std::max({ a.z, b.z, cc.z }) + gap };
    const auto c0 = grid.CellOf(lo), c1 = grid.CellOf(hi);
    if (!othersNear(c0, c1, q))
      continue;
    const Vec3 nt = OuterNormal(foam, t, q);
    for (long long k = c0[2]; k <= c1[2]; ++k)
      for (long long j = c0[1]; j <= c1[1]; ++j)
        for (long long i = c0[0]; i <= c1[0]; ++i)
          grid.ForCell(i, j, k, [&](std::size_t v) {
            const Vec3 x = foam.X[v];
            // Outside the triangle's box grown by the gap: farther than the gap.
            if (v == tri[0] || v == tri[1] || v == tri[2] || x.x < lo.x || x.y < lo.y || x.z < lo.z || x.x > hi.x ||
              x.y > hi.y || x.z > hi.z)
              return;
            double d = -1.0; // measured once, for the first bubble that asks
            const auto [pb, pe] = outer.Of(v);
            for (const int* p = pb; p != pe; ++p)
            {
              if (*p == q)
                continue;
              if (d < 0.0)
                d = PointTriangleDistance(foam.X[v], a, b, cc);
              if (d < gap && facing(v, p, nt))
                hits.push_back({ PairKey(*p, q), v, d });
            }
          });
  }
  // Near a border the two bubbles already share, their films meet
  // legitimately: those hits do not count.
  hits.erase(std::remove_if(hits.begin(), hits.end(),
               [&](const ContactHit& h) {
                 return NearSharedBorder(foam, c, h.Vertex, int(h.Pair >> 32), int(h.Pair & 0xffffffffu));
               }),
    hits.end());
  return GatherContacts(hits);
}

bool MergeFoamContacts(FoamSurface& foam, double edgeLength, double gap, std::string& error, FoamMergeStats* stats)
{
  if (!(std::isfinite(edgeLength) && edgeLength > 0.0))
  {
    std::ostringstream msg;
    msg << "merging contacts needs a positive finite edge length (got " << edgeLength << ")";
    error = msg.str();
    return false;
  }
  if (!(std::isfinite(gap) && gap >= 0.0))
  {
    std::ostringstream msg;
    msg << "merging contacts needs a gap >= 0 (got " << gap << ")";
    error = msg.str();
    return false;
  }
  std::string why;
  if (!ValidateFoam(foam, why, false))
  {
    error = "cannot merge contacts in this foam: " + why;
    return false;
  }
  const int bubbleCount = FoamBubbleCount(foam);
  const double h = edgeLength / kMergeVoxelsPerEdge;
  LabelVolume volume;
  if (!MergeGrid(foam, h, volume.Grid, error))
    return false;
  foam_contact_detail::LabelValidFoam(foam, volume.Grid, volume.Labels);
  FoamMergeStats done;
  done.Grid = volume.Grid;
  done.ClosedVoxels = CloseThinGaps(volume.Grid, gap, volume.Labels);
  done.PocketVoxels = FillTrappedOutside(volume.Grid, volume.Labels);

  // The full extraction with its check for crossing films: it costs 1.5 s
  // of a 2.3 s merge of the 1000-bubble packing (the whole foam's triangles
  // against each other), but the relabelled voxels can give crossing films
  // (seen on the jack filled at SeedScale 0.6), and a foam with crossing
  // films must stop the run with a message, not go on silently wrong.
  FoamSurface merged;
  if (!ExtractLabelSurface(volume, merged, why))
  {
    error = "merging contacts: the relabelled foam could not be extracted (" + why +
      "); the edge length may be too coarse for the smallest bubble";
    return false;
  }
  if (FoamBubbleCount(merged) != bubbleCount)
  {
    std::ostringstream msg;
    msg << "merging contacts at edge length " << edgeLength << " lost bubble " << FoamBubbleCount(merged)
        << " or later (thinner than a voxel of " << h << "); give a smaller edge length";
    error = msg.str();
    return false;
  }
  if (!foam.V.empty())
    merged.V = CarryVelocities(foam, foam.V, merged, edgeLength);
  if (!foam.H.empty())
    merged.H = CarryVelocities(foam, foam.H, merged, edgeLength);
  foam = std::move(merged);
  if (stats)
    *stats = done;
  return true;
}

} // namespace bubbleflow
