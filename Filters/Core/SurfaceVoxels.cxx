/**
 * @file SurfaceVoxels.cxx
 * @brief CheckClosedMesh, MergeCoincidentPoints, ChooseSurfaceGrid and the
 * exact winding-number rasteriser of SurfaceVoxels.h.
 */
#include "SurfaceVoxels.h"

#include "DriverField.h" // kSquarePixelTolerance

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <tuple>

namespace bubbleflow
{

namespace
{
using Int128 = __int128;

/// Fixed-point steps per voxel of the snapped vertices (2^16).
constexpr double kFixedScale = 65536.0;
constexpr std::int64_t kFixedOne = 65536;

struct EdgeUse
{
  std::size_t Lo, Hi, Triangle;
  bool Forward; ///< walked from Lo to Hi
};

std::size_t FindRoot(std::vector<std::size_t>& parent, std::size_t i)
{
  while (parent[i] != i)
  {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

bool HasRepeatedCorner(const Triangle& t)
{
  return t[0] == t[1] || t[1] == t[2] || t[2] == t[0];
}

/// Euler characteristic per component -> total genus.
int GenusOf(const SurfaceMesh& mesh, const std::vector<EdgeUse>& uses, std::vector<std::size_t>& parent,
  const std::vector<std::size_t>& counted, int& components)
{
  std::vector<long long> chi(mesh.Triangles.size(), 0);
  std::vector<char> isRoot(mesh.Triangles.size(), 0);
  for (std::size_t f : counted)
  {
    const std::size_t r = FindRoot(parent, f);
    isRoot[r] = 1;
    chi[r] += 1; // F
  }
  for (std::size_t e = 0; e < uses.size(); ++e)
  {
    if (e == 0 || uses[e].Lo != uses[e - 1].Lo || uses[e].Hi != uses[e - 1].Hi)
    {
      chi[FindRoot(parent, uses[e].Triangle)] -= 1; // E
    }
  }
  std::vector<std::size_t> vertexRoot(mesh.X.size(), mesh.Triangles.size());
  for (std::size_t f : counted)
  {
    const std::size_t r = FindRoot(parent, f);
    for (std::size_t v : mesh.Triangles[f])
    {
      if (vertexRoot[v] != r)
      {
        // A vertex shared by two components (two sheets touching) counts in both.
        vertexRoot[v] = r;
        chi[r] += 1; // V
      }
    }
  }
  components = 0;
  long long genus2 = 0;
  for (std::size_t r = 0; r < isRoot.size(); ++r)
  {
    if (isRoot[r])
    {
      ++components;
      genus2 += 2 - chi[r];
    }
  }
  return static_cast<int>(genus2 / 2);
}
} // namespace

//------------------------------------------------------------------------------
bool CheckClosedMesh(const SurfaceMesh& mesh, std::string& error, ClosedMeshReport* report)
{
  ClosedMeshReport r;
  std::ostringstream os;
  for (std::size_t f = 0; f < mesh.Triangles.size(); ++f)
  {
    for (std::size_t v : mesh.Triangles[f])
    {
      if (v >= mesh.X.size())
      {
        os << "triangle " << f << " uses point " << v << " but the mesh has " << mesh.X.size()
           << " points; the mesh is corrupt";
        error = os.str();
        return false;
      }
    }
  }
  std::vector<std::size_t> counted;
  counted.reserve(mesh.Triangles.size());
  std::vector<char> used(mesh.X.size(), 0);
  for (std::size_t f = 0; f < mesh.Triangles.size(); ++f)
  {
    if (!HasRepeatedCorner(mesh.Triangles[f]))
    {
      counted.push_back(f);
      for (std::size_t v : mesh.Triangles[f])
      {
        if (!Finite(mesh.X[v]))
        {
          os << "point " << v << " has a NaN or infinite coordinate; remove or repair it before voxelising";
          error = os.str();
          return false;
        }
        used[v] = 1;
      }
    }
  }
  r.Triangles = counted.size();
  r.UsedVertices = static_cast<std::size_t>(std::count(used.begin(), used.end(), 1));
  if (counted.empty())
  {
    error = "the mesh has no triangle (with three distinct corners); a target volume needs a closed "
            "triangle surface";
    return false;
  }

  std::vector<EdgeUse> uses;
  uses.reserve(3 * counted.size());
  for (std::size_t f : counted)
  {
    const Triangle& t = mesh.Triangles[f];
    for (int k = 0; k < 3; ++k)
    {
      const std::size_t a = t[k], b = t[(k + 1) % 3];
      uses.push_back({ std::min(a, b), std::max(a, b), f, a < b });
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return std::tie(x.Lo, x.Hi, x.Triangle) < std::tie(y.Lo, y.Hi, y.Triangle);
  });
  std::vector<std::size_t> parent(mesh.Triangles.size());
  std::iota(parent.begin(), parent.end(), std::size_t(0));
  for (std::size_t e = 0; e < uses.size();)
  {
    std::size_t end = e + 1;
    while (end < uses.size() && uses[end].Lo == uses[e].Lo && uses[end].Hi == uses[e].Hi)
    {
      ++end;
    }
    ++r.Edges;
    const std::size_t n = end - e;
    if (n == 1)
    {
      ++r.BoundaryEdges;
    }
    else if (n > 2)
    {
      ++r.NonManifoldEdges;
    }
    else if (uses[e].Forward == uses[e + 1].Forward)
    {
      ++r.MisorientedEdges;
    }
    for (std::size_t k = e + 1; k < end; ++k)
    {
      parent[FindRoot(parent, uses[k].Triangle)] = FindRoot(parent, uses[e].Triangle);
    }
    e = end;
  }
  r.Genus = GenusOf(mesh, uses, parent, counted, r.Components);

  // Signed volume relative to a vertex of the mesh (no loss far from the origin).
  const Vec3 o = mesh.X[mesh.Triangles[counted[0]][0]];
  double six = 0.0;
  for (std::size_t f : counted)
  {
    const Triangle& t = mesh.Triangles[f];
    six += Dot(mesh.X[t[0]] - o, Cross(mesh.X[t[1]] - o, mesh.X[t[2]] - o));
  }
  r.Volume = six / 6.0;
  if (report)
  {
    *report = r;
  }

  // Every problem found, the most fundamental first.
  auto also = [&]() -> std::ostream& { return os << (os.tellp() > 0 ? "; also, " : ""); };
  if (r.NonManifoldEdges > 0)
  {
    also() << "the mesh is non-manifold: " << r.NonManifoldEdges << " edges are shared by more than two "
           << "triangles; separate the touching parts or repair the mesh so that every edge joins exactly two "
           << "triangles";
  }
  if (r.BoundaryEdges > 0)
  {
    also() << "the mesh is open: it has " << r.BoundaryEdges << " boundary edges (edges of only one triangle) out "
           << "of " << r.Edges << "; close the holes (e.g. ParaView's Fill Holes filter, or repair the mesh in its "
           << "modeller) so that it bounds a volume";
  }
  if (r.MisorientedEdges > 0)
  {
    also() << "the triangles are inconsistently oriented: " << r.MisorientedEdges << " edges are walked the same "
           << "way by both of their triangles (flipped triangles); reorient them consistently (e.g. ParaView's "
           << "Generate Surface Normals with Consistency on)";
  }
  if (os.tellp() == 0 && !(std::abs(r.Volume) > 0.0))
  {
    os << "the mesh encloses no volume (flat or collapsed); a target needs a solid shape";
  }
  if (!os.str().empty())
  {
    error = os.str();
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
std::size_t MergeCoincidentPoints(SurfaceMesh& mesh)
{
  const std::size_t n = mesh.X.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t(0));
  auto key = [&](std::size_t i) { return std::make_tuple(mesh.X[i].x, mesh.X[i].y, mesh.X[i].z); };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  std::vector<std::size_t> representative(n);
  std::size_t merged = 0;
  for (std::size_t k = 0; k < n; ++k)
  {
    const bool same = k > 0 && !(key(order[k - 1]) < key(order[k])) && !(key(order[k]) < key(order[k - 1]));
    representative[order[k]] = same ? representative[order[k - 1]] : order[k];
    merged += same ? 1 : 0;
  }
  // Keep the triangles with three distinct corners, renumber the used points.
  std::vector<std::size_t> newIndex(n, n);
  std::vector<Vec3> x;
  std::vector<Triangle> triangles;
  triangles.reserve(mesh.Triangles.size());
  for (Triangle t : mesh.Triangles)
  {
    bool valid = true;
    for (std::size_t& v : t)
    {
      valid = valid && v < n;
      v = valid ? representative[v] : v;
    }
    if (!valid || HasRepeatedCorner(t))
    {
      continue;
    }
    for (std::size_t& v : t)
    {
      if (newIndex[v] == n)
      {
        newIndex[v] = x.size();
        x.push_back(mesh.X[v]);
      }
      v = newIndex[v];
    }
    triangles.push_back(t);
  }
  mesh.X = std::move(x);
  mesh.Triangles = std::move(triangles);
  mesh.V.clear();
  mesh.Component.assign(mesh.Triangles.size(), 0);
  return merged;
}

//------------------------------------------------------------------------------
bool ChooseSurfaceGrid(
  const SurfaceMesh& mesh, const SurfaceGridParameters& params, Grid3D& grid, std::string& error)
{
  std::ostringstream os;
  if (params.Padding < 0 || params.Padding > kMaximumSideVoxels / 4)
  {
    os << "Padding must be between 0 and " << kMaximumSideVoxels / 4 << " voxels (got " << params.Padding << ")";
    error = os.str();
    return false;
  }
  if (!(std::isfinite(params.Spacing) && params.Spacing >= 0.0))
  {
    os << "Spacing must be 0 (use Dimensions) or a positive voxel size in world units (got " << params.Spacing
       << ")";
    error = os.str();
    return false;
  }
  if (params.Spacing == 0.0 && (params.Dimensions < 2 * params.Padding + 3 || params.Dimensions >= kMaximumSideVoxels))
  {
    os << "Dimensions must be at least 2 Padding + 3 = " << 2 * params.Padding + 3 << " and under "
       << kMaximumSideVoxels << " voxels (got " << params.Dimensions << ")";
    error = os.str();
    return false;
  }
  if (params.MaximumVoxels < 1)
  {
    error = "MaximumVoxels must be at least 1";
    return false;
  }
  bool any = false;
  double lo[3] = { 0, 0, 0 }, hi[3] = { 0, 0, 0 };
  for (const Triangle& t : mesh.Triangles)
  {
    for (std::size_t v : t)
    {
      if (v >= mesh.X.size() || !Finite(mesh.X[v]))
      {
        error = "the mesh has an invalid point index or a NaN coordinate; check it (CheckClosedMesh) first";
        return false;
      }
      const double p[3] = { mesh.X[v].x, mesh.X[v].y, mesh.X[v].z };
      for (int a = 0; a < 3; ++a)
      {
        lo[a] = any ? std::min(lo[a], p[a]) : p[a];
        hi[a] = any ? std::max(hi[a], p[a]) : p[a];
      }
      any = true;
    }
  }
  const double largest = std::max({ hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2] });
  if (!any || !(largest > 0.0))
  {
    error = "the mesh is empty or a single point; a target volume needs a closed triangle surface";
    return false;
  }
  const double h = params.Spacing > 0.0 ? params.Spacing : largest / (params.Dimensions - 1 - 2 * params.Padding);
  int n[3];
  for (int a = 0; a < 3; ++a)
  {
    // The small tolerance keeps a side that spans a whole number of voxels
    // (always the largest side with Dimensions) from gaining one by rounding.
    const double steps = std::ceil((hi[a] - lo[a]) / h * (1.0 - 1e-12));
    const double side = std::max(steps, 0.0) + 1.0 + 2.0 * params.Padding;
    if (!(side < kMaximumSideVoxels))
    {
      os << "the mesh spans " << (hi[a] - lo[a]) / h << " voxels of Spacing " << h << " along "
         << "xyz"[a] << "; sides must stay under " << kMaximumSideVoxels << " voxels: use a larger Spacing";
      error = os.str();
      return false;
    }
    n[a] = static_cast<int>(side);
  }
  const double voxels = double(n[0]) * double(n[1]) * double(n[2]);
  if (voxels > static_cast<double>(params.MaximumVoxels))
  {
    os << "the target volume would have " << n[0] << " x " << n[1] << " x " << n[2] << " = "
       << static_cast<std::size_t>(voxels) << " voxels, over the cap of " << params.MaximumVoxels
       << " (MaximumVoxels); use a larger Spacing or smaller Dimensions, or raise MaximumVoxels";
    error = os.str();
    return false;
  }
  grid.nx = n[0];
  grid.ny = n[1];
  grid.nz = n[2];
  for (int a = 0; a < 3; ++a)
  {
    grid.spacing[a] = h;
    grid.origin[a] = 0.5 * (lo[a] + hi[a]) - 0.5 * (n[a] - 1) * h;
  }
  return true;
}

namespace
{
/// A snapped vertex: voxel coordinates times kFixedOne.
struct FixedPoint
{
  std::int64_t x, y, z;
};

/// (b - a) x (p - a) in the yz plane, exact.
inline Int128 EdgeFunction(const FixedPoint& a, const FixedPoint& b, std::int64_t py, std::int64_t pz)
{
  return Int128(b.y - a.y) * Int128(pz - a.z) - Int128(b.z - a.z) * Int128(py - a.y);
}

/// Sign of the edge function at the perturbed point (py + e', pz + e'^2):
/// the exact value, or where it is zero the first nonzero perturbation term.
inline int PerturbedSign(const FixedPoint& a, const FixedPoint& b, std::int64_t py, std::int64_t pz)
{
  const Int128 w = EdgeFunction(a, b, py, pz);
  if (w != 0)
  {
    return w > 0 ? 1 : -1;
  }
  if (b.z != a.z)
  {
    return b.z < a.z ? 1 : -1; // d w / d py = -(b.z - a.z)
  }
  return b.y > a.y ? 1 : (b.y < a.y ? -1 : 0); // d w / d pz = b.y - a.y
}

inline Int128 FloorDivide(Int128 num, Int128 den)
{
  if (den < 0)
  {
    num = -num;
    den = -den;
  }
  Int128 q = num / den;
  if (num % den != 0 && num < 0)
  {
    --q;
  }
  return q;
}

struct Crossing
{
  std::size_t Row;
  int Cut;   ///< voxels 0 .. Cut of the row lie before the crossing
  int Sign;  ///< +1 the ray leaves the interior, -1 it enters
};

/// The crossings of the rays of `grid` with triangle (p0, p1, p2).
void TriangleCrossings(const FixedPoint& p0, const FixedPoint& p1, const FixedPoint& p2, const Grid3D& g,
  int orientation, std::vector<Crossing>& out)
{
  const Int128 s = EdgeFunction(p0, p1, p2.y, p2.z); // twice the yz area: the normal's x
  if (s == 0)
  {
    return; // seen edge-on: no perturbed ray crosses it
  }
  auto firstRow = [](std::int64_t v) { return static_cast<std::int64_t>(std::ceil(double(v) / kFixedScale)); };
  auto lastRow = [](std::int64_t v) { return static_cast<std::int64_t>(std::floor(double(v) / kFixedScale)); };
  // Rows outside the closed bounds stay outside after the infinitesimal shift.
  const std::int64_t j0 = std::max<std::int64_t>(0, firstRow(std::min({ p0.y, p1.y, p2.y })));
  const std::int64_t j1 = std::min<std::int64_t>(g.ny - 1, lastRow(std::max({ p0.y, p1.y, p2.y })));
  const std::int64_t k0 = std::max<std::int64_t>(0, firstRow(std::min({ p0.z, p1.z, p2.z })));
  const std::int64_t k1 = std::min<std::int64_t>(g.nz - 1, lastRow(std::max({ p0.z, p1.z, p2.z })));
  const int want = s > 0 ? 1 : -1;
  const Int128 den = s * kFixedOne;
  for (std::int64_t k = k0; k <= k1; ++k)
  {
    const std::int64_t pz = k * kFixedOne;
    for (std::int64_t j = j0; j <= j1; ++j)
    {
      const std::int64_t py = j * kFixedOne;
      if (PerturbedSign(p1, p2, py, pz) != want || PerturbedSign(p2, p0, py, pz) != want ||
        PerturbedSign(p0, p1, py, pz) != want)
      {
        continue;
      }
      // x of the crossing times s: the barycentric blend of the corners' x.
      const Int128 num = EdgeFunction(p1, p2, py, pz) * p0.x + EdgeFunction(p2, p0, py, pz) * p1.x +
        EdgeFunction(p0, p1, py, pz) * p2.x;
      const Int128 cut = FloorDivide(num, den);
      if (cut < 0)
      {
        continue; // the crossing lies before every voxel of the row
      }
      const int c = cut >= g.nx - 1 ? g.nx - 1 : static_cast<int>(cut);
      out.push_back({ static_cast<std::size_t>(k) * g.ny + static_cast<std::size_t>(j), c, want * orientation });
    }
  }
}
} // namespace

//------------------------------------------------------------------------------
bool RasteriseClosedSurface(const SurfaceMesh& mesh, const Grid3D& g, std::vector<std::uint8_t>& inside,
  std::string& error, std::size_t* insideCount)
{
  std::ostringstream os;
  const double h = g.spacing[0];
  if (g.nx < 1 || g.ny < 1 || g.nz < 1 || g.nx >= kMaximumSideVoxels || g.ny >= kMaximumSideVoxels ||
    g.nz >= kMaximumSideVoxels || !(std::isfinite(h) && h > 0.0))
  {
    error = "the voxel grid is empty, too large or has a bad spacing";
    return false;
  }
  for (int a = 1; a < 3; ++a)
  {
    if (!(std::abs(g.spacing[a] - h) <= kSquarePixelTolerance * h))
    {
      os << "the voxels are not cubes (spacing " << g.spacing[0] << ", " << g.spacing[1] << ", " << g.spacing[2]
         << "); resample the target to cubic voxels";
      error = os.str();
      return false;
    }
  }
  std::vector<FixedPoint> q(mesh.X.size());
  for (std::size_t v = 0; v < mesh.X.size(); ++v)
  {
    const double c[3] = { (mesh.X[v].x - g.origin[0]) / h, (mesh.X[v].y - g.origin[1]) / h,
      (mesh.X[v].z - g.origin[2]) / h };
    std::int64_t f[3];
    for (int a = 0; a < 3; ++a)
    {
      if (!(std::abs(c[a]) < kMaximumVertexOffsetVoxels))
      {
        os << "point " << v << " is NaN or lies more than " << kMaximumVertexOffsetVoxels
           << " voxels from the grid; check the mesh's coordinates";
        error = os.str();
        return false;
      }
      f[a] = std::llround(c[a] * kFixedScale);
    }
    q[v] = { f[0], f[1], f[2] };
  }
  // A mesh turned inside out as a whole counts as its reverse.
  double six = 0.0;
  const Vec3 o = mesh.X.empty() ? Vec3{} : mesh.X[0];
  for (const Triangle& t : mesh.Triangles)
  {
    if (t[0] >= mesh.X.size() || t[1] >= mesh.X.size() || t[2] >= mesh.X.size())
    {
      error = "a triangle uses a point index out of range; the mesh is corrupt";
      return false;
    }
    six += Dot(mesh.X[t[0]] - o, Cross(mesh.X[t[1]] - o, mesh.X[t[2]] - o));
  }
  const int orientation = six < 0.0 ? -1 : 1;

  std::vector<Crossing> crossings;
  for (const Triangle& t : mesh.Triangles)
  {
    TriangleCrossings(q[t[0]], q[t[1]], q[t[2]], g, orientation, crossings);
  }
  std::sort(crossings.begin(), crossings.end(),
    [](const Crossing& a, const Crossing& b) { return a.Row < b.Row || (a.Row == b.Row && a.Cut > b.Cut); });
  inside.assign(g.Size(), 0);
  std::size_t count = 0;
  const std::size_t nx = static_cast<std::size_t>(g.nx);
  for (std::size_t c = 0; c < crossings.size();)
  {
    // Crossings of one row from the last voxel backwards: the winding number
    // of voxel i sums the crossings past it (Cut >= i).
    const std::size_t row = crossings[c].Row;
    int winding = 0;
    for (int i = g.nx - 1; i >= 0; --i)
    {
      while (c < crossings.size() && crossings[c].Row == row && crossings[c].Cut >= i)
      {
        winding += crossings[c].Sign;
        ++c;
      }
      if (winding > 0)
      {
        inside[row * nx + static_cast<std::size_t>(i)] = 1;
        ++count;
      }
    }
  }
  if (insideCount)
  {
    *insideCount = count;
  }
  return true;
}

//------------------------------------------------------------------------------
bool SurfaceToVoxelMask(const SurfaceMesh& input, const SurfaceGridParameters& params, Grid3D& grid,
  std::vector<std::uint8_t>& mask, std::string& error, ClosedMeshReport* report)
{
  SurfaceMesh mesh = input;
  MergeCoincidentPoints(mesh);
  if (!CheckClosedMesh(mesh, error, report) || !ChooseSurfaceGrid(mesh, params, grid, error))
  {
    return false;
  }
  std::size_t count = 0;
  if (!RasteriseClosedSurface(mesh, grid, mask, error, &count))
  {
    return false;
  }
  if (count == 0)
  {
    std::ostringstream os;
    os << "no voxel centre lies inside the mesh at voxel size " << grid.spacing[0]
       << "; the shape is thinner than a voxel: use a smaller Spacing or larger Dimensions";
    error = os.str();
    return false;
  }
  return true;
}

} // namespace bubbleflow
