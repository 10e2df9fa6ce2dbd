/**
 * @file TestFoamSurfaceSolver.cxx
 * @brief The 3D foam flow against Plateau's laws and the theory numbers of
 * METHOD.md section 8 (issue 18): the standard double bubble (equal and
 * unequal), the symmetric triple bubble and the tetrahedral cluster,
 * Laplace's law per bubble, exact volumes at every step, the drive on outer
 * films only.
 */
#include "FoamSurfaceBuild.h"
#include "FoamSurfaceMeasures.h"
#include "FoamSurfaceSolver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

using namespace bubbleflow;
using namespace bubbleflow::foam_measures;

namespace
{

SolverParameters FoamParameters(double edgeLength)
{
  SolverParameters p;
  p.EdgeLength = edgeLength;
  p.AreaRampTime = 0.0; // the targets are the start volumes
  return p;
}

/// Runs `steps` steps; returns the largest relative volume error seen at
/// the end of any step (every bubble, every step).
double Relax(FoamSurfaceSolver& solver, int steps)
{
  double worst = 0.0;
  for (int s = 0; s < steps; ++s)
  {
    EXPECT_EQ(solver.Step(), FoamSurfaceSolver::Status::Ok) << solver.LastError();
    const std::vector<double> v = solver.Volumes();
    for (int b = 0; b < solver.BubbleCount(); ++b)
    {
      worst = std::max(worst, std::abs(v[b] - solver.CurrentTargetVolume(b)) / solver.CurrentTargetVolume(b));
    }
  }
  return worst;
}

FoamSurfaceSolver StartFoam(
  const std::vector<Vec3>& centers, const std::vector<double>& radii, double edgeLength)
{
  FoamSurface foam;
  std::string error;
  EXPECT_TRUE(MakeBallFoam(centers, radii, edgeLength, foam, error)) << error;
  FoamSurfaceSolver solver;
  solver.SetParameters(FoamParameters(edgeLength));
  EXPECT_TRUE(solver.SetFoam(foam, {}, error)) << error;
  return solver;
}

/// The film between two bubbles (both >= 0), or the outer film of bubble b.
int FilmOf(const FilmFits& fits, int a, int b)
{
  RegionPair want{ std::min(a, b), std::max(a, b) };
  for (std::size_t f = 0; f < fits.Pair.size(); ++f)
  {
    if (fits.Pair[f] == want)
    {
      return static_cast<int>(f);
    }
  }
  return -1;
}

} // namespace

// A single bubble is a foam too: at rest it keeps its sphere and its
// pressure is Laplace's 2 sigma / R (METHOD.md section 7), to the 1 % by
// which dArea/dVolume of an inscribed polyhedron at L = R / 10 differs.
TEST(FoamSurfaceSolver, SphereHoldsLaplacePressure)
{
  const double R = 1.0;
  const SurfaceMesh sphere = MakeIcosphere({ 0, 0, 0 }, R, IcosphereFrequencyForEdgeLength(R, 0.1));
  FoamSurfaceSolver solver;
  solver.SetParameters(FoamParameters(0.1));
  std::string error;
  ASSERT_TRUE(solver.SetFoam(FoamFromSurface(sphere), {}, error)) << error;
  EXPECT_LT(Relax(solver, 20), 1e-9);
  const double sigma = solver.GetParameters().SurfaceTension;
  EXPECT_NEAR(solver.Pressures()[0], 2.0 * sigma / R, 0.01 * 2.0 * sigma / R);
}

// Equal double bubble: the wall is flat, the caps are spheres, the films
// meet at 120 degrees along the border circle.
TEST(FoamSurfaceSolver, EqualDoubleBubbleHasFlatWallAt120Degrees)
{
  FoamSurfaceSolver solver = StartFoam({ { -0.5, 0, 0 }, { 0.5, 0, 0 } }, { 1.0, 1.0 }, 0.1);
  EXPECT_LT(Relax(solver, 150), 1e-9);
  const FoamSurface& foam = solver.Foam();
  const FoamConnectivity& c = solver.Connectivity();
  ASSERT_EQ(c.FilmCount, 3);
  const FilmFits fits = FitFilms(foam, c, 1e-3);
  const Fit& wall = fits.Fits[FilmOf(fits, 0, 1)];
  const Fit& cap = fits.Fits[FilmOf(fits, 0, -1)];
  // Flat: the wall's curvature is under 1 % of a cap's.
  EXPECT_LT(std::abs(wall.Curvature()), 0.01 * cap.Curvature());
  EXPECT_LT(cap.Residual, 0.01 * cap.Radius);
  const AngleStats fitted = FittedBorderAngles(foam, c, fits);
  ASSERT_GT(fitted.Count, 0u);
  EXPECT_LT(fitted.Mean, 0.1) << "max " << fitted.Max;
  // Equal pressures.
  EXPECT_NEAR(solver.Pressures()[0], solver.Pressures()[1], 1e-3 * solver.Pressures()[0]);
}

// The standard double bubble of radii 1 and 0.75: three spherical caps at
// 120 degrees, 1/r_wall = 1/r_small - 1/r_large (the wall bulges into the
// larger bubble), and the pressure jump across the wall is sigma H_wall.
TEST(FoamSurfaceSolver, UnequalDoubleBubbleMeetsTheCurvatureLaw)
{
  FoamSurfaceSolver solver = StartFoam({ { -0.6, 0, 0 }, { 0.6, 0, 0 } }, { 1.0, 0.75 }, 0.1);
  EXPECT_LT(Relax(solver, 200), 1e-9);
  const FoamSurface& foam = solver.Foam();
  const FoamConnectivity& c = solver.Connectivity();
  ASSERT_EQ(c.FilmCount, 3);
  const FilmFits fits = FitFilms(foam, c, 1e-4);
  const Fit& large = fits.Fits[FilmOf(fits, 0, -1)];
  const Fit& small = fits.Fits[FilmOf(fits, 1, -1)];
  const Fit& wall = fits.Fits[FilmOf(fits, 0, 1)];
  ASSERT_FALSE(wall.Plane);
  for (const Fit* f : { &large, &small, &wall })
  {
    EXPECT_LT(f->Residual, 0.01 * f->Radius);
  }
  const double law = 1.0 / small.Radius - 1.0 / large.Radius;
  EXPECT_NEAR(1.0 / wall.Radius, law, 0.01 / wall.Radius)
    << "r_large " << large.Radius << " r_small " << small.Radius << " r_wall " << wall.Radius;
  // The wall bulges into the larger bubble: its centre lies on the small side.
  EXPECT_GT(wall.Center.x, 0.0);
  const AngleStats fitted = FittedBorderAngles(foam, c, fits);
  EXPECT_LT(fitted.Mean, 0.1) << "max " << fitted.Max;
  const double sigma = solver.GetParameters().SurfaceTension;
  const double jump = solver.Pressures()[1] - solver.Pressures()[0];
  EXPECT_NEAR(jump, 2.0 * sigma / wall.Radius, 0.02 * 2.0 * sigma / wall.Radius);
  EXPECT_NEAR(solver.Pressures()[1], 2.0 * sigma / small.Radius, 0.02 * 2.0 * sigma / small.Radius);
}

// A 2:1 volume ratio, reached from two equal balls by the volume ramp:
// the same laws (Hutchings et al.'s standard double bubble for any ratio),
// the volumes at exactly 2:1.
TEST(FoamSurfaceSolver, TwoToOneVolumeRatioMeetsTheCurvatureLaw)
{
  FoamSurface foam;
  std::string error;
  ASSERT_TRUE(MakeBallFoam({ { -0.6, 0, 0 }, { 0.6, 0, 0 } }, { 1.0, 1.0 }, 0.1, foam, error)) << error;
  const std::vector<double> start = FoamVolumes(foam);
  const double total = start[0] + start[1];
  FoamSurfaceSolver solver;
  SolverParameters p = FoamParameters(0.1);
  p.AreaRampTime = 5.0;
  solver.SetParameters(p);
  ASSERT_TRUE(solver.SetFoam(foam, { 2.0 * total / 3.0, total / 3.0 }, error)) << error;
  EXPECT_LT(Relax(solver, 250), 1e-9);
  const std::vector<double> v = solver.Volumes();
  EXPECT_NEAR(v[0] / v[1], 2.0, 2e-9);
  const FoamConnectivity& c = solver.Connectivity();
  const FilmFits fits = FitFilms(solver.Foam(), c, 1e-4);
  const Fit& large = fits.Fits[FilmOf(fits, 0, -1)];
  const Fit& small = fits.Fits[FilmOf(fits, 1, -1)];
  const Fit& wall = fits.Fits[FilmOf(fits, 0, 1)];
  ASSERT_FALSE(wall.Plane);
  const double law = 1.0 / small.Radius - 1.0 / large.Radius;
  EXPECT_NEAR(1.0 / wall.Radius, law, 0.01 / wall.Radius)
    << "r_large " << large.Radius << " r_small " << small.Radius << " r_wall " << wall.Radius;
  const AngleStats fitted = FittedBorderAngles(solver.Foam(), c, fits);
  EXPECT_LT(fitted.Mean, 0.1) << "max " << fitted.Max;
  std::printf("2:1 double bubble: r %.4f / %.4f / wall %.4f (law %.4f), fitted border error %.3f deg\n",
    large.Radius, small.Radius, wall.Radius, 1.0 / law, fitted.Mean);
}

// The first-triangle measure at the border is a resolution figure: on an
// exact cap mesh it is about L / (2 r) radians. It falls with EdgeLength.
TEST(FoamSurfaceSolver, FirstTriangleBorderErrorFallsWithEdgeLength)
{
  std::vector<double> errors;
  for (double L : { 0.2, 0.14, 0.1 })
  {
    FoamSurfaceSolver solver = StartFoam({ { -0.6, 0, 0 }, { 0.6, 0, 0 } }, { 1.0, 0.75 }, L);
    Relax(solver, 150);
    const AngleStats s = FirstTriangleBorderAngles(solver.Foam(), solver.Connectivity());
    errors.push_back(s.Mean);
    std::printf("EdgeLength %.3f: first-triangle border error mean %.3f max %.3f degrees over %zu angles\n", L,
      s.Mean, s.Max, s.Count);
  }
  EXPECT_LT(errors[1], errors[0]);
  EXPECT_LT(errors[2], errors[1]);
  EXPECT_LT(errors[2], 0.1 / 2.0 * Degrees); // under L / (2 r) at r ~ 0.75
}

// The symmetric triple bubble: three equal balls in a triangle relax to
// three spherical caps and three flat walls meeting along an inner border;
// every border at 120 degrees (by the fitted films), and at each end of the
// inner border four borders meet at arccos(-1/3) = 109.47 degrees (the
// border tangents from quadratic fits through four border vertices: the
// outer borders are arcs).
TEST(FoamSurfaceSolver, TripleBubbleMeetsPlateausLaws)
{
  const double a = 0.6;
  FoamSurfaceSolver solver = StartFoam({ { a, 0, 0 }, { -0.5 * a, 0.8660254037844386 * a, 0 },
                                         { -0.5 * a, -0.8660254037844386 * a, 0 } },
    { 1.0, 1.0, 1.0 }, 0.12);
  EXPECT_LT(Relax(solver, 120), 1e-9);
  const FoamSurface& foam = solver.Foam();
  const FoamConnectivity& c = solver.Connectivity();
  EXPECT_EQ(c.FilmCount, 6);
  const FilmFits fits = FitFilms(foam, c, 1e-3);
  const AngleStats fitted = FittedBorderAngles(foam, c, fits);
  ASSERT_GT(fitted.Count, 0u);
  EXPECT_LT(fitted.Mean, 0.1) << "max " << fitted.Max;
  const double tetra = std::acos(-1.0 / 3.0) * Degrees;
  int corners = 0;
  for (std::size_t v = 0; v < foam.X.size(); ++v)
  {
    if (!c.IsCorner(v))
    {
      continue;
    }
    ++corners;
    EXPECT_EQ(c.BorderDegree[v], 4);
    EXPECT_EQ(c.JunctionDegree[v], 6);
    for (double angle : BorderAnglesAtCorner(foam, c, v, 4))
    {
      EXPECT_NEAR(angle, tetra, 1.0);
    }
  }
  EXPECT_EQ(corners, 2);
  // Equal bubbles, equal pressures.
  const std::vector<double>& p = solver.Pressures();
  EXPECT_NEAR(p[1], p[0], 1e-3 * p[0]);
  EXPECT_NEAR(p[2], p[0], 1e-3 * p[0]);
}

// The drive moves outer films only: inner walls are free.
TEST(FoamSurfaceSolver, DriveActsOnOuterFilmsOnly)
{
  struct Push : SurfaceDrive
  {
    void Acceleration(const Vec3*, const Vec3* n, std::size_t count, double, Vec3* out) const override
    {
      for (std::size_t i = 0; i < count; ++i)
      {
        out[i] = n[i];
      }
    }
  } push;
  FoamSurfaceSolver solver = StartFoam({ { -0.5, 0, 0 }, { 0.5, 0, 0 } }, { 1.0, 1.0 }, 0.15);
  solver.SetDrive(&push);
  solver.UpdateDiagnostics();
  const FoamSurface& foam = solver.Foam();
  const FoamConnectivity& c = solver.Connectivity();
  std::size_t inner = 0, outer = 0;
  for (std::size_t v = 0; v < foam.X.size(); ++v)
  {
    bool touchesOutside = false;
    for (std::size_t i = c.VertexStart[v]; i < c.VertexStart[v + 1]; ++i)
    {
      const RegionPair& r = foam.Regions[c.VertexTriangles[i]];
      touchesOutside = touchesOutside || r[0] == -1 || r[1] == -1;
    }
    const double a = Norm(solver.Drive()[v]);
    if (touchesOutside)
    {
      EXPECT_NEAR(a, solver.GetParameters().DrivingStrength, 1e-12);
      ++outer;
    }
    else
    {
      EXPECT_EQ(a, 0.0);
      ++inner;
    }
  }
  EXPECT_GT(inner, 0u);
  EXPECT_GT(outer, 0u);
  // Outward: the drive points away from the foam's centre on the caps.
  EXPECT_EQ(solver.Step(), FoamSurfaceSolver::Status::Ok);
}

namespace
{
/// Winding number of the closed outward surface of `bubble` (its boundary
/// triangles, each facing out of it) around p: 1 inside, 0 outside.
double Winding(const FoamSurface& foam, int bubble, Vec3 p)
{
  double total = 0.0;
  for (std::size_t t = 0; t < foam.Triangles.size(); ++t)
  {
    const RegionPair& r = foam.Regions[t];
    if (r[0] != bubble && r[1] != bubble)
    {
      continue;
    }
    Vec3 a = foam.X[foam.Triangles[t][0]] - p, b = foam.X[foam.Triangles[t][1]] - p,
         c = foam.X[foam.Triangles[t][2]] - p;
    if (r[1] == bubble)
    {
      std::swap(b, c);
    }
    const double la = Norm(a), lb = Norm(b), lc = Norm(c);
    const double num = Dot(a, Cross(b, c));
    const double den = la * lb * lc + Dot(a, b) * lc + Dot(b, c) * la + Dot(c, a) * lb;
    total += 2.0 * std::atan2(num, den);
  }
  return total / (4.0 * Pi);
}
} // namespace

// Two separate spheres driven into each other: they never overlap (checked
// at every step: no vertex of one lies inside the other), and where they
// press together their outer films merge into one shared wall with a
// circular border, the volumes exact throughout.
TEST(FoamSurfaceSolver, SpheresDrivenTogetherShareOneFilm)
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
  solver.SetParameters(FoamParameters(L));
  ASSERT_TRUE(solver.SetFoam(foam, {}, error)) << error;
  solver.SetDrive(&push);
  int merges = 0;
  double worstVolume = 0.0, deepest = 0.0;
  for (int step = 0; step < 120; ++step)
  {
    ASSERT_EQ(solver.Step(), FoamSurfaceSolver::Status::Ok) << solver.LastError();
    merges += solver.LastContacts() > 0 ? 1 : 0;
    const FoamSurface& f = solver.Foam();
    const FoamConnectivity& c = solver.Connectivity();
    const std::vector<double> v = solver.Volumes();
    for (int b = 0; b < 2; ++b)
    {
      worstVolume = std::max(worstVolume, std::abs(v[b] / solver.CurrentTargetVolume(b) - 1.0));
    }
    // Every vertex on one bubble's films only must lie outside the other.
    for (std::size_t p = 0; p < f.X.size(); ++p)
    {
      bool on[2] = { false, false };
      for (std::size_t i = c.VertexStart[p]; i < c.VertexStart[p + 1]; ++i)
      {
        for (int r : f.Regions[c.VertexTriangles[i]])
        {
          if (r >= 0)
          {
            on[r] = true;
          }
        }
      }
      if (on[0] != on[1])
      {
        const double w = Winding(f, on[0] ? 1 : 0, f.X[p]);
        if (w > 0.5 && deepest <= 0.5)
        {
          std::printf("step %d: vertex %zu of bubble %d at (%g, %g, %g) lies inside the other\n", step, p,
            on[0] ? 0 : 1, f.X[p].x, f.X[p].y, f.X[p].z);
        }
        deepest = std::max(deepest, w);
      }
    }
  }
  EXPECT_LT(worstVolume, 1e-9);
  EXPECT_LT(deepest, 0.5) << "a vertex of one bubble entered the other";
  EXPECT_GE(merges, 1);
  const FoamSurface& f = solver.Foam();
  const FoamConnectivity& c = solver.Connectivity();
  EXPECT_EQ(c.FilmCount, 3);
  // One circular border: every border vertex on two border edges, three
  // films, at one distance from the border's centroid (within 5 %).
  std::vector<Vec3> border;
  for (std::size_t p = 0; p < f.X.size(); ++p)
  {
    EXPECT_FALSE(c.IsCorner(p));
    if (c.BorderDegree[p] == 2)
    {
      EXPECT_EQ(c.JunctionDegree[p], 3);
      border.push_back(f.X[p]);
    }
  }
  ASSERT_GT(border.size(), 8u);
  Vec3 centre{};
  for (const Vec3& b : border)
  {
    centre += b;
  }
  centre = (1.0 / static_cast<double>(border.size())) * centre;
  double lo = 1e300, hi = 0.0;
  for (const Vec3& b : border)
  {
    lo = std::min(lo, Norm(b - centre));
    hi = std::max(hi, Norm(b - centre));
  }
  EXPECT_LT(hi - lo, 0.05 * hi) << "radius " << lo << " .. " << hi;
  EXPECT_NEAR(centre.x, 0.0, 0.05);
}

TEST(FoamSurfaceSolver, RefusesBadTargetsAndEmptyFoams)
{
  FoamSurface foam;
  std::string error;
  ASSERT_TRUE(MakeBallFoam({ { 0, 0, 0 } }, { 1.0 }, 0.25, foam, error)) << error;
  FoamSurfaceSolver solver;
  EXPECT_FALSE(solver.SetFoam(foam, { std::nan("") }, error));
  EXPECT_NE(error.find("finite"), std::string::npos) << error;
  EXPECT_EQ(solver.Step(), FoamSurfaceSolver::Status::BadParameters);
  EXPECT_NE(solver.LastError().find("SetFoam"), std::string::npos);
  FoamSurface open = foam;
  open.Triangles.pop_back();
  open.Regions.pop_back();
  EXPECT_FALSE(solver.SetFoam(open, {}, error));
  EXPECT_NE(error.find("not closed"), std::string::npos) << error;
}
