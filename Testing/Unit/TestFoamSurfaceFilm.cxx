/**
 * @file TestFoamSurfaceFilm.cxx
 * @brief The soap film on 3D foams (FoamSurfaceFilm.h, issue 22): a still
 * double bubble keeps a uniform thickness, gravity thins the top and
 * thickens the bottom of a triple bubble, the liquid is conserved (1e-9
 * relative) through remeshing, a contact merge and ContinueSurfaces, the
 * remesher and the merge carry the thickness, bad thicknesses are refused.
 */
#include "FoamSurfaceBuild.h"
#include "FoamSurfaceContact.h"
#include "FoamSurfaceFilm.h"
#include "FoamSurfaceRemesh.h"
#include "FoamSurfaceSolver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

using namespace bubbleflow;

namespace
{

SolverParameters FoamParameters(double edgeLength)
{
  SolverParameters p;
  p.EdgeLength = edgeLength;
  p.AreaRampTime = 0.0;
  return p;
}

FoamSurfaceSolver StartFoam(const std::vector<Vec3>& centers, const std::vector<double>& radii, double L,
  const FilmParameters& film)
{
  FoamSurface foam;
  std::string error;
  EXPECT_TRUE(MakeBallFoam(centers, radii, L, foam, error)) << error;
  FoamSurfaceSolver solver;
  solver.SetParameters(FoamParameters(L));
  solver.SetFilmParameters(film);
  EXPECT_TRUE(solver.SetFoam(foam, {}, error)) << error;
  return solver;
}

double Relative(double a, double b) { return std::abs(a - b) / std::abs(b); }

/// Drives two spheres on either side of x = 0 into each other.
struct TowardMidplane : SurfaceDrive
{
  void Acceleration(const Vec3* x, const Vec3*, std::size_t count, double, Vec3* out) const override
  {
    for (std::size_t i = 0; i < count; ++i)
    {
      out[i] = { x[i].x > 0.0 ? -0.25 : 0.25, 0.0, 0.0 };
    }
  }
};

} // namespace

// Without gravity or spreading nothing moves the liquid but the film's own
// stretching. A double bubble at rest (relaxed first without a film for 200
// steps, then given a uniform 500 nm one) keeps it uniform to 0.5 % over
// 40 steps (0.1 % measured: what is left of the relaxation still creeps).
// The liquid stays to 1e-9 through every step, remeshing included.
TEST(FoamSurfaceFilm, StillDoubleBubbleKeepsUniformThickness)
{
  FilmParameters film;
  FilmParameters off;
  off.Enabled = false;
  FoamSurfaceSolver solver = StartFoam({ { -0.6, 0, 0 }, { 0.6, 0, 0 } }, { 1.0, 0.8 }, 0.2, off);
  for (int s = 0; s < 200; ++s)
  {
    ASSERT_EQ(solver.Step(), FoamSurfaceSolver::Status::Ok) << solver.LastError();
  }
  EXPECT_TRUE(solver.Foam().H.empty());
  solver.SetFilmParameters(film);
  ASSERT_EQ(solver.Foam().H.size(), solver.Foam().X.size());
  const double liquid0 = solver.LiquidVolume();
  EXPECT_NEAR(liquid0, 500.0 * FoamArea(solver.Foam()), 1e-9 * liquid0);
  std::size_t remeshed = 0;
  double worstLiquid = 0.0;
  for (int s = 0; s < 40; ++s)
  {
    ASSERT_EQ(solver.Step(), FoamSurfaceSolver::Status::Ok) << solver.LastError();
    remeshed += solver.LastRemesh().Splits + solver.LastRemesh().Collapses + solver.LastRemesh().Flips;
    worstLiquid = std::max(worstLiquid, Relative(solver.LiquidVolume(), liquid0));
  }
  EXPECT_LT(worstLiquid, 1e-9);
  const std::vector<double> h = solver.FilmThickness();
  ASSERT_EQ(h.size(), solver.Foam().X.size());
  const auto [lo, hi] = std::minmax_element(h.begin(), h.end());
  std::printf("still double bubble: thickness %.3f .. %.3f nm, liquid error %.2e, %zu remesh operations\n", *lo,
    *hi, worstLiquid, remeshed);
  EXPECT_GT(*lo, 0.995 * 500.0);
  EXPECT_LT(*hi, 1.005 * 500.0);
}

// A double bubble relaxing from its power-diagram start (its walls turning
// to 120 degrees) stretches and shrinks its films: the thickness moves, the
// liquid stays.
TEST(FoamSurfaceFilm, RelaxingDoubleBubbleKeepsItsLiquid)
{
  FilmParameters film;
  FoamSurfaceSolver solver = StartFoam({ { -0.6, 0, 0 }, { 0.6, 0, 0 } }, { 1.0, 1.0 }, 0.2, film);
  const double liquid0 = solver.LiquidVolume();
  EXPECT_NEAR(liquid0, 500.0 * FoamArea(solver.Foam()), 1e-9 * liquid0);
  double worstLiquid = 0.0;
  std::size_t remeshed = 0;
  for (int s = 0; s < 30; ++s)
  {
    ASSERT_EQ(solver.Step(), FoamSurfaceSolver::Status::Ok) << solver.LastError();
    remeshed += solver.LastRemesh().Splits + solver.LastRemesh().Collapses + solver.LastRemesh().Flips;
    worstLiquid = std::max(worstLiquid, Relative(solver.LiquidVolume(), liquid0));
  }
  EXPECT_GT(remeshed, 0u) << "the test should remesh";
  EXPECT_LT(worstLiquid, 1e-9);
  const std::vector<double> h = solver.FilmThickness();
  const auto [lo, hi] = std::minmax_element(h.begin(), h.end());
  std::printf("relaxing double bubble: thickness %.3f .. %.3f nm, liquid error %.2e, %zu remesh operations\n",
    *lo, *hi, worstLiquid, remeshed);
  EXPECT_GT(*lo, FilmFloorThickness);
  EXPECT_LT(*hi, 2.0 * 500.0);
}

// Gravity along -z drains every film down, through the Plateau borders
// from film to film: the top of a triple bubble thins, the bottom
// thickens, monotonically in height on average, the liquid kept.
TEST(FoamSurfaceFilm, GravityThinsTheTopAndThickensTheBottom)
{
  FilmParameters film;
  film.Gravity = { 0.0, 0.0, -2.0 };
  film.DrainageRate = 1.0;
  const double s3 = std::sqrt(3.0);
  FoamSurfaceSolver solver =
    StartFoam({ { 0.0, 0.0, 0.7 }, { -0.35 * s3, 0.0, -0.35 }, { 0.35 * s3, 0.0, -0.35 } }, { 1.0, 1.0, 1.0 },
      0.25, film);
  const double liquid0 = solver.LiquidVolume();
  double worstLiquid = 0.0;
  for (int s = 0; s < 20; ++s)
  {
    ASSERT_EQ(solver.Step(), FoamSurfaceSolver::Status::Ok) << solver.LastError();
    worstLiquid = std::max(worstLiquid, Relative(solver.LiquidVolume(), liquid0));
  }
  EXPECT_LT(worstLiquid, 1e-9);
  const FoamSurface& f = solver.Foam();
  const std::vector<double> h = solver.FilmThickness();
  double zlo = HUGE_VAL, zhi = -HUGE_VAL;
  for (const Vec3& x : f.X)
  {
    zlo = std::min(zlo, x.z);
    zhi = std::max(zhi, x.z);
  }
  // Mean thickness in four height bands, bottom to top.
  double sum[4] = {}, count[4] = {};
  for (std::size_t v = 0; v < f.X.size(); ++v)
  {
    const int band = std::min(3, static_cast<int>(4.0 * (f.X[v].z - zlo) / (zhi - zlo)));
    sum[band] += h[v];
    count[band] += 1.0;
  }
  double mean[4];
  for (int b = 0; b < 4; ++b)
  {
    ASSERT_GT(count[b], 0.0);
    mean[b] = sum[b] / count[b];
  }
  std::printf("triple bubble under gravity: bands bottom to top %.1f %.1f %.1f %.1f nm (top/bottom %.3f), "
              "liquid error %.2e\n",
    mean[0], mean[1], mean[2], mean[3], mean[3] / mean[0], worstLiquid);
  EXPECT_GT(mean[0], 500.0);
  EXPECT_LT(mean[3], 500.0);
  EXPECT_GT(mean[0], mean[1]);
  EXPECT_GT(mean[1], mean[2]);
  EXPECT_GT(mean[2], mean[3]);
  for (double v : h)
  {
    EXPECT_GE(v, FilmFloorThickness * (1.0 - 1e-12));
  }
}

// Two spheres driven into each other (as FoamSurfaceSolver's contact test):
// their outer films merge into one wall, the two clusters become one whose
// total is the sum of theirs, and the liquid stays to 1e-9 through it.
TEST(FoamSurfaceFilm, LiquidConservedThroughAContactMerge)
{
  const TowardMidplane push;
  FilmParameters film;
  film.InitialThicknessGradient = -200.0; // thicker at the bottom: a field worth carrying
  FoamSurfaceSolver solver = StartFoam({ { -1.3, 0, 0 }, { 1.3, 0, 0 } }, { 1.0, 1.0 }, 0.2, film);
  solver.SetDrive(&push);
  ASSERT_EQ(solver.ClusterLiquid().size(), 2u);
  const double liquid0 = solver.LiquidVolume();
  double worstLiquid = 0.0;
  int merges = 0;
  for (int s = 0; s < 120 && merges == 0; ++s)
  {
    ASSERT_EQ(solver.Step(), FoamSurfaceSolver::Status::Ok) << solver.LastError();
    merges += solver.LastContacts() > 0 ? 1 : 0;
    worstLiquid = std::max(worstLiquid, Relative(solver.LiquidVolume(), liquid0));
  }
  ASSERT_EQ(merges, 1);
  std::printf("contact merge at step %lld\n", solver.StepCount());
  EXPECT_EQ(solver.ClusterLiquid().size(), 1u);
  EXPECT_EQ(solver.Foam().H.size(), solver.Foam().X.size());
  std::size_t remeshed = 0;
  for (int s = 0; s < 5; ++s)
  {
    ASSERT_EQ(solver.Step(), FoamSurfaceSolver::Status::Ok) << solver.LastError();
    remeshed += solver.LastRemesh().Collapses;
    worstLiquid = std::max(worstLiquid, Relative(solver.LiquidVolume(), liquid0));
  }
  EXPECT_GT(remeshed, 0u) << "the merged films (edges of a voxel) are coarsened";
  std::printf("contact merge: liquid error %.2e, %zu collapses after it\n", worstLiquid, remeshed);
  EXPECT_LT(worstLiquid, 1e-9);
  // The carried gradient survives the merge: the bottom stays thicker.
  const FoamSurface& f = solver.Foam();
  const std::vector<double> h = solver.FilmThickness();
  double top = 0.0, bottom = 0.0;
  int nt = 0, nb = 0;
  for (std::size_t v = 0; v < f.X.size(); ++v)
  {
    if (f.X[v].z > 0.6)
    {
      top += h[v];
      ++nt;
    }
    else if (f.X[v].z < -0.6)
    {
      bottom += h[v];
      ++nb;
    }
  }
  ASSERT_GT(nt, 0);
  ASSERT_GT(nb, 0);
  EXPECT_GT(bottom / nb, top / nt + 100.0);
}

// Strong spreading (FilmDiffusion 5 on spheres of radius 1: more than 256
// stable substeps a step on the merged films' small triangles) stays
// positive and conservative: the vertices that would be unstable are
// slowed to the stable limit (without that limiter this run stopped at its
// first merge, ValidateFoam refusing a thickness of -4e145).
TEST(FoamSurfaceFilm, StrongSpreadingStaysPositive)
{
  FilmParameters film;
  film.InitialThicknessGradient = -200.0;
  film.Diffusion = 5.0;
  FoamSurfaceSolver solver = StartFoam({ { -1.3, 0, 0 }, { 1.3, 0, 0 } }, { 1.0, 1.0 }, 0.2, film);
  const TowardMidplane push;
  solver.SetDrive(&push);
  const double liquid0 = solver.LiquidVolume();
  double worstLiquid = 0.0, thinnest = HUGE_VAL;
  int merges = 0;
  for (int s = 0; s < 20; ++s)
  {
    ASSERT_EQ(solver.Step(), FoamSurfaceSolver::Status::Ok) << solver.LastError();
    merges += solver.LastContacts() > 0 ? 1 : 0;
    worstLiquid = std::max(worstLiquid, Relative(solver.LiquidVolume(), liquid0));
    const std::vector<double> h = solver.FilmThickness();
    thinnest = std::min(thinnest, *std::min_element(h.begin(), h.end()));
  }
  EXPECT_GE(merges, 1) << "the spheres should touch";
  std::printf("strong spreading: %d merges, thinnest %.1f nm, liquid error %.2e\n", merges, thinnest, worstLiquid);
  EXPECT_LT(worstLiquid, 1e-9);
  EXPECT_GT(thinnest, 0.0);
}

// Separate bubbles run as SurfaceSolver surfaces until they touch; the
// foam goes on with their film: the same liquid, the same thickness.
TEST(FoamSurfaceFilm, ContinueSurfacesKeepsTheFilm)
{
  const double R = 1.0, L = 0.2, gap = 0.02;
  const int frequency = IcosphereFrequencyForEdgeLength(R, L);
  SurfaceMesh mesh = MakeIcosphere({ -R - 0.5 * gap, 0.0, 0.0 }, R, frequency, 0);
  AppendSurface(mesh, MakeIcosphere({ R + 0.5 * gap, 0.0, 0.0 }, R, frequency, 0));
  SurfaceSolver surfaces;
  surfaces.SetParameters(FoamParameters(L));
  FilmParameters film;
  film.InitialThicknessGradient = 300.0;
  surfaces.SetFilmParameters(film);
  std::string error;
  ASSERT_TRUE(surfaces.SetSurface(mesh, {}, error)) << error;
  const double liquid0 = surfaces.LiquidVolume();
  FoamSurfaceSolver foam;
  foam.SetParameters(FoamParameters(L));
  ASSERT_TRUE(foam.ContinueSurfaces(surfaces, error)) << error;
  EXPECT_EQ(foam.ClusterLiquid().size(), 1u) << "the touching spheres merged";
  EXPECT_LT(Relative(foam.LiquidVolume(), liquid0), 1e-9);
  // The gradient came along: thickness still rises with height.
  const FoamSurface& f = foam.Foam();
  const std::vector<double> h = foam.FilmThickness();
  double top = 0.0, bottom = 0.0;
  for (std::size_t v = 0; v < f.X.size(); ++v)
  {
    if (f.X[v].z > 0.9)
      top = std::max(top, h[v]);
    if (f.X[v].z < -0.9)
      bottom = std::max(bottom, h[v]);
  }
  EXPECT_GT(top, bottom + 300.0);
  for (int s = 0; s < 3; ++s)
  {
    ASSERT_EQ(foam.Step(), FoamSurfaceSolver::Status::Ok) << foam.LastError();
  }
  EXPECT_LT(Relative(foam.LiquidVolume(), liquid0), 1e-9);
}

// The remesher carries H as it carries V; contact merging too.
TEST(FoamSurfaceFilm, RemeshAndMergeCarryTheThickness)
{
  FoamSurface foam;
  std::string error;
  ASSERT_TRUE(MakeBallFoam({ { -0.6, 0, 0 }, { 0.6, 0, 0 } }, { 1.0, 1.0 }, 0.2, foam, error)) << error;
  foam.H.resize(foam.X.size());
  for (std::size_t v = 0; v < foam.X.size(); ++v)
  {
    foam.H[v] = 500.0 + 100.0 * foam.X[v].z;
  }
  // Splits and collapses without relaxation keep a linear field linear.
  const FoamRemeshStats st = RemeshFoamSurface(foam, 0.12, nullptr, false);
  EXPECT_GT(st.Splits, 0u);
  ASSERT_EQ(foam.H.size(), foam.X.size());
  double worst = 0.0;
  for (std::size_t v = 0; v < foam.X.size(); ++v)
  {
    worst = std::max(worst, std::abs(foam.H[v] - (500.0 + 100.0 * foam.X[v].z)));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_TRUE(ValidateFoam(foam, error)) << error;

  // Contact merging re-extracts the films: every new vertex takes the
  // thickness of the nearest old vertex of each bubble around it (their
  // mean), so 300 nm on one sphere and 700 nm on the other give 300 and
  // 700 on their own films and 500 on the new wall between them.
  const int frequency = IcosphereFrequencyForEdgeLength(1.0, 0.1);
  SurfaceMesh mesh = MakeIcosphere({ -1.01, 0.0, 0.0 }, 1.0, frequency, 0);
  AppendSurface(mesh, MakeIcosphere({ 1.01, 0.0, 0.0 }, 1.0, frequency, 0));
  FoamSurface spheres = FoamFromSurface(mesh);
  spheres.H.resize(spheres.X.size());
  for (std::size_t t = 0; t < spheres.Triangles.size(); ++t)
  {
    for (std::size_t v : spheres.Triangles[t])
    {
      spheres.H[v] = spheres.Regions[t][0] == 0 ? 300.0 : 700.0;
    }
  }
  ASSERT_TRUE(MergeFoamContacts(spheres, 0.1, 0.03, error)) << error;
  ASSERT_EQ(spheres.H.size(), spheres.X.size());
  int wall = 0;
  for (std::size_t t = 0; t < spheres.Triangles.size(); ++t)
  {
    const RegionPair& r = spheres.Regions[t];
    const double want = r[0] >= 0 && r[1] >= 0 ? 500.0 : (r[0] == 0 || r[1] == 0 ? 300.0 : 700.0);
    if (want == 500.0)
    {
      ++wall;
    }
    // Border vertices (shared with the other bubble's films) take the mean.
    const Triangle& tri = spheres.Triangles[t];
    for (std::size_t v : tri)
    {
      const double h = spheres.H[v];
      EXPECT_TRUE(h == want || h == 500.0) << "triangle " << t << " vertex " << v << ": " << h;
    }
  }
  EXPECT_GT(wall, 0) << "the merge made a wall";
}

TEST(FoamSurfaceFilm, RefusesBadThicknesses)
{
  FoamSurface foam;
  std::string error;
  ASSERT_TRUE(MakeBallFoam({ { 0, 0, 0 } }, { 1.0 }, 0.3, foam, error)) << error;
  FoamSurfaceSolver solver;
  solver.SetParameters(FoamParameters(0.3));
  ASSERT_TRUE(solver.SetFoam(foam, {}, error)) << error;
  EXPECT_FALSE(solver.SetFilmThickness(std::vector<double>(foam.X.size() - 1, 500.0), error));
  EXPECT_NE(error.find("one per point"), std::string::npos) << error;
  std::vector<double> h(foam.X.size(), 500.0);
  h[3] = std::nan("");
  EXPECT_FALSE(solver.SetFilmThickness(h, error));
  EXPECT_NE(error.find("finite"), std::string::npos) << error;
  h[3] = -1.0;
  EXPECT_FALSE(solver.SetFilmThickness(h, error));
  foam.H.assign(foam.X.size() + 2, 500.0);
  EXPECT_FALSE(ValidateFoam(foam, error));
  EXPECT_NE(error.find("film thicknesses"), std::string::npos) << error;
  // The film off: no thickness, no liquid.
  FilmParameters off;
  off.Enabled = false;
  solver.SetFilmParameters(off);
  EXPECT_TRUE(solver.Foam().H.empty());
  EXPECT_TRUE(solver.FilmThickness().empty());
  EXPECT_EQ(solver.LiquidVolume(), 0.0);
}
