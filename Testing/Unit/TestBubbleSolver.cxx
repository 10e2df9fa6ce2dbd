// Physics of the VTK-free bubble solver against theory (METHOD.md section 2).
// Every tolerance is stated next to its assertion.
#include "BubbleSolver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

using namespace bubbleflow;

namespace
{
constexpr double Pi = 3.14159265358979323846;

std::vector<Vec2> Circle(Vec2 c, double r, int n, int mode = 0, double eps = 0.0)
{
  std::vector<Vec2> x(n);
  for (int i = 0; i < n; ++i)
  {
    const double t = 2.0 * Pi * i / n;
    const double rr = r * (1.0 + eps * std::cos(mode * t));
    x[i] = { c.x + rr * std::cos(t), c.y + rr * std::sin(t) };
  }
  return x;
}

/// Projection of the radius onto cos(n theta) about the area centroid.
double ModeAmplitude(const std::vector<Vec2>& x, int mode)
{
  const Vec2 c = AreaCentroid(x);
  double num = 0.0, den = 0.0;
  const std::size_t n = x.size();
  for (std::size_t i = 0; i < n; ++i)
  {
    const Vec2 d = x[i] - c;
    const double r = std::sqrt(Dot(d, d));
    const double th = std::atan2(d.y, d.x);
    // weight by the arc length each vertex represents
    const double w = 0.5 * (std::sqrt(Dot(x[(i + 1) % n] - x[i], x[(i + 1) % n] - x[i])) +
                             std::sqrt(Dot(x[i] - x[(i + n - 1) % n], x[i] - x[(i + n - 1) % n])));
    num += w * r * std::cos(mode * th);
    den += w * std::cos(mode * th) * std::cos(mode * th);
  }
  return num / den;
}

struct Oscillation
{
  std::vector<double> crossings; // times of zero crossings
  std::vector<double> peakTimes, peaks;
};

Oscillation Track(BubbleSolver& solver, int mode, int steps)
{
  Oscillation o;
  double prev = ModeAmplitude(solver.Loops()[0].X, mode);
  double prevPrev = prev;
  double tPrev = solver.Time();
  for (int s = 0; s < steps; ++s)
  {
    EXPECT_EQ(solver.Step(), BubbleSolver::Status::Ok) << solver.LastError();
    const double cur = ModeAmplitude(solver.Loops()[0].X, mode);
    const double t = solver.Time();
    if ((prev > 0.0) != (cur > 0.0))
    {
      o.crossings.push_back(tPrev + (t - tPrev) * prev / (prev - cur));
    }
    if (s >= 1 && std::abs(prev) >= std::abs(prevPrev) && std::abs(prev) > std::abs(cur))
    {
      o.peakTimes.push_back(tPrev);
      o.peaks.push_back(std::abs(prev));
    }
    prevPrev = prev;
    prev = cur;
    tPrev = t;
  }
  return o;
}

double MeasuredOmega(const Oscillation& o)
{
  // crossings are half a period apart
  const std::size_t k = o.crossings.size();
  if (k < 3)
  {
    return 0.0;
  }
  const double halfPeriod = (o.crossings[k - 1] - o.crossings[0]) / static_cast<double>(k - 1);
  return Pi / halfPeriod;
}

SolverParameters FreeParameters(double dt)
{
  SolverParameters p;
  p.SurfaceTension = 1.0;
  p.TimeStep = dt;
  p.Attenuation = 0.0;
  p.DrivingStrength = 0.0;
  p.AreaRampTime = 0.0;
  return p;
}
} // namespace

TEST(BubbleSolver, CircleAtRestStaysACircle)
{
  // Tolerance: radius drift below 1e-6 R over 1e4 steps (METHOD.md).
  const double R = 1.0;
  BubbleSolver solver;
  solver.SetParameters(FreeParameters(1e-3));
  solver.AddLoop(Circle({ 0.3, -0.2 }, R, 256), 0.0);
  for (int s = 0; s < 10000; ++s)
  {
    ASSERT_EQ(solver.Step(), BubbleSolver::Status::Ok);
  }
  const auto& x = solver.Loops()[0].X;
  ASSERT_EQ(x.size(), 256u);
  for (const Vec2& p : x)
  {
    const Vec2 d = p - Vec2{ 0.3, -0.2 };
    EXPECT_NEAR(std::sqrt(Dot(d, d)), R, 1e-6 * R);
  }
}

TEST(BubbleSolver, EllipseRelaxesWithExactArea)
{
  // Tolerance: relative area error below 1e-9 at every step; the ellipse
  // relaxes (axis ratio falls from 1.69 to below 1.05).
  std::vector<Vec2> x(300);
  for (int i = 0; i < 300; ++i)
  {
    const double t = 2.0 * Pi * i / 300;
    x[i] = { 1.3 * std::cos(t), 0.77 * std::sin(t) };
  }
  const double A0 = SignedArea(x);
  SolverParameters p = FreeParameters(2e-3);
  p.Attenuation = 1.0;
  BubbleSolver solver;
  solver.SetParameters(p);
  solver.AddLoop(x, 0.0);
  double worst = 0.0;
  for (int s = 0; s < 10000; ++s)
  {
    ASSERT_EQ(solver.Step(), BubbleSolver::Status::Ok);
    worst = std::max(worst, std::abs(SignedArea(solver.Loops()[0].X) - A0) / A0);
  }
  EXPECT_LT(worst, 1e-9);
  double rmin = 1e9, rmax = 0.0;
  const Vec2 c = AreaCentroid(solver.Loops()[0].X);
  for (const Vec2& q : solver.Loops()[0].X)
  {
    const double r = std::sqrt(Dot(q - c, q - c));
    rmin = std::min(rmin, r);
    rmax = std::max(rmax, r);
  }
  EXPECT_LT(rmax / rmin, 1.05);
}

class ModeOscillation : public ::testing::TestWithParam<int>
{
};

TEST_P(ModeOscillation, FrequencyMatchesTheory)
{
  // omega_n^2 = sigma (n^2 - 1) / R^2 within 1 % (METHOD.md section 2).
  const int mode = GetParam();
  const double R = 1.0, sigma = 1.0;
  BubbleSolver solver;
  solver.SetParameters(FreeParameters(1e-3));
  solver.AddLoop(Circle({ 0, 0 }, R, 256, mode, 1e-3), 0.0);
  const double omega = std::sqrt(sigma * (mode * mode - 1) / (R * R));
  const int steps = static_cast<int>(3.2 * 2.0 * Pi / omega / 1e-3);
  const Oscillation o = Track(solver, mode, steps);
  const double measured = MeasuredOmega(o);
  std::printf("mode %d: omega measured %.6f theory %.6f ratio %.5f\n", mode, measured, omega, measured / omega);
  EXPECT_NEAR(measured / omega, 1.0, 0.01) << "mode " << mode << " measured " << measured;
}

INSTANTIATE_TEST_SUITE_P(Modes, ModeOscillation, ::testing::Values(2, 3, 4));

TEST(BubbleSolver, AttenuationDecaysAmplitudeAsTheory)
{
  // Amplitude decays as exp(-gamma t / 2) within 2 %, and the damped period
  // is 2 pi / sqrt(omega^2 - gamma^2 / 4) within 1 %.
  const double gamma = 0.5;
  SolverParameters p = FreeParameters(1e-3);
  p.Attenuation = gamma;
  BubbleSolver solver;
  solver.SetParameters(p);
  solver.AddLoop(Circle({ 0, 0 }, 1.0, 256, 2, 1e-3), 0.0);
  const Oscillation o = Track(solver, 2, 12000);
  ASSERT_GE(o.peaks.size(), 4u);
  // least-squares slope of log(peak) against time
  double st = 0, sl = 0, stt = 0, stl = 0;
  const double k = static_cast<double>(o.peaks.size());
  for (std::size_t i = 0; i < o.peaks.size(); ++i)
  {
    const double t = o.peakTimes[i], l = std::log(o.peaks[i]);
    st += t;
    sl += l;
    stt += t * t;
    stl += t * l;
  }
  const double slope = (k * stl - st * sl) / (k * stt - st * st);
  std::printf("decay rate measured %.6f theory %.6f; omega_d measured %.6f theory %.6f\n", -slope,
    gamma / 2.0, MeasuredOmega(o), std::sqrt(3.0 - gamma * gamma / 4.0));
  EXPECT_NEAR(-slope / (gamma / 2.0), 1.0, 0.02);
  const double omegaD = std::sqrt(3.0 - gamma * gamma / 4.0);
  EXPECT_NEAR(MeasuredOmega(o) / omegaD, 1.0, 0.01);
}

TEST(BubbleSolver, LaplacePressureCorrection)
{
  // Steady per-step area correction d = (sigma / R) dt^2 within 1 %.
  const double R = 2.0, sigma = 1.5, dt = 1e-3;
  SolverParameters p = FreeParameters(dt);
  p.SurfaceTension = sigma;
  BubbleSolver solver;
  solver.SetParameters(p);
  solver.AddLoop(Circle({ 1, 1 }, R, 256), 0.0);
  for (int s = 0; s < 100; ++s)
  {
    ASSERT_EQ(solver.Step(), BubbleSolver::Status::Ok);
  }
  const double ratio = solver.Loops()[0].LastCorrection / (dt * dt) / (sigma / R);
  std::printf("Laplace: d/dt^2 / (sigma/R) = %.6f\n", ratio);
  EXPECT_NEAR(ratio, 1.0, 0.01);
}

TEST(BubbleSolver, SeparateBubblesKeepTheirOwnAreas)
{
  // Each loop's relative area error stays below 1e-9 while both relax.
  std::vector<Vec2> e(200);
  for (int i = 0; i < 200; ++i)
  {
    const double t = 2.0 * Pi * i / 200;
    e[i] = { 5.0 + 1.5 * std::cos(t), 0.6 * std::sin(t) };
  }
  const std::vector<Vec2> c = Circle({ 0, 0 }, 1.0, 128, 3, 0.05);
  const double Ae = SignedArea(e), Ac = SignedArea(c);
  SolverParameters p = FreeParameters(2e-3);
  p.Attenuation = 0.5;
  BubbleSolver solver;
  solver.SetParameters(p);
  solver.AddLoop(c, 0.0);
  solver.AddLoop(e, 0.0);
  for (int s = 0; s < 3000; ++s)
  {
    ASSERT_EQ(solver.Step(), BubbleSolver::Status::Ok);
  }
  EXPECT_NEAR(SignedArea(solver.Loops()[0].X) / Ac, 1.0, 1e-9);
  EXPECT_NEAR(SignedArea(solver.Loops()[1].X) / Ae, 1.0, 1e-9);
}

TEST(BubbleSolver, AreaRampIsSmoothAndReachesTarget)
{
  // A start at a quarter of the target area is ramped, never jumps: the
  // area change per step stays below 2x the mean ramp rate, and the target
  // is met to 1e-9 after the ramp.
  SolverParameters p = FreeParameters(0.01);
  p.AreaRampTime = 1.0;
  p.Attenuation = 2.0;
  BubbleSolver solver;
  solver.SetParameters(p);
  const double target = 4.0 * Pi; // radius 2
  solver.AddLoop(Circle({ 0, 0 }, 1.0, 128), target);
  double prevA = SignedArea(solver.Loops()[0].X);
  const double meanRate = (target - prevA) / 100.0;
  for (int s = 0; s < 200; ++s)
  {
    ASSERT_EQ(solver.Step(), BubbleSolver::Status::Ok);
    const double A = SignedArea(solver.Loops()[0].X);
    EXPECT_LT(A - prevA, 2.0 * meanRate);
    EXPECT_GE(A - prevA, -1e-9);
    prevA = A;
  }
  EXPECT_NEAR(prevA / target, 1.0, 1e-9);
}

TEST(BubbleSolver, SemiImplicitTensionIsStableBeyondTheExplicitLimit)
{
  // dt = 20 h sqrt(1/sigma), twenty times the explicit limit: the circle
  // with a zig-zag perturbation stays finite and its radius within 1 %.
  const int n = 256;
  std::vector<Vec2> x = Circle({ 0, 0 }, 1.0, n);
  for (int i = 0; i < n; ++i)
  {
    const double s = (i % 2 ? 1.0 : -1.0) * 1e-3;
    x[i] = (1.0 + s) * x[i];
  }
  const double h = 2.0 * Pi / n;
  SolverParameters p = FreeParameters(20.0 * h);
  p.Attenuation = 0.1;
  BubbleSolver solver;
  solver.SetParameters(p);
  solver.AddLoop(x, 0.0);
  for (int s = 0; s < 2000; ++s)
  {
    ASSERT_EQ(solver.Step(), BubbleSolver::Status::Ok) << solver.LastError();
  }
  for (const Vec2& q : solver.Loops()[0].X)
  {
    EXPECT_NEAR(std::sqrt(Dot(q, q)), 1.0, 0.01);
  }
}

TEST(BubbleSolver, RemeshingKeepsEdgesInRange)
{
  // After each step every edge lies in [0.5, 1.5] x EdgeLength while the
  // bubble grows fourfold in area.
  SolverParameters p = FreeParameters(0.01);
  p.AreaRampTime = 2.0;
  p.Attenuation = 2.0;
  p.EdgeLength = 0.05;
  BubbleSolver solver;
  solver.SetParameters(p);
  solver.AddLoop(Circle({ 0, 0 }, 1.0, 120), 4.0 * Pi);
  for (int s = 0; s < 300; ++s)
  {
    ASSERT_EQ(solver.Step(), BubbleSolver::Status::Ok);
    // The edges are checked at the start of the next step; one step moves
    // them little, so allow 10 % slack on the bounds.
    const auto& x = solver.Loops()[0].X;
    for (std::size_t i = 0; i < x.size(); ++i)
    {
      const Vec2 e = x[(i + 1) % x.size()] - x[i];
      const double l = std::sqrt(Dot(e, e));
      ASSERT_GT(l, 0.45 * 0.05);
      ASSERT_LT(l, 1.65 * 0.05);
    }
  }
  EXPECT_GT(solver.Loops()[0].X.size(), 200u);
}

TEST(BubbleSolver, CurvatureRefinementResolvesTheTightEnds)
{
  // An ellipse 3:1 has curvature a/b^2 = 3 at its long ends and b/a^2 = 1/9
  // on its flat sides. With CurvatureRefinement 4 and EdgeLength 0.1 the
  // ends' edges aim at 0.1 / (1 + 4 * 0.1 * 3) = 0.045 and the sides' at
  // 0.096: after remeshing, the ends' edges are at least 1.6x shorter. The
  // area stays exact (1e-9).
  std::vector<Vec2> x(400);
  for (int i = 0; i < 400; ++i)
  {
    const double t = 2.0 * Pi * i / 400;
    x[i] = { 3.0 * std::cos(t), 1.0 * std::sin(t) };
  }
  const double A0 = SignedArea(x);
  SolverParameters p = FreeParameters(1e-3);
  p.EdgeLength = 0.1;
  p.CurvatureRefinement = 4.0;
  p.SurfaceTension = 0.0; // keep the shape: this tests the remeshing
  BubbleSolver solver;
  solver.SetParameters(p);
  solver.AddLoop(x, 0.0);
  for (int s = 0; s < 5; ++s)
  {
    ASSERT_EQ(solver.Step(), BubbleSolver::Status::Ok);
  }
  const auto& y = solver.Loops()[0].X;
  double endSum = 0, sideSum = 0;
  int endCount = 0, sideCount = 0;
  for (std::size_t i = 0; i < y.size(); ++i)
  {
    const Vec2 e = y[(i + 1) % y.size()] - y[i];
    const double l = std::sqrt(Dot(e, e));
    if (std::abs(y[i].x) > 2.9)
    {
      endSum += l;
      ++endCount;
    }
    else if (std::abs(y[i].x) < 1.0)
    {
      sideSum += l;
      ++sideCount;
    }
  }
  ASSERT_GT(endCount, 0);
  ASSERT_GT(sideCount, 0);
  EXPECT_GT((sideSum / sideCount) / (endSum / endCount), 1.6);
  EXPECT_NEAR(SignedArea(y) / A0, 1.0, 1e-9);
}

TEST(BubbleSolver, RegionForceCentresOnDiskTarget)
{
  // A smaller circle off-centre in the signed-distance field of a disk of
  // radius 40 px (analytic, 1 px grid) ends centred (within 1 px) with radius
  // 40 +- 1 px, and settles: centroid speed below 0.01 px per time unit.
  const int nx = 256, ny = 256;
  const Vec2 c{ 128.0, 120.0 };
  const double r = 40.0;
  std::vector<float> rho(nx * ny, 0.0f), gx(nx * ny, 0.0f), gy(nx * ny, 0.0f), phi(nx * ny);
  for (int j = 0; j < ny; ++j)
  {
    for (int i = 0; i < nx; ++i)
    {
      const Vec2 d = Vec2{ double(i), double(j) } - c;
      phi[j * nx + i] = static_cast<float>(std::sqrt(Dot(d, d)) - r);
    }
  }
  DriverFieldView field;
  field.Grid.nx = nx;
  field.Grid.ny = ny;
  field.Field = rho.data();
  field.GradientX = gx.data();
  field.GradientY = gy.data();
  field.SignedDistance = phi.data();
  SolverParameters p;
  p.Model = ForceModel::Region;
  p.SurfaceTension = 1.0;
  p.DrivingStrength = 1.0;
  p.Attenuation = 2.0;
  p.TimeStep = 0.1;
  BubbleSolver solver;
  solver.SetParameters(p);
  solver.SetField(&field);
  solver.AddLoop(Circle({ 110.0, 135.0 }, 25.0, 160), Pi * r * r);
  Vec2 prev{};
  double lastSpeed = 1e9;
  for (int s = 0; s < 3000; ++s)
  {
    ASSERT_EQ(solver.Step(), BubbleSolver::Status::Ok) << solver.LastError();
    const Vec2 cen = AreaCentroid(solver.Loops()[0].X);
    if (s > 0)
    {
      const Vec2 d = cen - prev;
      lastSpeed = std::sqrt(Dot(d, d)) / p.TimeStep;
    }
    prev = cen;
  }
  const Vec2 cen = AreaCentroid(solver.Loops()[0].X);
  EXPECT_NEAR(cen.x, c.x, 1.0);
  EXPECT_NEAR(cen.y, c.y, 1.0);
  for (const Vec2& q : solver.Loops()[0].X)
  {
    EXPECT_NEAR(std::sqrt(Dot(q - c, q - c)), r, 1.0);
  }
  EXPECT_LT(lastSpeed, 0.01);
}

TEST(BubbleSolver, CleanLoopHandlesBadLoops)
{
  std::vector<Vec2> two{ { 0, 0 }, { 1, 0 } };
  EXPECT_EQ(CleanLoop(two, 1e-12), LoopStatus::TooFewPoints);
  std::vector<Vec2> nan{ { 0, 0 }, { 1, 0 }, { std::nan(""), 1 } };
  EXPECT_EQ(CleanLoop(nan, 1e-12), LoopStatus::NonFinitePoint);
  std::vector<Vec2> line{ { 0, 0 }, { 1, 0 }, { 2, 0 } };
  EXPECT_EQ(CleanLoop(line, 1e-12), LoopStatus::ZeroArea);
  std::vector<Vec2> dup{ { 0, 0 }, { 0, 0 }, { 1, 0 }, { 1, 1 }, { 1, 1 }, { 0, 0 } };
  EXPECT_EQ(CleanLoop(dup, 1e-12), LoopStatus::Ok);
  EXPECT_EQ(dup.size(), 3u);
  std::vector<Vec2> cw{ { 0, 0 }, { 0, 1 }, { 1, 1 }, { 1, 0 } };
  EXPECT_EQ(CleanLoop(cw, 1e-12), LoopStatus::Ok);
  EXPECT_GT(SignedArea(cw), 0.0);
}

TEST(BubbleSolver, BadParametersAreRejected)
{
  std::string err;
  SolverParameters p;
  p.TimeStep = 0.0;
  EXPECT_FALSE(BubbleSolver::ValidateParameters(p, err));
  EXPECT_NE(err.find("TimeStep"), std::string::npos);
  p = SolverParameters();
  p.SurfaceTension = -1.0;
  EXPECT_FALSE(BubbleSolver::ValidateParameters(p, err));
  p = SolverParameters();
  p.Attenuation = std::nan("");
  EXPECT_FALSE(BubbleSolver::ValidateParameters(p, err));
  p = SolverParameters();
  p.BlurAnnealTime = -1.0;
  EXPECT_FALSE(BubbleSolver::ValidateParameters(p, err));
  EXPECT_NE(err.find("BlurAnnealTime"), std::string::npos);
  p.BlurAnnealTime = std::nan("");
  EXPECT_FALSE(BubbleSolver::ValidateParameters(p, err));
  p.BlurAnnealTime = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(BubbleSolver::ValidateParameters(p, err));
  p = SolverParameters();
  EXPECT_DOUBLE_EQ(p.BlurAnnealTime, 0.0);
  EXPECT_TRUE(BubbleSolver::ValidateParameters(p, err));
}

namespace
{
// A ring-shaped band field of a disk of radius r centred at c, blurred with
// sigma (analytic: exp(-(|x - c| - r)^2 / (2 sigma^2))), and its gradient.
void RingField(int nx, int ny, Vec2 c, double r, double sigma, std::vector<float>& rho,
  std::vector<float>& gx, std::vector<float>& gy)
{
  rho.resize(static_cast<std::size_t>(nx) * ny);
  gx.resize(rho.size());
  gy.resize(rho.size());
  for (int j = 0; j < ny; ++j)
  {
    for (int i = 0; i < nx; ++i)
    {
      const Vec2 d = Vec2{ double(i), double(j) } - c;
      const double dist = std::max(std::sqrt(Dot(d, d)), 1e-9);
      const double u = (dist - r) / sigma;
      const double v = std::exp(-0.5 * u * u);
      const double dv = -v * u / sigma; // d rho / d dist
      const std::size_t k = static_cast<std::size_t>(j) * nx + i;
      rho[k] = static_cast<float>(v);
      gx[k] = static_cast<float>(dv * d.x / dist);
      gy[k] = static_cast<float>(dv * d.y / dist);
    }
  }
}

// Drive of a solver with parameters p over `field` at the given positions.
std::vector<Vec2> DriveAt(const SolverParameters& p, const DriverFieldView& field,
  const std::vector<Vec2>& x)
{
  BubbleSolver solver;
  solver.SetParameters(p);
  solver.SetField(&field);
  solver.AddLoop(x, 0.0);
  solver.UpdateDiagnostics();
  return solver.Loops()[0].Drive;
}

void ExpectSameDrive(const std::vector<Vec2>& a, const std::vector<Vec2>& b, const char* what)
{
  ASSERT_EQ(a.size(), b.size()) << what;
  double largest = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    EXPECT_NEAR(a[i].x, b[i].x, 1e-12) << what << ", vertex " << i;
    EXPECT_NEAR(a[i].y, b[i].y, 1e-12) << what << ", vertex " << i;
    largest = std::max(largest, std::sqrt(Dot(a[i], a[i])));
  }
  EXPECT_GT(largest, 1e-3) << what << ": the comparison needs a nonzero drive";
}
} // namespace

TEST(BubbleSolver, BlurAnnealBlendsCoarseIntoFine)
{
  // Gradient and LogGradient: at t = 0 the drive is the coarse field's, at
  // t = T/2 (smoothstep 1/2) the mean of the two for the linear Gradient
  // model, from t = T on the fine field's (all within 1e-12).
  const int nx = 160, ny = 160;
  const Vec2 c{ 80.0, 80.0 };
  std::vector<float> rho, gx, gy, rhoC, gxC, gyC;
  RingField(nx, ny, c, 40.0, 3.0, rho, gx, gy);
  RingField(nx, ny, c, 40.0, 12.0, rhoC, gxC, gyC);
  DriverFieldView fine;
  fine.Grid.nx = nx;
  fine.Grid.ny = ny;
  fine.Field = rho.data();
  fine.GradientX = gx.data();
  fine.GradientY = gy.data();
  DriverFieldView coarseOnly = fine;
  coarseOnly.Field = rhoC.data();
  coarseOnly.GradientX = gxC.data();
  coarseOnly.GradientY = gyC.data();
  DriverFieldView both = fine;
  both.FieldCoarse = rhoC.data();
  both.GradientCoarseX = gxC.data();
  both.GradientCoarseY = gyC.data();
  ASSERT_TRUE(both.HasCoarse());

  for (const ForceModel model : { ForceModel::Gradient, ForceModel::LogGradient })
  {
    SCOPED_TRACE(model == ForceModel::Gradient ? "Gradient" : "LogGradient");
    SolverParameters off;
    off.Model = model;
    off.DrivingStrength = model == ForceModel::Gradient ? 10.0 : 0.05;
    off.Attenuation = 4.0;
    off.TimeStep = 0.1;
    off.AreaRampTime = 0.0;
    SolverParameters on = off;
    on.BlurAnnealTime = 2.0;

    BubbleSolver solver;
    solver.SetParameters(on);
    solver.SetField(&both);
    // Off-centre so the vertices sample the field at many distances.
    solver.AddLoop(Circle({ 86.0, 77.0 }, 34.0, 120), 0.0);
    solver.UpdateDiagnostics();
    const std::vector<Vec2> x0 = solver.Loops()[0].X;
    ExpectSameDrive(solver.Loops()[0].Drive, DriveAt(off, coarseOnly, x0), "t = 0, coarse");
    // With the anneal off, the coarse arrays change nothing.
    ExpectSameDrive(DriveAt(off, both, x0), DriveAt(off, fine, x0), "anneal off");
    // Without the coarse arrays the anneal falls back to the fine field.
    ExpectSameDrive(DriveAt(on, fine, x0), DriveAt(off, fine, x0), "no coarse arrays");

    for (int s = 0; s < 10; ++s)
    {
      ASSERT_EQ(solver.Step(), BubbleSolver::Status::Ok) << solver.LastError();
    }
    ASSERT_DOUBLE_EQ(solver.Time(), 1.0);
    EXPECT_DOUBLE_EQ(solver.FineBlurWeightAt(solver.Time()), 0.5);
    if (model == ForceModel::Gradient)
    {
      solver.UpdateDiagnostics();
      const std::vector<Vec2>& x = solver.Loops()[0].X;
      const std::vector<Vec2> dc = DriveAt(off, coarseOnly, x);
      const std::vector<Vec2> df = DriveAt(off, fine, x);
      std::vector<Vec2> mean(dc.size());
      for (std::size_t i = 0; i < dc.size(); ++i)
      {
        mean[i] = 0.5 * (dc[i] + df[i]);
      }
      ExpectSameDrive(solver.Loops()[0].Drive, mean, "t = T/2, mean");
    }

    for (int s = 0; s < 15; ++s)
    {
      ASSERT_EQ(solver.Step(), BubbleSolver::Status::Ok) << solver.LastError();
    }
    ASSERT_GE(solver.Time(), on.BlurAnnealTime);
    EXPECT_EQ(solver.FineBlurWeightAt(solver.Time()), 1.0);
    solver.UpdateDiagnostics();
    ExpectSameDrive(solver.Loops()[0].Drive, DriveAt(off, fine, solver.Loops()[0].X), "t >= T, fine");
  }
}

TEST(BubbleSolver, HugeTimeStepWithDriveStopsWithAnError)
{
  // TimeStep 1e9 with a strong drive must end in a clear error or a finite
  // state, never a silent NaN.
  const int nx = 64, ny = 64;
  std::vector<float> rho(nx * ny, 0.f), g(nx * ny, 0.f), phi(nx * ny);
  for (int k = 0; k < nx * ny; ++k)
  {
    phi[k] = static_cast<float>((k % nx) - 32);
  }
  DriverFieldView field;
  field.Grid.nx = nx;
  field.Grid.ny = ny;
  field.Field = rho.data();
  field.GradientX = g.data();
  field.GradientY = g.data();
  field.SignedDistance = phi.data();
  SolverParameters p;
  p.TimeStep = 1e9;
  BubbleSolver solver;
  solver.SetParameters(p);
  solver.SetField(&field);
  solver.AddLoop(Circle({ 32, 32 }, 10, 64), 0.0);
  BubbleSolver::Status st = BubbleSolver::Status::Ok;
  for (int s = 0; s < 50 && st == BubbleSolver::Status::Ok; ++s)
  {
    st = solver.Step();
  }
  if (st == BubbleSolver::Status::Ok)
  {
    for (const Vec2& q : solver.Loops()[0].X)
    {
      ASSERT_TRUE(std::isfinite(q.x) && std::isfinite(q.y));
    }
  }
  else
  {
    EXPECT_FALSE(solver.LastError().empty());
  }
}
