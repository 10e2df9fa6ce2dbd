// Physics of the foam solver against theory (METHOD.md sections 2 and 6).
// Every tolerance is stated next to its assertion.
//
// Angles at a junction are measured between the films' tangents there, each
// tangent that of the circle through the junction and the film's 3rd and 6th
// vertices from it: exact on a circular arc, so neither the one-edge noise
// at the junction nor the chord's turning (kappa h / 2 per edge) enters.
#include "BubbleSolver.h"
#include "FoamSolver.h"
#include "FoamTestNetworks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

using namespace bubbleflow;
using foamtest::Pi;

namespace
{
SolverParameters TensionOnly(double sigma, double dt, double gamma)
{
  SolverParameters p;
  p.SurfaceTension = sigma;
  p.TimeStep = dt;
  p.Attenuation = gamma;
  p.DrivingStrength = 0.0;
  p.AreaRampTime = 0.0;
  return p;
}

/// Unit tangent at p0 of the circle through p0, p1, p2, pointing towards p1.
Vec2 TangentAt(Vec2 p0, Vec2 p1, Vec2 p2)
{
  const Vec2 a = p1 - p0, b = p2 - p0;
  const double d = 2.0 * Cross(a, b);
  if (std::abs(d) < 1e-14 * Dot(a, a) * Norm(b))
  {
    return (1.0 / Norm(a)) * a; // collinear: a straight film
  }
  // Circumcentre relative to p0.
  const Vec2 c{ (b.y * Dot(a, a) - a.y * Dot(b, b)) / d, (a.x * Dot(b, b) - b.x * Dot(a, a)) / d };
  Vec2 t{ -c.y, c.x }; // perpendicular to the radius at p0
  if (Dot(t, a) < 0.0)
  {
    t = -1.0 * t;
  }
  return (1.0 / Norm(t)) * t;
}

struct JunctionAngles
{
  std::size_t Vertex;
  std::vector<double> Degrees; ///< the angles between consecutive films (sum 360)
  bool Interior;               ///< no outside region around it
};

std::vector<JunctionAngles> MeasureJunctions(const FoamNetwork& net)
{
  const std::vector<int> deg = JunctionDegrees(net);
  std::vector<JunctionAngles> out;
  for (std::size_t v = 0; v < net.X.size(); ++v)
  {
    if (deg[v] < 3)
    {
      continue;
    }
    std::vector<double> angle;
    bool interior = true;
    for (const FoamFilm& f : net.Films)
    {
      if (f.Closed())
      {
        continue;
      }
      for (int end = 0; end < 2; ++end)
      {
        if ((end == 0 ? f.Points.front() : f.Points.back()) != v)
        {
          continue;
        }
        std::vector<std::size_t> p = f.Points;
        if (end == 1)
        {
          std::reverse(p.begin(), p.end());
        }
        const std::size_t k = std::min<std::size_t>(3, (p.size() - 1) / 2);
        const Vec2 t = k >= 1 ? TangentAt(net.X[p[0]], net.X[p[k]], net.X[p[2 * k]])
                              : (1.0 / Norm(net.X[p[1]] - net.X[p[0]])) * (net.X[p[1]] - net.X[p[0]]);
        angle.push_back(std::atan2(t.y, t.x));
        interior = interior && f.Left >= 0 && f.Right >= 0;
      }
    }
    std::sort(angle.begin(), angle.end());
    JunctionAngles j{ v, {}, interior };
    for (std::size_t i = 0; i < angle.size(); ++i)
    {
      const double next = i + 1 < angle.size() ? angle[i + 1] : angle[0] + 2.0 * Pi;
      j.Degrees.push_back((next - angle[i]) * 180.0 / Pi);
    }
    out.push_back(j);
  }
  return out;
}

/// Largest |angle - 120 deg| over the junctions (interior ones only if asked).
double WorstJunctionError(const FoamNetwork& net, bool interiorOnly, int* count = nullptr)
{
  double worst = 0.0;
  int n = 0;
  for (const JunctionAngles& j : MeasureJunctions(net))
  {
    if (interiorOnly && !j.Interior)
    {
      continue;
    }
    ++n;
    for (double a : j.Degrees)
    {
      worst = std::max(worst, std::abs(a - 120.0));
    }
  }
  if (count)
  {
    *count = n;
  }
  return worst;
}

struct CircleFit
{
  Vec2 Centre;
  double Radius{ 0.0 };
  double MaxResidual{ 0.0 }; ///< max | |x - c| - R |
};

/// Least-squares circle (Kasa's algebraic fit on centred coordinates).
CircleFit FitCircle(const std::vector<Vec2>& x)
{
  Vec2 m{};
  for (const Vec2& p : x)
  {
    m = m + p;
  }
  m = (1.0 / x.size()) * m;
  // minimise sum (u^2 + v^2 + D u + E v + F)^2
  double s[3][4] = {};
  for (const Vec2& p0 : x)
  {
    const Vec2 p = p0 - m;
    const double row[3] = { p.x, p.y, 1.0 };
    const double rhs = -(p.x * p.x + p.y * p.y);
    for (int i = 0; i < 3; ++i)
    {
      for (int j = 0; j < 3; ++j)
      {
        s[i][j] += row[i] * row[j];
      }
      s[i][3] += row[i] * rhs;
    }
  }
  for (int i = 0; i < 3; ++i) // Gauss-Jordan on the 3 x 4 system
  {
    int piv = i;
    for (int r = i + 1; r < 3; ++r)
    {
      if (std::abs(s[r][i]) > std::abs(s[piv][i]))
      {
        piv = r;
      }
    }
    for (int c = 0; c < 4; ++c)
    {
      std::swap(s[i][c], s[piv][c]);
    }
    for (int r = 0; r < 3; ++r)
    {
      if (r != i)
      {
        const double f = s[r][i] / s[i][i];
        for (int c = 0; c < 4; ++c)
        {
          s[r][c] -= f * s[i][c];
        }
      }
    }
  }
  const double D = s[0][3] / s[0][0], E = s[1][3] / s[1][1], F = s[2][3] / s[2][2];
  CircleFit fit;
  fit.Centre = m + Vec2{ -0.5 * D, -0.5 * E };
  fit.Radius = std::sqrt(0.25 * (D * D + E * E) - F);
  for (const Vec2& p : x)
  {
    fit.MaxResidual = std::max(fit.MaxResidual, std::abs(Norm(p - fit.Centre) - fit.Radius));
  }
  return fit;
}

std::vector<Vec2> FilmPoints(const FoamNetwork& net, const FoamFilm& f)
{
  std::vector<Vec2> x;
  for (std::size_t id : f.Points)
  {
    x.push_back(net.X[id]);
  }
  return x;
}

/// Steps the solver, checking after each step that every bubble's area is
/// its current target within `tol` relative; stops early once the fastest
/// vertex is slower than `still` (after at least minSteps).
int Relax(FoamSolver& s, int maxSteps, double tol, double still = 0.0, int minSteps = 0, double* worstArea = nullptr)
{
  double worst = 0.0;
  int k = 0;
  for (; k < maxSteps; ++k)
  {
    const FoamSolver::Status st = s.Step();
    EXPECT_EQ(st, FoamSolver::Status::Ok) << s.LastError();
    if (st != FoamSolver::Status::Ok)
    {
      break;
    }
    const std::vector<double> a = RegionAreas(s.Network());
    for (std::size_t r = 0; r < a.size(); ++r)
    {
      const double target = s.CurrentTargetArea(static_cast<int>(r));
      worst = std::max(worst, std::abs(a[r] - target) / target);
    }
    double vmax = 0.0;
    for (const Vec2& v : s.Network().V)
    {
      vmax = std::max(vmax, Norm(v));
    }
    if (k >= minSteps && vmax < still)
    {
      ++k;
      break;
    }
  }
  EXPECT_LE(worst, tol) << "area drift";
  if (worstArea)
  {
    *worstArea = worst;
  }
  return k;
}
} // namespace

TEST(FoamSolver, UnequalDoubleBubbleMeetsPlateauAndLaplace)
{
  // Start: the equal double bubble (R = 1, circles crossing at 120 deg);
  // targets 2:1 of the total, ramped over 5 time units. Relaxed, the three
  // films must be circular arcs (fit residual < 1 % of R), meet at
  // 120 +- 1 deg at both junctions, and satisfy kappa_wall = kappa_small -
  // kappa_large within 2 %, with the wall bulging into the larger bubble;
  // areas exact to 1e-9 relative at every step.
  const double h = 0.02;
  FoamNetwork net = foamtest::DoubleBubble(1.0, 1.0, std::sqrt(0.75), h);
  const double total = net.TargetArea[0] + net.TargetArea[1];
  net.TargetArea = { 2.0 * total / 3.0, total / 3.0 };
  FoamSolver s;
  SolverParameters p = TensionOnly(1.0, 0.05, 3.0);
  p.AreaRampTime = 5.0;
  s.SetParameters(p);
  std::string error;
  ASSERT_TRUE(s.SetNetwork(net, error)) << error;
  double worstArea = 0.0;
  const int steps = Relax(s, 2000, 1e-9, 1e-5, 200, &worstArea);
  const FoamNetwork& out = s.Network();
  ASSERT_TRUE(ValidateNetwork(out, error)) << error;
  const double worstAngle = WorstJunctionError(out, false);
  double kLarge = 0.0, kSmall = 0.0, kWall = 0.0, worstFit = 0.0;
  double wallCentreX = 0.0;
  for (const FoamFilm& f : out.Films)
  {
    const CircleFit fit = FitCircle(FilmPoints(out, f));
    worstFit = std::max(worstFit, fit.MaxResidual / fit.Radius);
    if (f.Left >= 0 && f.Right >= 0)
    {
      kWall = 1.0 / fit.Radius;
      wallCentreX = fit.Centre.x;
    }
    else
    {
      (std::max(f.Left, f.Right) == 0 ? kLarge : kSmall) = 1.0 / fit.Radius;
    }
  }
  std::printf("unequal double bubble: %d steps, worst angle error %.3f deg, worst arc fit %.2e R, "
              "kappa large %.5f small %.5f wall %.5f (theory %.5f, ratio %.5f), area drift %.1e\n",
    steps, worstAngle, worstFit, kLarge, kSmall, kWall, kSmall - kLarge, kWall / (kSmall - kLarge), worstArea);
  EXPECT_LT(worstAngle, 1.0);
  EXPECT_LT(worstFit, 0.01);
  EXPECT_NEAR(kWall / (kSmall - kLarge), 1.0, 0.02);
  // The large bubble (region 0) is on the left: the wall bulges left, so
  // the centre of its circle lies far to the right, on the small side.
  EXPECT_GT(wallCentreX, 0.0);
}

TEST(FoamSolver, EqualDoubleBubbleHasStraightWall)
{
  // Start: radii 1.15 and 0.85 with a straight wall at x = 0, target areas
  // equal (ramped over 5). Relaxed: the wall is straight (max distance from
  // its chord < 1 % of the chord), and each cell's area matches
  // R^2 (2 pi / 3 + sqrt(3) / 4) for the measured arc radius within 1 %.
  FoamNetwork net = foamtest::DoubleBubble(1.15, 0.85, 0.7, 0.02);
  const double half = 0.5 * (net.TargetArea[0] + net.TargetArea[1]);
  net.TargetArea = { half, half };
  FoamSolver s;
  SolverParameters p = TensionOnly(1.0, 0.05, 3.0);
  p.AreaRampTime = 5.0;
  s.SetParameters(p);
  std::string error;
  ASSERT_TRUE(s.SetNetwork(net, error)) << error;
  const int steps = Relax(s, 2000, 1e-9, 1e-5, 200);
  const FoamNetwork& out = s.Network();
  double deviation = 0.0, chord = 0.0;
  std::vector<double> radius;
  for (const FoamFilm& f : out.Films)
  {
    const std::vector<Vec2> x = FilmPoints(out, f);
    if (f.Left >= 0 && f.Right >= 0)
    {
      const Vec2 a = x.front(), b = x.back();
      chord = Norm(b - a);
      for (const Vec2& q : x)
      {
        deviation = std::max(deviation, std::abs(Cross(b - a, q - a)) / chord);
      }
    }
    else
    {
      radius.push_back(FitCircle(x).Radius);
    }
  }
  ASSERT_EQ(radius.size(), 2u);
  const double R = 0.5 * (radius[0] + radius[1]);
  const double theory = R * R * (2.0 * Pi / 3.0 + std::sqrt(3.0) / 4.0);
  std::printf("equal double bubble: %d steps, wall deviation %.2e of chord %.4f, arc radii %.5f %.5f, "
              "cell area %.6f vs R^2(2pi/3+sqrt3/4) = %.6f, worst angle error %.3f deg\n",
    steps, deviation / chord, chord, radius[0], radius[1], half, theory, WorstJunctionError(out, false));
  EXPECT_LT(deviation / chord, 0.01);
  EXPECT_NEAR(half / theory, 1.0, 0.01);
  EXPECT_NEAR(radius[0] / radius[1], 1.0, 0.01);
  EXPECT_LT(WorstJunctionError(out, false), 1.0);
}

TEST(FoamSolver, SymmetricTripleBubbleMeetsAt120)
{
  // Walls start at 90, 200 and 330 deg (not symmetric), equal targets: all
  // four junctions must relax to 120 +- 1 deg.
  const double angles[3] = { 0.5 * Pi, 200.0 * Pi / 180.0, 330.0 * Pi / 180.0 };
  FoamNetwork net = foamtest::TripleBubble(angles, 1.0, 0.35, 0.02);
  const double mean = (net.TargetArea[0] + net.TargetArea[1] + net.TargetArea[2]) / 3.0;
  net.TargetArea.assign(3, mean);
  FoamSolver s;
  SolverParameters p = TensionOnly(1.0, 0.05, 3.0);
  p.AreaRampTime = 5.0;
  s.SetParameters(p);
  std::string error;
  ASSERT_TRUE(s.SetNetwork(net, error)) << error;
  const double before = WorstJunctionError(s.Network(), false);
  const int steps = Relax(s, 3000, 1e-9, 1e-5, 200);
  int junctions = 0;
  const double after = WorstJunctionError(s.Network(), false, &junctions);
  std::printf("triple bubble: %d steps, %d junctions, worst angle error %.2f deg at the start, %.3f deg relaxed\n",
    steps, junctions, before, after);
  EXPECT_EQ(junctions, 4);
  EXPECT_GT(before, 10.0); // the start is far from Plateau's law
  EXPECT_LT(after, 1.0);
}

TEST(FoamSolver, HexagonalClusterRelaxesTo120)
{
  // 19 equal hexagons (side 1) with corners jittered by up to 0.15: every
  // interior junction relaxes to 120 +- 1 deg; areas exact.
  FoamNetwork net = foamtest::Honeycomb(2, 0, 1.0, 0.15, 0.05);
  double mean = 0.0;
  for (double a : net.TargetArea)
  {
    mean += a / net.TargetArea.size();
  }
  net.TargetArea.assign(net.TargetArea.size(), mean);
  FoamSolver s;
  SolverParameters p = TensionOnly(1.0, 0.05, 2.0);
  p.AreaRampTime = 2.0;
  s.SetParameters(p);
  std::string error;
  ASSERT_TRUE(s.SetNetwork(net, error)) << error;
  ASSERT_EQ(s.Network().RegionCount(), 19u);
  int interior = 0;
  const double before = WorstJunctionError(s.Network(), true, &interior);
  const int steps = Relax(s, 4000, 1e-9, 1e-5, 200);
  const double after = WorstJunctionError(s.Network(), true);
  const double all = WorstJunctionError(s.Network(), false);
  std::printf("19-bubble cluster: %d steps, %d interior junctions, worst interior angle error %.2f deg at the "
              "start, %.3f deg relaxed (all junctions %.3f)\n",
    steps, interior, before, after, all);
  EXPECT_EQ(interior, 24);
  EXPECT_GT(before, 3.0);
  EXPECT_LT(after, 1.0);
  EXPECT_TRUE(ValidateNetwork(s.Network(), error)) << error;
}

TEST(FoamSolver, T1SwapsTheShortFilm)
{
  // Four bubbles around a short film between top (0) and bottom (2) whose
  // junction films pull it shorter (they leave it at 80 deg, beyond 60):
  // the film must shrink below 0.1 h and swap (T1Count > 0); afterwards left
  // (1) and right (3) share a film, top and bottom none; the network stays
  // valid and the areas exact (1e-9) at every step, through the swap.
  const double h = 0.05;
  FoamNetwork net = foamtest::FourBubbleT1(2.0 * h, 2.0, h);
  FoamSolver s;
  s.SetParameters(TensionOnly(1.0, 0.02, 3.0));
  std::string error;
  ASSERT_TRUE(s.SetNetwork(net, error)) << error;
  int stepAtT1 = -1;
  double worst = 0.0;
  for (int k = 0; k < 3000 && (stepAtT1 < 0 || k < stepAtT1 + 200); ++k)
  {
    ASSERT_EQ(s.Step(), FoamSolver::Status::Ok) << s.LastError();
    ASSERT_TRUE(ValidateNetwork(s.Network(), error)) << "step " << k << ": " << error;
    const std::vector<double> a = RegionAreas(s.Network());
    for (std::size_t r = 0; r < a.size(); ++r)
    {
      worst = std::max(worst, std::abs(a[r] / s.CurrentTargetArea(static_cast<int>(r)) - 1.0));
    }
    if (stepAtT1 < 0 && s.T1Count() > 0)
    {
      stepAtT1 = k;
    }
  }
  bool leftRight = false, topBottom = false;
  double newLength = 0.0;
  for (const FoamFilm& f : s.Network().Films)
  {
    const int lo = std::min(f.Left, f.Right), hi = std::max(f.Left, f.Right);
    if (lo == 1 && hi == 3)
    {
      leftRight = true;
      for (std::size_t k = 0; k + 1 < f.Points.size(); ++k)
      {
        newLength += Norm(s.Network().X[f.Points[k + 1]] - s.Network().X[f.Points[k]]);
      }
    }
    topBottom = topBottom || (lo == 0 && hi == 2);
  }
  std::printf("T1: at step %d, %lld T1s, new film %.4f long (h %.3f) 200 steps later, worst area error %.1e\n",
    stepAtT1, s.T1Count(), newLength, h, worst);
  EXPECT_GT(s.T1Count(), 0);
  EXPECT_TRUE(leftRight);
  EXPECT_FALSE(topBottom);
  EXPECT_GT(newLength, 0.3 * h); // tension lengthens the new film
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(WorstJunctionError(s.Network(), true), 1.0);
}

TEST(FoamSolver, GrowingBubblesMergeIntoAWall)
{
  // Two separate bubbles (R = 1, centres 2.2 apart) whose areas grow to
  // pi 1.3^2 over 5 time units press into each other: at no step may their
  // films cross (ValidateNetwork: no crossing, every boundary closed,
  // positive areas), areas are exact (1e-9) at every step, they merge into
  // one wall between bubbles 0 and 1 with two junctions, and the pair
  // relaxes to the equal double bubble: 120 +- 1 deg at both junctions.
  std::vector<std::vector<Vec2>> loops(2);
  const int n = 126;
  for (int k = 0; k < 2; ++k)
  {
    for (int i = 0; i < n; ++i)
    {
      const double t = 2 * Pi * i / n;
      loops[k].push_back({ (k == 0 ? -1.1 : 1.1) + std::cos(t), std::sin(t) });
    }
  }
  const double grown = Pi * 1.3 * 1.3;
  FoamSolver s;
  SolverParameters p = TensionOnly(1.0, 0.05, 3.0);
  p.AreaRampTime = 5.0;
  s.SetParameters(p);
  std::string error;
  ASSERT_TRUE(s.SetNetwork(NetworkFromLoops(loops, { grown, grown }), error)) << error;
  double worst = 0.0;
  int mergedAt = -1;
  for (int k = 0; k < 1500; ++k)
  {
    ASSERT_EQ(s.Step(), FoamSolver::Status::Ok) << s.LastError();
    ASSERT_TRUE(ValidateNetwork(s.Network(), error)) << "step " << k << ": " << error;
    const std::vector<double> a = RegionAreas(s.Network());
    for (int r = 0; r < 2; ++r)
    {
      worst = std::max(worst, std::abs(a[r] / s.CurrentTargetArea(r) - 1.0));
    }
    if (mergedAt < 0 && s.MergeCount() > 0)
    {
      mergedAt = k;
    }
  }
  int walls = 0;
  for (const FoamFilm& f : s.Network().Films)
  {
    walls += std::min(f.Left, f.Right) == 0 && std::max(f.Left, f.Right) == 1;
  }
  int junctions = 0;
  const double angle = WorstJunctionError(s.Network(), false, &junctions);
  std::printf("contact: merged at step %d (%lld merges), %d wall(s), %d junctions, worst angle error %.3f deg, "
              "worst area error %.1e\n",
    mergedAt, s.MergeCount(), walls, junctions, angle, worst);
  EXPECT_GE(s.MergeCount(), 1);
  EXPECT_EQ(walls, 1);
  EXPECT_EQ(junctions, 2);
  EXPECT_LT(angle, 1.0);
  EXPECT_LT(worst, 1e-9);
}

TEST(FoamSolver, LoneCircleHasLaplaceCorrection)
{
  // METHOD.md section 2: steady per-step correction (sigma / R) dt^2 within
  // 1 %, as BubbleSolver's LaplacePressureCorrection.
  const double R = 2.0, sigma = 1.5, dt = 1e-3;
  std::vector<Vec2> c(256);
  for (int i = 0; i < 256; ++i)
  {
    c[i] = { 1.0 + R * std::cos(2 * Pi * i / 256), 1.0 + R * std::sin(2 * Pi * i / 256) };
  }
  FoamSolver s;
  s.SetParameters(TensionOnly(sigma, dt, 0.0));
  std::string error;
  ASSERT_TRUE(s.SetNetwork(NetworkFromLoops({ c }), error)) << error;
  const double area0 = RegionArea(s.Network(), 0);
  for (int k = 0; k < 100; ++k)
  {
    ASSERT_EQ(s.Step(), FoamSolver::Status::Ok) << s.LastError();
  }
  const double ratio = s.LastCorrection()[0] / (dt * dt) / (sigma / R);
  std::printf("foam Laplace: lambda/dt^2 / (sigma/R) = %.6f\n", ratio);
  EXPECT_NEAR(ratio, 1.0, 0.01);
  EXPECT_NEAR(RegionArea(s.Network(), 0) / area0, 1.0, 1e-12);
}

namespace
{
/// Projection of the radius onto cos(n theta) about the centroid (arc-length weighted).
double ModeAmplitude(const std::vector<Vec2>& x, int mode)
{
  const Vec2 c = AreaCentroid(x);
  double num = 0.0, den = 0.0;
  const std::size_t n = x.size();
  for (std::size_t i = 0; i < n; ++i)
  {
    const Vec2 d = x[i] - c;
    const double th = std::atan2(d.y, d.x);
    const double w = 0.5 * (Norm(x[(i + 1) % n] - x[i]) + Norm(x[i] - x[(i + n - 1) % n]));
    num += w * Norm(d) * std::cos(mode * th);
    den += w * std::cos(mode * th) * std::cos(mode * th);
  }
  return num / den;
}

/// Angular frequency from the zero crossings of the mode amplitude.
template <class Solver, class Loop>
double MeasureOmega(Solver& solver, Loop loop, int mode, double dt, int steps)
{
  std::vector<double> crossings;
  double prev = ModeAmplitude(loop(solver), mode);
  for (int k = 0; k < steps; ++k)
  {
    EXPECT_EQ(static_cast<int>(solver.Step()), 0);
    const double cur = ModeAmplitude(loop(solver), mode);
    if ((prev > 0.0) != (cur > 0.0))
    {
      crossings.push_back(dt * (k + prev / (prev - cur)));
    }
    prev = cur;
  }
  if (crossings.size() < 3)
  {
    return 0.0;
  }
  return Pi * (crossings.size() - 1) / (crossings.back() - crossings.front());
}
} // namespace

TEST(FoamSolver, LoneFilmOscillatesLikeBubbleSolver)
{
  // A lone closed film is today's bubble: small mode-n oscillations at
  // omega_n^2 = sigma (n^2 - 1) / R^2 within 1 % (BubbleSolver's tolerance,
  // METHOD.md section 2), and within 0.2 % of BubbleSolver's own measured
  // frequency on the same loop (R = 1, N = 256, dt = 1e-3, amplitude 1e-3).
  for (int mode : { 2, 3 })
  {
    std::vector<Vec2> c(256);
    for (int i = 0; i < 256; ++i)
    {
      const double t = 2 * Pi * i / 256, r = 1.0 + 1e-3 * std::cos(mode * t);
      c[i] = { r * std::cos(t), r * std::sin(t) };
    }
    const double dt = 1e-3, omega = std::sqrt(mode * mode - 1.0);
    const int steps = static_cast<int>(3.2 * 2.0 * Pi / omega / dt);
    const SolverParameters p = TensionOnly(1.0, dt, 0.0);
    BubbleSolver b;
    b.SetParameters(p);
    b.AddLoop(c, 0.0);
    FoamSolver f;
    f.SetParameters(p);
    std::string error;
    ASSERT_TRUE(f.SetNetwork(NetworkFromLoops({ c }), error)) << error;
    const double wb = MeasureOmega(b, [](const BubbleSolver& s) { return s.Loops()[0].X; }, mode, dt, steps);
    const double wf = MeasureOmega(f, [](const FoamSolver& s) { return RegionLoops(s.Network())[0]; }, mode, dt, steps);
    std::printf("mode %d: omega foam %.6f, BubbleSolver %.6f, theory %.6f\n", mode, wf, wb, omega);
    EXPECT_NEAR(wf / omega, 1.0, 0.01);
    EXPECT_NEAR(wf / wb, 1.0, 0.002);
    EXPECT_NEAR(RegionArea(f.Network(), 0) / SignedArea(b.Loops()[0].X), 1.0, 1e-12);
  }
}

TEST(FoamSolver, LargeTimeStepStaysStable)
{
  // The defaults (dt = 0.1, sigma = 0.5) at EdgeLength 0.2, far beyond the
  // explicit limit dt < h sqrt(1 / sigma) = 0.28 h... here 0.1 > 0.057:
  // semi-implicit tension keeps the 19-bubble cluster finite and its areas
  // exact for 300 steps.
  FoamNetwork net = foamtest::Honeycomb(2, 0, 1.0, 0.15, 0.2);
  SolverParameters p;
  p.DrivingStrength = 0.0;
  p.AreaRampTime = 0.0;
  FoamSolver s;
  s.SetParameters(p);
  std::string error;
  ASSERT_TRUE(s.SetNetwork(net, error)) << error;
  Relax(s, 300, 1e-9);
  double vmax = 0.0;
  for (const Vec2& v : s.Network().V)
  {
    vmax = std::max(vmax, Norm(v));
  }
  EXPECT_LT(vmax, 1.0);
  EXPECT_TRUE(ValidateNetwork(s.Network(), error)) << error;
}

TEST(FoamSolver, DriveActsOnOutsideFilmsOnly)
{
  // A disk target of radius 2 around a double bubble of radius 1: the
  // Region force pushes the outer films outwards (inside the target) and
  // leaves the wall free.
  const int N = 200;
  const double spacing = 0.05;
  std::vector<float> phi(N * N);
  for (int j = 0; j < N; ++j)
  {
    for (int i = 0; i < N; ++i)
    {
      const double x = -5.0 + i * spacing, y = -5.0 + j * spacing;
      phi[j * N + i] = static_cast<float>(std::hypot(x, y) - 2.0);
    }
  }
  DriverFieldView field;
  field.Grid.nx = N;
  field.Grid.ny = N;
  field.Grid.origin[0] = field.Grid.origin[1] = -5.0;
  field.Grid.spacing[0] = field.Grid.spacing[1] = spacing;
  field.SignedDistance = phi.data();
  FoamSolver s;
  SolverParameters p;
  p.AreaRampTime = 0.0;
  s.SetParameters(p);
  s.SetField(&field);
  std::string error;
  ASSERT_TRUE(s.SetNetwork(foamtest::DoubleBubble(1.0, 1.0, std::sqrt(0.75), 0.05), error)) << error;
  ASSERT_EQ(s.Step(), FoamSolver::Status::Ok) << s.LastError();
  s.UpdateDiagnostics();
  const FoamNetwork& net = s.Network();
  int outward = 0, outer = 0;
  for (const FoamFilm& f : net.Films)
  {
    for (std::size_t k = 1; k + 1 < f.Points.size(); ++k)
    {
      const std::size_t i = f.Points[k];
      const Vec2 d = s.Drive()[i];
      if (f.Left >= 0 && f.Right >= 0)
      {
        EXPECT_EQ(d.x, 0.0);
        EXPECT_EQ(d.y, 0.0);
      }
      else
      {
        ++outer;
        const Vec2 c{ f.Left == 0 || f.Right == 0 ? -0.5 : 0.5, 0.0 }; // the arc's centre
        outward += Dot(d, net.X[i] - c) > 0.0;
      }
    }
  }
  EXPECT_GT(outer, 0);
  EXPECT_EQ(outward, outer);
  // Curvature: about 1 / R = 1 on the outer arcs (convex seen from the bubble).
  for (const FoamFilm& f : net.Films)
  {
    if (f.Right == OutsideRegion)
    {
      EXPECT_NEAR(s.Curvature()[f.Points[f.Points.size() / 2]], 1.0, 0.05);
    }
  }
}

TEST(FoamSolver, BadInputsAreReported)
{
  FoamSolver s;
  EXPECT_EQ(s.Step(), FoamSolver::Status::BadParameters);
  EXPECT_NE(s.LastError().find("SetNetwork"), std::string::npos);
  FoamNetwork bad = foamtest::DoubleBubble(1.0, 1.0, 0.8, 0.05);
  bad.Films[0].Right = bad.Films[0].Left;
  std::string error;
  EXPECT_FALSE(s.SetNetwork(bad, error));
  EXPECT_NE(error.find("Left == Right"), std::string::npos);
  ASSERT_TRUE(s.SetNetwork(foamtest::DoubleBubble(1.0, 1.0, 0.8, 0.05), error)) << error;
  SolverParameters p;
  p.TimeStep = -1.0;
  s.SetParameters(p);
  EXPECT_EQ(s.Step(), FoamSolver::Status::BadParameters);
  EXPECT_NE(s.LastError().find("TimeStep"), std::string::npos);
  // A huge time step with a strong drive ends with an error, not a crash.
  p = SolverParameters{};
  p.TimeStep = 1e6;
  p.SurfaceTension = 1e6;
  s.SetParameters(p);
  FoamSolver::Status st = FoamSolver::Status::Ok;
  for (int k = 0; k < 50 && st == FoamSolver::Status::Ok; ++k)
  {
    st = s.Step();
  }
  SUCCEED() << "status " << static_cast<int>(st) << ": " << s.LastError();
}

TEST(FoamSolver, CopiesAreSnapshots)
{
  FoamSolver s;
  s.SetParameters(TensionOnly(1.0, 0.05, 2.0));
  std::string error;
  ASSERT_TRUE(s.SetNetwork(foamtest::DoubleBubble(1.1, 0.9, 0.7, 0.05), error)) << error;
  for (int k = 0; k < 10; ++k)
  {
    ASSERT_EQ(s.Step(), FoamSolver::Status::Ok);
  }
  FoamSolver copy = s;
  for (int k = 0; k < 10; ++k)
  {
    ASSERT_EQ(s.Step(), FoamSolver::Status::Ok);
    ASSERT_EQ(copy.Step(), FoamSolver::Status::Ok);
  }
  ASSERT_EQ(copy.Network().X.size(), s.Network().X.size());
  for (std::size_t i = 0; i < s.Network().X.size(); ++i)
  {
    EXPECT_EQ(copy.Network().X[i].x, s.Network().X[i].x);
    EXPECT_EQ(copy.Network().X[i].y, s.Network().X[i].y);
  }
  EXPECT_EQ(copy.StepCount(), 20);
}
