/**
 * @file FoamSurfaceFill.cxx
 * @brief FillVolumeWithFoam (FoamSurfaceBuild.h): a centroidal Voronoi
 * tessellation of a 3D target's inside voxels, resampled at the edge length,
 * its voxel topology repaired, and extracted as a 3D foam (issue 19).
 *
 * As in 2D (FoamFill.cxx) the tessellation is computed on the voxels, each
 * going to its exactly nearest site (a bucket grid of the sites), so every
 * bubble's target volume is its voxels' volume and the targets add up to
 * the mask's. Each 26-connected part of the mask (MaskTopology.h's parts,
 * so Bubble Seed and Foam Seed count parts alike) gets its own sites in
 * proportion to its volume. The labels are then resampled on a grid of the
 * edge length (the majority of each block), where two parts may not touch
 * and the shapes of a partition into cells are restored by the repair the
 * ball foam uses (FoamSurfaceLabelRepair.cxx), before ExtractLabelSurface.
 */
#include "FoamSurfaceBuildInternal.h"
#include "MaskTopology.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

namespace bubbleflow
{
namespace
{
using namespace foam_build_detail;
using Index3 = std::array<int, 3>;

/// Lloyd's iterations stop once no site moves more than this (voxels).
constexpr double ConvergedShiftVoxels = 1e-3;
/// The repair moves a label across a boundary at most this far (voxels of
/// the resampled grid), as for the ball foam.
constexpr double MaximumRelabelVoxels = 1.5;
/// Rounds of (pieces merged, topology repaired) before giving up.
constexpr int ConnectRounds = 4;
/// Smoothing passes of the extraction (ExtractLabelSurface's default).
constexpr int FillSmoothing = 10;

Index3 Coordinates(const Grid3D& g, std::size_t v)
{
  const std::size_t nx = std::size_t(g.nx), nxy = nx * std::size_t(g.ny);
  return { int(v % nx), int((v / nx) % std::size_t(g.ny)), int(v / nxy) };
}

std::size_t VoxelIndex(const Grid3D& g, const Index3& p)
{
  return (std::size_t(p[2]) * std::size_t(g.ny) + std::size_t(p[1])) * std::size_t(g.nx) + std::size_t(p[0]);
}

bool InGrid(const Grid3D& g, const Index3& p)
{
  return p[0] >= 0 && p[1] >= 0 && p[2] >= 0 && p[0] < g.nx && p[1] < g.ny && p[2] < g.nz;
}

Vec3 World(const Grid3D& g, Vec3 index)
{
  return { g.origin[0] + index.x * g.spacing[0], g.origin[1] + index.y * g.spacing[1],
    g.origin[2] + index.z * g.spacing[2] };
}

Vec3 AsVec(const Index3& p) { return { double(p[0]), double(p[1]), double(p[2]) }; }

bool CheckVolumeInputs(const Grid3D& g, const std::vector<unsigned char>& mask, const VolumeFoamOptions& o,
  std::size_t& inside, std::string& error)
{
  std::ostringstream msg;
  const double s = g.spacing[0];
  if (g.nx <= 0 || g.ny <= 0 || g.nz <= 0 || mask.size() != g.Size())
    msg << "the mask has " << mask.size() << " values for a " << g.nx << " x " << g.ny << " x " << g.nz
        << " volume; give one value per voxel";
  else if (g.Size() > kDefaultMaximumVoxels)
    msg << "the target has " << g.Size() << " voxels, more than " << kDefaultMaximumVoxels
        << "; resample it coarser (Surface To Target Volume's Dimensions)";
  else if (!(s > 0.0) || !std::isfinite(s) || !std::isfinite(g.origin[0] + g.origin[1] + g.origin[2]))
    msg << "the target's spacing must be positive and finite and its origin finite";
  else if (std::abs(g.spacing[1] - s) > 1e-6 * s || std::abs(g.spacing[2] - s) > 1e-6 * s)
    msg << "the target's voxels are not cubes (spacing " << g.spacing[0] << " x " << g.spacing[1] << " x "
        << g.spacing[2] << "); resample it to cubic voxels (Surface To Target Volume does, or ParaView's "
        << "Resample To Image with equal spacing)";
  else if (o.NumberOfBubbles < 1)
    msg << "the number of bubbles is " << o.NumberOfBubbles << "; ask for at least 1";
  else if (!(o.EdgeLength >= 0.0) || !std::isfinite(o.EdgeLength))
    msg << "the edge length is " << o.EdgeLength << "; give 0 (one voxel) or a positive number of world units";
  else if (o.LloydIterations < 0)
    msg << "the number of Lloyd iterations is " << o.LloydIterations << "; give 0 or more";
  if (msg.str().empty())
  {
    inside = std::size_t(std::count_if(mask.begin(), mask.end(), [](unsigned char v) { return v != 0; }));
    if (inside == 0)
      msg << "the target has no inside voxels; check the target volume (its TargetMask array)";
    else if (std::size_t(o.NumberOfBubbles) > inside)
      msg << o.NumberOfBubbles << " bubbles is more than the " << inside
          << " inside voxels of the target; ask for fewer bubbles or use a finer target volume";
  }
  error = msg.str();
  return error.empty();
}

/// One 26-connected part of the mask and its sites.
struct Part
{
  std::vector<std::size_t> Voxels;
  Index3 Lo{}, Hi{};
  std::vector<int> Sites; ///< global site ids
};

/// The mask's 26-connected parts (part id per voxel, -1 outside).
void FindParts(const Grid3D& g, const std::vector<unsigned char>& mask, std::vector<int>& partOf,
  std::vector<Part>& parts)
{
  partOf.assign(g.Size(), -1);
  std::vector<std::size_t> stack;
  for (std::size_t v = 0; v < g.Size(); ++v)
  {
    if (!mask[v] || partOf[v] >= 0)
      continue;
    const int id = int(parts.size());
    parts.emplace_back();
    Part& part = parts.back();
    part.Lo = part.Hi = Coordinates(g, v);
    partOf[v] = id;
    stack.assign(1, v);
    while (!stack.empty())
    {
      const std::size_t w = stack.back();
      stack.pop_back();
      part.Voxels.push_back(w);
      const Index3 p = Coordinates(g, w);
      for (int a = 0; a < 3; ++a)
      {
        part.Lo[a] = std::min(part.Lo[a], p[a]);
        part.Hi[a] = std::max(part.Hi[a], p[a]);
      }
      for (int d = 0; d < 27; ++d)
      {
        const Index3 q{ p[0] + d % 3 - 1, p[1] + (d / 3) % 3 - 1, p[2] + d / 9 - 1 };
        if (d == 13 || !InGrid(g, q))
          continue;
        const std::size_t u = VoxelIndex(g, q);
        if (mask[u] && partOf[u] < 0)
        {
          partOf[u] = id;
          stack.push_back(u);
        }
      }
    }
    std::sort(part.Voxels.begin(), part.Voxels.end());
  }
}

/// Bubbles a part needs at least: one, or three around each of its holes
/// (its genus, MaskTopology.h; the 2D fill's rule, FoamFill.cxx), so that
/// no bubble has to go around a hole.
int MinimumSites(const Grid3D& g, const std::vector<int>& partOf, int id, const Part& part)
{
  Grid3D sub;
  sub.nx = part.Hi[0] - part.Lo[0] + 3;
  sub.ny = part.Hi[1] - part.Lo[1] + 3;
  sub.nz = part.Hi[2] - part.Lo[2] + 3;
  std::vector<std::uint8_t> mask(sub.Size(), 0);
  for (const std::size_t v : part.Voxels)
  {
    const Index3 p = Coordinates(g, v);
    const Index3 q{ p[0] - part.Lo[0] + 1, p[1] - part.Lo[1] + 1, p[2] - part.Lo[2] + 1 };
    mask[VoxelIndex(sub, q)] = partOf[v] == id ? 1 : 0;
  }
  MaskTopology topology;
  std::string error;
  if (!ComputeMaskTopology(sub, mask.data(), topology, error))
    return 1;
  return int(std::max<long long>(1, 3 * topology.Genus));
}

/// Sites per part: each its minimum (MinimumSites; the foam has more
/// bubbles than asked when the holes need them), the rest by the largest
/// remainder of the volume share, never more than a part's voxels.
/// Returns the number of bubbles.
int ShareSites(const Grid3D& g, const std::vector<int>& partOf, std::vector<Part>& parts, int bubbles,
  std::size_t inside, std::string& error)
{
  const int n = int(parts.size());
  if (n > bubbles)
  {
    std::ostringstream msg;
    msg << "the target has " << n << " separate parts but only " << bubbles
        << " bubbles were asked for; ask for at least one bubble per part";
    error = msg.str();
    return 0;
  }
  std::vector<int> share(std::size_t(n), 1);
  int needed = 0;
  for (int c = 0; c < n; ++c)
  {
    const Part& part = parts[std::size_t(c)];
    share[std::size_t(c)] = std::min(int(part.Voxels.size()), MinimumSites(g, partOf, c, part));
    needed += share[std::size_t(c)];
  }
  const int total = std::max(bubbles, needed);
  std::vector<std::pair<double, int>> rest;
  int left = total - needed;
  for (int c = 0; c < n; ++c)
  {
    const Part& part = parts[std::size_t(c)];
    const double want = double(total) * double(part.Voxels.size()) / double(inside) - share[std::size_t(c)];
    const int whole = std::max(0, std::min({ left, int(std::floor(want)),
      int(part.Voxels.size()) - share[std::size_t(c)] }));
    share[std::size_t(c)] += whole;
    left -= whole;
    rest.push_back({ -(want - std::floor(want)), c });
  }
  std::sort(rest.begin(), rest.end());
  for (std::size_t k = 0, tries = 0; left > 0 && tries < 4 * rest.size() * std::size_t(total); k = (k + 1) % rest.size(), ++tries)
  {
    const int c = rest[k].second;
    if (std::size_t(share[std::size_t(c)]) < parts[std::size_t(c)].Voxels.size())
    {
      ++share[std::size_t(c)];
      --left;
    }
  }
  int next = 0;
  for (int c = 0; c < n; ++c)
    for (int k = 0; k < share[std::size_t(c)]; ++k)
      parts[std::size_t(c)].Sites.push_back(next++);
  return next;
}

/// The sites of one part in a uniform bucket grid (voxel index units), for
/// exact nearest-site queries.
class SiteGrid
{
public:
  SiteGrid(const std::vector<Vec3>& sites, const Part& part)
    : Sites(sites)
  {
    Vec3 lo = AsVec(part.Lo), hi = AsVec(part.Hi);
    for (const int id : part.Sites)
    {
      const Vec3 s = sites[std::size_t(id)];
      lo = { std::min(lo.x, s.x), std::min(lo.y, s.y), std::min(lo.z, s.z) };
      hi = { std::max(hi.x, s.x), std::max(hi.y, s.y), std::max(hi.z, s.z) };
    }
    this->Lo = lo;
    const Vec3 size = hi - lo + Vec3{ 1.0, 1.0, 1.0 };
    this->Cell = std::max(1.0, std::cbrt(size.x * size.y * size.z / double(part.Sites.size())));
    this->N = { int(size.x / this->Cell) + 1, int(size.y / this->Cell) + 1, int(size.z / this->Cell) + 1 };
    this->Buckets.assign(std::size_t(this->N[0]) * std::size_t(this->N[1]) * std::size_t(this->N[2]), {});
    for (const int id : part.Sites)
      this->Buckets[this->Bucket(this->CellOf(sites[std::size_t(id)]))].push_back(id);
  }

  int Nearest(Vec3 p) const
  {
    const Index3 c = this->CellOf(p);
    int best = -1;
    double bestD = std::numeric_limits<double>::infinity();
    const int maxRing = std::max({ this->N[0], this->N[1], this->N[2] });
    for (int r = 0; r <= maxRing; ++r)
    {
      for (int dz = -r; dz <= r; ++dz)
        for (int dy = -r; dy <= r; ++dy)
          for (int dx = -r; dx <= r; ++dx)
          {
            if (std::max({ std::abs(dx), std::abs(dy), std::abs(dz) }) != r)
              continue; // only the shell of ring r
            const Index3 q{ c[0] + dx, c[1] + dy, c[2] + dz };
            if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= this->N[0] || q[1] >= this->N[1] || q[2] >= this->N[2])
              continue;
            for (const int id : this->Buckets[this->Bucket(q)])
            {
              const double dd = Length2(this->Sites[std::size_t(id)] - p);
              if (dd < bestD || (dd == bestD && id < best))
              {
                bestD = dd;
                best = id;
              }
            }
          }
      // Cells of ring r + 1 are at least r cells away from p's cell.
      if (best >= 0 && bestD <= (r * this->Cell) * (r * this->Cell))
        break;
    }
    return best;
  }

private:
  Index3 CellOf(Vec3 p) const
  {
    auto clamp = [&](double v, int n) { return std::min(n - 1, std::max(0, int(std::floor(v / this->Cell)))); };
    return { clamp(p.x - this->Lo.x, this->N[0]), clamp(p.y - this->Lo.y, this->N[1]), clamp(p.z - this->Lo.z, this->N[2]) };
  }
  std::size_t Bucket(const Index3& c) const
  {
    return (std::size_t(c[2]) * std::size_t(this->N[1]) + std::size_t(c[1])) * std::size_t(this->N[0]) + std::size_t(c[0]);
  }
  const std::vector<Vec3>& Sites;
  Vec3 Lo;
  double Cell{ 1.0 };
  Index3 N{ 1, 1, 1 };
  std::vector<std::vector<int>> Buckets;
};

/// Van der Corput radical inverse: the Halton sequence's coordinates.
double RadicalInverse(unsigned k, unsigned base)
{
  double inv = 1.0 / base, f = inv, r = 0.0;
  for (; k > 0; k /= base, f *= inv)
    r += f * (k % base);
  return r;
}

/// Deterministic, well spread starting sites: Halton points of the part's
/// bounding box that land on distinct voxels of the part (stride fallback).
void StartSites(const Grid3D& g, const std::vector<int>& partOf, int partId, const Part& part,
  std::vector<Vec3>& sites)
{
  std::vector<std::size_t> chosen;
  const std::size_t want = part.Sites.size();
  std::vector<char> taken(part.Voxels.size(), 0);
  auto take = [&](std::size_t v) {
    const auto it = std::lower_bound(part.Voxels.begin(), part.Voxels.end(), v);
    char& t = taken[std::size_t(it - part.Voxels.begin())];
    if (!t)
      chosen.push_back(v);
    t = 1;
  };
  for (unsigned k = 1; chosen.size() < want && k < 200 * want + 10000; ++k)
  {
    const Index3 p{ part.Lo[0] + int(RadicalInverse(k, 2) * (part.Hi[0] - part.Lo[0] + 1)),
      part.Lo[1] + int(RadicalInverse(k, 3) * (part.Hi[1] - part.Lo[1] + 1)),
      part.Lo[2] + int(RadicalInverse(k, 5) * (part.Hi[2] - part.Lo[2] + 1)) };
    if (InGrid(g, p) && partOf[VoxelIndex(g, p)] == partId)
      take(VoxelIndex(g, p));
  }
  for (std::size_t k = 0; chosen.size() < want && k < part.Voxels.size(); ++k)
    take(part.Voxels[k]);
  for (std::size_t k = 0; k < want; ++k)
    sites[std::size_t(part.Sites[k])] = AsVec(Coordinates(g, chosen[k]));
}

/// Lloyd's iterations of one part; `label` receives the site of every
/// voxel. Returns the iterations run.
int LloydPart(const Grid3D& g, const Part& part, std::vector<Vec3>& sites, int iterations, std::vector<int>& label)
{
  std::vector<Vec3> sum(sites.size());
  std::vector<std::size_t> count(sites.size());
  int ran = 0;
  for (int it = 0; it <= iterations; ++it)
  {
    const SiteGrid grid(sites, part);
    for (const int id : part.Sites)
    {
      sum[std::size_t(id)] = {};
      count[std::size_t(id)] = 0;
    }
    for (const std::size_t v : part.Voxels)
    {
      const Vec3 x = AsVec(Coordinates(g, v));
      const int s = grid.Nearest(x);
      label[v] = s;
      sum[std::size_t(s)] += x;
      ++count[std::size_t(s)];
    }
    if (it == iterations)
      break; // the labels of the final sites
    double shift = 0.0;
    for (const int id : part.Sites)
    {
      const std::size_t i = std::size_t(id);
      // A site that lost every voxel restarts on a voxel of the part.
      const Vec3 next = count[i] > 0 ? (1.0 / double(count[i])) * sum[i]
                                     : AsVec(Coordinates(g, part.Voxels[(i * 7919u) % part.Voxels.size()])) +
          Vec3{ 1e-3 * double(i % 7), 1e-3 * double(i % 5), 1e-3 * double(i % 3) };
      shift = std::max(shift, Norm(next - sites[i]));
      sites[i] = next;
    }
    ++ran;
    if (shift < ConvergedShiftVoxels)
      iterations = it + 1; // one more pass labels the converged sites
  }
  return ran;
}
} // namespace

namespace
{
/// The regions of a filled target as the repair sees them: Voronoi cells of
/// the sites (world units), cut by the mask's surface (its signed distance,
/// sampled at the nearest voxel of the target grid); bubbles of different
/// parts may not touch.
class FillGeometry : public RegionGeometry
{
public:
  FillGeometry(const Grid3D& fine, const std::vector<float>& signedDistance, const std::vector<Vec3>& sites,
    const std::vector<int>& sitePart)
    : Fine(fine)
    , SD(signedDistance)
    , Sites(sites)
    , SitePart(sitePart)
  {
  }
  double Crossing(int from, int to, Vec3 x) const override
  {
    if (from >= 0 && to >= 0)
    {
      const Vec3 a = this->Sites[std::size_t(from)], b = this->Sites[std::size_t(to)];
      const double d = Norm(b - a);
      return d > 0.0 ? (Length2(x - b) - Length2(x - a)) / (2.0 * d) : std::numeric_limits<double>::infinity();
    }
    return from >= 0 ? -this->Signed(x) : this->Signed(x);
  }
  bool MayTouch(int a, int b) const override { return this->SitePart[std::size_t(a)] == this->SitePart[std::size_t(b)]; }
  double Depth(int, Vec3 x) const override { return -this->Signed(x); }

private:
  /// The signed distance (< 0 inside) at the voxel nearest x; beyond the
  /// grid, outside by at least the distance to it.
  double Signed(Vec3 x) const
  {
    const Grid3D& g = this->Fine;
    const int n[3] = { g.nx, g.ny, g.nz };
    const double c[3] = { x.x, x.y, x.z };
    Index3 p{};
    double beyond = 0.0;
    for (int a = 0; a < 3; ++a)
    {
      const double u = (c[a] - g.origin[a]) / g.spacing[a];
      const double clamped = std::min(double(n[a] - 1), std::max(0.0, u));
      beyond = std::max(beyond, std::abs(u - clamped) * g.spacing[a]);
      p[a] = int(std::lround(clamped));
    }
    return std::max(double(this->SD[VoxelIndex(g, p)]), beyond);
  }
  const Grid3D& Fine;
  const std::vector<float>& SD;
  const std::vector<Vec3>& Sites;
  const std::vector<int>& SitePart;
};

/// Makes every label one face-connected piece: each smaller piece goes to
/// the label of its part it shares most voxel faces with (failing that,
/// most of its 26 neighbours; failing that, the outside). The largest piece
/// stays, so no label vanishes. Returns the voxels relabelled.
std::size_t MergePieces(const Grid3D& g, std::vector<int>& labels, std::size_t n, const std::vector<int>& sitePart)
{
  std::vector<std::vector<std::vector<std::size_t>>> pieces(n);
  std::vector<char> seen(g.Size(), 0);
  for (std::size_t v = 0; v < g.Size(); ++v)
  {
    if (labels[v] < 0 || seen[v])
      continue;
    const int l = labels[v];
    std::vector<std::size_t> piece{ v };
    seen[v] = 1;
    for (std::size_t k = 0; k < piece.size(); ++k)
    {
      const Index3 p = Coordinates(g, piece[k]);
      for (int f = 0; f < 6; ++f)
      {
        Index3 q = p;
        q[f / 2] += f % 2 ? 1 : -1;
        if (InGrid(g, q) && !seen[VoxelIndex(g, q)] && labels[VoxelIndex(g, q)] == l)
        {
          seen[VoxelIndex(g, q)] = 1;
          piece.push_back(VoxelIndex(g, q));
        }
      }
    }
    pieces[std::size_t(l)].push_back(std::move(piece));
  }
  std::size_t moved = 0;
  for (std::size_t l = 0; l < n; ++l)
  {
    auto& list = pieces[l];
    std::sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
    for (std::size_t k = 1; k < list.size(); ++k)
    {
      std::map<int, std::array<std::size_t, 2>> touching; // label -> faces, 26-neighbours
      for (const std::size_t v : list[k])
      {
        const Index3 p = Coordinates(g, v);
        for (int d = 0; d < 27; ++d)
        {
          const Index3 q{ p[0] + d % 3 - 1, p[1] + (d / 3) % 3 - 1, p[2] + d / 9 - 1 };
          const int m = InGrid(g, q) ? labels[VoxelIndex(g, q)] : -1;
          if (m < 0 || std::size_t(m) == l || sitePart[std::size_t(m)] != sitePart[l])
            continue;
          const bool face = std::abs(d % 3 - 1) + std::abs((d / 3) % 3 - 1) + std::abs(d / 9 - 1) == 1;
          ++touching[m][face ? 0 : 1];
        }
      }
      int to = -1;
      std::array<std::size_t, 2> best{ 0, 0 };
      for (const auto& [m, count] : touching)
        if (count > best)
        {
          best = count;
          to = m;
        }
      for (const std::size_t v : list[k])
        labels[v] = to;
      moved += list[k].size();
    }
  }
  return moved;
}

/// The labels resampled on a grid `factor` times coarser: the majority of
/// each block (ties to the bubble of smallest id, a bubble before the
/// outside), the coarse voxel at the block's centre.
void Resample(const Grid3D& fine, const std::vector<int>& labels, int factor, LabelVolume& coarse)
{
  Grid3D& g = coarse.Grid;
  g.nx = (fine.nx + factor - 1) / factor;
  g.ny = (fine.ny + factor - 1) / factor;
  g.nz = (fine.nz + factor - 1) / factor;
  for (int a = 0; a < 3; ++a)
  {
    g.spacing[a] = fine.spacing[a] * factor;
    g.origin[a] = fine.origin[a] + 0.5 * (factor - 1) * fine.spacing[a];
  }
  coarse.Labels.assign(g.Size(), -1);
  std::map<int, int> votes;
  for (std::size_t c = 0; c < g.Size(); ++c)
  {
    const Index3 P = Coordinates(g, c);
    votes.clear();
    for (int dz = 0; dz < factor; ++dz)
      for (int dy = 0; dy < factor; ++dy)
        for (int dx = 0; dx < factor; ++dx)
        {
          const Index3 p{ P[0] * factor + dx, P[1] * factor + dy, P[2] * factor + dz };
          ++votes[InGrid(fine, p) ? labels[VoxelIndex(fine, p)] : -1];
        }
    int best = -1, most = -1;
    for (const auto& [l, count] : votes)
      if (count > most || (count == most && best < 0))
      {
        best = l;
        most = count;
      }
    coarse.Labels[c] = best;
  }
}

/// The first bubble whose boundary is not a sphere (Euler characteristic
/// V - E + F != 2), with that characteristic; -1 if all are.
int FirstBubbleNotASphere(const FoamSurface& f, int n, long long& chi)
{
  std::vector<std::vector<std::size_t>> vertices(static_cast<std::size_t>(n));
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> edges(static_cast<std::size_t>(n));
  std::vector<long long> faces(std::size_t(n), 0);
  for (std::size_t t = 0; t < f.Triangles.size(); ++t)
    for (const int r : f.Regions[t])
    {
      if (r < 0)
        continue;
      const Triangle& tri = f.Triangles[t];
      ++faces[std::size_t(r)];
      for (int k = 0; k < 3; ++k)
      {
        vertices[std::size_t(r)].push_back(tri[k]);
        edges[std::size_t(r)].push_back(std::minmax(tri[k], tri[(k + 1) % 3]));
      }
    }
  for (int b = 0; b < n; ++b)
  {
    auto& vs = vertices[std::size_t(b)];
    auto& es = edges[std::size_t(b)];
    std::sort(vs.begin(), vs.end());
    std::sort(es.begin(), es.end());
    chi = (long long)(std::unique(vs.begin(), vs.end()) - vs.begin()) -
      (long long)(std::unique(es.begin(), es.end()) - es.begin()) + faces[std::size_t(b)];
    if (chi != 2)
      return b;
  }
  return -1;
}

/// Shrinks each part's bubbles about the part's own centroid by `scale`
/// (parts share no vertex, so the foam stays valid): about the whole
/// target's centroid the end letters of a word would move off themselves.
void ShrinkParts(const Grid3D& g, const std::vector<Part>& parts, const std::vector<int>& sitePart, double scale,
  FoamSurface& foam)
{
  if (scale == 1.0)
    return;
  std::vector<Vec3> centroid(parts.size());
  for (std::size_t c = 0; c < parts.size(); ++c)
  {
    for (const std::size_t v : parts[c].Voxels)
      centroid[c] += World(g, AsVec(Coordinates(g, v)));
    centroid[c] = (1.0 / double(parts[c].Voxels.size())) * centroid[c];
  }
  std::vector<int> partOfVertex(foam.X.size(), -1);
  for (std::size_t t = 0; t < foam.Triangles.size(); ++t)
  {
    const int b = foam.Regions[t][0] >= 0 ? foam.Regions[t][0] : foam.Regions[t][1];
    for (const std::size_t v : foam.Triangles[t])
      partOfVertex[v] = sitePart[std::size_t(b)];
  }
  for (std::size_t v = 0; v < foam.X.size(); ++v)
  {
    const Vec3 c = centroid[std::size_t(std::max(0, partOfVertex[v]))];
    foam.X[v] = c + scale * (foam.X[v] - c);
  }
}

/// Fine labels: the Lloyd sites of every part, pieces merged. Sites in
/// world units on return.
void TessellateParts(const Grid3D& g, const std::vector<int>& partOf, const std::vector<Part>& parts, int iterations,
  std::vector<Vec3>& sites, std::vector<int>& sitePart, std::vector<int>& labels, int& ran)
{
  labels.assign(g.Size(), -1);
  ran = 0;
  for (std::size_t c = 0; c < parts.size(); ++c)
  {
    StartSites(g, partOf, int(c), parts[c], sites);
    ran = std::max(ran, LloydPart(g, parts[c], sites, iterations, labels));
    for (const int id : parts[c].Sites)
      sitePart[std::size_t(id)] = int(c);
  }
  MergePieces(g, labels, sites.size(), sitePart);
  for (Vec3& s : sites)
    s = World(g, s);
}

/// Resampled labels with the parts apart and the block topology repaired;
/// false with `error` when a bubble does not survive the resampling.
bool CoarseLabels(const Grid3D& fine, const std::vector<int>& labels, int factor, const FillGeometry& geometry,
  std::size_t n, const std::vector<int>& sitePart, const std::vector<Vec3>& sites, LabelVolume& coarse,
  VolumeFoamReport& report, std::string& error)
{
  Resample(fine, labels, factor, coarse);
  const Grid3D& g = coarse.Grid;
  SeparateRegions(geometry, g, coarse.Labels);
  const double maximumCost = MaximumRelabelVoxels * g.spacing[0];
  for (int round = 0; round < ConnectRounds; ++round)
  {
    std::size_t changed = 0;
    report.UnresolvedBlocks = RepairLabelTopology(geometry, g, coarse.Labels, n, maximumCost, changed);
    report.RelabelledVoxels += changed;
    if (MergePieces(g, coarse.Labels, n, sitePart) == 0)
      break;
  }
  std::vector<std::size_t> count(n, 0);
  for (const int l : coarse.Labels)
    if (l >= 0)
      ++count[std::size_t(l)];
  for (std::size_t k = 0; k < n; ++k)
    if (count[k] == 0)
    {
      std::ostringstream msg;
      msg << "bubble " << k << " (its cell around (" << sites[k].x << ", " << sites[k].y << ", " << sites[k].z
          << ")) is thinner than the edge length " << g.spacing[0]
          << " and vanishes on the foam's grid; give a smaller EdgeLength or ask for fewer bubbles";
      error = msg.str();
      return false;
    }
  return true;
}
} // namespace

bool FillVolumeWithFoam(const Grid3D& grid, const std::vector<unsigned char>& mask, const VolumeFoamOptions& options,
  FoamSurface& out, std::vector<double>& targetVolumes, std::string& error, VolumeFoamReport* report)
{
  out = FoamSurface{};
  targetVolumes.clear();
  error.clear();
  std::size_t inside = 0;
  if (!CheckVolumeInputs(grid, mask, options, inside, error))
    return false;
  if (!(options.SeedScale > 0.0 && options.SeedScale <= 1.0))
  {
    error = "SeedScale is " + std::to_string(options.SeedScale) + "; give a value in (0, 1] (1 fills the target)";
    return false;
  }
  std::vector<int> partOf;
  std::vector<Part> parts;
  FindParts(grid, mask, partOf, parts);
  const int bubbles = ShareSites(grid, partOf, parts, options.NumberOfBubbles, inside, error);
  if (bubbles == 0)
    return false;
  const std::size_t n = std::size_t(bubbles);
  VolumeFoamReport local;
  std::vector<Vec3> sites(n);
  std::vector<int> sitePart(n, 0), labels;
  TessellateParts(grid, partOf, parts, options.LloydIterations, sites, sitePart, labels, local.Iterations);
  targetVolumes.assign(n, 0.0);
  for (const int l : labels)
    if (l >= 0)
      targetVolumes[std::size_t(l)] += grid.VoxelVolume();

  DriverField3DParameters fieldParams;
  DriverField3DResult field;
  if (!ComputeDriverField3D(grid, mask.data(), fieldParams, field, error))
    return false;
  const FillGeometry geometry(grid, field.SignedDistance, sites, sitePart);
  const double s = grid.spacing[0];
  const int factor = options.EdgeLength > 0.0 ? std::max(1, int(std::lround(options.EdgeLength / s))) : 1;
  LabelVolume coarse;
  if (!CoarseLabels(grid, labels, factor, geometry, n, sitePart, sites, coarse, local, error))
    return false;
  LabelSurfaceOptions extraction;
  extraction.SmoothingIterations = FillSmoothing;
  if (!ExtractLabelSurface(coarse, out, error, extraction))
    return false;
  long long chi = 2;
  const int ring = FirstBubbleNotASphere(out, int(n), chi);
  if (ring >= 0)
  {
    std::ostringstream msg;
    msg << "bubble " << ring << " would not be a ball (its surface has Euler characteristic " << chi
        << ", a sphere's is 2): it goes around a hole or a thin part of the target; ask for more bubbles";
    error = msg.str();
    out = FoamSurface{};
    return false;
  }
  ShrinkParts(grid, parts, sitePart, options.SeedScale, out);
  local.Sites = sites;
  local.MaskVolume = double(inside) * grid.VoxelVolume();
  local.UsedEdgeLength = coarse.Grid.spacing[0] * options.SeedScale;
  local.Parts = parts.size();
  local.Bubbles = bubbles;
  if (report)
    *report = local;
  return true;
}

} // namespace bubbleflow
