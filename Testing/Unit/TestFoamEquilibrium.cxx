// Equilibrate (FoamSolver.h, FoamEquilibrium.cxx): free foams from Foam
// Seed's disks relaxed to rest, against theory (METHOD.md section 6):
// Plateau's 120 degrees at every junction, circular films, the curvature
// law 1 / r_wall = 1 / r_small - 1 / r_large of the unequal double bubble
// and sigma kappa = p_Left - p_Right on every film of the 19-bubble
// cluster, every area exact. Accuracy only: BenchFoam's BM_FoamEquilibrate
// times the same cases.
//
// The tolerances are the goals (0.01 deg, 0.1 %). What limits them
// is the polygon itself, not the relaxation: at rest a film's pull on its
// junction is sigma / cos(theta / 2) along the arc's tangent (theta = h
// kappa, the turning per edge), so junctions joining films of unequal
// curvature sit about theta^2 / 16 rad off 120 deg: 4e-4 deg for the double
// bubble at h = 0.3 px, 0.006 deg for the cluster at h = 1.7 px (0.009 at
// h = 2.1, its 1350 vertices). Surface Evolver's string model is the same
// polygon and has the same limit.
#include "FoamSeed.h"
#include "FoamSolver.h"
#include "FoamTestMeasures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace bubbleflow;

namespace
{
/// 1 + 6 + 12 disk centres of a hexagonal lattice of spacing d about o,
/// the centre first.
std::vector<Vec2> HexLattice19(double d, Vec2 o)
{
  std::vector<Vec2> c;
  for (int q = -2; q <= 2; ++q)
  {
    for (int r = std::max(-2, -q - 2); r <= std::min(2, -q + 2); ++r)
    {
      c.push_back({ o.x + d * (q + 0.5 * r), o.y + d * (std::sqrt(3.0) / 2.0) * r });
    }
  }
  std::stable_sort(c.begin(), c.end(), [o](Vec2 a, Vec2 b) { return Norm(a - o) < Norm(b - o) - 1e-9; });
  return c;
}

double WorstAreaError(const FoamSolver& s)
{
  const std::vector<double> a = RegionAreas(s.Network());
  double worst = 0.0;
  for (std::size_t r = 0; r < a.size(); ++r)
  {
    const double target = s.CurrentTargetArea(static_cast<int>(r));
    worst = std::max(worst, std::abs(a[r] - target) / target);
  }
  return worst;
}

/// Steps with Equilibrate until the foam is at rest (at most maxSteps),
/// checking every area after every step; returns the steps taken.
int RelaxToRest(FoamSolver& s, int maxSteps, double* worstArea)
{
  *worstArea = 0.0;
  int k = 0;
  while (k < maxSteps && !s.AtRest())
  {
    const FoamSolver::Status st = s.Step();
    EXPECT_EQ(st, FoamSolver::Status::Ok) << s.LastError();
    if (st != FoamSolver::Status::Ok)
    {
      break;
    }
    *worstArea = std::max(*worstArea, WorstAreaError(s));
    ++k;
  }
  return k;
}

/// The solver's defaults (SolverParameters{}) with Equilibrate on.
FoamSolver Equilibrator()
{
  FoamSolver s;
  s.SetParameters(SolverParameters{});
  s.SetEquilibrate(true);
  return s;
}
} // namespace

TEST(FoamEquilibrium, UnequalDoubleBubbleMeetsPlateauAndTheCurvatureLaw)
{
  // Disks of radii 40 and 28 px, centres 50 px apart: a straight wall on the
  // radical axis, junction angles 33 deg off 120. At rest: three circular
  // arcs meeting at 120 +- 0.01 deg at both junctions, 1 / r_wall = 1 /
  // r_small - 1 / r_large within 0.1 %, the wall bulging into the larger
  // bubble, every area its target within 1e-9 at every step.
  FoamNetwork net;
  std::string error;
  ASSERT_TRUE(FoamFromDisks({ { 0.0, 0.0 }, { 50.0, 0.0 } }, { 40.0, 28.0 }, {}, 0.3, net, error)) << error;
  const std::size_t vertices = net.X.size();
  const double before = foamtest::WorstPlateauError(net);
  FoamSolver s = Equilibrator();
  ASSERT_TRUE(s.SetNetwork(net, error)) << error;
  EXPECT_TRUE(s.Equilibrating());
  double worstArea = 0.0;
  const int steps = RelaxToRest(s, 2000, &worstArea);
  ASSERT_TRUE(s.AtRest()) << "not at rest after " << steps << " steps; motion " << s.EquilibriumMotion();
  const FoamNetwork& out = s.Network();
  ASSERT_TRUE(ValidateNetwork(out, error)) << error;
  int junctions = 0;
  const double angle = foamtest::WorstPlateauError(out, &junctions);
  double rLarge = 0.0, rSmall = 0.0, rWall = 0.0, worstFit = 0.0, wallCentreX = 0.0;
  for (const FoamFilm& f : out.Films)
  {
    const foamtest::FilmCircle c = foamtest::FitFilmCircle(out, f);
    worstFit = std::max(worstFit, c.MaxResidual / std::min(c.Radius, 1e6));
    if (f.Left >= 0 && f.Right >= 0)
    {
      rWall = c.Radius;
      wallCentreX = c.Centre.x;
    }
    else
    {
      (std::max(f.Left, f.Right) == 0 ? rLarge : rSmall) = c.Radius;
    }
  }
  const double law = (1.0 / rWall) / (1.0 / rSmall - 1.0 / rLarge);
  const double laplace = foamtest::WorstLaplaceError(out, s.Pressures(), s.GetParameters().SurfaceTension);
  std::printf("unequal double bubble 40/28: %zu vertices (%zu at rest), %d steps to rest, angle error %.3f deg at "
              "the start, %.5f deg at rest (%d junctions); radii large %.4f small %.4f wall %.4f, (1/r_wall) / "
              "(1/r_small - 1/r_large) = %.6f; worst arc fit %.1e R; sigma kappa vs dp %.1e; area drift %.1e\n",
    vertices, out.X.size(), steps, before, angle, junctions, rLarge, rSmall, rWall, law, worstFit, laplace, worstArea);
  EXPECT_EQ(junctions, 2);
  EXPECT_GT(before, 30.0);
  EXPECT_LT(angle, 0.01);
  EXPECT_LT(worstFit, 1e-5); // circular arcs
  EXPECT_NEAR(law, 1.0, 1e-3);
  EXPECT_LT(laplace, 1e-3);
  EXPECT_LE(worstArea, 1e-9);
  // The large bubble (region 0) is on the left: the wall bulges left, so
  // its circle's centre lies far to the right, on the small side.
  EXPECT_GT(wallCentreX, 50.0);
}

TEST(FoamEquilibrium, NineteenBubbleClusterMeetsPlateauAndLaplaceOnEveryFilm)
{
  // 1 + 6 + 12 disks of radius 40 px on a lattice of spacing 64 px (Foam
  // Seed's power diagram: straight walls, outer arcs of radius 40, junction
  // angles 46 deg off 120 on the outline). At rest: every junction within
  // 0.01 deg of 120, sigma kappa = p_Left - p_Right on every film within
  // 0.1 % (of the pressure difference, or of the mean bubble pressure for
  // walls between bubbles of equal pressure), areas exact.
  FoamNetwork net;
  std::string error;
  ASSERT_TRUE(FoamFromDisks(HexLattice19(64.0, { 300.0, 300.0 }), std::vector<double>(19, 40.0), {}, 1.7, net, error))
    << error;
  ASSERT_EQ(net.RegionCount(), 19u);
  const std::size_t vertices = net.X.size();
  const double before = foamtest::WorstPlateauError(net);
  FoamSolver s = Equilibrator();
  ASSERT_TRUE(s.SetNetwork(net, error)) << error;
  double worstArea = 0.0;
  const int steps = RelaxToRest(s, 2000, &worstArea);
  ASSERT_TRUE(s.AtRest()) << "not at rest after " << steps << " steps; motion " << s.EquilibriumMotion();
  const FoamNetwork& out = s.Network();
  ASSERT_TRUE(ValidateNetwork(out, error)) << error;
  int junctions = 0;
  const double angle = foamtest::WorstPlateauError(out, &junctions);
  const double laplace = foamtest::WorstLaplaceError(out, s.Pressures(), s.GetParameters().SurfaceTension);
  std::printf("19-bubble cluster: %zu vertices (%zu at rest), %d steps to rest, angle error %.2f deg at the start, "
              "%.5f deg at rest (%d junctions), sigma kappa vs dp %.1e, area drift %.1e, T1s %lld\n",
    vertices, out.X.size(), steps, before, angle, junctions, laplace, worstArea, s.T1Count());
  EXPECT_EQ(junctions, 36); // 24 inside, 12 on the outline
  EXPECT_GT(before, 30.0);
  EXPECT_LT(angle, 0.01);
  EXPECT_LT(laplace, 1e-3);
  EXPECT_LE(worstArea, 1e-9);
  EXPECT_EQ(s.T1Count(), 0);
}

TEST(FoamEquilibrium, RestIsKeptAndRampedAreasAreReachedFirst)
{
  // Equal disks, targets 2:1 ramped over AreaRampTime: not at rest before
  // the ramp ends, then at rest with the targets exact; later steps move
  // nothing and the time still advances by TimeStep.
  FoamNetwork net;
  std::string error;
  ASSERT_TRUE(FoamFromDisks({ { 0.0, 0.0 }, { 50.0, 0.0 } }, { 35.0, 35.0 }, {}, 0.75, net, error)) << error;
  const double total = net.TargetArea[0] + net.TargetArea[1];
  net.TargetArea = { 2.0 * total / 3.0, total / 3.0 };
  FoamSolver s = Equilibrator();
  SolverParameters p = s.GetParameters();
  p.AreaRampTime = 5.0;
  s.SetParameters(p);
  ASSERT_TRUE(s.SetNetwork(net, error)) << error;
  while (s.Time() < 4.9)
  {
    ASSERT_EQ(s.Step(), FoamSolver::Status::Ok) << s.LastError();
    EXPECT_FALSE(s.AtRest()) << "at rest at t = " << s.Time() << " during the ramp";
  }
  double worstArea = 0.0;
  RelaxToRest(s, 2000, &worstArea);
  ASSERT_TRUE(s.AtRest());
  EXPECT_LE(worstArea, 1e-9);
  EXPECT_LT(foamtest::WorstPlateauError(s.Network()), 0.01);
  const std::vector<Vec2> rest = s.Network().X;
  const long long iterations = s.EquilibriumIterations();
  const double t = s.Time();
  for (int k = 0; k < 10; ++k)
  {
    ASSERT_EQ(s.Step(), FoamSolver::Status::Ok);
  }
  EXPECT_EQ(s.Network().X.size(), rest.size());
  for (std::size_t i = 0; i < rest.size() && i < s.Network().X.size(); ++i)
  {
    EXPECT_EQ(s.Network().X[i].x, rest[i].x);
    EXPECT_EQ(s.Network().X[i].y, rest[i].y);
    EXPECT_EQ(s.Network().V[i].x, 0.0);
  }
  EXPECT_EQ(s.EquilibriumIterations(), iterations);
  EXPECT_NEAR(s.Time(), t + 10 * p.TimeStep, 1e-9);
}

TEST(FoamEquilibrium, LoneBubbleBecomesACircle)
{
  // A 2:1 ellipse as one closed film: at rest a circle of its area.
  std::vector<Vec2> loop;
  const double pi = 3.14159265358979323846;
  for (int k = 0; k < 400; ++k)
  {
    const double a = 2.0 * pi * k / 400;
    loop.push_back({ 40.0 * std::cos(a), 20.0 * std::sin(a) });
  }
  const FoamNetwork net = NetworkFromLoops({ loop });
  FoamSolver s = Equilibrator();
  std::string error;
  ASSERT_TRUE(s.SetNetwork(net, error)) << error;
  double worstArea = 0.0;
  RelaxToRest(s, 2000, &worstArea);
  ASSERT_TRUE(s.AtRest());
  const foamtest::FilmCircle c = foamtest::FitFilmCircle(s.Network(), s.Network().Films[0]);
  EXPECT_LT(c.MaxResidual / c.Radius, 1e-5);
  EXPECT_NEAR(pi * c.Radius * c.Radius / net.TargetArea[0], 1.0, 1e-3); // polygon vs circle: (h / R)^2 / 6
  EXPECT_LE(worstArea, 1e-9);
  // Young-Laplace: p = sigma / R.
  EXPECT_NEAR(s.Pressures()[0] * c.Radius / s.GetParameters().SurfaceTension, 1.0, 1e-3);
}

TEST(FoamEquilibrium, OnlyAFreeFoamIsEquilibrated)
{
  // With a field the flow stays the physical one (Equilibrate is ignored),
  // and without tension there is nothing to relax.
  FoamNetwork net;
  std::string error;
  ASSERT_TRUE(FoamFromDisks({ { 0.0, 0.0 }, { 50.0, 0.0 } }, { 40.0, 28.0 }, {}, 1.0, net, error)) << error;
  FoamSolver s = Equilibrator();
  ASSERT_TRUE(s.SetNetwork(net, error)) << error;
  EXPECT_TRUE(s.Equilibrating());
  DriverFieldView field;
  s.SetField(&field);
  EXPECT_FALSE(s.Equilibrating());
  s.SetField(nullptr);
  SolverParameters p = s.GetParameters();
  p.SurfaceTension = 0.0;
  s.SetParameters(p);
  EXPECT_FALSE(s.Equilibrating());
}
