/**
 * @file TestFoamSurfaceBuild.cxx
 * @brief Starting 3D foams (FoamSurfaceBuild.h): the power diagram of balls
 * against its closed-form geometry (spheres, radical planes, spherical caps,
 * border circles, the triple and tetrahedral junctions), multi-label surface
 * nets on hand-made label volumes (exact voxel volumes without smoothing),
 * and every refusal.
 */
#include "FoamSurfaceBuild.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

using namespace bubbleflow;

namespace
{
const double Pi = std::acos(-1.0);

double BallVolume(double r) { return 4.0 / 3.0 * Pi * r * r * r; }
/// Volume of the cap of height h cut from a ball of radius r.
double CapVolume(double r, double h) { return Pi * h * h * (3.0 * r - h) / 3.0; }
Vec3 Unit(Vec3 v) { return (1.0 / Norm(v)) * v; }

/// The exact bubble volumes of two overlapping balls split by their radical
/// plane: each ball minus the cap beyond the plane.
std::vector<double> LensCutVolumes(double ra, double rb, double d)
{
  const double xa = (d * d + ra * ra - rb * rb) / (2.0 * d); // plane's distance from centre a
  return { BallVolume(ra) - CapVolume(ra, ra - xa), BallVolume(rb) - CapVolume(rb, rb - (d - xa)) };
}

/// The foam, checked (ValidateFoam) and with its connectivity.
struct Checked
{
  FoamSurface Foam;
  FoamConnectivity C;
  BallFoamReport Report;
};

::testing::AssertionResult Build(const std::vector<Vec3>& centers, const std::vector<double>& radii, double edge,
  Checked& out, bool exact = true)
{
  std::string error;
  BallFoamReport report;
  if (!MakeBallFoam(centers, radii, edge, out.Foam, error, &report))
    return ::testing::AssertionFailure() << "MakeBallFoam refused: " << error;
  if (!ValidateFoam(out.Foam, error))
    return ::testing::AssertionFailure() << "ValidateFoam: " << error;
  BuildFoamConnectivity(out.Foam, out.C);
  out.Report = report;
  // The configurations built here have a voxel topology the repair settles
  // and every vertex reaches its exact geometry.
  if (exact && (report.UnresolvedBlocks != 0 || report.OffGeometryVertices != 0))
    return ::testing::AssertionFailure() << report.UnresolvedBlocks << " unresolved blocks, "
                                         << report.OffGeometryVertices << " vertices off the geometry";
  return ::testing::AssertionSuccess();
}

/// Vertices that are none of a film's (one film), a border's (two border
/// edges, three films) or a tetrahedral corner's (four borders, six films),
/// plus border edges without exactly three triangles.
int IrregularJunctions(const Checked& f)
{
  int irregular = 0;
  for (std::size_t v = 0; v < f.Foam.X.size(); ++v)
  {
    const int b = f.C.BorderDegree[v], j = f.C.JunctionDegree[v];
    irregular += (b == 0 && j == 1) || (b == 2 && j == 3) || (b == 4 && j == 6) ? 0 : 1;
  }
  for (std::size_t e = 0; e < f.C.Edges.size(); ++e)
    irregular += f.C.BorderEdge[e] && f.C.EdgeTriangleCount(e) != 3 ? 1 : 0;
  return irregular;
}

/// Rotation by angle a about the unit axis u (Rodrigues).
Vec3 Rotate(Vec3 x, Vec3 u, double a)
{
  return std::cos(a) * x + std::sin(a) * Cross(u, x) + ((1.0 - std::cos(a)) * Dot(u, x)) * u;
}

/// The regions on the sides of the triangles at each vertex.
std::vector<std::set<int>> VertexRegions(const FoamSurface& foam)
{
  std::vector<std::set<int>> regions(foam.X.size());
  for (std::size_t t = 0; t < foam.Triangles.size(); ++t)
    for (const std::size_t v : foam.Triangles[t])
    {
      regions[v].insert(foam.Regions[t][0]);
      regions[v].insert(foam.Regions[t][1]);
    }
  return regions;
}

/// Largest | |x - c| - r | over the vertices of the films {k, -1}.
double SphereDeviation(const FoamSurface& foam, int k, Vec3 c, double r)
{
  double worst = 0.0;
  for (std::size_t t = 0; t < foam.Triangles.size(); ++t)
    if ((foam.Regions[t][0] == k && foam.Regions[t][1] == -1))
      for (const std::size_t v : foam.Triangles[t])
        worst = std::max(worst, std::abs(Norm(foam.X[v] - c) - r));
  return worst;
}

/// Largest distance of the wall {a, b}'s vertices from the radical plane of
/// balls a and b (power difference over its gradient's length).
double RadicalPlaneDeviation(const FoamSurface& foam, int a, int b, const std::vector<Vec3>& c,
  const std::vector<double>& r)
{
  double worst = 0.0;
  const Vec3 ca = c[std::size_t(a)], cb = c[std::size_t(b)];
  const double ra = r[std::size_t(a)], rb = r[std::size_t(b)];
  for (std::size_t t = 0; t < foam.Triangles.size(); ++t)
    if (foam.Regions[t][0] == a && foam.Regions[t][1] == b)
      for (const std::size_t v : foam.Triangles[t])
      {
        const Vec3 x = foam.X[v];
        const double difference = Dot(x - ca, x - ca) - ra * ra - Dot(x - cb, x - cb) + rb * rb;
        worst = std::max(worst, std::abs(difference) / (2.0 * Norm(cb - ca)));
      }
  return worst;
}

int CountTriangles(const FoamSurface& foam, RegionPair pair)
{
  return int(std::count(foam.Regions.begin(), foam.Regions.end(), pair));
}

/// Border edges (and their vertices) reachable from border vertex `start`
/// along border edges.
std::size_t BorderComponentSize(const FoamConnectivity& c, std::size_t start)
{
  std::vector<std::vector<std::size_t>> next(c.BorderDegree.size());
  for (std::size_t e = 0; e < c.Edges.size(); ++e)
    if (c.BorderEdge[e])
    {
      next[c.Edges[e][0]].push_back(c.Edges[e][1]);
      next[c.Edges[e][1]].push_back(c.Edges[e][0]);
    }
  std::vector<char> seen(next.size(), 0);
  std::vector<std::size_t> stack{ start };
  seen[start] = 1;
  std::size_t size = 0;
  while (!stack.empty())
  {
    const std::size_t v = stack.back();
    stack.pop_back();
    ++size;
    for (const std::size_t w : next[v])
      if (!seen[w])
      {
        seen[w] = 1;
        stack.push_back(w);
      }
  }
  return size;
}

/**
 * The checks every double bubble passes: two bubbles, the wall on the
 * radical plane, the outer films on their spheres, one closed circle of
 * border edges (each with three triangles, each vertex with two border
 * edges and three films) on the spheres' intersection circle, and the
 * lens-cut volumes.
 */
void CheckDoubleBubble(const std::vector<Vec3>& c, const std::vector<double>& r, double edge)
{
  Checked f;
  ASSERT_TRUE(Build(c, r, edge, f));
  const FoamSurface& foam = f.Foam;
  ASSERT_EQ(FoamBubbleCount(foam), 2);
  // Projection is Newton to rounding (1e-16): 1e-9 is far above it and far
  // below any voxel-scale error (edge / 2 = 0.05).
  EXPECT_LT(SphereDeviation(foam, 0, c[0], r[0]), 1e-9);
  EXPECT_LT(SphereDeviation(foam, 1, c[1], r[1]), 1e-9);
  EXPECT_GT(CountTriangles(foam, { 0, 1 }), 0);
  EXPECT_EQ(CountTriangles(foam, { 1, 0 }), 0); // walls from the smaller id
  EXPECT_LT(RadicalPlaneDeviation(foam, 0, 1, c, r), 1e-9);

  // The border: every border edge has the three films, every border vertex
  // lies on both spheres (the circle where they cross) with three films.
  std::size_t borderEdges = 0, borderVertices = 0, first = 0;
  for (std::size_t e = 0; e < f.C.Edges.size(); ++e)
    if (f.C.BorderEdge[e])
    {
      ++borderEdges;
      EXPECT_EQ(f.C.EdgeTriangleCount(e), 3u) << "border edge " << e;
    }
  for (std::size_t v = 0; v < foam.X.size(); ++v)
  {
    if (f.C.BorderDegree[v] == 0)
      continue;
    first = v;
    ++borderVertices;
    EXPECT_EQ(f.C.BorderDegree[v], 2) << "vertex " << v;
    EXPECT_EQ(f.C.JunctionDegree[v], 3) << "vertex " << v;
    EXPECT_LT(std::abs(Norm(foam.X[v] - c[0]) - r[0]), 1e-9);
    EXPECT_LT(std::abs(Norm(foam.X[v] - c[1]) - r[1]), 1e-9);
  }
  ASSERT_GT(borderEdges, 8u);
  // A closed curve has as many edges as vertices; one component: all of them.
  EXPECT_EQ(borderEdges, borderVertices);
  EXPECT_EQ(BorderComponentSize(f.C, first), borderVertices);

  // Vertices on the spheres and the plane: each bubble is an inscribed
  // polyhedron, short of the exact volume by the segments its flat
  // triangles cut off, second order in h / r (measured: 0.29 % / 0.30 % for
  // the equal pair at h = 0.1, 0.29 % / 0.51 % for radii 1 and 0.75);
  // 1 % bounds it.
  const std::vector<double> exact = LensCutVolumes(r[0], r[1], Norm(c[1] - c[0]));
  const std::vector<double> volumes = FoamVolumes(foam);
  for (int k = 0; k < 2; ++k)
  {
    EXPECT_LT(volumes[std::size_t(k)], exact[std::size_t(k)]) << "inscribed: bubble " << k;
    EXPECT_NEAR(volumes[std::size_t(k)] / exact[std::size_t(k)], 1.0, 0.01) << "bubble " << k;
  }
}

/// A label volume of the given size, spacing 0.5 and origin (1, 2, 3):
/// dyadic values, so the voxel faces' volumes are exact in floating point.
LabelVolume Volume(int nx, int ny, int nz, std::vector<int> labels)
{
  LabelVolume v;
  v.Grid.nx = nx;
  v.Grid.ny = ny;
  v.Grid.nz = nz;
  for (int a = 0; a < 3; ++a)
  {
    v.Grid.spacing[a] = 0.5;
    v.Grid.origin[a] = 1.0 + a;
  }
  v.Labels = std::move(labels);
  return v;
}

::testing::AssertionResult Extract(const LabelVolume& v, int iterations, Checked& out)
{
  std::string error;
  LabelSurfaceOptions options;
  options.SmoothingIterations = iterations;
  if (!ExtractLabelSurface(v, out.Foam, error, options))
    return ::testing::AssertionFailure() << "ExtractLabelSurface refused: " << error;
  if (!ValidateFoam(out.Foam, error))
    return ::testing::AssertionFailure() << "ValidateFoam: " << error;
  BuildFoamConnectivity(out.Foam, out.C);
  return ::testing::AssertionSuccess();
}

} // namespace

// ---------------------------------------------------------------------------
// MakeBallFoam

TEST(MakeBallFoam, OneBallIsASphereWhoseVolumeConvergesWithTheEdgeLength)
{
  const Vec3 c{ 0.3, -0.2, 0.1 };
  const double r = 1.0;
  double previousError = 1.0;
  for (const double edge : { 0.1, 0.05 })
  {
    Checked f;
    ASSERT_TRUE(Build({ c }, { r }, edge, f));
    ASSERT_EQ(FoamBubbleCount(f.Foam), 1);
    EXPECT_EQ(CountTriangles(f.Foam, { 0, -1 }), int(f.Foam.Triangles.size()));
    EXPECT_LT(SphereDeviation(f.Foam, 0, c, r), 1e-9);
    EXPECT_EQ(std::count(f.C.BorderEdge.begin(), f.C.BorderEdge.end(), char(1)), 0);
    EXPECT_EQ(f.C.FilmCount, 1);
    // Inscribed: short of 4/3 pi r^3 by the segments the flat triangles cut
    // off, second order (measured 0.32 % at r / 10, 0.078 % at r / 20); the
    // bound 1 %, and the error must at least halve when the edge halves.
    const double error = 1.0 - FoamVolumes(f.Foam)[0] / BallVolume(r);
    EXPECT_GT(error, 0.0) << "edge " << edge;
    EXPECT_LT(error, 0.01) << "edge " << edge;
    EXPECT_LT(error, 0.5 * previousError) << "edge " << edge;
    previousError = error;
  }
}

TEST(MakeBallFoam, DefaultEdgeLengthIsAnEighthOfTheSmallestRadius)
{
  // r = 2, edge 0.25: mean edge between h and the quad diagonal 1.41 h.
  Checked f;
  ASSERT_TRUE(Build({ { 0.0, 0.0, 0.0 } }, { 2.0 }, 0.0, f));
  double sum = 0.0;
  for (const auto& e : f.C.Edges)
    sum += Norm(f.Foam.X[e[0]] - f.Foam.X[e[1]]);
  const double mean = sum / double(f.C.Edges.size());
  EXPECT_GT(mean, 0.25 * 0.7);
  EXPECT_LT(mean, 0.25 * 1.5);
}

TEST(MakeBallFoam, EqualDoubleBubbleHasAFlatWallOnTheRadicalPlane)
{
  CheckDoubleBubble({ { -0.5, 0.0, 0.0 }, { 0.5, 0.0, 0.0 } }, { 1.0, 1.0 }, 0.1);
}

TEST(MakeBallFoam, UnequalDoubleBubbleWallSitsOnTheRadicalPlane)
{
  CheckDoubleBubble({ { 0.0, 0.0, 0.0 }, { 1.2, 0.0, 0.0 } }, { 1.0, 0.75 }, 0.1);
  // The same pair along a direction no grid axis follows.
  const Vec3 axis = Unit({ 1.0, 0.7, -0.4 });
  CheckDoubleBubble({ { 0.1, 0.2, 0.3 }, Vec3{ 0.1, 0.2, 0.3 } + 1.2 * axis }, { 1.0, 0.75 }, 0.1);
}

TEST(MakeBallFoam, TripleBubbleHasAnInnerBorderOnTheRadicalAxis)
{
  // Three unit balls on an equilateral triangle of side 1.2 in z = 0: the
  // inner border is the z axis (the three radical planes' common line), from
  // z = -h to h where it leaves the spheres, h^2 = 1 - (1.2 / sqrt 3)^2.
  const double side = 1.2, R = side / std::sqrt(3.0);
  std::vector<Vec3> c;
  for (int k = 0; k < 3; ++k)
    c.push_back({ R * std::cos(2.0 * Pi * k / 3.0 + 0.3), R * std::sin(2.0 * Pi * k / 3.0 + 0.3), 0.0 });
  const std::vector<double> r(3, 1.0);
  Checked f;
  ASSERT_TRUE(Build(c, r, 0.1, f));
  ASSERT_EQ(FoamBubbleCount(f.Foam), 3);
  const std::vector<std::set<int>> regions = VertexRegions(f.Foam);
  const double tip = std::sqrt(1.0 - R * R);
  int inner = 0, tips = 0;
  for (std::size_t v = 0; v < f.Foam.X.size(); ++v)
  {
    const Vec3 x = f.Foam.X[v];
    if (regions[v] == std::set<int>{ 0, 1, 2 })
    {
      ++inner;
      EXPECT_EQ(f.C.BorderDegree[v], 2);
      EXPECT_EQ(f.C.JunctionDegree[v], 3);
      EXPECT_LT(std::hypot(x.x, x.y), 1e-9) << "inner border vertex " << v;
    }
    if (regions[v] == std::set<int>{ -1, 0, 1, 2 })
    {
      // Where the inner border meets the outside: four borders, six films.
      ++tips;
      EXPECT_EQ(f.C.BorderDegree[v], 4);
      EXPECT_EQ(f.C.JunctionDegree[v], 6);
      EXPECT_LT(std::hypot(x.x, x.y), 1e-9);
      EXPECT_NEAR(std::abs(x.z), tip, 1e-9);
    }
  }
  // 2 h / edge = 14 edges along the axis.
  EXPECT_GE(inner, 8);
  EXPECT_EQ(tips, 2);
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b)
    {
      EXPECT_GT(CountTriangles(f.Foam, { a, b }), 0);
      EXPECT_LT(RadicalPlaneDeviation(f.Foam, a, b, c, r), 1e-9);
    }
  // By symmetry the three volumes are equal; the voxel grid breaks the
  // symmetry only at the resolution's order (1 % of a bubble).
  const std::vector<double> volumes = FoamVolumes(f.Foam);
  EXPECT_NEAR(volumes[1] / volumes[0], 1.0, 0.01);
  EXPECT_NEAR(volumes[2] / volumes[0], 1.0, 0.01);
}

TEST(MakeBallFoam, TetrahedralClusterHasAFourBorderVertexAtTheRadicalCentre)
{
  // Four unit balls on a regular tetrahedron of edge 1.2, turned off the
  // grid's axes: the six walls meet at the centroid (the radical centre of
  // four equal balls), where four inner borders and six films meet.
  const Vec3 centre{ 0.05, -0.1, 0.2 };
  const Vec3 u = Unit({ 1.0, 0.2, 0.1 });
  const Vec3 w0 = Unit(Cross(u, { 0.0, 0.3, 1.0 }));
  const Vec3 w1 = Cross(u, w0);
  const double s = 1.2 / std::sqrt(8.0); // the cube corners (+-s, +-s, +-s) with an even number of minus signs
  std::vector<Vec3> c;
  for (const auto& sign : { Vec3{ 1, 1, 1 }, Vec3{ 1, -1, -1 }, Vec3{ -1, 1, -1 }, Vec3{ -1, -1, 1 } })
    c.push_back(centre + (s * sign.x) * u + (s * sign.y) * w0 + (s * sign.z) * w1);
  const std::vector<double> r(4, 1.0);
  Checked f;
  ASSERT_TRUE(Build(c, r, 0.1, f));
  ASSERT_EQ(FoamBubbleCount(f.Foam), 4);
  const std::vector<std::set<int>> regions = VertexRegions(f.Foam);
  int centres = 0, innerBorder = 0;
  for (std::size_t v = 0; v < f.Foam.X.size(); ++v)
  {
    if (regions[v] == std::set<int>{ 0, 1, 2, 3 })
    {
      ++centres;
      EXPECT_EQ(f.C.BorderDegree[v], 4);
      EXPECT_EQ(f.C.JunctionDegree[v], 6);
      EXPECT_LT(Norm(f.Foam.X[v] - centre), 1e-9);
    }
    if (regions[v].size() == 3 && *regions[v].begin() >= 0)
      ++innerBorder;
  }
  EXPECT_EQ(centres, 1);
  // Four inner borders from the centre to the outside, each about 0.4 long.
  EXPECT_GE(innerBorder, 4 * 2);
  for (int a = 0; a < 4; ++a)
  {
    EXPECT_LT(SphereDeviation(f.Foam, a, c[std::size_t(a)], 1.0), 1e-9);
    for (int b = a + 1; b < 4; ++b)
      EXPECT_LT(RadicalPlaneDeviation(f.Foam, a, b, c, r), 1e-9);
  }
}

TEST(MakeBallFoam, SeparateAndTouchingBallsAreSeparateClosedBubbles)
{
  // Apart (gap 0.5) and touching at one point (centre distance 2 r, a gap
  // thinner than a voxel on the grid): no wall, no border.
  for (const double d : { 2.5, 2.0 })
  {
    const std::vector<Vec3> c{ { 0.0, 0.0, 0.0 }, { d, 0.0, 0.0 } };
    Checked f;
    ASSERT_TRUE(Build(c, { 1.0, 1.0 }, 0.1, f));
    ASSERT_EQ(FoamBubbleCount(f.Foam), 2);
    EXPECT_EQ(CountTriangles(f.Foam, { 0, -1 }) + CountTriangles(f.Foam, { 1, -1 }), int(f.Foam.Triangles.size()));
    EXPECT_EQ(std::count(f.C.BorderEdge.begin(), f.C.BorderEdge.end(), char(1)), 0) << "d " << d;
    EXPECT_EQ(f.C.FilmCount, 2);
    for (int k = 0; k < 2; ++k)
      EXPECT_LT(SphereDeviation(f.Foam, k, c[std::size_t(k)], 1.0), 1e-9);
  }
}

TEST(MakeBallFoam, TurnedClustersHaveOnlyFilmBorderAndCornerVertices)
{
  // Borders oblique to the grid sample into checkerboard edges, pinched
  // sheets and split corners; the label repair must leave none, whatever
  // the orientation. Five turns each of a triple bubble and a tetrahedral
  // cluster at edge 0.1.
  const Vec3 axis = Unit({ 0.3, -0.5, 0.8 });
  const double s = 1.2 / std::sqrt(8.0), R = 1.2 / std::sqrt(3.0);
  for (int turn = 0; turn < 5; ++turn)
  {
    const double angle = 0.37 + 1.1 * turn;
    std::vector<Vec3> triple, tetra;
    for (int k = 0; k < 3; ++k)
      triple.push_back(Rotate({ R * std::cos(2.0 * Pi * k / 3.0), R * std::sin(2.0 * Pi * k / 3.0), 0.0 }, axis, angle));
    for (const auto& sign : { Vec3{ 1, 1, 1 }, Vec3{ 1, -1, -1 }, Vec3{ -1, 1, -1 }, Vec3{ -1, -1, 1 } })
      tetra.push_back(Rotate(s * sign, axis, angle));
    for (const auto* c : { &triple, &tetra })
    {
      Checked f;
      ASSERT_TRUE(Build(*c, std::vector<double>(c->size(), 1.0), 0.1, f)) << "turn " << turn;
      EXPECT_EQ(FoamBubbleCount(f.Foam), int(c->size()));
      EXPECT_EQ(IrregularJunctions(f), 0) << c->size() << " balls, turn " << turn;
    }
  }
}

TEST(MakeBallFoam, JitteredLatticeOfEightIsAValidFoam)
{
  // Eight balls on a 2 x 2 x 2 lattice (spacing 1.6, radius 1), moved by up
  // to 0.2: near the centre eight cells almost meet at one point, so some
  // walls and borders there are shorter than a voxel and the voxel topology
  // cannot follow them. The foam must still be valid with only regular
  // junctions, and the vertices left at their voxel positions must stay few
  // (none for this jitter; 0 to 11 of 2900 at edge 0.2 over six random
  // jitters: 1 % bounds it).
  const double jitter[8][3] = { { 0.13, -0.07, 0.19 }, { -0.18, 0.04, -0.11 }, { 0.02, 0.16, -0.15 },
    { -0.09, -0.19, 0.06 }, { 0.17, 0.11, 0.03 }, { -0.04, -0.13, -0.17 }, { 0.08, 0.19, 0.12 },
    { -0.15, 0.01, 0.09 } };
  std::vector<Vec3> c;
  std::vector<double> r;
  for (int k = 0; k < 8; ++k)
  {
    c.push_back({ 1.6 * (k & 1) + jitter[k][0], 1.6 * (k >> 1 & 1) + jitter[k][1], 1.6 * (k >> 2 & 1) + jitter[k][2] });
    r.push_back(1.0 + 0.05 * ((k * 5) % 3 - 1));
  }
  Checked f;
  ASSERT_TRUE(Build(c, r, 0.2, f, false));
  EXPECT_EQ(FoamBubbleCount(f.Foam), 8);
  EXPECT_EQ(f.Report.UnresolvedBlocks, 0u);
  EXPECT_EQ(IrregularJunctions(f), 0);
  EXPECT_LE(double(f.Report.OffGeometryVertices), 0.01 * double(f.Foam.X.size()));
}

TEST(MakeBallFoam, BadInputsAreRefusedWithAReason)
{
  FoamSurface foam;
  std::string error;
  const std::vector<Vec3> one{ { 0.0, 0.0, 0.0 } };
  const double nan = std::nan("");
  auto refused = [&](const std::vector<Vec3>& c, const std::vector<double>& r, double edge, const char* word) {
    error.clear();
    const bool ok = MakeBallFoam(c, r, edge, foam, error);
    EXPECT_FALSE(ok) << word;
    EXPECT_NE(error.find(word), std::string::npos) << "'" << word << "' not in: " << error;
  };
  refused({}, {}, 0.1, "no balls");
  refused(one, { 1.0, 2.0 }, 0.1, "radius per ball");
  refused({ { nan, 0.0, 0.0 } }, { 1.0 }, 0.1, "centre");
  refused(one, { 0.0 }, 0.1, "radius");
  refused(one, { -1.0 }, 0.1, "radius");
  refused(one, { std::numeric_limits<double>::infinity() }, 0.1, "radius");
  refused(one, { 1.0 }, nan, "edge length");
  refused(one, { 1.0 }, 1e-4, "larger edge length");
  // A ball inside a larger one with the same centre has no power cell.
  refused({ { 0.0, 0.0, 0.0 }, { 0.0, 0.0, 0.0 } }, { 1.0, 0.5 }, 0.1, "ball 1 is hidden");
  // Nor does a small ball deep inside a big one, off its centre.
  refused({ { 0.0, 0.0, 0.0 }, { 0.3, 0.0, 0.0 } }, { 1.0, 0.2 }, 0.1, "ball 1 is hidden");
}

// ---------------------------------------------------------------------------
// ExtractLabelSurface

TEST(ExtractLabelSurface, TwoVoxelsShareOneWall)
{
  const LabelVolume v = Volume(2, 1, 1, { 0, 1 });
  Checked f;
  ASSERT_TRUE(Extract(v, 0, f));
  // 3 x 2 x 2 corners, 11 faces (10 outer + the wall) of two triangles.
  EXPECT_EQ(f.Foam.X.size(), 12u);
  EXPECT_EQ(f.Foam.Triangles.size(), 22u);
  EXPECT_EQ(CountTriangles(f.Foam, { 0, 1 }), 2);
  EXPECT_EQ(CountTriangles(f.Foam, { 0, -1 }), 10);
  EXPECT_EQ(CountTriangles(f.Foam, { 1, -1 }), 10);
  // Unsmoothed the films are the voxel faces: volumes exactly 0.5^3 (dyadic
  // coordinates, so every product and sum is exact).
  const std::vector<double> volumes = FoamVolumes(f.Foam);
  EXPECT_EQ(volumes[0], 0.125);
  EXPECT_EQ(volumes[1], 0.125);
  // The wall's four edges are the border (three films each).
  EXPECT_EQ(std::count(f.C.BorderEdge.begin(), f.C.BorderEdge.end(), char(1)), 4);
  for (std::size_t v2 = 0; v2 < f.Foam.X.size(); ++v2)
    EXPECT_EQ(f.C.BorderDegree[v2], f.C.JunctionDegree[v2] == 3 ? 2 : 0);

  Checked s;
  ASSERT_TRUE(Extract(v, 10, s));
  EXPECT_EQ(s.Foam.Triangles.size(), 22u);
}

TEST(ExtractLabelSurface, FourLabelsAroundOneEdgeAndASingleVoxel)
{
  // 2 x 2 x 1: labels 0 1 / 2 3; the vertical middle edge has four walls
  // (a checkerboard edge: four films at one edge).
  const LabelVolume v = Volume(2, 2, 1, { 0, 1, 2, 3 });
  Checked f;
  ASSERT_TRUE(Extract(v, 0, f));
  ASSERT_EQ(FoamBubbleCount(f.Foam), 4);
  for (const double volume : FoamVolumes(f.Foam))
    EXPECT_EQ(volume, 0.125);
  for (const RegionPair wall : { RegionPair{ 0, 1 }, RegionPair{ 0, 2 }, RegionPair{ 1, 3 }, RegionPair{ 2, 3 } })
    EXPECT_EQ(CountTriangles(f.Foam, wall), 2);
  EXPECT_EQ(CountTriangles(f.Foam, { 0, 3 }), 0);
  int fourFilmEdges = 0;
  for (std::size_t e = 0; e < f.C.Edges.size(); ++e)
    fourFilmEdges += f.C.EdgeTriangleCount(e) == 4 ? 1 : 0;
  EXPECT_EQ(fourFilmEdges, 1);

  const LabelVolume one = Volume(1, 1, 1, { 0 });
  Checked g;
  ASSERT_TRUE(Extract(one, 0, g));
  EXPECT_EQ(g.Foam.X.size(), 8u);
  EXPECT_EQ(g.Foam.Triangles.size(), 12u);
  EXPECT_EQ(FoamVolumes(g.Foam)[0], 0.125);

  // Smoothed, both stay valid (Extract checks ValidateFoam).
  Checked fs, gs;
  ASSERT_TRUE(Extract(v, 10, fs));
  ASSERT_TRUE(Extract(one, 10, gs));
}

TEST(ExtractLabelSurface, SmoothedBallKeepsItsVoxelVolumes)
{
  // A ball of radius 7 voxels cut in two labels by the plane x = 0.3
  // voxels: after ten smoothing iterations both volumes within 2 % of the
  // voxel volumes (Taubin's mu step undoes the shrinkage: measured +0.8 %;
  // plain averaging loses 10 % here), the wall within half a voxel of the
  // plane.
  const int n = 18;
  std::vector<int> labels(std::size_t(n) * n * n, -1);
  std::vector<double> voxelVolume(2, 0.0);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        const double x = i - 8.5, y = j - 8.6, z = k - 8.4;
        if (x * x + y * y + z * z < 49.0)
        {
          const int l = x < 0.3 ? 0 : 1;
          labels[std::size_t((k * n + j) * n + i)] = l;
          voxelVolume[std::size_t(l)] += 0.125;
        }
      }
  const LabelVolume v = Volume(n, n, n, labels);
  Checked f;
  ASSERT_TRUE(Extract(v, 10, f));
  const std::vector<double> volumes = FoamVolumes(f.Foam);
  for (int k = 0; k < 2; ++k)
    EXPECT_NEAR(volumes[std::size_t(k)] / voxelVolume[std::size_t(k)], 1.0, 0.02) << "bubble " << k;
  // The wall between labels sits between voxel centres i = 8 and 9 (x =
  // -0.5 and 0.5 voxels from the plane): world x = 1 + 0.5 * 8.5 = 5.25.
  for (std::size_t t = 0; t < f.Foam.Triangles.size(); ++t)
    if (f.Foam.Regions[t] == RegionPair{ 0, 1 })
      for (const std::size_t w : f.Foam.Triangles[t])
        EXPECT_NEAR(f.Foam.X[w].x, 5.25, 0.25 + 1e-12);
  Checked raw;
  ASSERT_TRUE(Extract(v, 0, raw));
  const std::vector<double> exact = FoamVolumes(raw.Foam);
  EXPECT_EQ(exact[0], voxelVolume[0]);
  EXPECT_EQ(exact[1], voxelVolume[1]);
}

TEST(ExtractLabelSurface, NonManifoldVoxelContactsStayClosed)
{
  // Two voxels of one label touching at an edge, two touching at a corner,
  // and a 2 x 2 x 2 checkerboard of two labels: sheets that touch at an
  // edge or a point; every bubble's boundary stays closed and oriented.
  Checked f;
  ASSERT_TRUE(Extract(Volume(2, 2, 1, { 0, -1, -1, 0 }), 0, f));
  ASSERT_TRUE(Extract(Volume(2, 2, 1, { 0, -1, -1, 0 }), 10, f));
  ASSERT_TRUE(Extract(Volume(2, 2, 2, { 0, -1, -1, -1, -1, -1, -1, 0 }), 10, f));
  ASSERT_TRUE(Extract(Volume(2, 2, 2, { 0, 1, 1, 0, 1, 0, 0, 1 }), 0, f));
  EXPECT_EQ(FoamVolumes(f.Foam)[0], 0.5);
  ASSERT_TRUE(Extract(Volume(2, 2, 2, { 0, 1, 1, 0, 1, 0, 0, 1 }), 10, f));
}

TEST(ExtractLabelSurface, BadInputsAreRefusedWithAReason)
{
  FoamSurface foam;
  std::string error;
  auto refused = [&](const LabelVolume& v, const char* word, LabelSurfaceOptions options = {}) {
    error.clear();
    EXPECT_FALSE(ExtractLabelSurface(v, foam, error, options)) << word;
    EXPECT_NE(error.find(word), std::string::npos) << "'" << word << "' not in: " << error;
  };
  refused(Volume(2, 1, 1, { 0, -2 }), "label -2");
  refused(Volume(2, 1, 1, { 0 }), "one label per voxel");
  refused(Volume(0, 1, 1, {}), "no voxel");
  refused(Volume(2, 1, 1, { -1, -1 }), "no bubble voxel");
  refused(Volume(3, 1, 1, { 0, 2, -1 }), "label 1 has no voxel");
  refused(Volume(3, 1, 1, { 0, 2, -1 }), "renumber");
  refused(Volume(2, 1, 1, { 0, 1 << 30 }), "renumber"); // refused before sizing a table by the id
  LabelVolume bad = Volume(2, 1, 1, { 0, 1 });
  bad.Grid.spacing[1] = 0.0;
  refused(bad, "spacing");
  bad.Grid.spacing[1] = std::nan("");
  refused(bad, "spacing");
  bad.Grid.spacing[1] = 0.5;
  bad.Grid.origin[2] = std::numeric_limits<double>::infinity();
  refused(bad, "origin");
  LabelSurfaceOptions small;
  small.MaximumVoxels = 7;
  refused(Volume(2, 2, 2, std::vector<int>(8, 0)), "MaximumVoxels", small);
  LabelSurfaceOptions negative;
  negative.SmoothingIterations = -1;
  refused(Volume(1, 1, 1, { 0 }), "SmoothingIterations", negative);
  // The cap is checked before the labels are looked at (no allocation).
  refused(Volume(1 << 12, 1 << 12, 1 << 12, {}), "MaximumVoxels");
}
