/**
 * @file TestFoamSurfaceCluster.cxx
 * @brief The tetrahedral 4-bubble cluster against Plateau's laws (issue 18,
 * METHOD.md section 8): every border at 120 degrees, the central vertex's
 * four borders at arccos(-1/3) = 109.47 degrees.
 *
 * Four unit balls at the corners of a tetrahedron overlap so much that the
 * seed's four outer corners sit at 0.55 from the centre; at rest they are
 * at 1.15. A corner vertex that far from its place stops while the borders
 * leaving it run on side by side; the remesher's corner zips
 * (FoamSurfaceRemesh.h) move it along them. The first test checks one zip
 * on its own, the second the whole relaxation. Measured numbers are
 * printed and recorded as test properties.
 */
#include "FoamSurfaceBuild.h"
#include "FoamSurfaceMeasures.h"
#include "FoamSurfaceRemesh.h"
#include "FoamSurfaceSolver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace bubbleflow;
using namespace bubbleflow::foam_measures;

namespace
{

/// Four unit balls centred at (a, a, a), (a, -a, -a), (-a, a, -a), (-a, -a, a).
FoamSurface TetrahedralSeed(double a, double edgeLength)
{
  FoamSurface foam;
  std::string error;
  EXPECT_TRUE(MakeBallFoam({ { a, a, a }, { a, -a, -a }, { -a, a, -a }, { -a, -a, a } }, { 1.0, 1.0, 1.0, 1.0 },
    edgeLength, foam, error))
    << error;
  return foam;
}

std::vector<std::size_t> Corners(const FoamConnectivity& c)
{
  std::vector<std::size_t> corners;
  for (std::size_t v = 0; v < c.BorderDegree.size(); ++v)
  {
    if (c.IsCorner(v))
    {
      corners.push_back(v);
    }
  }
  return corners;
}

/// The far ends of v's border edges.
std::vector<std::size_t> BorderEnds(const FoamConnectivity& c, std::size_t v)
{
  std::vector<std::size_t> ends;
  for (std::size_t e = 0; e < c.Edges.size(); ++e)
  {
    if (c.BorderEdge[e] && (c.Edges[e][0] == v || c.Edges[e][1] == v))
    {
      ends.push_back(c.Edges[e][0] == v ? c.Edges[e][1] : c.Edges[e][0]);
    }
  }
  return ends;
}

} // namespace

// One zip on its own: squeeze the first vertices of the three outer borders
// at each outer corner of the seed toward their mean (the films between
// them become slivers of about 10 degrees at the corner, as the flow makes
// them); one remeshing pass merges them there into the new corner, the old
// corner becomes a vertex of the inner border. The same films, five corners
// of four borders and six films each, a valid foam.
TEST(FoamSurfaceCluster, ZippedBordersMoveTheirCorner)
{
  const double L = 0.12;
  FoamSurface foam = TetrahedralSeed(0.6, L);
  FoamConnectivity c;
  BuildFoamConnectivity(foam, c);
  ASSERT_EQ(c.FilmCount, 10);
  ASSERT_EQ(Corners(c).size(), 5u);
  std::vector<Vec3> expected;
  for (std::size_t corner : Corners(c))
  {
    if (Norm(foam.X[corner]) < 0.1)
    {
      continue; // the centre: its borders are at 109.47 degrees already
    }
    // The outer borders leave the corner outward, the inner one toward the centre.
    std::vector<std::size_t> outer;
    for (std::size_t end : BorderEnds(c, corner))
    {
      if (Norm(foam.X[end]) > Norm(foam.X[corner]))
      {
        outer.push_back(end);
      }
    }
    ASSERT_EQ(outer.size(), 3u);
    Vec3 mean{};
    for (std::size_t end : outer)
    {
      mean += (1.0 / 3.0) * foam.X[end];
    }
    for (std::size_t end : outer)
    {
      foam.X[end] = mean + 0.2 * (foam.X[end] - mean);
    }
    expected.push_back(mean);
  }
  ASSERT_EQ(expected.size(), 4u);
  const std::vector<double> before = FoamVolumes(foam);
  const FoamRemeshStats s = RemeshFoamSurface(foam, L);
  EXPECT_EQ(s.Zips, 4u);
  std::string error;
  EXPECT_TRUE(ValidateFoam(foam, error)) << error;
  BuildFoamConnectivity(foam, c);
  EXPECT_EQ(c.FilmCount, 10);
  const std::vector<std::size_t> corners = Corners(c);
  ASSERT_EQ(corners.size(), 5u);
  for (std::size_t corner : corners)
  {
    EXPECT_EQ(c.BorderDegree[corner], 4);
    EXPECT_EQ(c.JunctionDegree[corner], 6);
  }
  // Each outer corner now sits where its borders' first vertices merged.
  for (const Vec3& want : expected)
  {
    double nearest = 1e300;
    for (std::size_t corner : corners)
    {
      nearest = std::min(nearest, Norm(foam.X[corner] - want));
    }
    EXPECT_LT(nearest, 1e-12);
  }
  // The merge drops the slivers between the zipped borders: volumes move by
  // far less than the remeshing of curved films moves them anyway.
  const std::vector<double> after = FoamVolumes(foam);
  for (std::size_t b = 0; b < before.size(); ++b)
  {
    EXPECT_NEAR(after[b], before[b], 1e-3 * before[b]);
  }
}

// The whole relaxation (15 time units): every border at 120 degrees by the
// fitted films, all five corners at the tetrahedral angle (the centre's
// borders by quadratic fits through four border vertices, as the triple
// bubble's), the outer corners where the films put them, exact volumes and
// no contact at any step (the bubbles share every wall from the start: a
// contact would be a fold of the mesh, whose merge re-extracts the foam
// and splits the centre into two corners of three borders).
TEST(FoamSurfaceCluster, TetrahedralClusterMeetsAtTheTetrahedralAngle)
{
  const double L = 0.12;
  const auto start = std::chrono::steady_clock::now();
  FoamSurfaceSolver solver;
  SolverParameters p;
  p.EdgeLength = L;
  p.AreaRampTime = 0.0; // the targets are the start volumes
  solver.SetParameters(p);
  std::string error;
  ASSERT_TRUE(solver.SetFoam(TetrahedralSeed(0.6, L), {}, error)) << error;
  ASSERT_EQ(solver.Connectivity().FilmCount, 10);
  double worstVolume = 0.0;
  std::size_t zips = 0;
  int iterations = 0;
  for (int step = 0; step < 150; ++step)
  {
    ASSERT_EQ(solver.Step(), FoamSurfaceSolver::Status::Ok) << solver.LastError();
    EXPECT_EQ(solver.LastContacts(), 0u) << "step " << step;
    zips += solver.LastRemesh().Zips;
    iterations = std::max(iterations, solver.LastSolverIterations());
    const std::vector<double> v = solver.Volumes();
    for (int b = 0; b < solver.BubbleCount(); ++b)
    {
      worstVolume = std::max(worstVolume, std::abs(v[b] / solver.CurrentTargetVolume(b) - 1.0));
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(worstVolume, 1e-9);
  const FoamSurface& foam = solver.Foam();
  const FoamConnectivity& c = solver.Connectivity();
  EXPECT_TRUE(ValidateFoam(foam, error)) << error;
  EXPECT_EQ(c.FilmCount, 10);
  const std::vector<std::size_t> corners = Corners(c);
  ASSERT_EQ(corners.size(), 5u);
  std::size_t centre = corners[0];
  for (std::size_t corner : corners)
  {
    EXPECT_EQ(c.BorderDegree[corner], 4);
    EXPECT_EQ(c.JunctionDegree[corner], 6);
    centre = Norm(foam.X[corner]) < Norm(foam.X[centre]) ? corner : centre;
  }
  const double tetra = std::acos(-1.0 / 3.0) * Degrees;
  double centreError = 0.0, outerError = 0.0, outerLo = 1e300, outerHi = 0.0;
  for (std::size_t corner : corners)
  {
    const std::vector<double> angles = BorderAnglesAtCorner(foam, c, corner, 4);
    ASSERT_EQ(angles.size(), 6u);
    for (double angle : angles)
    {
      EXPECT_NEAR(angle, tetra, 1.0) << "corner at " << Norm(foam.X[corner]) << " from the centre";
      double& worst = corner == centre ? centreError : outerError;
      worst = std::max(worst, std::abs(angle - tetra));
    }
    if (corner != centre)
    {
      outerLo = std::min(outerLo, Norm(foam.X[corner]));
      outerHi = std::max(outerHi, Norm(foam.X[corner]));
    }
  }
  EXPECT_LT(Norm(foam.X[centre]), 0.01);
  // The outer corners moved out from the seed's 0.55, all alike.
  EXPECT_GT(outerLo, 1.0);
  EXPECT_LT(outerHi - outerLo, 0.01 * outerHi);
  const FilmFits fits = FitFilms(foam, c, 1e-3);
  const AngleStats fitted = FittedBorderAngles(foam, c, fits);
  ASSERT_GT(fitted.Count, 0u);
  EXPECT_LT(fitted.Mean, 0.2) << "max " << fitted.Max;
  const AngleStats first = FirstTriangleBorderAngles(foam, c);
  // Equal bubbles, equal pressures.
  const std::vector<double>& pressure = solver.Pressures();
  for (double q : pressure)
  {
    EXPECT_NEAR(q, pressure[0], 1e-3 * pressure[0]);
  }
  std::printf("tetrahedral cluster, L %.2f, 150 steps in %.2f s (%zu vertices, %zu zips, CG at most %d "
              "iterations): centre corner off 109.47 by %.3f deg, outer corners by %.3f deg at %.4f..%.4f from "
              "the centre; fitted border angle error mean %.3f max %.3f deg, first-triangle mean %.3f max %.3f "
              "deg; volumes within %.1e\n",
    L, seconds, foam.X.size(), zips, iterations, centreError, outerError, outerLo, outerHi, fitted.Mean, fitted.Max,
    first.Mean, first.Max, worstVolume);
  RecordProperty("centre_angle_error_deg", std::to_string(centreError));
  RecordProperty("outer_angle_error_deg", std::to_string(outerError));
  RecordProperty("fitted_border_error_mean_deg", std::to_string(fitted.Mean));
  RecordProperty("first_triangle_error_mean_deg", std::to_string(first.Mean));
  RecordProperty("zips", std::to_string(zips));
  RecordProperty("seconds", std::to_string(seconds));
}
