/**
 * @file TestSurfaceMesh.cxx
 * @brief Geometry of closed triangle surfaces against the sphere's exact
 * values, the corner table, the remesher's invariants, and CleanSurface's
 * answer to each kind of bad input (issue 12, section 5).
 */
#include "SurfaceMesh.h"
#include "SurfaceSolver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

using namespace bubbleflow;

namespace
{
constexpr double Pi = 3.14159265358979323846;

bool Mentions(const std::string& text, const std::string& word)
{
  return text.find(word) != std::string::npos;
}

/// Two copies of an icosahedron that share the edge (or the vertex) `shared`
/// of the first: the second is its mirror image across the plane through
/// that edge (vertex) perpendicular to its direction from the centre, so
/// they touch only there.
SurfaceMesh TouchingIcosahedra(bool shareEdge)
{
  SurfaceMesh a = MakeIcosphere({}, 1.0, 1);
  const Triangle t0 = a.Triangles[0];
  const Vec3 mid = shareEdge ? 0.5 * (a.X[t0[0]] + a.X[t0[1]]) : a.X[t0[0]];
  const Vec3 r = (1.0 / Norm(mid)) * mid;
  SurfaceMesh b = a;
  for (Vec3& p : b.X)
  {
    p = p - (2.0 * Dot(p - mid, r)) * r;
  }
  b.X[t0[0]] = a.X[t0[0]];
  if (shareEdge)
  {
    b.X[t0[1]] = a.X[t0[1]];
  }
  AppendSurface(a, b);
  return a;
}
} // namespace

TEST(SurfaceMesh, IcosphereMatchesTheSphere)
{
  const double R = 2.0;
  const int n = 16;
  const SurfaceMesh m = MakeIcosphere({ 1.0, -2.0, 3.0 }, R, n);
  EXPECT_EQ(m.X.size(), static_cast<std::size_t>(10 * n * n + 2));
  EXPECT_EQ(m.Triangles.size(), static_cast<std::size_t>(20 * n * n));
  std::string error;
  EXPECT_TRUE(ValidateSurface(m, error)) << error;
  // Inscribed polyhedron: volume and area below the sphere's by O(h^2).
  const double V = ComponentVolumes(m)[0], A = SurfaceArea(m);
  EXPECT_NEAR(V / (4.0 / 3.0 * Pi * R * R * R), 1.0, 0.01);
  EXPECT_LT(V, 4.0 / 3.0 * Pi * R * R * R);
  EXPECT_NEAR(A / (4.0 * Pi * R * R), 1.0, 0.01);
  const std::vector<double> mass = VertexAreas(m);
  double total = 0.0;
  for (double x : mass)
  {
    total += x;
  }
  EXPECT_NEAR(total, A, 1e-12 * A);
  // Mean curvature H = 2/R and radial normals at every vertex.
  const std::vector<Vec3> hn = MeanCurvatureNormals(m), nrm = VertexNormals(m);
  // Pointwise, the cotangent H over barycentric areas is only first-order
  // consistent where the triangles around a vertex differ in size (the
  // icosphere's grid does): its area-weighted mean is 2/R to O(h^2), single
  // vertices are within about 15 %.
  double worstH = 0.0, worstN = 0.0, meanH = 0.0;
  for (std::size_t i = 0; i < m.X.size(); ++i)
  {
    const Vec3 radial = (1.0 / R) * (m.X[i] - Vec3{ 1.0, -2.0, 3.0 });
    const double H = Dot(hn[i], nrm[i]);
    meanH += mass[i] * H / A;
    worstH = std::max(worstH, std::abs(H * R / 2.0 - 1.0));
    worstN = std::max(worstN, Norm(nrm[i] - radial));
  }
  RecordProperty("worst_H_error", std::to_string(worstH));
  EXPECT_NEAR(meanH * R / 2.0, 1.0, 0.005);
  EXPECT_LT(worstH, 0.2);
  EXPECT_LT(worstN, 5e-3);
  EXPECT_NEAR(MeanEdgeLength(m), R * 1.18 / n, 0.05 * R / n);
  EXPECT_EQ(IcosphereFrequencyForEdgeLength(R, MeanEdgeLength(m)), n);
}

TEST(SurfaceMesh, VolumeDoesNotDependOnTheOrigin)
{
  SurfaceMesh m = MakeIcosphere({}, 1.0, 8);
  const double V = ComponentVolumes(m)[0];
  for (Vec3& p : m.X)
  {
    p = p + Vec3{ 1e6, -2e6, 3e6 };
  }
  EXPECT_NEAR(ComponentVolumes(m)[0], V, 1e-9 * V);
}

TEST(SurfaceMesh, CornerTableIsConsistent)
{
  const SurfaceMesh m = MakeIcosphere({}, 1.0, 5);
  HalfedgeTopology t;
  std::string error;
  ASSERT_TRUE(BuildHalfedgeTopology(m, t, error)) << error;
  for (std::size_t h = 0; h < t.Opposite.size(); ++h)
  {
    const std::size_t g = t.Opposite[h];
    ASSERT_EQ(t.Opposite[g], h);
    ASSERT_EQ(HalfedgeOrigin(m, g), HalfedgeTarget(m, h));
    ASSERT_EQ(HalfedgeTarget(m, g), HalfedgeOrigin(m, h));
  }
}

TEST(SurfaceMesh, RemeshingKeepsAClosedWellShapedSurface)
{
  // A coarse ellipsoid remeshed to a finer length: splits, then collapses,
  // flips and relaxation; the corner table must stay exact, the surface
  // closed and the angles within HGF's 3..177 degrees.
  SurfaceMesh m = MakeIcosphere({}, 1.0, 6);
  for (Vec3& p : m.X)
  {
    p = { 1.6 * p.x, p.y, 0.7 * p.z };
  }
  HalfedgeTopology t;
  std::string error;
  ASSERT_TRUE(BuildHalfedgeTopology(m, t, error)) << error;
  RemeshStats total;
  for (int pass = 0; pass < 30; ++pass)
  {
    const RemeshStats s = RemeshSurface(m, t, 0.12);
    total.Splits += s.Splits;
    total.Collapses += s.Collapses;
    total.Flips += s.Flips;
  }
  EXPECT_GT(total.Splits, 0u);
  EXPECT_GT(total.Flips, 0u);
  HalfedgeTopology fresh;
  ASSERT_TRUE(BuildHalfedgeTopology(m, fresh, error)) << error;
  EXPECT_EQ(fresh.Opposite, t.Opposite);
  EXPECT_TRUE(ValidateSurface(m, error)) << error;
  double minAngle = 180.0, maxAngle = 0.0, meanEdge = MeanEdgeLength(m);
  for (const Triangle& tri : m.Triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      const Vec3 u = m.X[tri[(k + 1) % 3]] - m.X[tri[k]], w = m.X[tri[(k + 2) % 3]] - m.X[tri[k]];
      const double angle = std::acos(std::clamp(Dot(u, w) / (Norm(u) * Norm(w)), -1.0, 1.0)) * 180.0 / Pi;
      minAngle = std::min(minAngle, angle);
      maxAngle = std::max(maxAngle, angle);
    }
  }
  RecordProperty("min_angle", std::to_string(minAngle));
  RecordProperty("max_angle", std::to_string(maxAngle));
  EXPECT_GE(minAngle, 3.0);
  EXPECT_LE(maxAngle, 177.0);
  EXPECT_NEAR(meanEdge, 0.12, 0.3 * 0.12);
}

TEST(SurfaceCheck, OpenSurfaceIsRefusedWithTheEdgeCount)
{
  SurfaceMesh m = MakeIcosphere({}, 1.0, 4);
  m.Triangles.pop_back();
  m.Component.pop_back();
  std::string error;
  EXPECT_FALSE(CleanSurface(m, error));
  EXPECT_TRUE(Mentions(error, "open")) << error;
  EXPECT_TRUE(Mentions(error, "3 boundary edges")) << error;
}

TEST(SurfaceCheck, NonManifoldEdgeIsRefused)
{
  SurfaceMesh m = TouchingIcosahedra(true);
  std::string error;
  EXPECT_FALSE(CleanSurface(m, error));
  EXPECT_TRUE(Mentions(error, "non-manifold")) << error;
  EXPECT_TRUE(Mentions(error, "more than two triangles")) << error;
}

TEST(SurfaceCheck, SurfacesTouchingAtAPointAreRefused)
{
  SurfaceMesh m = TouchingIcosahedra(false);
  std::string error;
  EXPECT_FALSE(CleanSurface(m, error));
  EXPECT_TRUE(Mentions(error, "non-manifold at point")) << error;
}

TEST(SurfaceCheck, InconsistentOrientationIsRepaired)
{
  const SurfaceMesh good = MakeIcosphere({}, 1.0, 4);
  SurfaceMesh m = good;
  // Whole sphere inside out, then a few triangles turned back.
  for (std::size_t f = 0; f < m.Triangles.size(); ++f)
  {
    if (f % 7 != 3)
    {
      std::swap(m.Triangles[f][1], m.Triangles[f][2]);
    }
  }
  std::string error;
  EXPECT_FALSE(ValidateSurface(m, error));
  EXPECT_TRUE(Mentions(error, "reorients")) << error;
  SurfaceCleanReport report;
  ASSERT_TRUE(CleanSurface(m, error, &report)) << error;
  EXPECT_EQ(report.ReorientedTriangles, good.Triangles.size() - (good.Triangles.size() + 3) / 7);
  EXPECT_EQ(m.Triangles, good.Triangles);
  EXPECT_GT(ComponentVolumes(m)[0], 0.0);
}

TEST(SurfaceCheck, DuplicatePointsAreMergedAndCollapsedTrianglesDropped)
{
  // STL-like: every triangle with its own three points, plus one triangle
  // repeating a corner.
  const SurfaceMesh good = MakeIcosphere({}, 1.0, 3);
  SurfaceMesh m;
  for (const Triangle& t : good.Triangles)
  {
    const std::size_t base = m.X.size();
    for (std::size_t v : t)
    {
      m.X.push_back(good.X[v]);
    }
    m.Triangles.push_back({ base, base + 1, base + 2 });
  }
  m.Triangles.push_back({ 0, 0, 1 });
  m.Component.assign(m.Triangles.size(), 0);
  SurfaceCleanReport report;
  std::string error;
  ASSERT_TRUE(CleanSurface(m, error, &report)) << error;
  EXPECT_EQ(m.X.size(), good.X.size());
  EXPECT_EQ(report.DroppedTriangles, 1u);
  EXPECT_EQ(report.MergedVertices, 3 * good.Triangles.size() - good.X.size());
  EXPECT_NEAR(ComponentVolumes(m)[0], ComponentVolumes(good)[0], 1e-12);
}

TEST(SurfaceCheck, ZeroAreaTriangleIsRefused)
{
  // Edge (a, b) of triangle f0 = (a, b, c) bent through its own midpoint m:
  // f0 becomes (a, m, c) + (m, b, c) and the flat triangle (m, a, b) closes
  // the surface (collinear corners, zero area).
  SurfaceMesh m = MakeIcosphere({}, 1.0, 3);
  const Triangle t0 = m.Triangles[0];
  const std::size_t a = t0[0], b = t0[1], c = t0[2];
  const std::size_t mid = m.X.size();
  m.X.push_back(0.5 * (m.X[a] + m.X[b]));
  m.V.push_back({});
  m.Triangles[0] = { a, mid, c };
  m.Triangles.push_back({ mid, b, c });
  m.Triangles.push_back({ mid, a, b });
  m.Component.assign(m.Triangles.size(), 0);
  std::string error;
  EXPECT_FALSE(CleanSurface(m, error));
  EXPECT_TRUE(Mentions(error, "zero area")) << error;
}

TEST(SurfaceCheck, NaNCoordinateIsRefused)
{
  SurfaceMesh m = MakeIcosphere({}, 1.0, 3);
  m.X[5].y = std::numeric_limits<double>::quiet_NaN();
  std::string error;
  EXPECT_FALSE(CleanSurface(m, error));
  EXPECT_TRUE(Mentions(error, "NaN")) << error;
  EXPECT_TRUE(Mentions(error, "point 5")) << error;
}

TEST(SurfaceCheck, IndexOutOfRangeAndTooFewTrianglesAreRefused)
{
  SurfaceMesh m = MakeIcosphere({}, 1.0, 2);
  m.Triangles[3][1] = m.X.size() + 4;
  std::string error;
  EXPECT_FALSE(CleanSurface(m, error));
  EXPECT_TRUE(Mentions(error, "refers to point")) << error;
  SurfaceMesh tiny;
  tiny.X = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 } };
  tiny.Triangles = { { 0, 1, 2 }, { 0, 2, 1 } };
  EXPECT_FALSE(CleanSurface(tiny, error));
  EXPECT_TRUE(Mentions(error, "at least 4 triangles")) << error;
}

TEST(SurfaceCheck, SeveralComponentsAreSeparateBubbles)
{
  SurfaceMesh m = MakeIcosphere({ -3.0, 0.0, 0.0 }, 1.0, 4);
  AppendSurface(m, MakeIcosphere({ 3.0, 0.0, 0.0 }, 0.5, 4));
  // Component ids given wrongly: CleanSurface renumbers them.
  std::fill(m.Component.begin(), m.Component.end(), 0);
  SurfaceCleanReport report;
  std::string error;
  ASSERT_TRUE(CleanSurface(m, error, &report)) << error;
  EXPECT_EQ(report.Components, 2);
  const std::vector<double> v = ComponentVolumes(m);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_NEAR(v[0] / v[1], 8.0, 1e-9);
}

TEST(SurfaceCheck, SelfIntersectingInputIsRefused)
{
  SurfaceMesh m = MakeIcosphere({}, 1.0, 6);
  AppendSurface(m, MakeIcosphere({ 0.7, 0.2, 0.1 }, 1.0, 6));
  std::string error;
  EXPECT_FALSE(CleanSurface(m, error));
  EXPECT_TRUE(Mentions(error, "intersects itself")) << error;
  // A dent pushed through the far side of one sphere.
  SurfaceMesh dent = MakeIcosphere({}, 1.0, 6);
  for (Vec3& p : dent.X)
  {
    if (p.z > 0.9)
    {
      p.z -= 2.5;
    }
  }
  EXPECT_TRUE(SurfaceSelfIntersects(dent));
  EXPECT_FALSE(SurfaceSelfIntersects(MakeIcosphere({}, 1.0, 6)));
}
