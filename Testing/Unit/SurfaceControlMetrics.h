/**
 * @file SurfaceControlMetrics.h
 * @brief Test-side measures of 3D shape control (METHOD.md section 4 in 3D):
 * voxel IoU of a closed surface's interior with a mask, and the surface
 * distances both ways in voxels. Header-only, for the unit tests.
 */
#ifndef bubbleflow_SurfaceControlMetrics_h
#define bubbleflow_SurfaceControlMetrics_h

#include "DriverField3D.h"
#include "SurfaceMesh.h"
#include "SurfaceRegionDrive.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace bubbleflow
{
namespace surfacemetrics
{

/// Voxel (i, j, k) inside the closed surface: the winding number of a ray
/// from its centre along +x (crossings of triangles whose normal has x > 0
/// count +1, x < 0 count -1).
inline std::vector<std::uint8_t> RasteriseSurface(const SurfaceMesh& m, const Grid3D& g)
{
  std::vector<std::vector<std::pair<double, int>>> lines(static_cast<std::size_t>(g.ny) * g.nz);
  const double h = g.spacing[0];
  for (const Triangle& t : m.Triangles)
  {
    Vec3 p[3];
    for (int c = 0; c < 3; ++c)
    {
      const Vec3 x = m.X[t[c]];
      p[c] = { (x.x - g.origin[0]) / h, (x.y - g.origin[1]) / h, (x.z - g.origin[2]) / h };
    }
    const double nx = (p[1].y - p[0].y) * (p[2].z - p[0].z) - (p[1].z - p[0].z) * (p[2].y - p[0].y);
    if (nx == 0.0)
    {
      continue;
    }
    const int j0 = std::max(0, static_cast<int>(std::ceil(std::min({ p[0].y, p[1].y, p[2].y }))));
    const int j1 = std::min(g.ny - 1, static_cast<int>(std::floor(std::max({ p[0].y, p[1].y, p[2].y }))));
    const int k0 = std::max(0, static_cast<int>(std::ceil(std::min({ p[0].z, p[1].z, p[2].z }))));
    const int k1 = std::min(g.nz - 1, static_cast<int>(std::floor(std::max({ p[0].z, p[1].z, p[2].z }))));
    for (int k = k0; k <= k1; ++k)
    {
      for (int j = j0; j <= j1; ++j)
      {
        // Barycentric coordinates of (j, k) in the triangle's yz projection.
        auto edge = [&](const Vec3& a, const Vec3& b) {
          return (b.y - a.y) * (k - a.z) - (b.z - a.z) * (j - a.y);
        };
        const double w0 = edge(p[1], p[2]), w1 = edge(p[2], p[0]), w2 = edge(p[0], p[1]);
        const bool in = (w0 > 0 && w1 > 0 && w2 > 0) || (w0 < 0 && w1 < 0 && w2 < 0);
        if (!in)
        {
          continue;
        }
        const double s = w0 + w1 + w2;
        const double x = (w0 * p[0].x + w1 * p[1].x + w2 * p[2].x) / s;
        lines[static_cast<std::size_t>(k) * g.ny + j].emplace_back(x, nx > 0 ? 1 : -1);
      }
    }
  }
  std::vector<std::uint8_t> inside(g.Size(), 0);
  for (std::size_t row = 0; row < lines.size(); ++row)
  {
    auto& l = lines[row];
    std::sort(l.begin(), l.end());
    int winding = 0; // crossings beyond the voxel: start with all of them
    for (const auto& c : l)
    {
      winding += c.second;
    }
    std::size_t next = 0;
    for (int i = 0; i < g.nx; ++i)
    {
      while (next < l.size() && l[next].first < i)
      {
        winding -= l[next].second;
        ++next;
      }
      inside[row * g.nx + i] = winding > 0 ? 1 : 0;
    }
  }
  return inside;
}

inline double VoxelIoU(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b)
{
  std::size_t both = 0, either = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    both += (a[i] != 0) && (b[i] != 0);
    either += (a[i] != 0) || (b[i] != 0);
  }
  return either ? static_cast<double>(both) / either : 1.0;
}

/// Squared distance from p to triangle abc (closest point by regions).
inline double PointTriangleDistance2(Vec3 p, Vec3 a, Vec3 b, Vec3 c)
{
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = Dot(ab, ap), d2 = Dot(ac, ap);
  auto dist2 = [&](Vec3 q) { return Dot(p - q, p - q); };
  if (d1 <= 0 && d2 <= 0)
    return dist2(a);
  const Vec3 bp = p - b;
  const double d3 = Dot(ab, bp), d4 = Dot(ac, bp);
  if (d3 >= 0 && d4 <= d3)
    return dist2(b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0)
    return dist2(a + (d1 / (d1 - d3)) * ab);
  const Vec3 cp = p - c;
  const double d5 = Dot(ab, cp), d6 = Dot(ac, cp);
  if (d6 >= 0 && d5 <= d6)
    return dist2(c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0)
    return dist2(a + (d2 / (d2 - d6)) * ac);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return dist2(b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b));
  const double den = 1.0 / (va + vb + vc);
  return dist2(a + (vb * den) * ab + (vc * den) * ac);
}

struct SurfaceDistances
{
  double MeshToTarget{ 0.0 };  ///< max |phi| over the vertices, voxels
  double TargetToMesh{ 0.0 };  ///< max over the target's boundary faces of the distance to the mesh, voxels
  double Mean{ 0.0 };          ///< mean of both directions' distances, voxels
  double Hausdorff() const { return std::max(MeshToTarget, TargetToMesh); }
};

/// Both ways: vertices to the target (|phi|, trilinear) and the centres of the
/// mask's boundary faces (the target's surface, half-way between an inside
/// and an outside voxel centre) to the nearest triangle (through buckets of
/// triangles; farther than 4 buckets falls back to all triangles).
inline SurfaceDistances MeasureSurfaceDistances(const SurfaceMesh& m, const Grid3D& g,
  const std::vector<std::uint8_t>& mask, const SurfaceRegionDrive& field)
{
  SurfaceDistances out;
  const double h = g.spacing[0];
  double sum = 0.0;
  std::size_t n = 0;
  for (const Vec3& x : m.X)
  {
    double phi = 0.0;
    const double d = field.Sample(x, phi) ? std::abs(phi) / h : std::numeric_limits<double>::infinity();
    out.MeshToTarget = std::max(out.MeshToTarget, d);
    sum += d;
    ++n;
  }
  // Buckets of 2 voxels.
  const double cell = 2.0 * h;
  const int bx = g.nx / 2 + 2, by = g.ny / 2 + 2, bz = g.nz / 2 + 2;
  std::vector<std::vector<std::size_t>> buckets(static_cast<std::size_t>(bx) * by * bz);
  auto bucketOf = [&](double v, int axis, int count) {
    return std::min(count - 1, std::max(0, static_cast<int>(std::floor((v - g.origin[axis]) / cell))));
  };
  for (std::size_t f = 0; f < m.Triangles.size(); ++f)
  {
    const Vec3 a = m.X[m.Triangles[f][0]], b = m.X[m.Triangles[f][1]], c = m.X[m.Triangles[f][2]];
    const int x0 = bucketOf(std::min({ a.x, b.x, c.x }), 0, bx), x1 = bucketOf(std::max({ a.x, b.x, c.x }), 0, bx);
    const int y0 = bucketOf(std::min({ a.y, b.y, c.y }), 1, by), y1 = bucketOf(std::max({ a.y, b.y, c.y }), 1, by);
    const int z0 = bucketOf(std::min({ a.z, b.z, c.z }), 2, bz), z1 = bucketOf(std::max({ a.z, b.z, c.z }), 2, bz);
    for (int k = z0; k <= z1; ++k)
      for (int j = y0; j <= y1; ++j)
        for (int i = x0; i <= x1; ++i)
          buckets[(static_cast<std::size_t>(k) * by + j) * bx + i].push_back(f);
  }
  auto nearest = [&](Vec3 p) {
    const int ci = bucketOf(p.x, 0, bx), cj = bucketOf(p.y, 1, by), ck = bucketOf(p.z, 2, bz);
    double best = std::numeric_limits<double>::infinity();
    const int reach = 4;
    for (int k = std::max(0, ck - reach); k <= std::min(bz - 1, ck + reach); ++k)
      for (int j = std::max(0, cj - reach); j <= std::min(by - 1, cj + reach); ++j)
        for (int i = std::max(0, ci - reach); i <= std::min(bx - 1, ci + reach); ++i)
          for (std::size_t f : buckets[(static_cast<std::size_t>(k) * by + j) * bx + i])
          {
            const Triangle& t = m.Triangles[f];
            best = std::min(best, PointTriangleDistance2(p, m.X[t[0]], m.X[t[1]], m.X[t[2]]));
          }
    if (!(best <= (reach * cell) * (reach * cell)))
    {
      for (const Triangle& t : m.Triangles)
      {
        best = std::min(best, PointTriangleDistance2(p, m.X[t[0]], m.X[t[1]], m.X[t[2]]));
      }
    }
    return std::sqrt(best) / h;
  };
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
          Vec3 p{ g.origin[0] + i * h, g.origin[1] + j * h, g.origin[2] + k * h };
          (axis == 0 ? p.x : axis == 1 ? p.y : p.z) += 0.5 * h;
          const double d = nearest(p);
          out.TargetToMesh = std::max(out.TargetToMesh, d);
          sum += d;
          ++n;
        }
      }
  out.Mean = n ? sum / n : 0.0;
  return out;
}

} // namespace surfacemetrics
} // namespace bubbleflow

#endif
