/**
 * @file ShapeMetrics3D.cxx
 * @brief The 3D shape metrics of ShapeMetrics3D.h: rasterised IoU, surface
 * distances both ways, volume error and the gap at convex corners.
 */
#include "ShapeMetrics3D.h"

#include "DriverField.h" // kSquarePixelTolerance
#include "SurfaceVoxels.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

namespace bubbleflow
{

//------------------------------------------------------------------------------
double VoxelIoU(const std::uint8_t* a, const std::uint8_t* b, std::size_t count)
{
  std::size_t both = 0, either = 0;
  for (std::size_t i = 0; i < count; ++i)
  {
    both += (a[i] != 0) && (b[i] != 0);
    either += (a[i] != 0) || (b[i] != 0);
  }
  return either ? static_cast<double>(both) / static_cast<double>(either) : 1.0;
}

//------------------------------------------------------------------------------
double PointTriangleDistance2(Vec3 p, Vec3 a, Vec3 b, Vec3 c)
{
  // The closest point by the Voronoi regions of the corners, edges and face.
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = Dot(ab, ap), d2 = Dot(ac, ap);
  auto dist2 = [&](Vec3 q) { return Dot(p - q, p - q); };
  if (d1 <= 0 && d2 <= 0)
  {
    return dist2(a);
  }
  const Vec3 bp = p - b;
  const double d3 = Dot(ab, bp), d4 = Dot(ac, bp);
  if (d3 >= 0 && d4 <= d3)
  {
    return dist2(b);
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0)
  {
    return dist2(a + (d1 / (d1 - d3)) * ab);
  }
  const Vec3 cp = p - c;
  const double d5 = Dot(ab, cp), d6 = Dot(ac, cp);
  if (d6 >= 0 && d5 <= d6)
  {
    return dist2(c);
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0)
  {
    return dist2(a + (d2 / (d2 - d6)) * ac);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
  {
    return dist2(b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b));
  }
  const double den = va + vb + vc;
  if (!(den > 0.0))
  {
    // A degenerate (zero-area) triangle: the nearest of its edges' ends.
    return std::min({ dist2(a), dist2(b), dist2(c) });
  }
  return dist2(a + (vb / den) * ab + (vc / den) * ac);
}

//------------------------------------------------------------------------------
struct TriangleLocator::Internals
{
  const SurfaceMesh* Mesh{ nullptr };
  double Origin[3]{ 0, 0, 0 };
  double Cell{ 1.0 };
  int N[3]{ 0, 0, 0 };
  std::vector<std::size_t> Start, Ids; ///< cell c holds Ids[Start[c] .. Start[c + 1])

  int CellOf(double v, int axis) const
  {
    const double c = std::floor((v - this->Origin[axis]) / this->Cell);
    return static_cast<int>(std::min<double>(this->N[axis] - 1, std::max(0.0, c)));
  }
  std::size_t Index(int i, int j, int k) const
  {
    return (static_cast<std::size_t>(k) * this->N[1] + static_cast<std::size_t>(j)) * this->N[0] +
      static_cast<std::size_t>(i);
  }
};

TriangleLocator::TriangleLocator(const SurfaceMesh& mesh)
  : Data(new Internals)
{
  Internals& d = *this->Data;
  d.Mesh = &mesh;
  const std::size_t nf = mesh.Triangles.size();
  if (nf == 0)
  {
    return;
  }
  double lo[3], hi[3];
  const Vec3 first = mesh.X[mesh.Triangles[0][0]];
  lo[0] = hi[0] = first.x;
  lo[1] = hi[1] = first.y;
  lo[2] = hi[2] = first.z;
  for (const Triangle& t : mesh.Triangles)
  {
    for (std::size_t v : t)
    {
      const double p[3] = { mesh.X[v].x, mesh.X[v].y, mesh.X[v].z };
      for (int a = 0; a < 3; ++a)
      {
        lo[a] = std::min(lo[a], p[a]);
        hi[a] = std::max(hi[a], p[a]);
      }
    }
  }
  const double side = std::max({ hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-300 });
  // About one cell per triangle over the bounds (at most 256 along a side).
  double boxVolume = 1.0;
  for (int a = 0; a < 3; ++a)
  {
    boxVolume *= std::max(hi[a] - lo[a], side / 256.0);
  }
  d.Cell = std::max(std::cbrt(boxVolume / static_cast<double>(nf)), side / 256.0);
  for (int a = 0; a < 3; ++a)
  {
    d.Origin[a] = lo[a];
    d.N[a] = std::min(256, static_cast<int>((hi[a] - lo[a]) / d.Cell) + 1);
  }
  const std::size_t cells = static_cast<std::size_t>(d.N[0]) * d.N[1] * d.N[2];
  d.Start.assign(cells + 1, 0);
  auto forCells = [&](std::size_t f, auto&& visit) {
    const Triangle& t = mesh.Triangles[f];
    int c0[3], c1[3];
    for (int a = 0; a < 3; ++a)
    {
      const double v0 = a == 0 ? mesh.X[t[0]].x : a == 1 ? mesh.X[t[0]].y : mesh.X[t[0]].z;
      const double v1 = a == 0 ? mesh.X[t[1]].x : a == 1 ? mesh.X[t[1]].y : mesh.X[t[1]].z;
      const double v2 = a == 0 ? mesh.X[t[2]].x : a == 1 ? mesh.X[t[2]].y : mesh.X[t[2]].z;
      c0[a] = d.CellOf(std::min({ v0, v1, v2 }), a);
      c1[a] = d.CellOf(std::max({ v0, v1, v2 }), a);
    }
    for (int k = c0[2]; k <= c1[2]; ++k)
      for (int j = c0[1]; j <= c1[1]; ++j)
        for (int i = c0[0]; i <= c1[0]; ++i)
          visit(d.Index(i, j, k));
  };
  for (std::size_t f = 0; f < nf; ++f)
  {
    forCells(f, [&](std::size_t c) { ++d.Start[c + 1]; });
  }
  for (std::size_t c = 0; c < cells; ++c)
  {
    d.Start[c + 1] += d.Start[c];
  }
  d.Ids.resize(d.Start.back());
  std::vector<std::size_t> fill(d.Start.begin(), d.Start.end() - 1);
  for (std::size_t f = 0; f < nf; ++f)
  {
    forCells(f, [&](std::size_t c) { d.Ids[fill[c]++] = f; });
  }
}

TriangleLocator::~TriangleLocator() = default;

double TriangleLocator::Distance(Vec3 p) const
{
  const Internals& d = *this->Data;
  double best = std::numeric_limits<double>::infinity();
  if (d.Ids.empty())
  {
    return best;
  }
  const SurfaceMesh& m = *d.Mesh;
  const int c[3] = { d.CellOf(p.x, 0), d.CellOf(p.y, 1), d.CellOf(p.z, 2) };
  const int maxRing = std::max({ d.N[0], d.N[1], d.N[2] });
  auto visit = [&](int i, int j, int k) {
    const std::size_t cell = d.Index(i, j, k);
    for (std::size_t s = d.Start[cell]; s < d.Start[cell + 1]; ++s)
    {
      const Triangle& t = m.Triangles[d.Ids[s]];
      best = std::min(best, PointTriangleDistance2(p, m.X[t[0]], m.X[t[1]], m.X[t[2]]));
    }
  };
  for (int r = 0; r <= maxRing; ++r)
  {
    // The shell of cells at Chebyshev distance r from p's (clamped) cell.
    for (int dk = -r; dk <= r; ++dk)
    {
      const int k = c[2] + dk;
      if (k < 0 || k >= d.N[2])
      {
        continue;
      }
      for (int dj = -r; dj <= r; ++dj)
      {
        const int j = c[1] + dj;
        if (j < 0 || j >= d.N[1])
        {
          continue;
        }
        const bool face = std::abs(dk) == r || std::abs(dj) == r;
        for (int di = -r; di <= r; di += (face || r == 0) ? 1 : 2 * r)
        {
          const int i = c[0] + di;
          if (i >= 0 && i < d.N[0])
          {
            visit(i, j, k);
          }
        }
      }
    }
    // Cells beyond this shell are at least r cells away from p.
    const double reach = r * d.Cell;
    if (best <= reach * reach)
    {
      break;
    }
  }
  return std::sqrt(best);
}

//------------------------------------------------------------------------------
SurfaceMesh MaskBoundaryFaces(const Grid3D& g, const std::uint8_t* mask)
{
  SurfaceMesh faces;
  const double h = g.spacing[0];
  const int dims[3] = { g.nx, g.ny, g.nz };
  const std::size_t stride[3] = { 1, static_cast<std::size_t>(g.nx), static_cast<std::size_t>(g.nx) * g.ny };
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
      {
        const int ijk[3] = { i, j, k };
        const std::size_t at = (static_cast<std::size_t>(k) * g.ny + j) * g.nx + i;
        for (int axis = 0; axis < 3; ++axis)
        {
          if (ijk[axis] + 1 >= dims[axis] || (mask[at] != 0) == (mask[at + stride[axis]] != 0))
          {
            continue;
          }
          // The unit square half-way between the two centres, as two triangles.
          const int a = (axis + 1) % 3, b = (axis + 2) % 3;
          const std::size_t first = faces.X.size();
          for (int corner = 0; corner < 4; ++corner)
          {
            double p[3] = { g.origin[0] + i * h, g.origin[1] + j * h, g.origin[2] + k * h };
            p[axis] += 0.5 * h;
            p[a] += ((corner == 1 || corner == 2) ? 0.5 : -0.5) * h;
            p[b] += (corner >= 2 ? 0.5 : -0.5) * h;
            faces.X.push_back({ p[0], p[1], p[2] });
          }
          faces.Triangles.push_back({ first, first + 1, first + 2 });
          faces.Triangles.push_back({ first, first + 2, first + 3 });
        }
      }
  faces.Component.assign(faces.Triangles.size(), 0);
  return faces;
}

//------------------------------------------------------------------------------
SurfaceDistances MeasureSurfaceDistances(const SurfaceMesh& m, const Grid3D& g, const std::uint8_t* mask)
{
  SurfaceDistances out;
  const double h = g.spacing[0];
  double sum = 0.0;
  std::size_t n = 0;
  const SurfaceMesh target = MaskBoundaryFaces(g, mask);
  {
    const TriangleLocator toTarget(target);
    for (const Vec3& x : m.X)
    {
      const double d = toTarget.Distance(x) / h;
      out.MeshToTarget = std::max(out.MeshToTarget, d);
      sum += d;
      ++n;
    }
  }
  // The centres of the target's faces: every fourth point is a square's
  // first corner; its centre is half-way to the third.
  const TriangleLocator toMesh(m);
  for (std::size_t f = 0; f < target.X.size(); f += 4)
  {
    const Vec3 centre = 0.5 * (target.X[f] + target.X[f + 2]);
    const double d = toMesh.Distance(centre) / h;
    out.TargetToMesh = std::max(out.TargetToMesh, d);
    sum += d;
    ++n;
  }
  out.Mean = n ? sum / static_cast<double>(n) : 0.0;
  return out;
}

//------------------------------------------------------------------------------
std::vector<Vec3> ConvexCornerPoints(const Grid3D& g, const std::uint8_t* mask, const ShapeMetrics3DParameters& params)
{
  std::vector<Vec3> corners;
  const int r = params.CornerRadius;
  const double h = g.spacing[0];
  auto at = [&](int i, int j, int k) {
    return mask[(static_cast<std::size_t>(k) * g.ny + j) * g.nx + i] != 0;
  };
  auto in = [&](int i, int j, int k) { return i >= 0 && j >= 0 && k >= 0 && i < g.nx && j < g.ny && k < g.nz; };
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
      {
        if (!at(i, j, k))
        {
          continue;
        }
        // Towards the outside face neighbours (0 when both or neither are outside).
        int s[3] = { 0, 0, 0 };
        bool boundary = false;
        for (int axis = 0; axis < 3; ++axis)
        {
          int lo[3] = { i, j, k }, hi[3] = { i, j, k };
          --lo[axis];
          ++hi[axis];
          const bool outLo = in(lo[0], lo[1], lo[2]) && !at(lo[0], lo[1], lo[2]);
          const bool outHi = in(hi[0], hi[1], hi[2]) && !at(hi[0], hi[1], hi[2]);
          s[axis] = (outHi ? 1 : 0) - (outLo ? 1 : 0);
          boundary = boundary || outLo || outHi;
        }
        if (!boundary)
        {
          continue;
        }
        std::size_t total = 0, outside = 0;
        for (int c = -r; c <= r; ++c)
          for (int b = -r; b <= r; ++b)
            for (int a = -r; a <= r; ++a)
            {
              if (in(i + a, j + b, k + c))
              {
                ++total;
                outside += at(i + a, j + b, k + c) ? 0 : 1;
              }
            }
        if (static_cast<double>(outside) >= params.CornerFraction * static_cast<double>(total))
        {
          corners.push_back({ g.origin[0] + (i + 0.5 * s[0]) * h, g.origin[1] + (j + 0.5 * s[1]) * h,
            g.origin[2] + (k + 0.5 * s[2]) * h });
        }
      }
  return corners;
}

//------------------------------------------------------------------------------
bool ComputeShapeMetrics3D(const Grid3D& g, const std::uint8_t* mask, const SurfaceMesh& surface,
  ShapeMetrics3DResult& result, std::string& error, const ShapeMetrics3DParameters& params)
{
  result = ShapeMetrics3DResult();
  std::ostringstream os;
  if (!mask || g.nx < 2 || g.ny < 2 || g.nz < 2)
  {
    error = "3D shape metrics need a target volume with at least 2 voxels along x, y and z";
    return false;
  }
  if (!(params.CornerRadius >= 1 && params.CornerRadius <= 8 && params.CornerFraction >= 0.5 &&
        params.CornerFraction <= 1.0))
  {
    error = "CornerRadius must be 1 to 8 voxels and CornerFraction 0.5 to 1";
    return false;
  }
  if (surface.Triangles.empty())
  {
    error = "the bubble surface has no triangle";
    return false;
  }
  for (std::size_t i = 0; i < g.Size(); ++i)
  {
    result.InsideVoxels += mask[i] != 0 ? 1 : 0;
  }
  if (result.InsideVoxels == 0)
  {
    error = "the target mask has no inside voxel (check the mask array and its threshold)";
    return false;
  }
  for (int a = 0; a < 3; ++a)
  {
    if (!(std::isfinite(g.spacing[a]) && g.spacing[a] > 0.0))
    {
      error = "the target volume's spacing must be positive";
      return false;
    }
  }
  std::vector<std::uint8_t> bubble;
  if (!RasteriseClosedSurface(surface, g, bubble, error))
  {
    return false;
  }
  result.IoU = VoxelIoU(bubble.data(), mask, g.Size());
  const SurfaceDistances d = MeasureSurfaceDistances(surface, g, mask);
  result.SurfaceToTarget = d.MeshToTarget;
  result.TargetToSurface = d.TargetToMesh;
  result.Hausdorff = d.Hausdorff();
  result.MeanDistance = d.Mean;

  double six = 0.0;
  const Vec3 o = surface.X[surface.Triangles[0][0]];
  for (const Triangle& t : surface.Triangles)
  {
    six += Dot(surface.X[t[0]] - o, Cross(surface.X[t[1]] - o, surface.X[t[2]] - o));
  }
  const double maskVolume = static_cast<double>(result.InsideVoxels) * g.VoxelVolume();
  result.VolumeError = std::abs(six / 6.0 - maskVolume) / maskVolume;

  const std::vector<Vec3> corners = ConvexCornerPoints(g, mask, params);
  result.CornerVoxels = corners.size();
  const TriangleLocator locator(surface);
  for (const Vec3& c : corners)
  {
    result.CornerGap = std::max(result.CornerGap, locator.Distance(c) / g.spacing[0]);
  }
  return true;
}

SurfaceMesh FoamUnionSurface(const FoamSurface& foam)
{
  SurfaceMesh m;
  std::vector<std::size_t> index(foam.X.size(), foam.X.size());
  auto point = [&](std::size_t v) {
    if (index[v] == foam.X.size())
    {
      index[v] = m.X.size();
      m.X.push_back(foam.X[v]);
    }
    return index[v];
  };
  for (std::size_t t = 0; t < foam.Triangles.size() && t < foam.Regions.size(); ++t)
  {
    const Triangle& tri = foam.Triangles[t];
    const RegionPair& r = foam.Regions[t];
    if (r[1] < 0 && r[0] >= 0)
      m.Triangles.push_back({ point(tri[0]), point(tri[1]), point(tri[2]) });
    else if (r[0] < 0 && r[1] >= 0)
      m.Triangles.push_back({ point(tri[0]), point(tri[2]), point(tri[1]) });
  }
  m.Component.assign(m.Triangles.size(), 0);
  return m;
}

SurfaceMesh UnionOfTouchingSurfaces(const SurfaceMesh& surfaces)
{
  std::map<std::array<double, 3>, std::size_t> merged;
  std::vector<std::size_t> id(surfaces.X.size());
  SurfaceMesh joined;
  for (std::size_t v = 0; v < surfaces.X.size(); ++v)
  {
    const Vec3 x = surfaces.X[v];
    const auto it = merged.emplace(std::array<double, 3>{ x.x, x.y, x.z }, joined.X.size()).first;
    if (it->second == joined.X.size())
      joined.X.push_back(x);
    id[v] = it->second;
  }
  std::map<std::array<std::size_t, 3>, int> seen;
  std::vector<Triangle> triangles;
  for (const Triangle& t : surfaces.Triangles)
  {
    const Triangle u{ id[t[0]], id[t[1]], id[t[2]] };
    std::array<std::size_t, 3> key{ u[0], u[1], u[2] };
    std::sort(key.begin(), key.end());
    ++seen[key];
    triangles.push_back(u);
  }
  // Only the kept triangles' points (a wall's points would count as the
  // surface's in the distances).
  SurfaceMesh out;
  std::vector<std::size_t> index(joined.X.size(), joined.X.size());
  for (const Triangle& u : triangles)
  {
    std::array<std::size_t, 3> key{ u[0], u[1], u[2] };
    std::sort(key.begin(), key.end());
    if (seen[key] != 1)
      continue;
    Triangle kept{};
    for (int k = 0; k < 3; ++k)
    {
      if (index[u[k]] == joined.X.size())
      {
        index[u[k]] = out.X.size();
        out.X.push_back(joined.X[u[k]]);
      }
      kept[k] = index[u[k]];
    }
    out.Triangles.push_back(kept);
  }
  out.Component.assign(out.Triangles.size(), 0);
  return out;
}

} // namespace bubbleflow
