/**
 * @file TestSurfaceVoxels.cxx
 * @brief A closed triangle mesh as a 3D target (SurfaceVoxels.h) and the 3D
 * shape metrics (ShapeMetrics3D.h): the exact inside test against geometry
 * known in closed form, the degenerate rays of meshes whose vertices sit on
 * voxel-centre rows, a genus-1 torus, the refusals, the grid choice, and the
 * metrics of a sphere against its own and a shifted rasterisation.
 */
#include "ShapeMetrics3D.h"
#include "SurfaceVoxels.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace bubbleflow;

namespace
{
const double Pi = std::acos(-1.0);

/// An axis-aligned box [lo, hi] with each face cut into n x n squares (two
/// triangles each), oriented outward, vertices shared.
SurfaceMesh MakeBox(Vec3 lo, Vec3 hi, int n)
{
  const double l[3] = { lo.x, lo.y, lo.z }, u[3] = { hi.x, hi.y, hi.z };
  auto coord = [&](int axis, int i) { return i == n ? u[axis] : l[axis] + (u[axis] - l[axis]) * i / n; };
  SurfaceMesh m;
  // Per face: the fixed axis and side, then the two in-face axes (a, b)
  // with e_a x e_b pointing outward.
  const int faces[6][4] = { { 0, 0, 2, 1 }, { 0, 1, 1, 2 }, { 1, 0, 0, 2 }, { 1, 1, 2, 0 }, { 2, 0, 1, 0 },
    { 2, 1, 0, 1 } };
  for (const auto& f : faces)
  {
    auto point = [&](int i, int j) {
      int idx[3];
      idx[f[0]] = f[1] ? n : 0;
      idx[f[2]] = i;
      idx[f[3]] = j;
      m.X.push_back({ coord(0, idx[0]), coord(1, idx[1]), coord(2, idx[2]) });
      return m.X.size() - 1;
    };
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
      {
        const std::size_t a = point(i, j), b = point(i + 1, j), c = point(i + 1, j + 1), d = point(i, j + 1);
        m.Triangles.push_back({ a, b, c });
        m.Triangles.push_back({ a, c, d });
      }
  }
  MergeCoincidentPoints(m);
  return m;
}

/// A torus about z: tube radius r around a circle of radius R, nu x nv quads.
SurfaceMesh MakeTorus(Vec3 c, double R, double r, int nu, int nv)
{
  SurfaceMesh m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j)
    {
      const double a = 2 * Pi * i / nu, b = 2 * Pi * j / nv;
      m.X.push_back({ c.x + (R + r * std::cos(b)) * std::cos(a), c.y + (R + r * std::cos(b)) * std::sin(a),
        c.z + r * std::sin(b) });
    }
  auto id = [&](int i, int j) { return static_cast<std::size_t>((i % nu) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j)
    {
      m.Triangles.push_back({ id(i, j), id(i + 1, j), id(i + 1, j + 1) });
      m.Triangles.push_back({ id(i, j), id(i + 1, j + 1), id(i, j + 1) });
    }
  m.Component.assign(m.Triangles.size(), 0);
  return m;
}

Grid3D CubeGrid(int n, double h = 1.0, double origin = 0.0)
{
  Grid3D g;
  g.nx = g.ny = g.nz = n;
  for (int a = 0; a < 3; ++a)
  {
    g.spacing[a] = h;
    g.origin[a] = origin;
  }
  return g;
}

std::size_t Count(const std::vector<std::uint8_t>& v)
{
  return static_cast<std::size_t>(std::count(v.begin(), v.end(), std::uint8_t(1)));
}

/// Inside voxels with an outside (or out-of-grid) face neighbour.
std::size_t SurfaceVoxelCount(const Grid3D& g, const std::vector<std::uint8_t>& v)
{
  std::size_t s = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
      {
        auto at = [&](int a, int b, int c) {
          return a >= 0 && b >= 0 && c >= 0 && a < g.nx && b < g.ny && c < g.nz &&
            v[(static_cast<std::size_t>(c) * g.ny + b) * g.nx + a];
        };
        if (at(i, j, k) && !(at(i - 1, j, k) && at(i + 1, j, k) && at(i, j - 1, k) && at(i, j + 1, k) &&
                              at(i, j, k - 1) && at(i, j, k + 1)))
        {
          ++s;
        }
      }
  return s;
}

std::size_t Index(const Grid3D& g, int i, int j, int k)
{
  return (static_cast<std::size_t>(k) * g.ny + j) * g.nx + i;
}
} // namespace

// Every voxel centre nearer the centre than the icosphere's innermost face
// is inside, every one beyond its circumsphere outside (exact, no
// tolerance); the count is within the surface voxels' share of the volume.
TEST(SurfaceVoxels, IcosphereMatchesTheBall)
{
  const double R = 14.3;
  const Vec3 c{ 20.2, 19.7, 20.45 };
  const SurfaceMesh m = MakeIcosphere(c, R, 24);
  ClosedMeshReport report;
  std::string error;
  ASSERT_TRUE(CheckClosedMesh(m, error, &report)) << error;
  EXPECT_EQ(report.Genus, 0);
  EXPECT_EQ(report.Components, 1);
  double inner = R;
  for (const Triangle& t : m.Triangles)
  {
    inner = std::min(inner, std::sqrt(PointTriangleDistance2(c, m.X[t[0]], m.X[t[1]], m.X[t[2]])));
  }
  const Grid3D g = CubeGrid(41);
  std::vector<std::uint8_t> inside;
  std::size_t count = 0;
  ASSERT_TRUE(RasteriseClosedSurface(m, g, inside, error, &count)) << error;
  EXPECT_EQ(count, Count(inside));
  std::size_t wrong = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
      {
        const double r = Norm(Vec3{ double(i), double(j), double(k) } - c);
        const bool in = inside[Index(g, i, j, k)] != 0;
        wrong += (r < inner && !in) || (r > R && in) ? 1 : 0;
      }
  EXPECT_EQ(wrong, 0u);
  // A centre is misclassified only within a voxel of the surface, and those
  // errors (each under one voxel, of either sign) cancel along it like a
  // random walk: |count - V| stays under 2 sqrt(S) for S surface voxels
  // (about 5 standard deviations; measured 0.16 sqrt(S) here, 0.8 sqrt(S)
  // for the torus below; the strict bound S is 20 x looser).
  const double S = static_cast<double>(SurfaceVoxelCount(g, inside));
  const double ball = 4.0 / 3.0 * Pi * R * R * R;
  std::printf("ball %.1f, icosphere %.1f, voxels %zu, surface voxels %.0f\n", ball, report.Volume, count, S);
  EXPECT_LE(std::abs(double(count) - report.Volume), 2.0 * std::sqrt(S));
  EXPECT_LE(std::abs(double(count) - ball), 2.0 * std::sqrt(S) + (ball - report.Volume));
}

// A cube whose faces lie half-way between voxel centres: exactly its voxels,
// although the centres with j == k lie on the x faces' diagonals.
TEST(SurfaceVoxels, AlignedCubeIsExact)
{
  const SurfaceMesh m = MakeBox({ 2.5, 3.5, 1.5 }, { 12.5, 9.5, 14.5 }, 1);
  std::string error;
  ASSERT_TRUE(CheckClosedMesh(m, error)) << error;
  const Grid3D g = CubeGrid(16);
  std::vector<std::uint8_t> inside;
  ASSERT_TRUE(RasteriseClosedSurface(m, g, inside, error)) << error;
  EXPECT_EQ(Count(inside), 10u * 6u * 13u);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
      {
        const bool in = i >= 3 && i <= 12 && j >= 4 && j <= 9 && k >= 2 && k <= 14;
        ASSERT_EQ(inside[Index(g, i, j, k)] != 0, in) << i << " " << j << " " << k;
      }
}

// Vertices, edges and faces exactly on voxel centres (every ray of the box
// runs through mesh vertices or along edges): the half-open rule of the
// symbolic perturbation (x - e, y + e', z + e'^2) gives exactly the centres
// in (x0, x1] x [y0, y1) x [z0, z1), whatever the subdivision, the order
// of the triangles or the corner that starts each triangle.
TEST(SurfaceVoxels, CubeOnVoxelCentresIsConsistent)
{
  const Grid3D g = CubeGrid(16);
  for (int n : { 1, 2, 5, 10 })
  {
    SurfaceMesh m = MakeBox({ 3, 2, 4 }, { 13, 12, 9 }, n);
    for (int variant = 0; variant < 2; ++variant)
    {
      if (variant == 1)
      {
        std::reverse(m.Triangles.begin(), m.Triangles.end());
        for (Triangle& t : m.Triangles)
        {
          std::rotate(t.begin(), t.begin() + 1, t.end());
        }
      }
      std::string error;
      std::vector<std::uint8_t> inside;
      ASSERT_TRUE(RasteriseClosedSurface(m, g, inside, error)) << error;
      EXPECT_EQ(Count(inside), 10u * 10u * 5u) << n;
      std::size_t wrong = 0;
      for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
          for (int i = 0; i < g.nx; ++i)
          {
            const bool in = i > 3 && i <= 13 && j >= 2 && j < 12 && k >= 4 && k < 9;
            wrong += (inside[Index(g, i, j, k)] != 0) != in ? 1 : 0;
          }
      EXPECT_EQ(wrong, 0u) << "subdivision " << n << " variant " << variant;
    }
  }
}

// Genus 1: the hole stays empty, the tube is filled, the report says genus 1.
TEST(SurfaceVoxels, TorusWorks)
{
  const Vec3 c{ 24.3, 24.1, 12.2 };
  const double R = 14.0, r = 5.5;
  const SurfaceMesh m = MakeTorus(c, R, r, 160, 48);
  ClosedMeshReport report;
  std::string error;
  ASSERT_TRUE(CheckClosedMesh(m, error, &report)) << error;
  EXPECT_EQ(report.Genus, 1);
  EXPECT_GT(report.Volume, 0.0);
  Grid3D g = CubeGrid(49);
  g.nz = 25;
  std::vector<std::uint8_t> inside;
  std::size_t count = 0;
  ASSERT_TRUE(RasteriseClosedSurface(m, g, inside, error, &count)) << error;
  // Exact away from the surface: the polygonal tube lies between radii
  // r cos(pi / nv) and r (up to the polygon's sag along the ring).
  const double sag = R * (1.0 - std::cos(Pi / 160)) + r * (1.0 - std::cos(Pi / 48));
  std::size_t wrong = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
      {
        const double dx = i - c.x, dy = j - c.y, dz = k - c.z;
        const double ring = std::sqrt(dx * dx + dy * dy) - R;
        const double tube = std::sqrt(ring * ring + dz * dz);
        const bool in = inside[Index(g, i, j, k)] != 0;
        wrong += (tube < r - sag - 1e-9 && !in) || (tube > r && in) ? 1 : 0;
      }
  EXPECT_EQ(wrong, 0u);
  EXPECT_EQ(inside[Index(g, 24, 24, 12)], 0); // the hole
  const double S = static_cast<double>(SurfaceVoxelCount(g, inside));
  std::printf("torus: mesh volume %.1f (2 pi^2 R r^2 = %.1f), voxels %zu, surface voxels %.0f\n", report.Volume,
    2 * Pi * Pi * R * r * r, count, S);
  EXPECT_LE(std::abs(double(count) - report.Volume), 2.0 * std::sqrt(S));
}

TEST(SurfaceVoxels, RefusesOpenNonManifoldFlippedAndNaN)
{
  const SurfaceMesh sphere = MakeIcosphere({ 0, 0, 0 }, 5.0, 6);
  std::string error;
  ClosedMeshReport report;
  ASSERT_TRUE(CheckClosedMesh(sphere, error, &report)) << error;

  SurfaceMesh open = sphere;
  open.Triangles.erase(open.Triangles.begin() + 7);
  open.Triangles.erase(open.Triangles.begin() + 100); // not adjacent to the first hole
  EXPECT_FALSE(CheckClosedMesh(open, error, &report));
  EXPECT_EQ(report.BoundaryEdges, 6u);
  EXPECT_NE(error.find("6 boundary edges"), std::string::npos) << error;
  EXPECT_NE(error.find("Fill Holes"), std::string::npos) << error;

  SurfaceMesh fin = sphere; // a third triangle on an edge
  const Triangle t = fin.Triangles[3];
  fin.X.push_back({ 9.0, 9.0, 9.0 });
  fin.Triangles.push_back({ t[1], t[0], fin.X.size() - 1 });
  EXPECT_FALSE(CheckClosedMesh(fin, error, &report));
  EXPECT_EQ(report.NonManifoldEdges, 1u);
  EXPECT_NE(error.find("non-manifold: 1 edges"), std::string::npos) << error;
  EXPECT_NE(error.find("also, the mesh is open: it has 2 boundary edges"), std::string::npos) << error;

  SurfaceMesh flipped = sphere;
  std::swap(flipped.Triangles[11][0], flipped.Triangles[11][1]);
  EXPECT_FALSE(CheckClosedMesh(flipped, error, &report));
  EXPECT_EQ(report.MisorientedEdges, 3u);
  EXPECT_NE(error.find("inconsistently oriented"), std::string::npos) << error;

  SurfaceMesh nan = sphere;
  nan.X[5].y = std::nan("");
  EXPECT_FALSE(CheckClosedMesh(nan, error));
  EXPECT_NE(error.find("NaN"), std::string::npos) << error;

  SurfaceMesh bad = sphere;
  bad.Triangles[0][2] = bad.X.size() + 3;
  EXPECT_FALSE(CheckClosedMesh(bad, error));
  EXPECT_NE(error.find("corrupt"), std::string::npos) << error;

  EXPECT_FALSE(CheckClosedMesh(SurfaceMesh{}, error));
  EXPECT_NE(error.find("no triangle"), std::string::npos) << error;

  // Turned inside out as a whole: accepted, and voxelised like the original.
  SurfaceMesh inverted = sphere;
  for (Triangle& f : inverted.Triangles)
  {
    std::swap(f[0], f[1]);
  }
  ASSERT_TRUE(CheckClosedMesh(inverted, error, &report)) << error;
  EXPECT_LT(report.Volume, 0.0);
  Grid3D g = CubeGrid(14, 1.0, -6.5);
  std::vector<std::uint8_t> a, b;
  ASSERT_TRUE(RasteriseClosedSurface(sphere, g, a, error)) << error;
  ASSERT_TRUE(RasteriseClosedSurface(inverted, g, b, error)) << error;
  EXPECT_EQ(a, b);
  EXPECT_GT(Count(a), 0u);
}

// An STL repeats every point per triangle: merged back to the shared mesh.
TEST(SurfaceVoxels, MergesCoincidentPoints)
{
  const SurfaceMesh sphere = MakeIcosphere({ 1, 2, 3 }, 4.0, 5);
  SurfaceMesh soup;
  for (const Triangle& t : sphere.Triangles)
  {
    for (std::size_t v : t)
    {
      soup.X.push_back(sphere.X[v]);
    }
    const std::size_t n = soup.X.size();
    soup.Triangles.push_back({ n - 3, n - 2, n - 1 });
  }
  std::string error;
  EXPECT_FALSE(CheckClosedMesh(soup, error));
  EXPECT_NE(error.find("boundary edges"), std::string::npos) << error;
  EXPECT_EQ(MergeCoincidentPoints(soup), 3 * sphere.Triangles.size() - sphere.X.size());
  EXPECT_EQ(soup.X.size(), sphere.X.size());
  EXPECT_TRUE(CheckClosedMesh(soup, error)) << error;
}

TEST(SurfaceVoxels, ChoosesTheGridAndChecksTheCap)
{
  const SurfaceMesh box = MakeBox({ -1, 0, 2 }, { 9, 4, 7 }, 1); // 10 x 4 x 5
  SurfaceGridParameters p;
  Grid3D g;
  std::string error;
  ASSERT_TRUE(ChooseSurfaceGrid(box, p, g, error)) << error;
  EXPECT_EQ(g.nx, 96); // Dimensions is the largest side, padding included
  const double h = 10.0 / (96 - 1 - 8);
  EXPECT_NEAR(g.spacing[0], h, 1e-12);
  EXPECT_EQ(g.spacing[1], g.spacing[0]);
  EXPECT_NEAR(g.origin[0], -1.0 - 4 * h, 1e-9);
  EXPECT_EQ(g.ny, static_cast<int>(std::ceil(4.0 / h)) + 9);
  // Centred: as much room below the bounds as above.
  EXPECT_NEAR(g.origin[1] + (g.ny - 1) * h - 4.0, 0.0 - g.origin[1], 1e-9);

  p.Spacing = 0.5;
  p.Padding = 2;
  ASSERT_TRUE(ChooseSurfaceGrid(box, p, g, error)) << error;
  EXPECT_EQ(g.nx, 21 + 4);
  EXPECT_EQ(g.ny, 9 + 4);
  EXPECT_EQ(g.nz, 11 + 4);
  std::vector<std::uint8_t> mask;
  ASSERT_TRUE(SurfaceToVoxelMask(box, p, g, mask, error)) << error;
  EXPECT_EQ(Count(mask), 20u * 8u * 10u); // faces on centre planes: one of each pair

  p.Spacing = 1e-4; // 10^5 voxels a side: refused before anything is allocated
  EXPECT_FALSE(ChooseSurfaceGrid(box, p, g, error));
  EXPECT_NE(error.find("must stay under"), std::string::npos) << error;
  p.Spacing = 0.01; // 1001 x 401 x 501 voxels
  EXPECT_FALSE(ChooseSurfaceGrid(box, p, g, error));
  EXPECT_NE(error.find("MaximumVoxels"), std::string::npos) << error;
  p.Spacing = 0.0;
  p.Dimensions = 10; // < 2 Padding + 3 with Padding 4
  p.Padding = 4;
  EXPECT_FALSE(ChooseSurfaceGrid(box, p, g, error));
  EXPECT_NE(error.find("Dimensions"), std::string::npos) << error;
  p.Dimensions = 96;
  p.Spacing = -1.0;
  EXPECT_FALSE(ChooseSurfaceGrid(box, p, g, error));
  EXPECT_NE(error.find("Spacing"), std::string::npos) << error;

  // Thinner than a voxel: no centre inside.
  const SurfaceMesh sheet = MakeBox({ 0, 0, 0 }, { 10, 10, 0.01 }, 1);
  p.Spacing = 1.0;
  p.Padding = 1;
  EXPECT_FALSE(SurfaceToVoxelMask(sheet, p, g, mask, error));
  EXPECT_NE(error.find("thinner than a voxel"), std::string::npos) << error;
}

// The metrics: a sphere against its own voxels, shifted by 2 voxels, a cube
// against itself and against a sphere of its volume (the corner gap).
TEST(ShapeMetrics3D, SphereAgainstItsVoxels)
{
  const Grid3D g = CubeGrid(48);
  const Vec3 c{ 23.3, 23.6, 23.1 };
  const SurfaceMesh sphere = MakeIcosphere(c, 14.0, 40);
  std::vector<std::uint8_t> mask;
  std::string error;
  ASSERT_TRUE(RasteriseClosedSurface(sphere, g, mask, error)) << error;
  ShapeMetrics3DResult r;
  ASSERT_TRUE(ComputeShapeMetrics3D(g, mask.data(), sphere, r, error)) << error;
  std::printf("self: IoU %.4f Hausdorff %.3f mean %.3f volume error %.2e corners %zu\n", r.IoU, r.Hausdorff,
    r.MeanDistance, r.VolumeError, r.CornerVoxels);
  EXPECT_DOUBLE_EQ(r.IoU, 1.0);
  EXPECT_LT(r.Hausdorff, 1.0);
  EXPECT_LT(r.MeanDistance, 0.5);
  EXPECT_LT(r.VolumeError, 0.01);
  EXPECT_EQ(r.CornerVoxels, 0u); // radius 14: no part is a corner

  SurfaceMesh shifted = sphere;
  for (Vec3& x : shifted.X)
  {
    x.x += 2.0;
  }
  ASSERT_TRUE(ComputeShapeMetrics3D(g, mask.data(), shifted, r, error)) << error;
  std::printf("shifted by 2: IoU %.4f Hausdorff %.3f (%.3f, %.3f) mean %.3f\n", r.IoU, r.Hausdorff,
    r.SurfaceToTarget, r.TargetToSurface, r.MeanDistance);
  EXPECT_NEAR(r.Hausdorff, 2.0, 0.5);
  EXPECT_NEAR(r.SurfaceToTarget, 2.0, 0.5);
  EXPECT_NEAR(r.TargetToSurface, 2.0, 0.5);
  // Mean distance of two unit spheres 2/R apart: |2 cos(theta)| averages to 1.
  EXPECT_NEAR(r.MeanDistance, 1.0, 0.3);
  // IoU of two balls d apart: 1 - 3d/(4R) + ... over 1 + 3d/(4R) ...
  const double R = 14.0, d = 2.0;
  const double lens = Pi / 12.0 * (4 * R + d) * (2 * R - d) * (2 * R - d);
  const double ball = 4.0 / 3.0 * Pi * R * R * R;
  EXPECT_NEAR(r.IoU, lens / (2 * ball - lens), 0.02);
}

TEST(ShapeMetrics3D, CornerGapOfACube)
{
  const Grid3D g = CubeGrid(40);
  const SurfaceMesh cube = MakeBox({ 9.5, 9.5, 9.5 }, { 29.5, 29.5, 29.5 }, 4); // side 20
  std::vector<std::uint8_t> mask;
  std::string error;
  ASSERT_TRUE(RasteriseClosedSurface(cube, g, mask, error)) << error;
  ShapeMetrics3DResult r;
  ASSERT_TRUE(ComputeShapeMetrics3D(g, mask.data(), cube, r, error)) << error;
  std::printf("cube: Hausdorff %.3f (%.3f, %.3f) corners %zu\n", r.Hausdorff, r.SurfaceToTarget,
    r.TargetToSurface, r.CornerVoxels);
  EXPECT_DOUBLE_EQ(r.IoU, 1.0);
  EXPECT_NEAR(r.Hausdorff, 0.0, 1e-6);
  EXPECT_NEAR(r.VolumeError, 0.0, 1e-12);
  EXPECT_NEAR(r.CornerGap, 0.0, 1e-9); // the voxels' outer corners are the cube's
  // 12 edges of 20 voxels and no face voxel (measured: the edge voxels and
  // their neighbours along the faces at radius 2 are above 0.6).
  EXPECT_GE(r.CornerVoxels, 12u * 18u);
  EXPECT_LT(r.CornerVoxels, 12u * 20u * 3u);
  // A ball of the cube's volume: the gap at the cube's corners is the
  // half-diagonal minus the radius.
  const double R = 20.0 * std::cbrt(3.0 / (4.0 * Pi));
  const SurfaceMesh ball = MakeIcosphere({ 19.5, 19.5, 19.5 }, R, 40);
  ASSERT_TRUE(ComputeShapeMetrics3D(g, mask.data(), ball, r, error)) << error;
  std::printf("ball in cube: corner gap %.3f (theory %.3f), IoU %.3f, volume error %.4f\n", r.CornerGap,
    10.0 * std::sqrt(3.0) - R, r.IoU, r.VolumeError);
  EXPECT_NEAR(r.CornerGap, 10.0 * std::sqrt(3.0) - R, 0.1);
  // The farthest face centres sit half a voxel from the corner along two axes.
  EXPECT_NEAR(r.Hausdorff, std::sqrt(100.0 + 2 * 9.5 * 9.5) - R, 0.1);
  EXPECT_LT(r.VolumeError, 0.01);
}

TEST(ShapeMetrics3D, RefusesBadInput)
{
  const Grid3D g = CubeGrid(10);
  std::vector<std::uint8_t> mask(g.Size(), 0);
  const SurfaceMesh sphere = MakeIcosphere({ 5, 5, 5 }, 3.0, 4);
  ShapeMetrics3DResult r;
  std::string error;
  EXPECT_FALSE(ComputeShapeMetrics3D(g, mask.data(), sphere, r, error));
  EXPECT_NE(error.find("no inside voxel"), std::string::npos) << error;
  mask[555] = 1;
  EXPECT_FALSE(ComputeShapeMetrics3D(g, mask.data(), SurfaceMesh{}, r, error));
  EXPECT_NE(error.find("no triangle"), std::string::npos) << error;
  Grid3D flat = g;
  flat.nz = 1;
  EXPECT_FALSE(ComputeShapeMetrics3D(flat, mask.data(), sphere, r, error));
  EXPECT_NE(error.find("2 voxels"), std::string::npos) << error;
  SurfaceMesh far = sphere;
  far.X[0].x = 1e12;
  EXPECT_FALSE(ComputeShapeMetrics3D(g, mask.data(), far, r, error));
  EXPECT_NE(error.find("voxels from the grid"), std::string::npos) << error;
}
