/**
 * @file FoamSurfaceLabelRepair.cxx
 * @brief The voxel topology repair shared by the 3D foam builders
 * (FoamSurfaceBuildInternal.h): labels sampled at voxel centres are
 * relabelled, cheapest first, until every 2 x 2 x 2 block is one of the
 * shapes a partition into cells has at a point. The geometry the labels
 * sample (balls and their power diagram, or a target's Voronoi cells) says
 * what each change costs.
 */
#include "FoamSurfaceBuildInternal.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace bubbleflow
{
namespace foam_build_detail
{
namespace
{
/**
 * How far a 2 x 2 x 2 block of labels (index dx + 2 dy + 4 dz) is from one
 * of the four shapes a partition into convex cells has at a point: one
 * region, a film (two), a border (three wedges) or a tetrahedral corner
 * (four regions, all six pairs touching). Counted: 2 x 2 squares with four
 * label changes (a checkerboard edge or four regions at one edge), labels
 * whose voxels or whose complement fall apart within the block (sheets
 * touching at an edge or a point), more than four labels, four labels with
 * a pair that does not touch. Checked by enumeration: the 4^8 blocks of up
 * to four labels that count zero are exactly those four shapes.
 */
int BlockViolations(const std::array<int, 8>& L)
{
  if (std::all_of(L.begin(), L.end(), [&](int l) { return l == L[0]; }))
    return 0;
  int violations = 0;
  for (int a = 0; a < 3; ++a)
  {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    for (int s = 0; s < 2; ++s)
    {
      const int o[4] = { s << a, (s << a) | (1 << u), (s << a) | (1 << u) | (1 << v), (s << a) | (1 << v) };
      int changes = 0;
      for (int c = 0; c < 4; ++c)
        changes += L[std::size_t(o[c])] != L[std::size_t(o[(c + 1) % 4])] ? 1 : 0;
      violations += changes == 4 ? 1 : 0;
    }
  }
  // Connected parts of {o : (L[o] == label) == inside} along block faces.
  auto parts = [&](int label, bool inside) {
    int seen = 0, count = 0;
    for (int start = 0; start < 8; ++start)
    {
      if ((seen >> start & 1) || (L[std::size_t(start)] == label) != inside)
        continue;
      ++count;
      int stack[8], n = 0;
      stack[n++] = start;
      seen |= 1 << start;
      while (n > 0)
      {
        const int x = stack[--n];
        for (int a = 0; a < 3; ++a)
        {
          const int y = x ^ (1 << a);
          if (!(seen >> y & 1) && (L[std::size_t(y)] == label) == inside)
          {
            seen |= 1 << y;
            stack[n++] = y;
          }
        }
      }
    }
    return count;
  };
  int distinct[8], nd = 0;
  for (const int l : L)
    if (std::find(distinct, distinct + nd, l) == distinct + nd)
      distinct[nd++] = l;
  for (int i = 0; i < nd; ++i)
    violations += (parts(distinct[i], true) > 1 ? 1 : 0) + (parts(distinct[i], false) > 1 ? 1 : 0);
  if (nd > 4)
    violations += nd - 4;
  if (nd == 4)
  {
    int pairs = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
      {
        bool touch = false;
        for (int o = 0; o < 8 && !touch; ++o)
          for (int a = 0; a < 3 && !touch; ++a)
            touch = L[std::size_t(o)] == distinct[i] && L[std::size_t(o ^ (1 << a))] == distinct[j];
        pairs += touch ? 1 : 0;
      }
    violations += pairs < 6 ? 1 : 0;
  }
  return violations;
}

/**
 * Relabels the voxels the geometry leaves least certain until every block
 * has one of the four shapes BlockViolations accepts: sampled at voxel
 * centres, a border running obliquely to the grid leaves checkerboard edges and
 * pinched sheets, and a tetrahedral corner can come out as two corners
 * joined by four walls at one edge. A change gives a voxel the label of a
 * region present in its block (or the outside) and costs the distance from
 * its centre to the boundary it crosses (RegionGeometry::Crossing, at most
 * the given maximum): the cheapest change that lowers
 * the violations of the blocks around it is made, or, where no single
 * change does, the cheapest pair within the block. The total falls at every
 * change, so the repair ends. No change makes a label vanish, nor gives a
 * voxel a region that may not touch a region labelled next to it
 * (RegionGeometry::MayTouch). Returns the blocks
 * still in violation (zero in every configuration the tests build).
 *
 * The state of the repair (labels, populations) and its steps; Run is the
 * whole repair.
 */
class LabelRepair
{
public:
  using Index = std::array<long long, 3>;

  LabelRepair(const RegionGeometry& geometry, const Grid3D& g, std::vector<int>& labels, std::size_t regions,
    double maximumCost)
    : B(geometry)
    , G(g)
    , Labels(labels)
    , n{ g.nx, g.ny, g.nz }
    , cn{ n[0] + 1, n[1] + 1, n[2] + 1 }
    , MaximumCost(maximumCost)
    , Population(regions, 0)
  {
    for (const int l : labels)
      if (l >= 0)
        ++this->Population[std::size_t(l)];
  }

  /// Repairs the blocks in violation, counting the voxels relabelled in
  /// `changed`; returns the blocks still in violation.
  std::size_t Run(std::size_t& changed);

private:
  /// One or two voxels of a block, the labels they would get, the cost.
  struct Change
  {
    double Cost{ std::numeric_limits<double>::infinity() };
    Index Voxel[2]{};
    int Label[2]{ 0, 0 };
    int Count{ 0 };
  };

  bool InGrid(const Index& p) const
  {
    return p[0] >= 0 && p[1] >= 0 && p[2] >= 0 && p[0] < n[0] && p[1] < n[1] && p[2] < n[2];
  }
  std::size_t VoxelId(const Index& p) const { return std::size_t((p[2] * n[1] + p[1]) * n[0] + p[0]); }
  std::size_t CornerId(const Index& c) const { return std::size_t((c[2] * cn[1] + c[1]) * cn[0] + c[0]); }
  int Label(const Index& p) const { return this->InGrid(p) ? this->Labels[this->VoxelId(p)] : -1; }
  /// The labels of the block around corner c (index dx + 2 dy + 4 dz).
  std::array<int, 8> Block(const Index& c) const
  {
    std::array<int, 8> L;
    for (int o = 0; o < 8; ++o)
      L[std::size_t(o)] = this->Label({ c[0] - 1 + (o & 1), c[1] - 1 + (o >> 1 & 1), c[2] - 1 + (o >> 2 & 1) });
    return L;
  }
  int Around(const Index* p, int count) const;
  double Cost(const Index& p, int to) const;
  bool Allowed(const Index& p, int to) const;
  void Relabel(const Index& p, int to);
  Change CheapestChange(const Index& c, const std::array<int, 8>& L);
  void CheapestSingle(const Index* voxels, int nv, const int* candidates, int nc, Change& best);
  void CheapestPair(const Index* voxels, int nv, const int* candidates, int nc, Change& best);

  const RegionGeometry& B;
  const Grid3D& G;
  std::vector<int>& Labels;
  const long long n[3];
  const long long cn[3];
  const double MaximumCost;
  std::vector<std::size_t> Population;
};

/// The violations of the blocks around the given voxels (each block once).
int LabelRepair::Around(const Index* p, int count) const
{
  Index seen[16];
  int ns = 0, sum = 0;
  for (int i = 0; i < count; ++i)
    for (int o = 0; o < 8; ++o)
    {
      const Index c{ p[i][0] + (o & 1), p[i][1] + (o >> 1 & 1), p[i][2] + (o >> 2 & 1) };
      if (std::find(seen, seen + ns, c) != seen + ns)
        continue;
      seen[ns++] = c;
      sum += BlockViolations(this->Block(c));
    }
  return sum;
}

/// The distance from voxel p's centre to the boundary between its region
/// and `to`; infinite beyond MaximumCost or for no change.
double LabelRepair::Cost(const Index& p, int to) const
{
  const Grid3D& g = this->G;
  const int from = this->Labels[this->VoxelId(p)];
  if (to == from)
    return std::numeric_limits<double>::infinity();
  const Vec3 x{ g.origin[0] + double(p[0]) * g.spacing[0], g.origin[1] + double(p[1]) * g.spacing[1],
    g.origin[2] + double(p[2]) * g.spacing[2] };
  const double c = this->B.Crossing(from, to, x);
  return c <= this->MaximumCost ? c : std::numeric_limits<double>::infinity();
}

/// No label may vanish, and no voxel may take a region that may not touch a
/// region labelled next to it.
bool LabelRepair::Allowed(const Index& p, int to) const
{
  const int from = this->Labels[this->VoxelId(p)];
  if (from >= 0 && this->Population[std::size_t(from)] <= 1)
    return false;
  if (to < 0)
    return true;
  for (int d = 0; d < 27; ++d)
  {
    const int l = this->Label({ p[0] + d % 3 - 1, p[1] + (d / 3) % 3 - 1, p[2] + d / 9 - 1 });
    if (d != 13 && l >= 0 && l != to && !this->B.MayTouch(l, to))
      return false;
  }
  return true;
}

void LabelRepair::Relabel(const Index& p, int to)
{
  int& l = this->Labels[this->VoxelId(p)];
  if (l >= 0)
    --this->Population[std::size_t(l)];
  l = to;
  if (l >= 0)
    ++this->Population[std::size_t(l)];
}

/// The cheapest single change in the block at corner c that helps, else
/// the cheapest pair (Count 0 when none helps).
LabelRepair::Change LabelRepair::CheapestChange(const Index& c, const std::array<int, 8>& L)
{
  Index voxels[8];
  int nv = 0;
  for (int o = 0; o < 8; ++o)
  {
    const Index p{ c[0] - 1 + (o & 1), c[1] - 1 + (o >> 1 & 1), c[2] - 1 + (o >> 2 & 1) };
    if (this->InGrid(p))
      voxels[nv++] = p;
  }
  int candidates[9], nc = 0;
  candidates[nc++] = -1;
  for (const int l : L)
    if (std::find(candidates, candidates + nc, l) == candidates + nc)
      candidates[nc++] = l;

  Change best;
  this->CheapestSingle(voxels, nv, candidates, nc, best);
  if (best.Count == 0)
  {
    this->CheapestPair(voxels, nv, candidates, nc, best);
    if (std::isfinite(best.Cost))
      best.Count = 2;
  }
  return best;
}

void LabelRepair::CheapestSingle(const Index* voxels, int nv, const int* candidates, int nc, Change& best)
{
  for (int i = 0; i < nv; ++i)
  {
    const int from = this->Labels[this->VoxelId(voxels[i])];
    const int before = this->Around(&voxels[i], 1);
    for (int k = 0; k < nc; ++k)
    {
      const int to = candidates[k];
      const double price = this->Cost(voxels[i], to);
      if (!(price < best.Cost) || !this->Allowed(voxels[i], to))
        continue;
      this->Relabel(voxels[i], to);
      const int after = this->Around(&voxels[i], 1);
      this->Relabel(voxels[i], from);
      if (after < before)
      {
        best.Cost = price;
        best.Voxel[0] = voxels[i];
        best.Label[0] = to;
        best.Count = 1;
      }
    }
  }
}

void LabelRepair::CheapestPair(const Index* voxels, int nv, const int* candidates, int nc, Change& best)
{
  for (int i = 0; i < nv; ++i)
    for (int j = i + 1; j < nv; ++j)
    {
      const Index pair[2] = { voxels[i], voxels[j] };
      const int from[2] = { this->Labels[this->VoxelId(pair[0])], this->Labels[this->VoxelId(pair[1])] };
      const int before = this->Around(pair, 2);
      for (int ki = 0; ki < nc; ++ki)
        for (int kj = 0; kj < nc; ++kj)
        {
          const int to[2] = { candidates[ki], candidates[kj] };
          const double price = this->Cost(pair[0], to[0]) + this->Cost(pair[1], to[1]);
          if (!(price < best.Cost) || !this->Allowed(pair[0], to[0]) || !this->Allowed(pair[1], to[1]))
            continue;
          this->Relabel(pair[0], to[0]);
          this->Relabel(pair[1], to[1]);
          const int after = this->Around(pair, 2);
          this->Relabel(pair[1], from[1]);
          this->Relabel(pair[0], from[0]);
          if (after < before)
          {
            best.Cost = price;
            best.Voxel[0] = pair[0];
            best.Voxel[1] = pair[1];
            best.Label[0] = to[0];
            best.Label[1] = to[1];
          }
        }
    }
}

std::size_t LabelRepair::Run(std::size_t& changed)
{
  std::vector<char> queued(std::size_t(cn[0] * cn[1] * cn[2]), 0);
  std::vector<Index> work;
  for (long long K = 0; K < cn[2]; ++K)
    for (long long J = 0; J < cn[1]; ++J)
      for (long long I = 0; I < cn[0]; ++I)
        if (BlockViolations(this->Block({ I, J, K })) > 0)
        {
          queued[this->CornerId({ I, J, K })] = 1;
          work.push_back({ I, J, K });
        }
  changed = 0;
  for (std::size_t w = 0; w < work.size(); ++w)
  {
    const Index c = work[w];
    queued[this->CornerId(c)] = 0;
    const std::array<int, 8> L = this->Block(c);
    if (BlockViolations(L) == 0)
      continue;
    const Change best = this->CheapestChange(c, L);
    if (best.Count == 0)
      continue; // stuck: left for the projection's fallback
    for (int i = 0; i < best.Count; ++i)
    {
      this->Relabel(best.Voxel[i], best.Label[i]);
      ++changed;
      for (int o = 0; o < 8; ++o)
      {
        const Index b{ best.Voxel[i][0] + (o & 1), best.Voxel[i][1] + (o >> 1 & 1), best.Voxel[i][2] + (o >> 2 & 1) };
        if (!queued[this->CornerId(b)])
        {
          queued[this->CornerId(b)] = 1;
          work.push_back(b);
        }
      }
    }
  }
  std::size_t remaining = 0;
  for (long long K = 0; K < cn[2]; ++K)
    for (long long J = 0; J < cn[1]; ++J)
      for (long long I = 0; I < cn[0]; ++I)
        remaining += BlockViolations(this->Block({ I, J, K })) > 0 ? 1 : 0;
  return remaining;
}
} // namespace

void SeparateRegions(const RegionGeometry& geometry, const Grid3D& g, std::vector<int>& labels)
{
  auto centre = [&](long long i, long long j, long long k) {
    return Vec3{ g.origin[0] + double(i) * g.spacing[0], g.origin[1] + double(j) * g.spacing[1],
      g.origin[2] + double(k) * g.spacing[2] };
  };
  for (long long k = 0; k < g.nz; ++k)
    for (long long j = 0; j < g.ny; ++j)
      for (long long i = 0; i < g.nx; ++i)
      {
        const std::size_t v = std::size_t((k * g.ny + j) * g.nx + i);
        for (int d = 0; d < 27 && labels[v] >= 0; ++d)
        {
          const long long ii = i + d % 3 - 1, jj = j + (d / 3) % 3 - 1, kk = k + d / 9 - 1;
          if (d == 13 || ii < 0 || jj < 0 || kk < 0 || ii >= g.nx || jj >= g.ny || kk >= g.nz)
            continue;
          const std::size_t w = std::size_t((kk * g.ny + jj) * g.nx + ii);
          const int a = labels[v], b = labels[w];
          if (b < 0 || a == b || geometry.MayTouch(a, b))
            continue;
          if (geometry.Depth(a, centre(i, j, k)) < geometry.Depth(b, centre(ii, jj, kk)))
            labels[v] = -1;
          else
            labels[w] = -1;
        }
      }
}

std::size_t RepairLabelTopology(const RegionGeometry& geometry, const Grid3D& g, std::vector<int>& labels,
  std::size_t regions, double maximumCost, std::size_t& changed)
{
  return LabelRepair(geometry, g, labels, regions, maximumCost).Run(changed);
}

} // namespace foam_build_detail
} // namespace bubbleflow
