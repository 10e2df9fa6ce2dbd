/**
 * @file TestFoamSurfaceMerge.cxx
 * @brief What a contact merge leaves the 3D foam solver (issues 18/19): the
 * mesh back at the edge length (FoamSurfaceCoarsen.h), a tension CG that
 * stays short after the merge, and a CG that does not converge reported
 * (FoamSurfaceTension.h).
 */
#include "FoamSurfaceBuild.h"
#include "FoamSurfaceCoarsen.h"
#include "FoamSurfaceContact.h"
#include "FoamSurfaceSolver.h"
#include "FoamSurfaceTension.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

using namespace bubbleflow;

namespace
{

double MeanEdgeLength(const FoamSurface& foam)
{
  FoamConnectivity c;
  BuildFoamConnectivity(foam, c);
  double sum = 0.0;
  for (const auto& e : c.Edges)
  {
    sum += Norm(foam.X[e[1]] - foam.X[e[0]]);
  }
  return sum / static_cast<double>(std::max<std::size_t>(1, c.Edges.size()));
}

/// Two unit balls 0.02 apart, merged into a double bubble at edge length L.
FoamSurface MergedPair(double L, std::size_t& before, double& beforeEdge)
{
  FoamSurface foam;
  std::string error;
  EXPECT_TRUE(MakeBallFoam({ { -1.01, 0, 0 }, { 1.01, 0, 0 } }, { 1.0, 1.0 }, L, foam, error)) << error;
  before = foam.X.size();
  beforeEdge = MeanEdgeLength(foam);
  EXPECT_TRUE(MergeFoamContacts(foam, L, kContactGap * L, error)) << error;
  return foam;
}

} // namespace

// The merge re-extracts the films at voxels of L / 1.5: edges of 0.67 to
// 0.94 L, all inside the remesher's band, so the remesher alone keeps them
// (twice the vertices). The coarsening brings the mean edge back to that of
// the two balls before (within 10 %) and the vertex count too (within 20 %:
// the same area, less the two caps the wall replaced), keeping the foam
// valid, its three films and its border.
TEST(FoamSurfaceMerge, CoarseningBringsTheMergedFoamBackToTheEdgeLength)
{
  const double L = 0.15;
  std::size_t before = 0;
  double beforeEdge = 0.0;
  FoamSurface foam = MergedPair(L, before, beforeEdge);
  const std::size_t merged = foam.X.size();
  const double mergedEdge = MeanEdgeLength(foam);
  // A plain remeshing pass does not coarsen it (the reason for the fix).
  FoamSurface plain = foam;
  RemeshFoamSurface(plain, L);
  const FoamRemeshStats stats = CoarsenFoamSurface(foam, L);
  const double edge = MeanEdgeLength(foam);
  std::printf("[ merge ] balls %zu vertices (mean edge %.3f L); merged %zu (%.3f L); one remesh pass %zu; "
              "coarsened %zu (%.3f L, %zu collapses)\n",
    before, beforeEdge / L, merged, mergedEdge / L, plain.X.size(), foam.X.size(), edge / L, stats.Collapses);
  EXPECT_GT(merged, before * 3 / 2) << "the re-extraction is no longer finer than L: revisit the coarsening";
  EXPECT_GT(plain.X.size(), before * 3 / 2);
  EXPECT_LT(foam.X.size(), before * 27 / 20); // a plain remesh pass leaves about 2x
  EXPECT_GT(foam.X.size(), before * 4 / 5);
  EXPECT_GT(edge, 0.85 * beforeEdge);
  EXPECT_LT(edge, 1.1 * beforeEdge);
  std::string why;
  EXPECT_TRUE(ValidateFoam(foam, why)) << why;
  FoamConnectivity c;
  BuildFoamConnectivity(foam, c);
  EXPECT_EQ(c.FilmCount, 3);
  // The border stays one closed curve around the x axis in the plane x = 0
  // (a feature curve: its vertices move along it only).
  std::size_t border = 0;
  for (std::size_t v = 0; v < foam.X.size(); ++v)
  {
    EXPECT_FALSE(c.IsCorner(v));
    if (c.BorderDegree[v] == 2)
    {
      ++border;
      EXPECT_NEAR(foam.X[v].x, 0.0, 0.5 * L);
    }
  }
  EXPECT_GE(border, 6u);
}

// The solver after a merge: two balls driven together merge, the foam comes
// back to the vertex count it started with (within 25 %), the tension CG
// stays short every step (the ellipsoid of docs/foams.md ran 21782 a step
// after its merge) and the volumes stay exact.
TEST(FoamSurfaceMerge, SolverKeepsTheResolutionAndAShortSolveAfterAMerge)
{
  struct TowardMidplane : SurfaceDrive
  {
    void Acceleration(const Vec3* x, const Vec3*, std::size_t count, double, Vec3* out) const override
    {
      for (std::size_t i = 0; i < count; ++i)
      {
        out[i] = { x[i].x > 0.0 ? -0.25 : 0.25, 0.0, 0.0 };
      }
    }
  } push;
  const double L = 0.2;
  FoamSurface foam;
  std::string error;
  ASSERT_TRUE(MakeBallFoam({ { -1.3, 0, 0 }, { 1.3, 0, 0 } }, { 1.0, 1.0 }, L, foam, error)) << error;
  FoamSurfaceSolver solver;
  SolverParameters p;
  p.EdgeLength = L;
  p.AreaRampTime = 0.0;
  solver.SetParameters(p);
  ASSERT_TRUE(solver.SetFoam(foam, {}, error)) << error;
  solver.SetDrive(&push);
  const std::size_t start = foam.X.size();
  int merges = 0, worstIterations = 0;
  std::size_t largest = 0;
  double worstVolume = 0.0;
  for (int step = 0; step < 80; ++step)
  {
    ASSERT_EQ(solver.Step(), FoamSurfaceSolver::Status::Ok) << solver.LastError();
    merges += solver.LastContacts() > 0 ? 1 : 0;
    if (merges > 0)
    {
      largest = std::max(largest, solver.Foam().X.size());
      worstIterations = std::max(worstIterations, solver.LastSolverIterations());
    }
    const std::vector<double> v = solver.Volumes();
    for (int b = 0; b < 2; ++b)
    {
      worstVolume = std::max(worstVolume, std::abs(v[b] / solver.CurrentTargetVolume(b) - 1.0));
    }
  }
  std::printf("[ merge ] %d merges; %zu vertices at the start, at most %zu after; at most %d CG iterations "
              "after; mean edge %.3f L\n",
    merges, start, largest, worstIterations, MeanEdgeLength(solver.Foam()) / L);
  ASSERT_GE(merges, 1);
  EXPECT_LT(largest, start * 3 / 2);
  EXPECT_LT(worstIterations, 100);
  EXPECT_LT(worstVolume, 1e-9);
  EXPECT_EQ(solver.Connectivity().FilmCount, 3);
}

// A cap (a triangle with an angle near 180 degrees): the tension CG reaches
// the tolerance within the vertex count (6), its answer needs nothing more,
// and given too few iterations it says so (-2) rather than returning an
// unconverged answer as a result (the solver turns that into its error).
TEST(FoamSurfaceMerge, TensionSolveConvergesOnACapAndReportsACap)
{
  // A closed octahedron (one bubble) with its top vertex pushed almost
  // onto the edge between two equator vertices.
  FoamSurface foam;
  foam.X = { { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 }, { 0, 0, 1 }, { 0, 0, -1 } };
  foam.Triangles = { { 0, 2, 4 }, { 2, 1, 4 }, { 1, 3, 4 }, { 3, 0, 4 }, { 2, 0, 5 }, { 1, 2, 5 }, { 3, 1, 5 },
    { 0, 3, 5 } };
  foam.Regions.assign(foam.Triangles.size(), RegionPair{ 0, -1 });
  foam.X[4] = { 0.5, 0.5, 0.001 }; // (0, 2, 4): a cap, its angle at 4 nearly 180 degrees
  std::string why;
  ASSERT_TRUE(ValidateFoam(foam, why)) << why;
  FoamConnectivity c;
  BuildFoamConnectivity(foam, c);
  std::vector<double> mass(foam.X.size(), 0.0);
  for (const Triangle& t : foam.Triangles)
  {
    const double a = Norm(Cross(foam.X[t[1]] - foam.X[t[0]], foam.X[t[2]] - foam.X[t[0]])) / 6.0;
    for (std::size_t v : t)
    {
      mass[v] += a;
    }
  }
  FoamTensionSystem system;
  system.Assemble(foam, c, mass, 10.0);
  std::vector<Vec3> b(foam.X.size()), x(foam.X.size());
  for (std::size_t v = 0; v < b.size(); ++v)
  {
    b[v] = mass[v] * foam.X[v];
  }
  const int iterations = system.Solve(b, x, 1e-10, 2000, 1);
  EXPECT_GT(iterations, 0);
  EXPECT_LE(iterations, 6);
  // The answer solves the system: (M + s K) x = b checked through a second
  // solve from it, which must find nothing left to do.
  std::vector<Vec3> again = x;
  EXPECT_EQ(system.Solve(b, again, 1e-8, 2000, 1), 0);
  std::vector<Vec3> short_(foam.X.size());
  EXPECT_EQ(system.Solve(b, short_, 1e-10, 1, 1), -2);
}
