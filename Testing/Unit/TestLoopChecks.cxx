// bubbleflow::LoopSelfIntersects: simple and self-intersecting loops, exact
// agreement with a brute-force O(N^2) check on random loops, and speed on a
// million points.
#include "LoopChecks.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace
{
using bubbleflow::LoopIntersection;
using bubbleflow::LoopSelfIntersects;
using bubbleflow::Vec2;
constexpr double Pi = 3.14159265358979323846;

std::vector<Vec2> Circle(std::size_t n, double r = 10.0, double cx = 0.0, double cy = 0.0)
{
  std::vector<Vec2> x(n);
  for (std::size_t k = 0; k < n; ++k)
  {
    const double t = 2.0 * Pi * static_cast<double>(k) / static_cast<double>(n);
    x[k] = { cx + r * std::cos(t), cy + r * std::sin(t) };
  }
  return x;
}

/// Figure-eight (x = sin t, y = sin 2t / 2) crossing itself once at the
/// origin, between vertices (the samples are offset by half a step).
std::vector<Vec2> FigureEight(std::size_t n, double scale = 10.0)
{
  std::vector<Vec2> x(n);
  for (std::size_t k = 0; k < n; ++k)
  {
    const double t = 2.0 * Pi * (static_cast<double>(k) + 0.5) / static_cast<double>(n);
    x[k] = { scale * std::sin(t), 0.5 * scale * std::sin(2.0 * t) };
  }
  return x;
}

double Orient(Vec2 a, Vec2 b, Vec2 c)
{
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

bool Touch(Vec2 a, Vec2 b, Vec2 c, Vec2 d)
{
  auto on = [](Vec2 p, Vec2 q, Vec2 r) {
    return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
      r.y <= std::max(p.y, q.y);
  };
  const double o1 = Orient(a, b, c), o2 = Orient(a, b, d), o3 = Orient(c, d, a), o4 = Orient(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
    return true;
  return (o1 == 0 && on(a, b, c)) || (o2 == 0 && on(a, b, d)) || (o3 == 0 && on(c, d, a)) ||
    (o4 == 0 && on(c, d, b));
}

/// Reference: every pair of edges.
bool BruteForce(const std::vector<Vec2>& x)
{
  const std::size_t n = x.size();
  for (std::size_t k = 0; k < n; ++k)
  {
    const Vec2 p = x[(k + n - 1) % n], q = x[k], r = x[(k + 1) % n];
    if (Orient(p, q, r) == 0.0 && ((p.x - q.x) * (r.x - q.x) + (p.y - q.y) * (r.y - q.y)) > 0.0)
      return true;
  }
  for (std::size_t e = 0; e < n; ++e)
    for (std::size_t f = e + 1; f < n; ++f)
    {
      if ((e + 1) % n == f || (f + 1) % n == e)
        continue;
      if (Touch(x[e], x[(e + 1) % n], x[f], x[(f + 1) % n]))
        return true;
    }
  return false;
}
} // namespace

TEST(LoopChecks, SimpleLoopsPass)
{
  EXPECT_FALSE(LoopSelfIntersects({ { 0, 0 }, { 1, 0 }, { 0, 1 } }));
  EXPECT_FALSE(LoopSelfIntersects({ { 0, 0 }, { 1, 0 }, { 1, 1 }, { 0, 1 } }));
  EXPECT_FALSE(LoopSelfIntersects({ { 0, 0 }, { 0, 1 }, { 1, 1 }, { 1, 0 } })); // clockwise
  EXPECT_FALSE(LoopSelfIntersects(Circle(7)));
  EXPECT_FALSE(LoopSelfIntersects(Circle(1000)));
  // Non-convex: an L shape and a thin comb whose teeth are closer than the mean edge.
  EXPECT_FALSE(LoopSelfIntersects({ { 0, 0 }, { 3, 0 }, { 3, 1 }, { 1, 1 }, { 1, 3 }, { 0, 3 } }));
  std::vector<Vec2> comb;
  for (int t = 0; t < 50; ++t)
  {
    comb.push_back({ t * 0.02, 0.0 });
    comb.push_back({ t * 0.02, 10.0 });
    comb.push_back({ t * 0.02 + 0.01, 10.0 });
    comb.push_back({ t * 0.02 + 0.01, 0.0 });
  }
  comb.push_back({ 1.0, -1.0 });
  comb.push_back({ 0.0, -1.0 });
  // The first tooth's left side goes down to (0, -1): make it a valid loop.
  comb.front() = { 0.0, -0.5 };
  EXPECT_EQ(LoopSelfIntersects(comb), BruteForce(comb));
  EXPECT_FALSE(LoopSelfIntersects(comb));
}

TEST(LoopChecks, CrossingsAreFound)
{
  LoopIntersection where;
  // Bow tie: edges 0 and 2 cross at (0.5, 0.5).
  ASSERT_TRUE(LoopSelfIntersects({ { 0, 0 }, { 1, 1 }, { 1, 0 }, { 0, 1 } }, &where));
  EXPECT_EQ(where.EdgeA, 0u);
  EXPECT_EQ(where.EdgeB, 2u);
  EXPECT_NEAR(where.Point.x, 0.5, 1e-12);
  EXPECT_NEAR(where.Point.y, 0.5, 1e-12);
  // Figure-eight: crosses at the origin.
  ASSERT_TRUE(LoopSelfIntersects(FigureEight(41), &where));
  EXPECT_NEAR(where.Point.x, 0.0, 1e-9);
  EXPECT_NEAR(where.Point.y, 0.0, 1e-9);
  // A vertex lying on a non-adjacent edge (the loop touches itself).
  EXPECT_TRUE(LoopSelfIntersects({ { 0, 0 }, { 4, 0 }, { 4, 4 }, { 2, 0 }, { 0, 4 } }));
  // Doubling back along itself (a zero-width spike).
  EXPECT_TRUE(LoopSelfIntersects({ { 0, 0 }, { 4, 0 }, { 2, 0 }, { 2, 3 } }));
  // Two vertices at the same place (a pinch).
  EXPECT_TRUE(LoopSelfIntersects({ { 0, 0 }, { 2, 1 }, { 4, 0 }, { 4, 2 }, { 2, 1 }, { 0, 2 } }));
}

TEST(LoopChecks, DegenerateInputIsLeftToCleanLoop)
{
  EXPECT_FALSE(LoopSelfIntersects({}));
  EXPECT_FALSE(LoopSelfIntersects({ { 0, 0 }, { 1, 0 } }));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(LoopSelfIntersects({ { 0, 0 }, { nan, 0 }, { 1, 1 }, { 0, 1 } }));
  EXPECT_FALSE(LoopSelfIntersects({ { 0, 0 }, { inf, 0 }, { 1, 1 }, { 0, 1 } }));
  // All points equal (CleanLoop refuses it first): degenerate, reported as
  // touching itself, and no crash.
  EXPECT_TRUE(LoopSelfIntersects({ { 1, 1 }, { 1, 1 }, { 1, 1 }, { 1, 1 } }));
}

TEST(LoopChecks, ExtremeCoordinates)
{
  const double big = std::numeric_limits<double>::max() / 4.0;
  std::vector<Vec2> c = Circle(100, big);
  EXPECT_FALSE(LoopSelfIntersects(c));
  EXPECT_TRUE(LoopSelfIntersects(FigureEight(100, big)));
  EXPECT_FALSE(LoopSelfIntersects(Circle(100, 1e-300, 1e-290, 0.0)));
  EXPECT_TRUE(LoopSelfIntersects(FigureEight(100, 1e-300)));
  // Extent beyond DBL_MAX: coordinates from -big*3 to +big*3 (difference overflows).
  EXPECT_FALSE(LoopSelfIntersects(Circle(64, 3.0 * big)));
  EXPECT_TRUE(LoopSelfIntersects(FigureEight(64, 3.0 * big)));
}

// Found by FuzzBubbleSolver: nearly vertical edges a hair right of a grid
// column boundary (x ~ 1e-50, dx ~ 1e-58). The padded column range then
// included a column the segment does not reach, and extrapolating its steep
// line there spanned ~1e54 grid rows (gigabytes of bucket entries).
TEST(LoopChecks, SteepEdgesBesideAColumnBoundary)
{
  std::vector<Vec2> x;
  const int side = 100;
  for (int i = 0; i < side; ++i) // bottom, right, top
    x.push_back({ i / double(side), 0.0 });
  for (int i = 0; i < side; ++i)
    x.push_back({ 1.0, i / double(side) });
  for (int i = 0; i < side; ++i)
    x.push_back({ 1.0 - i / double(side), 1.0 });
  for (int i = 0; i < side; ++i) // left side, zig-zagging by 3e-58 at x ~ 1e-50
    x.push_back({ i == 0 ? 0.0 : 1e-50 + ((i % 2) ? 3e-58 : 0.0), 1.0 - i / double(side) });
  ASSERT_FALSE(BruteForce(x));
  EXPECT_FALSE(LoopSelfIntersects(x));
  EXPECT_FALSE(bubbleflow::LoopCrossesItselfFast(x));
  x[250] = { 1e-50 - 1e-58, 0.5 }; // a top vertex pulled across the left side
  ASSERT_TRUE(BruteForce(x));
  EXPECT_TRUE(LoopSelfIntersects(x));
}

TEST(LoopChecks, AgreesWithBruteForceOnRandomLoops)
{
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int simple = 0, crossing = 0;
  for (int trial = 0; trial < 3000; ++trial)
  {
    const std::size_t n = 3 + rng() % 30;
    std::vector<Vec2> x(n);
    if (trial % 3 == 0)
    {
      // Star-shaped (simple) loop: random radii at increasing angles.
      for (std::size_t k = 0; k < n; ++k)
      {
        const double t = 2.0 * Pi * (static_cast<double>(k) + 0.4 * u(rng)) / static_cast<double>(n);
        const double r = 1.0 + 0.9 * u(rng);
        x[k] = { r * std::cos(t), r * std::sin(t) };
      }
    }
    else
    {
      // Random points, some on a coarse lattice so that touching and
      // collinear cases occur.
      for (auto& p : x)
      {
        p = trial % 3 == 1 ? Vec2{ u(rng), u(rng) }
                           : Vec2{ std::round(3 * u(rng)), std::round(3 * u(rng)) };
      }
    }
    // Drop consecutive duplicates, as CleanLoop would.
    std::vector<Vec2> clean;
    for (const Vec2& p : x)
      if (clean.empty() || p.x != clean.back().x || p.y != clean.back().y)
        clean.push_back(p);
    while (clean.size() > 1 && clean.back().x == clean.front().x && clean.back().y == clean.front().y)
      clean.pop_back();
    if (clean.size() < 3)
      continue;
    const bool expected = BruteForce(clean);
    ASSERT_EQ(LoopSelfIntersects(clean), expected) << "trial " << trial;
    (expected ? crossing : simple) += 1;
  }
  EXPECT_GT(simple, 500);
  EXPECT_GT(crossing, 500);
}

TEST(LoopChecks, MillionPointsIsFast)
{
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(LoopSelfIntersects(Circle(1000000, 1000.0)));
  EXPECT_TRUE(LoopSelfIntersects(FigureEight(1000001, 1000.0)));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // About 0.3 s in a Release build; generous for sanitizer builds.
  EXPECT_LT(seconds, 20.0);
}
