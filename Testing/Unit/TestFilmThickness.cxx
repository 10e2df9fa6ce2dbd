/**
 * @file TestFilmThickness.cxx
 * @brief The film thickness of 3D bubbles (FilmThickness.h, METHOD.md
 * section 10, issue 22): a still sphere keeps a uniform film, gravity thins
 * the top and thickens the bottom monotonically in height, a stretched film
 * thins by its area ratio, the liquid is conserved through drainage and
 * remeshing (splits, collapses, flips, relaxation), the floor holds, and
 * bad parameters are refused.
 */
#include "FilmThickness.h"
#include "SurfaceSolver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

using namespace bubbleflow;

namespace
{
std::string Sci(double v)
{
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", v);
  return buf;
}

/// The film on (it is off by default).
FilmParameters On()
{
  FilmParameters f;
  f.Enabled = true;
  return f;
}

SolverParameters Physics(double dt, double attenuation, bool remesh)
{
  SolverParameters p;
  p.SurfaceTension = 1.0;
  p.Attenuation = attenuation;
  p.TimeStep = dt;
  p.Remesh = remesh;
  p.DrivingStrength = 0.0;
  return p;
}

double MaxRelativeDeviation(const std::vector<double>& h, double h0)
{
  double worst = 0.0;
  for (double v : h)
  {
    worst = std::max(worst, std::abs(v - h0) / h0);
  }
  return worst;
}

/// An icosphere settled into the discrete equilibrium of its connectivity
/// (the mesh creeps there from the exact sphere: SurfaceSolver's
/// SphereAtRestStaysASphere), velocities kept.
SurfaceMesh SettledSphere(int frequency, bool remesh, int steps = 20000)
{
  SurfaceSolver s;
  s.SetFilmParameters(On());
  s.SetParameters(Physics(0.01, 4.0, remesh));
  FilmParameters off;
  off.Enabled = false;
  s.SetFilmParameters(off);
  std::string error;
  EXPECT_TRUE(s.SetSurface(MakeIcosphere({}, 1.0, frequency), {}, error)) << error;
  for (int k = 0; k < steps; ++k)
  {
    EXPECT_EQ(s.Step(), SurfaceSolver::Status::Ok) << s.LastError();
  }
  return s.Surface();
}

/// Forcing in the l = 2 shape that keeps the bubble stretching between a
/// cigar and a disk (as BenchSurfaceFlow's Wobble): splits, collapses and
/// flips every few steps.
class Wobble : public SurfaceDrive
{
public:
  explicit Wobble(double amplitude)
    : Amplitude(amplitude)
  {
  }
  void Acceleration(const Vec3* x, const Vec3* n, std::size_t count, double t, Vec3* out) const override
  {
    const double c = this->Amplitude * std::cos(2.0 * 3.14159265358979 * t / 4.0);
    for (std::size_t i = 0; i < count; ++i)
    {
      const double r2 = Dot(x[i], x[i]);
      const double u2 = r2 > 0.0 ? x[i].z * x[i].z / r2 : 0.0;
      out[i] = (c * 0.5 * (3.0 * u2 - 1.0)) * n[i];
    }
  }

private:
  double Amplitude;
};

/// Mean thickness in `bins` slabs of height z over [-1, 1].
std::vector<double> ThicknessByHeight(const SurfaceSolver& s, int bins)
{
  const std::vector<double> h = s.FilmThickness();
  const std::vector<double> a = VertexAreas(s.Surface());
  std::vector<double> sum(static_cast<std::size_t>(bins), 0.0), area(static_cast<std::size_t>(bins), 0.0);
  for (std::size_t v = 0; v < h.size(); ++v)
  {
    const double z = s.Surface().X[v].z;
    const int b = std::clamp(static_cast<int>((z + 1.0) / 2.0 * bins), 0, bins - 1);
    sum[static_cast<std::size_t>(b)] += h[v] * a[v];
    area[static_cast<std::size_t>(b)] += a[v];
  }
  for (int b = 0; b < bins; ++b)
  {
    sum[static_cast<std::size_t>(b)] /= area[static_cast<std::size_t>(b)];
  }
  return sum;
}
} // namespace

TEST(FilmThickness, ParametersAreValidated)
{
  std::string error;
  FilmParameters p = On();
  EXPECT_TRUE(ValidateFilmParameters(p, error)) << error;
  for (double bad : { -1.0, 0.0, std::numeric_limits<double>::quiet_NaN(), HUGE_VAL })
  {
    FilmParameters q = On();
    q.InitialThickness = bad;
    error.clear();
    EXPECT_FALSE(ValidateFilmParameters(q, error)) << bad;
    EXPECT_NE(error.find("InitialThickness"), std::string::npos) << error;
  }
  FilmParameters q = On();
  q.Gravity = { 0.0, std::numeric_limits<double>::quiet_NaN(), -1.0 };
  EXPECT_FALSE(ValidateFilmParameters(q, error));
  EXPECT_NE(error.find("Gravity"), std::string::npos) << error;
  q = On();
  q.DrainageRate = -1.0;
  EXPECT_FALSE(ValidateFilmParameters(q, error));
  q = On();
  q.InitialThicknessGradient = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(ValidateFilmParameters(q, error));
  for (double bad : { -0.5, std::numeric_limits<double>::quiet_NaN() })
  {
    q = On();
    q.Diffusion = bad;
    EXPECT_FALSE(ValidateFilmParameters(q, error)) << bad;
    EXPECT_NE(error.find("Diffusion"), std::string::npos) << error;
  }

  // The solver refuses to step with them, and a thickness of the wrong length.
  SurfaceSolver s;
  s.SetFilmParameters(On());
  s.SetParameters(Physics(0.01, 4.0, true));
  ASSERT_TRUE(s.SetSurface(MakeIcosphere({}, 1.0, 4), {}, error)) << error;
  FilmParameters nan = On();
  nan.InitialThickness = std::numeric_limits<double>::quiet_NaN();
  s.SetFilmParameters(nan);
  EXPECT_EQ(s.Step(), SurfaceSolver::Status::BadParameters);
  EXPECT_NE(s.LastError().find("InitialThickness"), std::string::npos) << s.LastError();
  s.SetFilmParameters(On());
  EXPECT_FALSE(s.SetFilmThickness(std::vector<double>(s.Surface().X.size() - 1, 500.0), error));
  EXPECT_NE(error.find("one per point"), std::string::npos) << error;
  std::vector<double> h(s.Surface().X.size(), 500.0);
  h[3] = -1.0;
  EXPECT_FALSE(s.SetFilmThickness(h, error));
  h[3] = 500.0;
  EXPECT_TRUE(s.SetFilmThickness(h, error)) << error;
  EXPECT_EQ(s.Step(), SurfaceSolver::Status::Ok) << s.LastError();
}

TEST(FilmThickness, InitialFilmAndItsGradient)
{
  const SurfaceMesh m = MakeIcosphere({ 0.0, 0.0, 5.0 }, 2.0, 8);
  FilmParameters p = On();
  const std::vector<double> liquid = InitialFilmLiquid(m, p);
  const std::vector<double> a = VertexAreas(m);
  EXPECT_LT(MaxRelativeDeviation(FilmThicknessFromLiquid(liquid, a), 500.0), 1e-14);
  EXPECT_NEAR(TotalLiquid(liquid) / (500.0 * SurfaceArea(m)), 1.0, 1e-14);
  // 100 nm per unit of height along -Gravity, from the bubble's mid-height
  // (z = 5): 300 nm at the bottom, 700 at the top.
  p.Gravity = { 0.0, 0.0, -9.8 };
  p.InitialThicknessGradient = 100.0;
  const std::vector<double> h = FilmThicknessFromLiquid(InitialFilmLiquid(m, p), a);
  for (std::size_t v = 0; v < h.size(); ++v)
  {
    EXPECT_NEAR(h[v], 500.0 + 100.0 * (m.X[v].z - 5.0), 1e-9);
  }
  // A steep gradient stops at the floor.
  p.InitialThicknessGradient = 1000.0;
  const std::vector<double> steep = FilmThicknessFromLiquid(InitialFilmLiquid(m, p), a);
  EXPECT_NEAR(*std::min_element(steep.begin(), steep.end()), FilmFloorThickness, 1e-9);
}

TEST(FilmThickness, StretchedFilmThinsByItsAreaRatio)
{
  // A uniform scaling by s: every lumped area grows by s^2 exactly.
  SurfaceMesh m = MakeIcosphere({}, 1.0, 10);
  const std::vector<double> liquid = InitialFilmLiquid(m, On());
  for (double s : { 0.5, 1.7, 3.0 })
  {
    SurfaceMesh scaled = m;
    for (Vec3& x : scaled.X)
    {
      x = s * x;
    }
    const double worst = MaxRelativeDeviation(FilmThicknessFromLiquid(liquid, VertexAreas(scaled)), 500.0 / (s * s));
    EXPECT_LT(worst, 1e-12) << "s = " << s;
  }
  // Through the solver: a bubble inflated to 8 times its volume (twice its
  // radius) with remeshing keeping the edges near their length (thousands of
  // splits): the film thins to a quarter, uniformly.
  SurfaceSolver s;
  s.SetFilmParameters(On());
  SolverParameters p = Physics(0.02, 4.0, true);
  p.AreaRampTime = 4.0;
  s.SetParameters(p);
  std::string error;
  ASSERT_TRUE(s.SetSurface(m, { 8.0 * ComponentVolumes(m)[0] }, error)) << error;
  const double L0 = s.LiquidVolume();
  std::size_t splits = 0;
  for (int k = 0; k < 400; ++k)
  {
    ASSERT_EQ(s.Step(), SurfaceSolver::Status::Ok) << s.LastError();
    splits += s.LastRemesh().Splits;
  }
  const double ratio = SurfaceArea(s.Surface()) / SurfaceArea(m);
  const std::vector<double> h = s.FilmThickness();
  const double worst = MaxRelativeDeviation(h, 500.0 / ratio);
  RecordProperty("area_ratio", Sci(ratio));
  RecordProperty("splits", std::to_string(splits));
  RecordProperty("worst_thickness_deviation", Sci(worst));
  RecordProperty("liquid_error", Sci(s.LiquidVolume() / L0 - 1.0));
  EXPECT_NEAR(ratio, 4.0, 0.05);
  EXPECT_GT(splits, 1000u);
  double rms = 0.0;
  const std::vector<double> a = VertexAreas(s.Surface());
  for (std::size_t v = 0; v < h.size(); ++v)
  {
    rms += a[v] * std::pow(h[v] * ratio / 500.0 - 1.0, 2.0);
  }
  rms = std::sqrt(rms / SurfaceArea(s.Surface()));
  RecordProperty("rms_thickness_deviation", Sci(rms));
  // The mean is exact; the spread is what 1830 splits and their relaxation
  // leave while this bubble quadruples its area in 4 time units (measured:
  // worst 0.022, RMS 0.0053; before relaxed vertices kept their thickness
  // and the flow's tangential drift stopped counting as stretching: worst
  // 1.04, RMS 0.27).
  EXPECT_NEAR(TotalLiquid(s.FilmLiquid()) / SurfaceArea(s.Surface()), 500.0 / ratio, 1e-9 * 500.0);
  EXPECT_LT(rms, 0.02);
  EXPECT_LT(worst, 0.08);
  EXPECT_LT(std::abs(s.LiquidVolume() / L0 - 1.0), 1e-12);
}

/// Pulls the poles out and the equator in (l = 2): a sphere becomes a cigar.
class PullPoles : public SurfaceDrive
{
public:
  void Acceleration(const Vec3* x, const Vec3* n, std::size_t count, double, Vec3* out) const override
  {
    for (std::size_t i = 0; i < count; ++i)
    {
      const double r2 = Dot(x[i], x[i]);
      const double u2 = r2 > 0.0 ? x[i].z * x[i].z / r2 : 0.0;
      out[i] = (1.5 * (3.0 * u2 - 1.0)) * n[i];
    }
  }
};

// A film stretched where the bubble grows thins there: a sphere pulled into
// a cigar stretches its film at the poles and gathers it at the waist.
TEST(FilmThickness, LocalStretchThinsWhereTheFilmGrows)
{
  SurfaceSolver s;
  s.SetFilmParameters(On());
  SolverParameters p = Physics(0.02, 4.0, true);
  p.DrivingStrength = 1.0;
  s.SetParameters(p);
  const PullPoles pull;
  s.SetDrive(&pull);
  std::string error;
  ASSERT_TRUE(s.SetSurface(MakeIcosphere({}, 1.0, 12), {}, error)) << error;
  const double L0 = s.LiquidVolume();
  for (int k = 0; k < 100; ++k)
  {
    ASSERT_EQ(s.Step(), SurfaceSolver::Status::Ok) << s.LastError();
  }
  const std::vector<double> h = s.FilmThickness();
  const std::vector<double> a = VertexAreas(s.Surface());
  double hPole = 0.0, aPole = 0.0, hWaist = 0.0, aWaist = 0.0, zmax = 0.0, rmax = 0.0;
  for (std::size_t v = 0; v < h.size(); ++v)
  {
    const Vec3& x = s.Surface().X[v];
    zmax = std::max(zmax, std::abs(x.z));
    rmax = std::max(rmax, std::hypot(x.x, x.y));
  }
  for (std::size_t v = 0; v < h.size(); ++v)
  {
    const Vec3& x = s.Surface().X[v];
    if (std::abs(x.z) > 0.8 * zmax)
    {
      hPole += h[v] * a[v];
      aPole += a[v];
    }
    else if (std::abs(x.z) < 0.2 * zmax)
    {
      hWaist += h[v] * a[v];
      aWaist += a[v];
    }
  }
  hPole /= aPole;
  hWaist /= aWaist;
  RecordProperty("aspect", Sci(zmax / rmax));
  RecordProperty("mean_h_poles", Sci(hPole));
  RecordProperty("mean_h_waist", Sci(hWaist));
  EXPECT_GT(zmax / rmax, 1.3); // a cigar
  EXPECT_LT(hPole, 0.95 * 500.0);
  EXPECT_GT(hWaist, 500.0);
  EXPECT_LT(std::abs(s.LiquidVolume() / L0 - 1.0), 1e-12);
}

// Stretching, like drainage, stops at the black film's floor: a 30 nm film
// pulled into the same cigar would be about 5 nm at the poles; it stays at
// the floor (to the few per cent the bubble's rescale to its exact liquid
// moves it), the liquid exact.
TEST(FilmThickness, StretchingStopsAtTheFloor)
{
  SurfaceSolver s;
  FilmParameters f = On();
  f.InitialThickness = 30.0;
  s.SetFilmParameters(f);
  SolverParameters p = Physics(0.02, 4.0, true);
  p.DrivingStrength = 1.0;
  s.SetParameters(p);
  const PullPoles pull;
  s.SetDrive(&pull);
  std::string error;
  ASSERT_TRUE(s.SetSurface(MakeIcosphere({}, 1.0, 12), {}, error)) << error;
  const double L0 = s.LiquidVolume();
  for (int k = 0; k < 100; ++k)
  {
    ASSERT_EQ(s.Step(), SurfaceSolver::Status::Ok) << s.LastError();
  }
  const std::vector<double> h = s.FilmThickness();
  const double thinnest = *std::min_element(h.begin(), h.end());
  RecordProperty("thinnest", Sci(thinnest));
  EXPECT_GT(thinnest, 0.9 * FilmFloorThickness);
  EXPECT_LT(thinnest, 1.1 * FilmFloorThickness); // it did reach the floor
  EXPECT_LT(std::abs(s.LiquidVolume() / L0 - 1.0), 1e-12);
}

// Diffusion against theory: on a sphere of radius R an l-th spherical
// harmonic of the thickness decays as exp(-D l (l + 1) t / R^2). Measured
// by projecting h onto z (l = 1) and onto P2(z) (l = 2) on a still sphere;
// the liquid is exact throughout.
TEST(FilmThickness, DiffusionDecaysSphericalHarmonicsAtTheirRates)
{
  const double R = 1.0, D = 0.05, T = 5.0;
  const SurfaceMesh sphere = SettledSphere(12, false, 5000);
  for (int l : { 1, 2 })
  {
    SurfaceSolver s;
    FilmParameters f = On();
    f.Diffusion = D;
    s.SetFilmParameters(f);
    s.SetParameters(Physics(0.01, 4.0, false));
    std::string error;
    ASSERT_TRUE(s.SetSurface(sphere, {}, error)) << error;
    auto shape = [l](const Vec3& x) {
      const double u = x.z / Norm(x);
      return l == 1 ? u : 0.5 * (3.0 * u * u - 1.0);
    };
    // h = 500 + 100 Y_l
    std::vector<double> h0(s.Surface().X.size());
    for (std::size_t v = 0; v < h0.size(); ++v)
    {
      h0[v] = 500.0 + 100.0 * shape(s.Surface().X[v]);
    }
    ASSERT_TRUE(s.SetFilmThickness(h0, error)) << error;
    auto amplitude = [&]() {
      const std::vector<double> h = s.FilmThickness();
      const std::vector<double> a = VertexAreas(s.Surface());
      double num = 0.0, den = 0.0;
      for (std::size_t v = 0; v < h.size(); ++v)
      {
        const double y = shape(s.Surface().X[v]);
        num += a[v] * (h[v] - 500.0) * y;
        den += a[v] * y * y;
      }
      return num / den;
    };
    const double a0 = amplitude(), L0 = s.LiquidVolume();
    const int steps = static_cast<int>(std::lround(T / 0.01));
    for (int k = 0; k < steps; ++k)
    {
      ASSERT_EQ(s.Step(), SurfaceSolver::Status::Ok) << s.LastError();
    }
    const double measured = amplitude() / a0, theory = std::exp(-D * l * (l + 1) * T / (R * R));
    RecordProperty(l == 1 ? "decay_l1" : "decay_l2", Sci(measured));
    RecordProperty(l == 1 ? "theory_l1" : "theory_l2", Sci(theory));
    // measured 0.6064 / 0.6065 (l = 1) and 0.2235 / 0.2231 (l = 2)
    EXPECT_NEAR(measured, theory, 0.005 * theory) << "l = " << l;
    EXPECT_LT(std::abs(s.LiquidVolume() / L0 - 1.0), 1e-12);
  }
}

/// The same push everywhere: the bubble translates without deforming.
class PushAlongX : public SurfaceDrive
{
public:
  void Acceleration(const Vec3*, const Vec3*, std::size_t count, double, Vec3* out) const override
  {
    for (std::size_t i = 0; i < count; ++i)
    {
      out[i] = { 1.0, 0.0, 0.0 };
    }
  }
};

// A bubble that moves carries its film: no side is stretched.
TEST(FilmThickness, TranslatingBubbleKeepsItsFilm)
{
  SurfaceSolver s;
  s.SetFilmParameters(On());
  SolverParameters p = Physics(0.02, 0.5, true);
  p.DrivingStrength = 1.0;
  p.NormalForceOnly = false;
  s.SetParameters(p);
  const PushAlongX push;
  s.SetDrive(&push);
  std::string error;
  ASSERT_TRUE(s.SetSurface(SettledSphere(8, true), {}, error)) << error;
  for (int k = 0; k < 200; ++k)
  {
    ASSERT_EQ(s.Step(), SurfaceSolver::Status::Ok) << s.LastError();
  }
  double cx = 0.0;
  for (const Vec3& x : s.Surface().X)
  {
    cx += x.x / static_cast<double>(s.Surface().X.size());
  }
  const double worst = MaxRelativeDeviation(s.FilmThickness(), 500.0);
  RecordProperty("moved", Sci(cx));
  RecordProperty("worst", Sci(worst));
  EXPECT_GT(cx, 1.0); // moved by more than its radius
  EXPECT_LT(worst, 1e-3);
}

TEST(FilmThickness, StillSphereKeepsAUniformFilm)
{
  for (bool remesh : { false, true })
  {
    SurfaceSolver s;
    s.SetFilmParameters(On());
    s.SetParameters(Physics(0.01, 4.0, remesh));
    std::string error;
    ASSERT_TRUE(s.SetSurface(SettledSphere(8, remesh), {}, error)) << error;
    double worst = 0.0;
    for (int k = 0; k < 2000; ++k)
    {
      ASSERT_EQ(s.Step(), SurfaceSolver::Status::Ok) << s.LastError();
      if (k % 100 == 99)
      {
        worst = std::max(worst, MaxRelativeDeviation(s.FilmThickness(), 500.0));
      }
    }
    RecordProperty(remesh ? "worst_remeshed" : "worst", Sci(worst));
    // The icosphere's vertices keep creeping along the sphere (slow
    // tangential modes: 2.4e-5 of their area in 2000 steps after 20000
    // settling steps) and relaxation slides them: neither is the film's own
    // motion, so the thickness stays (measured 4.8e-8 without remeshing,
    // 5.8e-9 with it: the exp(-H d_n) of a sphere's discrete curvature).
    EXPECT_LT(worst, 1e-6) << (remesh ? "remeshed" : "not remeshed");
  }
}

TEST(FilmThickness, GravityDrainsTheTopIntoTheBottom)
{
  SurfaceSolver s;
  s.SetFilmParameters(On());
  s.SetParameters(Physics(0.01, 4.0, true));
  FilmParameters f = On();
  f.Gravity = { 0.0, 0.0, -1.0 };
  f.DrainageRate = 1.0;
  s.SetFilmParameters(f);
  std::string error;
  ASSERT_TRUE(s.SetSurface(SettledSphere(12, true), {}, error)) << error;
  const double L0 = s.LiquidVolume();
  for (int k = 0; k < 2000; ++k)
  {
    ASSERT_EQ(s.Step(), SurfaceSolver::Status::Ok) << s.LastError();
  }
  const std::vector<double> bands = ThicknessByHeight(s, 10);
  std::string profile;
  for (double b : bands)
  {
    profile += Sci(b) + " ";
  }
  RecordProperty("profile_bottom_to_top", profile);
  RecordProperty("liquid_error", Sci(s.LiquidVolume() / L0 - 1.0));
  for (std::size_t b = 1; b < bands.size(); ++b)
  {
    EXPECT_LT(bands[b], bands[b - 1]) << "band " << b << ": " << profile;
  }
  EXPECT_LT(bands.back(), 0.5 * 500.0);
  EXPECT_GT(bands.front(), 1.5 * 500.0);
  EXPECT_LT(std::abs(s.LiquidVolume() / L0 - 1.0), 1e-12);
  // Point by point too, away from the poles' few vertices: thinner higher up.
  const std::vector<double> h = s.FilmThickness();
  double worstInversion = 0.0;
  for (std::size_t v = 0; v < h.size(); ++v)
  {
    for (std::size_t w = v + 1; w < h.size(); w += 7)
    {
      const double dz = s.Surface().X[w].z - s.Surface().X[v].z;
      if (dz > 0.2 && h[w] > h[v])
      {
        worstInversion = std::max(worstInversion, (h[w] - h[v]) / h[v]);
      }
    }
  }
  RecordProperty("worst_inversion", Sci(worstInversion));
  EXPECT_EQ(worstInversion, 0.0);
}

TEST(FilmThickness, LiquidIsConservedThroughRemeshing)
{
  // A wobbling bubble under gravity: splits, collapses and flips every few
  // steps, drainage every step.
  const double R = 1.0;
  SurfaceSolver s;
  s.SetFilmParameters(On());
  SolverParameters p = Physics(0.01, 2.0, true);
  p.DrivingStrength = 1.0;
  const SurfaceMesh start = MakeIcosphere({}, R, 10);
  p.EdgeLength = 0.8 * MeanEdgeLength(start);
  s.SetParameters(p);
  const Wobble wobble(3.0 * R);
  s.SetDrive(&wobble);
  FilmParameters f = On();
  f.Gravity = { 0.3, 0.0, -1.0 };
  s.SetFilmParameters(f);
  std::string error;
  ASSERT_TRUE(s.SetSurface(start, {}, error)) << error;
  const double L0 = s.LiquidVolume();
  double worst = 0.0, thinnest = HUGE_VAL;
  RemeshStats total;
  for (int k = 0; k < 1200; ++k)
  {
    ASSERT_EQ(s.Step(), SurfaceSolver::Status::Ok) << s.LastError();
    ASSERT_LT(s.Surface().X.size(), 20000u) << "the wobble wrinkled the bubble at step " << k;
    total.Splits += s.LastRemesh().Splits;
    total.Collapses += s.LastRemesh().Collapses;
    total.Flips += s.LastRemesh().Flips;
    worst = std::max(worst, std::abs(s.LiquidVolume() / L0 - 1.0));
    const std::vector<double> h = s.FilmThickness();
    thinnest = std::min(thinnest, *std::min_element(h.begin(), h.end()));
  }
  RecordProperty("worst_liquid_error", Sci(worst));
  RecordProperty("splits", std::to_string(total.Splits));
  RecordProperty("collapses", std::to_string(total.Collapses));
  RecordProperty("flips", std::to_string(total.Flips));
  RecordProperty("thinnest", Sci(thinnest));
  EXPECT_GT(total.Splits, 100u);
  EXPECT_GT(total.Collapses, 100u);
  EXPECT_GT(total.Flips, 100u);
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(thinnest, 0.0);
}

TEST(FilmThickness, RemeshingCarriesTheThickness)
{
  // A pass that splits nearly every edge (target 0.6 of the mean), then
  // collapses, flips and relaxes, carrying a thickness as it carries the
  // velocities: a uniform film stays exactly uniform, a linear one stays
  // linear but for the relaxation's slide (less than 0.3 edge lengths of
  // the gradient). The liquid is the solver's to keep (its next step
  // rescales each bubble: LiquidIsConservedThroughRemeshing).
  for (double slope : { 0.0, 100.0 })
  {
    SurfaceMesh m = MakeIcosphere({}, 1.0, 8);
    HalfedgeTopology t;
    std::string error;
    ASSERT_TRUE(BuildHalfedgeTopology(m, t, error)) << error;
    std::vector<double> h(m.X.size());
    for (std::size_t v = 0; v < h.size(); ++v)
    {
      h[v] = 500.0 + slope * m.X[v].z;
    }
    const double L = 0.6 * MeanEdgeLength(m);
    const RemeshStats stats = RemeshSurface(m, t, L, 1, &h);
    ASSERT_EQ(h.size(), m.X.size());
    EXPECT_GT(stats.Splits, 1000u);
    double worst = 0.0;
    for (std::size_t v = 0; v < h.size(); ++v)
    {
      worst = std::max(worst, std::abs(h[v] - (500.0 + slope * m.X[v].z)));
    }
    RecordProperty(slope == 0.0 ? "uniform_worst_nm" : "linear_worst_nm", Sci(worst));
    if (slope == 0.0)
    {
      EXPECT_LT(worst, 1e-12);
    }
    else
    {
      EXPECT_LT(worst, 0.3 * L * slope);
    }
  }
}

TEST(FilmThickness, FloorHoldsUnderStrongGravity)
{
  SurfaceSolver s;
  s.SetFilmParameters(On());
  s.SetParameters(Physics(0.01, 4.0, true));
  FilmParameters f = On();
  f.Gravity = { 0.0, 0.0, -50.0 };
  f.DrainageRate = 2.0;
  s.SetFilmParameters(f);
  std::string error;
  ASSERT_TRUE(s.SetSurface(MakeIcosphere({}, 1.0, 10), {}, error)) << error;
  const double L0 = s.LiquidVolume();
  double worst = 0.0, thinnest = HUGE_VAL;
  for (int k = 0; k < 3000; ++k)
  {
    ASSERT_EQ(s.Step(), SurfaceSolver::Status::Ok) << s.LastError();
    worst = std::max(worst, std::abs(s.LiquidVolume() / L0 - 1.0));
    if (k % 10 == 9)
    {
      const std::vector<double> h = s.FilmThickness();
      thinnest = std::min(thinnest, *std::min_element(h.begin(), h.end()));
    }
  }
  const std::vector<double> h = s.FilmThickness();
  const std::size_t atFloor = static_cast<std::size_t>(
    std::count_if(h.begin(), h.end(), [](double v) { return v < 1.01 * FilmFloorThickness; }));
  RecordProperty("thinnest", Sci(thinnest));
  RecordProperty("at_floor", std::to_string(atFloor) + " of " + std::to_string(h.size()));
  RecordProperty("worst_liquid_error", Sci(worst));
  EXPECT_GT(atFloor, h.size() / 4);
  // Held at the floor to the per-step rescale that keeps the liquid exact
  // (measured 9.99997 nm).
  EXPECT_GE(thinnest, FilmFloorThickness * (1.0 - 1e-4));
  EXPECT_LT(worst, 1e-9);
}

TEST(FilmThickness, OffMeansNoFilm)
{
  SurfaceSolver s;
  s.SetFilmParameters(On());
  s.SetParameters(Physics(0.01, 4.0, true));
  FilmParameters off;
  off.Enabled = false;
  s.SetFilmParameters(off);
  std::string error;
  ASSERT_TRUE(s.SetSurface(MakeIcosphere({}, 1.0, 4), {}, error)) << error;
  ASSERT_EQ(s.Step(), SurfaceSolver::Status::Ok);
  EXPECT_TRUE(s.FilmLiquid().empty());
  EXPECT_TRUE(s.FilmThickness().empty());
  EXPECT_EQ(s.LiquidVolume(), 0.0);
}
