// Front-tracking pinch-off (BubbleSolver step 5, SplitAtSelfCrossings): a
// self-crossing loop is cut and reconnected at its crossings, the inverted
// lobe is dropped, and the bubble keeps its identity, target area and
// velocities; a loop that never crosses itself is untouched.
#include "BubbleSolver.h"
#include "LoopChecks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace
{
using namespace bubbleflow;
constexpr double Pi = 3.14159265358979323846;

/// Figure-eight x = s sin t, y = -s sin 2t / 2: the right lobe (x > 0) runs
/// counter-clockwise, the left one clockwise; `grow` scales the right lobe so
/// the two differ in area.
std::vector<Vec2> FigureEight(std::size_t n, double s = 10.0, double grow = 1.5)
{
  std::vector<Vec2> x(n);
  for (std::size_t k = 0; k < n; ++k)
  {
    const double t = 2.0 * Pi * (static_cast<double>(k) + 0.5) / static_cast<double>(n);
    const double px = s * std::sin(t);
    x[k] = { px > 0.0 ? grow * px : px, -0.5 * s * std::sin(2.0 * t) * (px > 0.0 ? grow : 1.0) };
  }
  return x;
}

std::vector<Vec2> Circle(std::size_t n, double r, double cx = 0.0)
{
  std::vector<Vec2> x(n);
  for (std::size_t k = 0; k < n; ++k)
  {
    const double t = 2.0 * Pi * static_cast<double>(k) / static_cast<double>(n);
    x[k] = { cx + r * std::cos(t), r * std::sin(t) };
  }
  return x;
}
} // namespace

TEST(PinchOff, SplitsFigureEightIntoTwoSimpleLobes)
{
  const std::vector<Vec2> x = FigureEight(200);
  ASSERT_TRUE(LoopSelfIntersects(x));
  std::vector<Vec2> v(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
  {
    v[i] = { 1.0, static_cast<double>(i) };
  }
  const std::vector<LoopPiece> pieces = SplitAtSelfCrossings(x, v);
  ASSERT_EQ(pieces.size(), 2u);
  int positive = 0, negative = 0;
  std::size_t total = 0;
  for (const LoopPiece& p : pieces)
  {
    EXPECT_FALSE(LoopSelfIntersects(p.X));
    EXPECT_EQ(p.V.size(), p.X.size());
    EXPECT_NEAR(p.Area, SignedArea(p.X), 1e-9);
    positive += p.Area > 0.0;
    negative += p.Area < 0.0;
    total += p.X.size();
    for (const Vec2& vi : p.V)
    {
      EXPECT_DOUBLE_EQ(vi.x, 1.0); // carried along (or interpolated) with the vertices
    }
  }
  EXPECT_EQ(positive, 1);
  EXPECT_EQ(negative, 1);
  EXPECT_EQ(total, x.size() + 2); // the crossing point joins both pieces
  // Lobe areas: the right lobe is grow^2 times the left one (area 2 s^2 / 3
  // each for the plain figure-eight, up to the polygon's sampling).
  const double lobe = 2.0 * 100.0 / 3.0;
  for (const LoopPiece& p : pieces)
  {
    EXPECT_NEAR(std::abs(p.Area), p.Area > 0.0 ? 2.25 * lobe : lobe, 0.01 * lobe);
  }
}

TEST(PinchOff, SimpleLoopComesBackUnchanged)
{
  const std::vector<Vec2> x = Circle(64, 5.0);
  const std::vector<LoopPiece> pieces = SplitAtSelfCrossings(x, {});
  ASSERT_EQ(pieces.size(), 1u);
  ASSERT_EQ(pieces[0].X.size(), x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
  {
    EXPECT_EQ(pieces[0].X[i].x, x[i].x);
    EXPECT_EQ(pieces[0].X[i].y, x[i].y);
  }
}

TEST(PinchOff, SeveralCrossingsGiveSimplePieces)
{
  // A rose-like curve r = 10 + 6 cos(5 t) traversed twice with a shift
  // crosses itself many times; every piece must come back simple.
  const std::size_t n = 2000;
  std::vector<Vec2> x(n);
  for (std::size_t k = 0; k < n; ++k)
  {
    const double t = 4.0 * Pi * (static_cast<double>(k) + 0.37) / static_cast<double>(n);
    const double r = 10.0 + 6.0 * std::cos(2.5 * t);
    x[k] = { r * std::cos(t), r * std::sin(t) };
  }
  ASSERT_TRUE(LoopSelfIntersects(x));
  const std::vector<LoopPiece> pieces = SplitAtSelfCrossings(x, {});
  ASSERT_GE(pieces.size(), 2u);
  for (const LoopPiece& p : pieces)
  {
    EXPECT_GE(p.X.size(), 3u);
    EXPECT_FALSE(LoopSelfIntersects(p.X));
  }
}

TEST(PinchOff, SolverKeepsTheBubbleAndDropsTheInvertedLobe)
{
  // Two bubbles: a figure-eight (as if a thin tip had been pushed through
  // itself) and a plain circle. Pinch-off keeps the figure-eight's positive
  // lobe as bubble 0 with its absolute target area, drops the inverted lobe,
  // and leaves bubble 1 alone.
  BubbleSolver solver;
  SolverParameters p;
  p.AreaRampTime = 0.0;
  solver.SetParameters(p);
  const std::vector<Vec2> eight = FigureEight(200);
  const std::vector<Vec2> circle = Circle(100, 5.0, 60.0);
  solver.AddLoop(eight, 500.0); // bubble 0
  solver.AddLoop(circle, 0.0);  // bubble 1
  for (std::size_t i = 0; i < solver.Loops()[0].V.size(); ++i)
  {
    solver.Loops()[0].V[i] = { 0.25, -0.5 };
  }
  const std::vector<Vec2> circleBefore = solver.Loops()[1].X;

  EXPECT_FALSE(solver.PinchOff(1));
  ASSERT_TRUE(solver.PinchOff(0));
  EXPECT_EQ(solver.PinchOffCount(), 1);
  ASSERT_EQ(solver.Loops().size(), 2u);
  const BubbleLoop& kept = solver.Loops()[0];
  EXPECT_FALSE(LoopSelfIntersects(kept.X));
  EXPECT_GT(SignedArea(kept.X), 0.0);
  EXPECT_NEAR(SignedArea(kept.X), 2.25 * 200.0 / 3.0, 2.0); // the larger, CCW lobe
  EXPECT_GT(AreaCentroid(kept.X).x, 0.0);                    // ... on the right
  EXPECT_EQ(kept.TargetArea, 500.0);                          // bookkeeping stays absolute
  EXPECT_EQ(kept.V.size(), kept.X.size());
  EXPECT_EQ(kept.Curvature.size(), kept.X.size());
  EXPECT_EQ(kept.Drive.size(), kept.X.size());
  for (const Vec2& vi : kept.V)
  {
    EXPECT_DOUBLE_EQ(vi.x, 0.25);
    EXPECT_DOUBLE_EQ(vi.y, -0.5);
  }
  EXPECT_EQ(solver.Loops()[1].X.size(), circleBefore.size());

  // Stepping on: tension only (no field); the area correction restores bubble
  // 0's absolute target area, and the loops stay simple.
  for (int s = 0; s < 20; ++s)
  {
    ASSERT_EQ(solver.Step(), BubbleSolver::Status::Ok) << solver.LastError();
  }
  EXPECT_NEAR(SignedArea(solver.Loops()[0].X), 500.0, 1e-6 * 500.0);
  EXPECT_NEAR(SignedArea(solver.Loops()[1].X), SignedArea(circle), 1e-6 * SignedArea(circle));
  for (const BubbleLoop& l : solver.Loops())
  {
    EXPECT_FALSE(LoopSelfIntersects(l.X));
    EXPECT_EQ(l.V.size(), l.X.size());
  }
}

TEST(PinchOff, NeverCrossingRunIsUnchanged)
{
  // A tension-only circle never crosses itself: no pinch-off happens.
  BubbleSolver solver;
  solver.AddLoop(Circle(80, 8.0), 0.0);
  for (int s = 0; s < 50; ++s)
  {
    ASSERT_EQ(solver.Step(), BubbleSolver::Status::Ok);
  }
  EXPECT_EQ(solver.PinchOffCount(), 0);
}

TEST(PinchOff, FastCheckAgreesWithLoopSelfIntersects)
{
  // Random star-shaped loops with noise (some cross, some do not), figure-
  // eights and circles: the solver's per-step check gives the same answer.
  std::uint64_t state = 12345;
  auto uniform = [&state]() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  int crossing = 0;
  for (int trial = 0; trial < 400; ++trial)
  {
    const std::size_t n = 4 + static_cast<std::size_t>(uniform() * 300);
    const double noise = uniform() * 0.6;
    std::vector<Vec2> x(n);
    for (std::size_t k = 0; k < n; ++k)
    {
      const double t = 2.0 * Pi * (static_cast<double>(k) + 4.0 * noise * (uniform() - 0.5)) / static_cast<double>(n);
      const double r = 10.0 * (1.0 + noise * (uniform() - 0.5));
      x[k] = { r * std::cos(t), r * std::sin(t) };
    }
    const bool slow = LoopSelfIntersects(x);
    crossing += slow;
    EXPECT_EQ(LoopCrossesItselfFast(x), slow) << "trial " << trial;
  }
  EXPECT_GT(crossing, 20);
  EXPECT_LT(crossing, 380);
  EXPECT_TRUE(LoopCrossesItselfFast(FigureEight(500)));
  EXPECT_FALSE(LoopCrossesItselfFast(Circle(500, 3.0)));
  // A spike doubling back exactly along itself.
  EXPECT_TRUE(LoopCrossesItselfFast({ { 0, 0 }, { 4, 0 }, { 2, 0 }, { 2, 3 } }));
}
