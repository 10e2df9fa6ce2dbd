/**
 * @file TestSurfaceSolver.cxx
 * @brief The 3D bubble solver against the theory of METHOD.md section 7:
 * a sphere at rest and its Laplace correction 2 sigma dt^2 / R, the l = 2
 * and l = 3 oscillation frequencies omega_l^2 = sigma (l - 1)(l + 2) / R^2
 * with and without remeshing, damping, exact volume through remeshing, an
 * ellipsoid relaxing to a sphere, separate bubbles, a large time step, the
 * drive hook, and the guards (issue 12, sections 2 and 5).
 */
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
constexpr double Pi = 3.14159265358979323846;

std::string Sci(double v)
{
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", v);
  return buf;
}

double Legendre(int l, double c)
{
  return l == 2 ? 0.5 * (3.0 * c * c - 1.0) : 0.5 * (5.0 * c * c * c - 3.0 * c);
}

Vec3 MassCentroid(const SurfaceMesh& m)
{
  const std::vector<double> mass = VertexAreas(m);
  Vec3 c{};
  double total = 0.0;
  for (std::size_t i = 0; i < m.X.size(); ++i)
  {
    c += mass[i] * m.X[i];
    total += mass[i];
  }
  return (1.0 / total) * c;
}

/// Coefficient of P_l(cos theta) in r(theta) - mean r, about the centroid.
double ModeCoefficient(const SurfaceMesh& m, int l)
{
  const std::vector<double> mass = VertexAreas(m);
  const Vec3 c = MassCentroid(m);
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < m.X.size(); ++i)
  {
    const Vec3 d = m.X[i] - c;
    const double r = Norm(d), p = Legendre(l, d.z / r);
    num += mass[i] * r * p;
    den += mass[i] * p * p;
  }
  return num / den;
}

/// Relative spread (max - min) / mean of the vertex distances to the centroid.
double RadiusSpread(const SurfaceMesh& m, double* meanRadius = nullptr)
{
  const Vec3 c = MassCentroid(m);
  double lo = 1e300, hi = 0.0, mean = 0.0;
  for (const Vec3& p : m.X)
  {
    const double r = Norm(p - c);
    lo = std::min(lo, r);
    hi = std::max(hi, r);
    mean += r / static_cast<double>(m.X.size());
  }
  if (meanRadius)
  {
    *meanRadius = mean;
  }
  return (hi - lo) / mean;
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

struct Oscillation
{
  double Period{ 0.0 };
  double DecayRate{ 0.0 }; ///< fitted rate of |a| at the extrema
  double WorstVolumeError{ 0.0 };
  std::size_t RemeshOps{ 0 };
};

/// Perturbs a unit sphere by eps P_l and measures the mode's period from its
/// zero crossings and its decay from the extrema.
Oscillation MeasureMode(
  int l, int frequency, double dt, double attenuation, bool remesh, int halfPeriods, double edgeFactor = 0.0)
{
  SurfaceMesh m = MakeIcosphere({}, 1.0, frequency);
  const double base = ModeCoefficient(m, l);
  const double eps = 5e-3;
  for (Vec3& p : m.X)
  {
    p = (1.0 + eps * Legendre(l, p.z / Norm(p))) * p;
  }
  SurfaceSolver s;
  SolverParameters p = Physics(dt, attenuation, remesh);
  p.EdgeLength = edgeFactor * MeanEdgeLength(m);
  s.SetParameters(p);
  std::string error;
  EXPECT_TRUE(s.SetSurface(m, {}, error)) << error;
  const double V0 = s.Volumes()[0];
  Oscillation out;
  std::vector<double> crossings, peakT, peakA;
  double prev = ModeCoefficient(s.Surface(), l) - base, prevPrev = prev, prevT = 0.0;
  const double omega = std::sqrt((l - 1.0) * (l + 2.0));
  const int maxSteps = static_cast<int>((halfPeriods + 1) * Pi / omega / dt) + 10;
  for (int k = 0; k < maxSteps && static_cast<int>(crossings.size()) < halfPeriods + 1; ++k)
  {
    EXPECT_EQ(s.Step(), SurfaceSolver::Status::Ok) << s.LastError();
    out.WorstVolumeError = std::max(out.WorstVolumeError, std::abs(s.Volumes()[0] / V0 - 1.0));
    out.RemeshOps += s.LastRemesh().Splits + s.LastRemesh().Collapses + s.LastRemesh().Flips;
    const double a = ModeCoefficient(s.Surface(), l) - base, t = s.Time();
    if ((a > 0.0) != (prev > 0.0))
    {
      crossings.push_back(prevT + (t - prevT) * prev / (prev - a));
    }
    if (std::abs(prev) > std::abs(a) && std::abs(prev) > std::abs(prevPrev))
    {
      // Parabola through the three samples around the extremum.
      const double den = prevPrev - 2.0 * prev + a;
      const double off = den != 0.0 ? 0.5 * (prevPrev - a) / den : 0.0;
      peakT.push_back(prevT + off * dt);
      peakA.push_back(std::abs(prev - 0.25 * (prevPrev - a) * off));
    }
    prevPrev = prev;
    prev = a;
    prevT = t;
  }
  if (crossings.size() >= 2)
  {
    out.Period = 2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  }
  if (peakA.size() >= 2)
  {
    out.DecayRate = -std::log(peakA.back() / peakA.front()) / (peakT.back() - peakT.front());
  }
  return out;
}
} // namespace


TEST(SurfaceSolver, SphereAtRestStaysASphere)
{
  // Remeshing off (the remeshed sphere is the next test), 362 vertices. The
  // icosphere's points lie on the sphere, but its discrete equilibrium
  // (least area at this volume for this connectivity) differs from it by
  // O(h^2): the mesh creeps into it (mean radius -5e-5 R, time constant
  // about 20 time units). The drift is measured over the 10^4 steps after
  // 5000 settling steps.
  const double R = 1.0, dt = 0.01;
  SurfaceSolver s;
  s.SetParameters(Physics(dt, 4.0, false));
  std::string error;
  ASSERT_TRUE(s.SetSurface(MakeIcosphere({}, R, 6), {}, error)) << error;
  const double V0 = s.Volumes()[0];
  double r0 = 0.0, rSettled = 0.0, rEnd = 0.0, worstVolume = 0.0;
  RadiusSpread(s.Surface(), &r0);
  for (int k = 1; k <= 15000; ++k)
  {
    ASSERT_EQ(s.Step(), SurfaceSolver::Status::Ok) << s.LastError();
    worstVolume = std::max(worstVolume, std::abs(s.Volumes()[0] / V0 - 1.0));
    if (k == 5000)
    {
      RadiusSpread(s.Surface(), &rSettled);
    }
  }
  const double spread = RadiusSpread(s.Surface(), &rEnd);
  RecordProperty("settling", Sci((rSettled - r0) / R));
  RecordProperty("drift", Sci((rEnd - rSettled) / R));
  RecordProperty("spread", Sci(spread));
  EXPECT_LT(std::abs(rEnd - rSettled), 1e-6 * R);
  EXPECT_LT(std::abs(rSettled - r0), 1e-3 * R);
  EXPECT_LT(spread, 0.01);
  EXPECT_LT(worstVolume, 1e-9);
  // Laplace: tension shrinks the sphere by 2 sigma dt^2 / R per step, the
  // correction pushes it back. Discretisation: the polyhedron's dArea/dV is
  // 2/R to O(h^2) (about 0.5 % at this mesh); the implicit solve shrinks by
  // 1 / (1 + O(dt^2 sigma / h^2)) of the explicit step (1e-3 here).
  const double RV = std::cbrt(3.0 * V0 / (4.0 * Pi));
  const double laplace = 2.0 * 1.0 * dt * dt / RV;
  RecordProperty("correction_over_laplace", Sci(s.LastCorrections()[0] / laplace));
  EXPECT_NEAR(s.LastCorrections()[0] / laplace, 1.0, 0.01);
}

TEST(SurfaceSolver, SphereAtRestWithRemeshing)
{
  const double R = 1.0;
  SurfaceSolver s;
  s.SetParameters(Physics(0.01, 4.0, true));
  std::string error;
  ASSERT_TRUE(s.SetSurface(MakeIcosphere({}, R, 8), {}, error)) << error;
  const double V0 = s.Volumes()[0];
  double r0 = 0.0, rEnd = 0.0, worstVolume = 0.0;
  RadiusSpread(s.Surface(), &r0);
  for (int k = 1; k <= 2000; ++k)
  {
    ASSERT_EQ(s.Step(), SurfaceSolver::Status::Ok) << s.LastError();
    worstVolume = std::max(worstVolume, std::abs(s.Volumes()[0] / V0 - 1.0));
  }
  const double spread = RadiusSpread(s.Surface(), &rEnd);
  RecordProperty("radius_change", Sci((rEnd - r0) / R));
  RecordProperty("spread", Sci(spread));
  EXPECT_LT(std::abs(rEnd - r0), 1e-3 * R);
  EXPECT_LT(spread, 0.01);
  EXPECT_LT(worstVolume, 1e-9);
}

namespace
{
void ExpectModeFrequency(int l, bool remesh)
{
  // 2562 vertices: the measured omega^2 converges as h^2 (1.3 %, 0.47 %,
  // 0.19 % low at 362, 1002, 2562 vertices for l = 2). dt = 0.004 keeps the
  // semi-implicit shift (dt omega)^2 below 2e-4. Remeshed, the run starts
  // from 1442 vertices with a target edge 0.7 of the input's, so it splits
  // thousands of edges (and flips, relaxes) while the mode oscillates.
  const Oscillation o = MeasureMode(l, remesh ? 12 : 16, 0.004, 0.0, remesh, 3, remesh ? 0.7 : 0.0);
  const double omega2 = (l - 1.0) * (l + 2.0);
  const double measured = std::pow(2.0 * Pi / o.Period, 2.0);
  ::testing::Test::RecordProperty("omega2_ratio", Sci(measured / omega2));
  ::testing::Test::RecordProperty("remesh_ops", std::to_string(o.RemeshOps));
  EXPECT_NEAR(measured / omega2, 1.0, 0.01) << "l = " << l << (remesh ? " remeshed" : "");
  EXPECT_LT(o.WorstVolumeError, 1e-9);
  if (remesh)
  {
    EXPECT_GT(o.RemeshOps, 1000u);
  }
}
} // namespace

TEST(SurfaceSolver, ModeL2OscillatesAtTheTheoryFrequency)
{
  ExpectModeFrequency(2, false);
}

TEST(SurfaceSolver, ModeL3OscillatesAtTheTheoryFrequency)
{
  ExpectModeFrequency(3, false);
}

TEST(SurfaceSolver, ModeL2OscillatesAtTheTheoryFrequencyWhileRemeshed)
{
  ExpectModeFrequency(2, true);
}

TEST(SurfaceSolver, ModeL3OscillatesAtTheTheoryFrequencyWhileRemeshed)
{
  ExpectModeFrequency(3, true);
}

TEST(SurfaceSolver, DampedModeMatchesTheDampedOscillator)
{
  // Amplitude ~ exp(-gamma t / 2), period 2 pi / sqrt(omega^2 - gamma^2 / 4).
  // The semi-implicit step has its own damping, dt omega^2 (measured at
  // gamma = 0: 0.0162 at dt = 0.004, half that at dt = 0.002); Attenuation
  // adds gamma / 2 on top of it.
  const double gamma = 0.8, omega2 = 4.0, dt = 0.004;
  const Oscillation free = MeasureMode(2, 12, dt, 0.0, false, 4);
  const Oscillation o = MeasureMode(2, 12, dt, gamma, false, 4);
  const double period = 2.0 * Pi / std::sqrt(omega2 - 0.25 * gamma * gamma);
  RecordProperty("period_ratio", Sci(o.Period / period));
  RecordProperty("numerical_decay", Sci(free.DecayRate));
  RecordProperty("decay_ratio", Sci((o.DecayRate - free.DecayRate) / (0.5 * gamma)));
  EXPECT_NEAR(o.Period / period, 1.0, 0.01);
  EXPECT_NEAR((o.DecayRate - free.DecayRate) / (0.5 * gamma), 1.0, 0.01);
  EXPECT_NEAR(free.DecayRate / (dt * omega2), 1.0, 0.2);
}

namespace
{
SurfaceMesh Ellipsoid(Vec3 axes, int frequency, Vec3 center = {})
{
  SurfaceMesh m = MakeIcosphere({}, 1.0, frequency);
  for (Vec3& p : m.X)
  {
    p = center + Vec3{ axes.x * p.x, axes.y * p.y, axes.z * p.z };
  }
  return m;
}
} // namespace

TEST(SurfaceSolver, VolumeIsExactAtEveryStepThroughRemeshing)
{
  // A finer target length than the input: splits first, then collapses
  // and flips as the ellipsoid rounds off.
  SurfaceSolver s;
  SolverParameters p = Physics(0.01, 2.0, true);
  const SurfaceMesh m = Ellipsoid({ 1.5, 1.0, 0.6 }, 8);
  p.EdgeLength = 0.7 * MeanEdgeLength(m);
  s.SetParameters(p);
  std::string error;
  ASSERT_TRUE(s.SetSurface(m, {}, error)) << error;
  const double V0 = s.Volumes()[0];
  double worst = 0.0;
  RemeshStats total;
  for (int k = 0; k < 400; ++k)
  {
    ASSERT_EQ(s.Step(), SurfaceSolver::Status::Ok) << s.LastError();
    worst = std::max(worst, std::abs(s.Volumes()[0] / V0 - 1.0));
    total.Splits += s.LastRemesh().Splits;
    total.Collapses += s.LastRemesh().Collapses;
    total.Flips += s.LastRemesh().Flips;
  }
  RecordProperty("worst_volume_error", Sci(worst));
  RecordProperty("splits", std::to_string(total.Splits));
  RecordProperty("collapses", std::to_string(total.Collapses));
  RecordProperty("flips", std::to_string(total.Flips));
  EXPECT_GT(total.Splits, 0u);
  EXPECT_GT(total.Flips, 0u);
  EXPECT_LT(worst, 1e-9);
  std::string why;
  EXPECT_TRUE(ValidateSurface(s.Surface(), why)) << why;
}

TEST(SurfaceSolver, EllipsoidRelaxesToASphereOfTheSameVolume)
{
  SurfaceSolver s;
  s.SetParameters(Physics(0.01, 4.0, true));
  std::string error;
  ASSERT_TRUE(s.SetSurface(Ellipsoid({ 1.3, 1.0, 0.77 }, 12), {}, error)) << error;
  const double V0 = s.Volumes()[0];
  for (int k = 0; k < 1500; ++k)
  {
    ASSERT_EQ(s.Step(), SurfaceSolver::Status::Ok) << s.LastError();
  }
  double mean = 0.0;
  const double spread = RadiusSpread(s.Surface(), &mean);
  const double RV = std::cbrt(3.0 * V0 / (4.0 * Pi));
  RecordProperty("spread", Sci(spread));
  EXPECT_LT(spread, 0.01);
  EXPECT_NEAR(mean / RV, 1.0, 0.01);
  EXPECT_NEAR(s.Volumes()[0] / V0, 1.0, 1e-9);
}

TEST(SurfaceSolver, SeparateBubblesKeepTheirOwnVolumes)
{
  // Bubble 0 keeps its volume, bubble 1 grows to 1.5 times its own over
  // AreaRampTime; both are ellipsoids that round off meanwhile.
  SurfaceMesh m = Ellipsoid({ 1.2, 1.0, 0.9 }, 10, { -2.5, 0.0, 0.0 });
  AppendSurface(m, Ellipsoid({ 0.5, 0.6, 0.7 }, 8, { 2.5, 0.0, 0.0 }));
  SurfaceSolver s;
  SolverParameters p = Physics(0.01, 4.0, true);
  p.AreaRampTime = 1.0;
  s.SetParameters(p);
  const std::vector<double> start = ComponentVolumes(m);
  std::string error;
  ASSERT_TRUE(s.SetSurface(m, { 0.0, 1.5 * start[1] }, error)) << error;
  double worst0 = 0.0, worst1 = 0.0;
  for (int k = 0; k < 300; ++k)
  {
    ASSERT_EQ(s.Step(), SurfaceSolver::Status::Ok) << s.LastError();
    const std::vector<double> v = s.Volumes();
    ASSERT_EQ(v.size(), 2u);
    worst0 = std::max(worst0, std::abs(v[0] / start[0] - 1.0));
    worst1 = std::max(worst1, std::abs(v[1] / s.CurrentTargetVolume(1) - 1.0));
  }
  EXPECT_LT(worst0, 1e-9);
  EXPECT_LT(worst1, 1e-9);
  EXPECT_NEAR(s.Volumes()[1] / start[1], 1.5, 1e-9);
}

TEST(SurfaceSolver, LargeTimeStepStaysStable)
{
  // 20 times the explicit limit h sqrt(lambda / sigma) (lambda = 1).
  const SurfaceMesh m = Ellipsoid({ 1.2, 1.0, 1.0 / 1.2 }, 12);
  const double h = MeanEdgeLength(m), sigma = 1.0;
  SurfaceSolver s;
  s.SetParameters(Physics(20.0 * h * std::sqrt(1.0 / sigma), 4.0, true));
  std::string error;
  ASSERT_TRUE(s.SetSurface(m, {}, error)) << error;
  const double spread0 = RadiusSpread(s.Surface());
  for (int k = 0; k < 100; ++k)
  {
    ASSERT_EQ(s.Step(), SurfaceSolver::Status::Ok) << s.LastError();
    for (const Vec3& x : s.Surface().X)
    {
      ASSERT_TRUE(Finite(x));
    }
  }
  const double spread = RadiusSpread(s.Surface());
  RecordProperty("spread", Sci(spread));
  RecordProperty("cg_iterations", std::to_string(s.LastSolverIterations()));
  EXPECT_LT(spread, 0.05);
  EXPECT_LT(spread, spread0);
}

namespace
{
struct UniformDrive : SurfaceDrive
{
  Vec3 G{};
  void Acceleration(const Vec3*, const Vec3*, std::size_t count, double, Vec3* out) const override
  {
    for (std::size_t i = 0; i < count; ++i)
    {
      out[i] = this->G;
    }
  }
};
} // namespace

TEST(SurfaceSolver, DriveHookIsApplied)
{
  // A uniform acceleration g moves the centroid by g t^2 / 2 (tension is an
  // internal force; symplectic Euler gives the factor 1 + 1/n after n steps).
  UniformDrive drive;
  drive.G = { 0.1, 0.0, 0.0 };
  SurfaceSolver s;
  SolverParameters p = Physics(0.01, 0.0, true);
  p.DrivingStrength = 2.0;
  p.NormalForceOnly = false;
  s.SetParameters(p);
  s.SetDrive(&drive);
  std::string error;
  ASSERT_TRUE(s.SetSurface(MakeIcosphere({}, 1.0, 8), {}, error)) << error;
  const int n = 200;
  for (int k = 0; k < n; ++k)
  {
    ASSERT_EQ(s.Step(), SurfaceSolver::Status::Ok) << s.LastError();
  }
  const double t = s.Time();
  const double expected = 0.5 * 0.2 * t * t * (1.0 + 1.0 / n);
  EXPECT_NEAR(MassCentroid(s.Surface()).x / expected, 1.0, 0.01);
  EXPECT_NEAR(s.Drive()[0].x, 0.2, 1e-15);
}

TEST(SurfaceSolver, GuardsStopRunawaysWithAMessage)
{
  UniformDrive drive;
  SurfaceSolver s;
  SolverParameters p = Physics(0.01, 0.0, true);
  p.DrivingStrength = 1.0;
  p.NormalForceOnly = false;
  s.SetParameters(p);
  s.SetDrive(&drive);
  std::string error;
  EXPECT_EQ(s.Step(), SurfaceSolver::Status::BadParameters);
  EXPECT_NE(s.LastError().find("SetSurface"), std::string::npos) << s.LastError();
  ASSERT_TRUE(s.SetSurface(MakeIcosphere({}, 1.0, 4), {}, error)) << error;
  const SurfaceSolver fresh = s;
  drive.G = { 1e30, 0.0, 0.0 };
  EXPECT_EQ(s.Step(), SurfaceSolver::Status::Runaway);
  EXPECT_NE(s.LastError().find("ran away"), std::string::npos) << s.LastError();
  s = fresh;
  drive.G = { std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0 };
  EXPECT_EQ(s.Step(), SurfaceSolver::Status::NonFinite);
  EXPECT_NE(s.LastError().find("NaN"), std::string::npos) << s.LastError();
  s = fresh;
  p.TimeStep = -1.0;
  s.SetParameters(p);
  EXPECT_EQ(s.Step(), SurfaceSolver::Status::BadParameters);
  EXPECT_NE(s.LastError().find("TimeStep"), std::string::npos) << s.LastError();
}

TEST(SurfaceSolver, SetSurfaceRefusesBadInputAndKeepsTheOldSurface)
{
  SurfaceSolver s;
  std::string error;
  ASSERT_TRUE(s.SetSurface(MakeIcosphere({}, 1.0, 4), {}, error)) << error;
  const std::size_t before = s.Surface().X.size();
  SurfaceMesh open = MakeIcosphere({}, 2.0, 5);
  open.Triangles.resize(open.Triangles.size() - 2);
  open.Component.resize(open.Triangles.size());
  EXPECT_FALSE(s.SetSurface(open, {}, error));
  EXPECT_NE(error.find("open"), std::string::npos) << error;
  EXPECT_FALSE(s.SetSurface(MakeIcosphere({}, 2.0, 5), { std::numeric_limits<double>::infinity() }, error));
  EXPECT_NE(error.find("finite"), std::string::npos) << error;
  EXPECT_EQ(s.Surface().X.size(), before);
  // Inside out: accepted, reoriented to a positive volume.
  SurfaceMesh inverted = MakeIcosphere({}, 2.0, 5);
  for (Triangle& t : inverted.Triangles)
  {
    std::swap(t[0], t[1]);
  }
  ASSERT_TRUE(s.SetSurface(inverted, {}, error)) << error;
  EXPECT_GT(s.Volumes()[0], 0.0);
  EXPECT_GT(s.MeanCurvature()[0], 0.0);
}

TEST(SurfaceSolver, CopiesAndThreadCountsGiveTheSameResult)
{
  // Above the parallel threshold (20000 vertices), with remeshing: the
  // parallel sums use fixed blocks, so 1 and 2 threads agree bit for bit,
  // and a copy (the filter's snapshot) continues exactly as the original.
  const SurfaceMesh m = Ellipsoid({ 1.2, 1.0, 0.9 }, 46);
  SurfaceSolver one, two;
  one.SetParameters(Physics(0.01, 4.0, true));
  two.SetParameters(Physics(0.01, 4.0, true));
  one.SetThreadCount(1);
  two.SetThreadCount(2);
  std::string error;
  ASSERT_TRUE(one.SetSurface(m, {}, error)) << error;
  ASSERT_TRUE(two.SetSurface(m, {}, error)) << error;
  for (int k = 0; k < 3; ++k)
  {
    ASSERT_EQ(one.Step(), SurfaceSolver::Status::Ok);
    ASSERT_EQ(two.Step(), SurfaceSolver::Status::Ok);
  }
  SurfaceSolver copy = two;
  for (int k = 0; k < 3; ++k)
  {
    ASSERT_EQ(one.Step(), SurfaceSolver::Status::Ok);
    ASSERT_EQ(two.Step(), SurfaceSolver::Status::Ok);
    ASSERT_EQ(copy.Step(), SurfaceSolver::Status::Ok);
  }
  ASSERT_EQ(one.Surface().X.size(), two.Surface().X.size());
  ASSERT_EQ(copy.Surface().X.size(), two.Surface().X.size());
  bool same = true, sameCopy = true;
  for (std::size_t i = 0; i < one.Surface().X.size(); ++i)
  {
    const Vec3 a = one.Surface().X[i], b = two.Surface().X[i], c = copy.Surface().X[i];
    same = same && a.x == b.x && a.y == b.y && a.z == b.z;
    sameCopy = sameCopy && c.x == b.x && c.y == b.y && c.z == b.z;
  }
  EXPECT_TRUE(same);
  EXPECT_TRUE(sameCopy);
}
