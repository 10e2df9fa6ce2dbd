/**
 * @file FoamSurfaceVoxels.cxx
 * @brief LabelFoamVoxels: the region of every voxel centre of a grid, by
 * exact ray casting with a symbolic perturbation (one ray along +x per row,
 * crossings counted per region; FoamSurfaceContact.h says why). Used by
 * MergeFoamContacts and, as a point-in-bubble oracle, by the tests.
 */
#include "FoamSurfaceContact.h"
#include "FoamSurfaceContactInternal.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

namespace bubbleflow
{
namespace
{
/// Lattice steps across the (y, z) extent of the foam and the grid: fine
/// enough that snapping moves nothing visibly, coarse enough that the edge
/// functions (products of two differences, 2^82 at most) fit in 128 bits.
constexpr double LatticeSteps = 1099511627776.0; // 2^40

using Wide = __int128;

bool CheckGrid(const Grid3D& g, std::size_t maximumVoxels, std::string& error)
{
  std::ostringstream msg;
  if (g.nx < 1 || g.ny < 1 || g.nz < 1)
  {
    msg << "the grid has no voxel (" << g.nx << " x " << g.ny << " x " << g.nz
        << "); give at least one voxel along each axis";
    error = msg.str();
    return false;
  }
  const std::size_t cap = std::max<std::size_t>(maximumVoxels, 1);
  const std::size_t nx = std::size_t(g.nx), ny = std::size_t(g.ny), nz = std::size_t(g.nz);
  if (nx > cap || ny > cap / nx || nz > cap / (nx * ny))
  {
    msg << "the grid " << g.nx << " x " << g.ny << " x " << g.nz << " has more than " << cap
        << " voxels; give a coarser spacing";
    error = msg.str();
    return false;
  }
  for (int a = 0; a < 3; ++a)
  {
    if (!(std::isfinite(g.spacing[a]) && g.spacing[a] > 0.0) || !std::isfinite(g.origin[a]))
    {
      msg << "the grid's spacing along " << "xyz"[a] << " is " << g.spacing[a] << " and its origin "
          << g.origin[a] << "; give a positive finite spacing and a finite origin";
      error = msg.str();
      return false;
    }
  }
  return true;
}

/// (y, z) snapped to the integer lattice.
struct Lattice
{
  double Y0{ 0.0 }, Z0{ 0.0 }, Step{ 1.0 };
  long long Y(double y) const { return std::llround((y - this->Y0) / this->Step); }
  long long Z(double z) const { return std::llround((z - this->Z0) / this->Step); }
};

/// Side of the ray (qy, qz) + (epsilon, epsilon^2) relative to the directed
/// edge a -> b in the (y, z) plane: the sign of cross(b - a, q - a), exact,
/// then of its epsilon and epsilon^2 terms where it is zero. 0 only when a
/// and b snap to one point (the triangle is seen edge-on).
int PerturbedSide(long long ay, long long az, long long by, long long bz, long long qy, long long qz, Wide& value)
{
  value = Wide(by - ay) * Wide(qz - az) - Wide(bz - az) * Wide(qy - ay);
  if (value != 0)
    return value > 0 ? 1 : -1;
  if (bz != az)
    return bz < az ? 1 : -1;
  if (by != ay)
    return by > ay ? 1 : -1;
  return 0;
}

struct Crossing
{
  std::size_t Row;
  double X;
  int From, To;
  bool operator<(const Crossing& o) const
  {
    if (this->Row != o.Row)
      return this->Row < o.Row;
    if (this->X != o.X)
      return this->X < o.X;
    return this->From != o.From ? this->From < o.From : this->To < o.To;
  }
};

/// Every crossing of every row's ray with the foam's triangles.
std::vector<Crossing> CastRows(const FoamSurface& foam, const Grid3D& g)
{
  double lo[2] = { g.origin[1], g.origin[2] };
  double hi[2] = { g.origin[1] + (g.ny - 1) * g.spacing[1], g.origin[2] + (g.nz - 1) * g.spacing[2] };
  for (const Vec3& p : foam.X)
  {
    lo[0] = std::min(lo[0], p.y);
    hi[0] = std::max(hi[0], p.y);
    lo[1] = std::min(lo[1], p.z);
    hi[1] = std::max(hi[1], p.z);
  }
  Lattice lattice;
  lattice.Y0 = lo[0];
  lattice.Z0 = lo[1];
  const double extent = std::max({ hi[0] - lo[0], hi[1] - lo[1], g.spacing[1], g.spacing[2] });
  lattice.Step = extent / LatticeSteps;

  std::vector<long long> rowY(std::size_t(g.ny)), rowZ(std::size_t(g.nz));
  for (int j = 0; j < g.ny; ++j)
    rowY[std::size_t(j)] = lattice.Y(g.origin[1] + j * g.spacing[1]);
  for (int k = 0; k < g.nz; ++k)
    rowZ[std::size_t(k)] = lattice.Z(g.origin[2] + k * g.spacing[2]);
  std::vector<long long> sy(foam.X.size()), sz(foam.X.size());
  for (std::size_t v = 0; v < foam.X.size(); ++v)
  {
    sy[v] = lattice.Y(foam.X[v].y);
    sz[v] = lattice.Z(foam.X[v].z);
  }

  std::vector<Crossing> crossings;
  for (std::size_t t = 0; t < foam.Triangles.size(); ++t)
  {
    const Triangle& tri = foam.Triangles[t];
    const long long y[3] = { sy[tri[0]], sy[tri[1]], sy[tri[2]] };
    const long long z[3] = { sz[tri[0]], sz[tri[1]], sz[tri[2]] };
    // The perturbed ray can only be inside the closed projected triangle.
    const auto j0 = std::lower_bound(rowY.begin(), rowY.end(), std::min({ y[0], y[1], y[2] })) - rowY.begin();
    const auto j1 = std::upper_bound(rowY.begin(), rowY.end(), std::max({ y[0], y[1], y[2] })) - rowY.begin();
    const auto k0 = std::lower_bound(rowZ.begin(), rowZ.end(), std::min({ z[0], z[1], z[2] })) - rowZ.begin();
    const auto k1 = std::upper_bound(rowZ.begin(), rowZ.end(), std::max({ z[0], z[1], z[2] })) - rowZ.begin();
    for (auto k = k0; k < k1; ++k)
      for (auto j = j0; j < j1; ++j)
      {
        const long long qy = rowY[std::size_t(j)], qz = rowZ[std::size_t(k)];
        Wide e[3];
        // e[i]: the edge opposite corner i, so e[i] / (e0 + e1 + e2) is
        // corner i's barycentric weight.
        const int s0 = PerturbedSide(y[1], z[1], y[2], z[2], qy, qz, e[0]);
        const int s1 = PerturbedSide(y[2], z[2], y[0], z[0], qy, qz, e[1]);
        const int s2 = PerturbedSide(y[0], z[0], y[1], z[1], qy, qz, e[2]);
        if (s0 == 0 || s0 != s1 || s1 != s2)
          continue;
        const double w0 = double(e[0]), w1 = double(e[1]), w2 = double(e[2]);
        const double sum = w0 + w1 + w2;
        // Equal signs make the weights add up to twice the projected area,
        // never zero (their epsilon terms sum to zero too, so three zero
        // values cannot share a sign); the fallback only keeps x finite.
        const double x = sum != 0.0
          ? (w0 * foam.X[tri[0]].x + w1 * foam.X[tri[1]].x + w2 * foam.X[tri[2]].x) / sum
          : (foam.X[tri[0]].x + foam.X[tri[1]].x + foam.X[tri[2]].x) / 3.0;
        // Counter-clockwise in (y, z) is a normal with positive x: the ray
        // goes from Regions[0] into Regions[1].
        const RegionPair& r = foam.Regions[t];
        const std::size_t row = std::size_t(k) * std::size_t(g.ny) + std::size_t(j);
        crossings.push_back(s0 > 0 ? Crossing{ row, x, r[0], r[1] } : Crossing{ row, x, r[1], r[0] });
      }
  }
  std::sort(crossings.begin(), crossings.end());
  return crossings;
}

/// Per-region crossing counts along one ray (the outside is not counted).
struct RegionCounts
{
  std::vector<std::pair<int, int>> Count; // (region, count), few per ray

  void Add(int region, int delta)
  {
    if (region < 0)
      return;
    for (auto& c : this->Count)
      if (c.first == region)
      {
        c.second += delta;
        return;
      }
    this->Count.push_back({ region, delta });
  }
  /// The region the ray is in: the one counted in (the largest count, then
  /// the smallest id, should rounding have left two), or the outside.
  int Current() const
  {
    int best = -1, bestCount = 0;
    for (const auto& c : this->Count)
      if (c.second > bestCount || (c.second == bestCount && c.second > 0 && c.first < best))
      {
        best = c.first;
        bestCount = c.second;
      }
    return best;
  }
};

void LabelRows(const Grid3D& g, const std::vector<Crossing>& crossings, std::vector<int>& labels)
{
  labels.assign(g.Size(), -1);
  for (std::size_t s = 0; s < crossings.size();)
  {
    const std::size_t row = crossings[s].Row;
    std::size_t e = s;
    while (e < crossings.size() && crossings[e].Row == row)
      ++e;
    RegionCounts counts;
    int current = -1;
    std::size_t next = s;
    int* out = labels.data() + row * std::size_t(g.nx);
    for (int i = 0; i < g.nx; ++i)
    {
      const double x = g.origin[0] + i * g.spacing[0];
      bool moved = false;
      for (; next < e && crossings[next].X <= x; ++next)
      {
        counts.Add(crossings[next].From, -1);
        counts.Add(crossings[next].To, +1);
        moved = true;
      }
      if (moved)
        current = counts.Current();
      out[i] = current;
    }
    s = e;
  }
}

} // namespace

namespace foam_contact_detail
{
void LabelValidFoam(const FoamSurface& foam, const Grid3D& g, std::vector<int>& labels)
{
  LabelRows(g, CastRows(foam, g), labels);
}
} // namespace foam_contact_detail

bool LabelFoamVoxels(const FoamSurface& foam, const Grid3D& grid, std::vector<int>& labels, std::string& error,
  std::size_t maximumVoxels)
{
  if (!CheckGrid(grid, maximumVoxels, error))
    return false;
  std::string why;
  if (!ValidateFoam(foam, why, false))
  {
    error = "cannot label voxels by this foam: " + why;
    return false;
  }
  foam_contact_detail::LabelValidFoam(foam, grid, labels);
  return true;
}

} // namespace bubbleflow
