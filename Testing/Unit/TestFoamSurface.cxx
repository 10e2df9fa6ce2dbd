/**
 * @file TestFoamSurface.cxx
 * @brief 3D foam geometry, connectivity and checks (FoamSurface.h) on foams
 * whose numbers are known exactly: two unit cubes sharing a face, an
 * icosphere, and each kind of bad input ValidateFoam refuses.
 */
#include "FoamSurface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

using namespace bubbleflow;

namespace
{

bool Mentions(const std::string& text, const std::string& word)
{
  return text.find(word) != std::string::npos;
}

/// Adds the square (a, b, c, d) (counter-clockwise seen along its normal) as
/// two triangles with `regions`.
void AddSquare(FoamSurface& f, std::size_t a, std::size_t b, std::size_t c, std::size_t d, RegionPair regions)
{
  f.Triangles.push_back({ a, b, c });
  f.Triangles.push_back({ a, c, d });
  f.Regions.push_back(regions);
  f.Regions.push_back(regions);
}

/// Two unit cubes, bubble 0 on x in [0, 1] and bubble 1 on [1, 2], sharing
/// the wall x = 1 (normal +x, from 0 into 1). Vertex (i, j, k) = i + 3 (j + 2 k).
FoamSurface TwoCubes()
{
  FoamSurface f;
  for (int k = 0; k < 2; ++k)
  {
    for (int j = 0; j < 2; ++j)
    {
      for (int i = 0; i < 3; ++i)
      {
        f.X.push_back({ double(i), double(j), double(k) });
      }
    }
  }
  auto id = [](int i, int j, int k) { return static_cast<std::size_t>(i + 3 * (j + 2 * k)); };
  for (int b = 0; b < 2; ++b)
  {
    const int i0 = b, i1 = b + 1;
    const RegionPair out{ b, -1 };
    AddSquare(f, id(i0, 0, 0), id(i0, 1, 0), id(i1, 1, 0), id(i1, 0, 0), out); // z = 0, normal -z
    AddSquare(f, id(i0, 0, 1), id(i1, 0, 1), id(i1, 1, 1), id(i0, 1, 1), out); // z = 1, +z
    AddSquare(f, id(i0, 0, 0), id(i1, 0, 0), id(i1, 0, 1), id(i0, 0, 1), out); // y = 0, -y
    AddSquare(f, id(i0, 1, 0), id(i0, 1, 1), id(i1, 1, 1), id(i1, 1, 0), out); // y = 1, +y
  }
  AddSquare(f, id(0, 0, 0), id(0, 0, 1), id(0, 1, 1), id(0, 1, 0), { 0, -1 }); // x = 0, -x
  AddSquare(f, id(2, 0, 0), id(2, 1, 0), id(2, 1, 1), id(2, 0, 1), { 1, -1 }); // x = 2, +x
  AddSquare(f, id(1, 0, 0), id(1, 1, 0), id(1, 1, 1), id(1, 0, 1), { 0, 1 });  // the wall, +x
  return f;
}

} // namespace

TEST(FoamSurface, TwoCubesHaveExactVolumesAreasAndOneBorderLoop)
{
  const FoamSurface f = TwoCubes();
  std::string error;
  ASSERT_TRUE(ValidateFoam(f, error)) << error;
  EXPECT_EQ(FoamBubbleCount(f), 2);
  const std::vector<double> v = FoamVolumes(f);
  EXPECT_DOUBLE_EQ(v[0], 1.0);
  EXPECT_DOUBLE_EQ(v[1], 1.0);
  EXPECT_DOUBLE_EQ(FoamArea(f), 11.0); // 10 outer faces and the wall once
  const std::vector<double> a = FoamBubbleAreas(f);
  EXPECT_DOUBLE_EQ(a[0], 6.0);
  EXPECT_DOUBLE_EQ(a[1], 6.0);
  FoamConnectivity c;
  BuildFoamConnectivity(f, c);
  EXPECT_EQ(c.FilmCount, 3);
  std::size_t borderEdges = 0;
  for (std::size_t e = 0; e < c.Edges.size(); ++e)
  {
    if (c.BorderEdge[e])
    {
      ++borderEdges;
      EXPECT_EQ(c.EdgeTriangleCount(e), 3u);
    }
  }
  EXPECT_EQ(borderEdges, 4u); // the wall's square outline
  for (std::size_t p = 0; p < f.X.size(); ++p)
  {
    const bool onWall = f.X[p].x == 1.0;
    EXPECT_EQ(c.BorderDegree[p], onWall ? 2 : 0) << p;
    EXPECT_EQ(c.JunctionDegree[p], onWall ? 3 : 1) << p;
    EXPECT_FALSE(c.IsCorner(p));
  }
  double lumped = 0.0;
  for (double m : FoamVertexAreas(f))
  {
    lumped += m;
  }
  EXPECT_NEAR(lumped, 11.0, 1e-12);
}

TEST(FoamSurface, BubblesViewRepeatsTheWallFacingOutOfEach)
{
  const FoamSurface f = TwoCubes();
  std::vector<std::size_t> sourceTriangle, sourceVertex;
  const SurfaceMesh bubbles = FoamBubbles(f, &sourceTriangle, &sourceVertex);
  EXPECT_EQ(bubbles.Triangles.size(), f.Triangles.size() + 2); // the wall twice
  EXPECT_EQ(sourceTriangle.size(), bubbles.Triangles.size());
  EXPECT_EQ(sourceVertex.size(), bubbles.X.size());
  EXPECT_EQ(bubbles.X.size(), 16u); // 8 corners per cube
  // Each bubble on its own is a closed outward surface (together they are
  // not: the two copies of the wall coincide, which CleanSurface would merge).
  for (int b = 0; b < 2; ++b)
  {
    SurfaceMesh one;
    one.X = bubbles.X;
    for (std::size_t t = 0; t < bubbles.Triangles.size(); ++t)
    {
      if (bubbles.Component[t] == b)
      {
        one.Triangles.push_back(bubbles.Triangles[t]);
        one.Component.push_back(0);
      }
    }
    std::string error;
    EXPECT_TRUE(CleanSurface(one, error)) << error;
    EXPECT_EQ(one.X.size(), 8u);
    EXPECT_DOUBLE_EQ(ComponentVolumes(one)[0], 1.0);
  }
  const std::vector<double> v = ComponentVolumes(bubbles);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_DOUBLE_EQ(v[0], 1.0);
  EXPECT_DOUBLE_EQ(v[1], 1.0);
}

// On an icosphere the area gradient per lumped area is the mean-curvature
// normal 2/R n of SurfaceMesh (the same cotangent formula, per triangle).
TEST(FoamSurface, SingleSphereMatchesTheSurfaceGeometry)
{
  const SurfaceMesh sphere = MakeIcosphere({ 1, 2, 3 }, 2.0, 12);
  const FoamSurface f = FoamFromSurface(sphere);
  std::string error;
  ASSERT_TRUE(ValidateFoam(f, error)) << error;
  EXPECT_NEAR(FoamVolumes(f)[0], ComponentVolumes(sphere)[0], 1e-12 * ComponentVolumes(sphere)[0]);
  const std::vector<Vec3> g = FoamAreaGradient(f);
  const std::vector<Vec3> h = MeanCurvatureNormals(sphere);
  for (std::size_t v = 0; v < g.size(); ++v)
  {
    EXPECT_NEAR(Norm(g[v] - h[v]), 0.0, 1e-9 * Norm(h[v]));
  }
  FoamConnectivity c;
  BuildFoamConnectivity(f, c);
  EXPECT_EQ(c.FilmCount, 1);
  for (char b : c.BorderEdge)
  {
    EXPECT_EQ(b, 0);
  }
}

TEST(FoamSurface, ValidateRefusesEachKindOfBadFoam)
{
  std::string error;
  struct Case
  {
    const char* name;
    void (*spoil)(FoamSurface&);
    const char* word;
  };
  const Case cases[] = {
    { "Empty", [](FoamSurface& f) { f = FoamSurface{}; }, "no triangles" },
    { "RegionsCount", [](FoamSurface& f) { f.Regions.pop_back(); }, "Regions pairs" },
    { "VelocityCount", [](FoamSurface& f) { f.V.assign(3, Vec3{}); }, "velocities" },
    { "NaN", [](FoamSurface& f) { f.X[4].y = std::numeric_limits<double>::quiet_NaN(); }, "NaN" },
    { "Index", [](FoamSurface& f) { f.Triangles[0][1] = 99; }, "uses point 99" },
    { "RepeatedCorner", [](FoamSurface& f) { f.Triangles[0][1] = f.Triangles[0][0]; }, "repeats a corner" },
    { "SameRegionBothSides", [](FoamSurface& f) { f.Regions[0] = { 0, 0 }; }, "different bubbles" },
    { "RegionBelowMinusOne", [](FoamSurface& f) { f.Regions[0] = { -2, 0 }; }, "-1 for the outside" },
    { "Gap",
      [](FoamSurface& f) {
        for (RegionPair& r : f.Regions)
        {
          for (int& b : r)
          {
            b = b == 1 ? 2 : b;
          }
        }
      },
      "bubble 1 bounds no triangle" },
    { "Unused", [](FoamSurface& f) { f.X.push_back({ 5, 5, 5 }); }, "used by no triangle" },
    { "Collinear", [](FoamSurface& f) { f.X[3] = 0.5 * (f.X[0] + f.X[4]); }, "zero area" },
    { "Open",
      [](FoamSurface& f) {
        f.Triangles.pop_back();
        f.Regions.pop_back();
      },
      "not closed" },
    { "WallFacingTheWrongWay",
      [](FoamSurface& f) {
        f.Regions[f.Regions.size() - 1] = { 1, 0 };
        f.Regions[f.Regions.size() - 2] = { 1, 0 };
      },
      "not closed or not consistently oriented" },
    { "FilmsCross",
      [](FoamSurface& f) {
        // A closed tetrahedron as a third bubble, one edge through cube 0's
        // x = 0 face.
        const std::size_t base = f.X.size();
        f.X.push_back({ -0.5, 0.5, 0.5 });
        f.X.push_back({ 0.4, 0.45, 0.55 });
        f.X.push_back({ -0.5, 0.8, 0.6 });
        f.X.push_back({ -0.6, 0.5, 0.9 });
        const std::size_t a = base, b = base + 1, c = base + 2, d = base + 3;
        for (Triangle t : { Triangle{ a, c, b }, Triangle{ a, b, d }, Triangle{ a, d, c }, Triangle{ b, c, d } })
        {
          f.Triangles.push_back(t);
          f.Regions.push_back({ 2, -1 });
        }
      },
      "cross each other" },
    { "InsideOut",
      [](FoamSurface& f) {
        for (RegionPair& r : f.Regions)
        {
          std::swap(r[0], r[1]);
        }
      },
      "swapped" },
  };
  for (const Case& c : cases)
  {
    FoamSurface f = TwoCubes();
    c.spoil(f);
    error.clear();
    EXPECT_FALSE(ValidateFoam(f, error)) << c.name;
    EXPECT_TRUE(Mentions(error, c.word)) << c.name << ": " << error;
  }
}
