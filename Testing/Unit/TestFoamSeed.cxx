// bubbleflow::FoamFromDisks and FoamFillingMask: double and triple bubbles
// against the exact power-diagram geometry, a 19-disk hexagonal cluster,
// separate disks, centroidal Voronoi fills of masks (areas, sites at their
// centroids, one simple boundary per bubble), and every bad input.
#include "FoamLabels.h"
#include "FoamSeed.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace
{
using bubbleflow::FoamFillReport;
using bubbleflow::FoamNetwork;
using bubbleflow::Vec2;
constexpr double Pi = 3.14159265358979323846;

/// Junction vertices (degree >= 3) of a network.
std::vector<std::size_t> Junctions(const FoamNetwork& net)
{
  const std::vector<int> deg = bubbleflow::JunctionDegrees(net);
  std::vector<std::size_t> j;
  for (std::size_t v = 0; v < deg.size(); ++v)
  {
    if (deg[v] >= 3)
    {
      j.push_back(v);
    }
  }
  return j;
}

/// Number of boundary cycles of region r (its films directed with r on the
/// left; a simple region has exactly one).
int BoundaryCycles(const FoamNetwork& net, int r)
{
  std::multimap<std::size_t, std::size_t> next; // start vertex -> end vertex
  int closed = 0;
  for (const auto& f : net.Films)
  {
    if (f.Left != r && f.Right != r)
    {
      continue;
    }
    if (f.Closed())
    {
      ++closed;
      continue;
    }
    const bool left = f.Left == r;
    next.emplace(left ? f.Points.front() : f.Points.back(), left ? f.Points.back() : f.Points.front());
  }
  int cycles = closed;
  while (!next.empty())
  {
    const std::size_t start = next.begin()->first;
    std::size_t cur = start;
    do
    {
      auto it = next.find(cur);
      if (it == next.end())
      {
        return -1; // does not close
      }
      cur = it->second;
      next.erase(it);
    } while (cur != start);
    ++cycles;
  }
  return cycles;
}

/// Circular-segment area cut off by the chords of region r's outer films
/// on circle (c, radius): what sampling the arcs removes from the exact cell.
double ArcDeficit(const FoamNetwork& net, int r, double radius)
{
  double deficit = 0.0;
  for (const auto& f : net.Films)
  {
    if (f.Left != r || f.Right != bubbleflow::OutsideRegion)
    {
      continue;
    }
    for (std::size_t k = 0; k + 1 < f.Points.size(); ++k)
    {
      const double chord = Norm(net.X[f.Points[k + 1]] - net.X[f.Points[k]]);
      const double phi = 2.0 * std::asin(std::min(1.0, chord / (2.0 * radius)));
      deficit += 0.5 * radius * radius * (phi - std::sin(phi));
    }
  }
  return deficit;
}

/// Area of the disk of radius R beyond a line at distance a from its centre.
double Cap(double R, double a) { return R * R * std::acos(a / R) - a * std::sqrt(R * R - a * a); }

void ExpectValid(const FoamNetwork& net)
{
  std::string error;
  EXPECT_TRUE(bubbleflow::ValidateNetwork(net, error)) << error;
  for (std::size_t r = 0; r < net.RegionCount(); ++r)
  {
    EXPECT_EQ(BoundaryCycles(net, static_cast<int>(r)), 1) << "region " << r;
  }
}

std::vector<Vec2> HexLattice(int rings, double d, Vec2 o)
{
  std::vector<Vec2> c;
  for (int q = -rings; q <= rings; ++q)
  {
    for (int r = std::max(-rings, -q - rings); r <= std::min(rings, -q + rings); ++r)
    {
      c.push_back({ o.x + d * (q + 0.5 * r), o.y + d * (std::sqrt(3.0) / 2.0) * r });
    }
  }
  // The centre first, so bubble 0 is the interior hexagon.
  std::stable_sort(c.begin(), c.end(), [o](Vec2 a, Vec2 b) { return Norm(a - o) < Norm(b - o) - 1e-9; });
  return c;
}
} // namespace

TEST(FoamFromDisks, EqualDoubleBubbleHasAStraightWallOnTheRadicalAxis)
{
  const double R = 40.0, d = 60.0, h = 1.0;
  FoamNetwork net;
  std::string error;
  ASSERT_TRUE(bubbleflow::FoamFromDisks({ { 100, 100 }, { 100 + d, 100 } }, { R, R }, {}, h, net, error)) << error;
  ExpectValid(net);
  ASSERT_EQ(net.RegionCount(), 2u);
  const std::vector<std::size_t> junctions = Junctions(net);
  ASSERT_EQ(junctions.size(), 2u);
  const std::vector<int> deg = bubbleflow::JunctionDegrees(net);
  const double yj = std::sqrt(R * R - 0.25 * d * d);
  for (std::size_t v : junctions)
  {
    EXPECT_EQ(deg[v], 3);
    EXPECT_NEAR(net.X[v].x, 100 + 0.5 * d, 1e-12);
    EXPECT_NEAR(std::abs(net.X[v].y - 100), yj, 1e-12);
  }
  int walls = 0;
  for (const auto& f : net.Films)
  {
    if (f.Right >= 0)
    {
      ++walls;
      EXPECT_EQ(f.Left, 0);
      EXPECT_EQ(f.Right, 1);
      for (std::size_t id : f.Points)
      {
        EXPECT_NEAR(net.X[id].x, 100 + 0.5 * d, 1e-12); // straight, on the radical axis
      }
      // Sampled at edge length h: 2 yj / h segments, rounded up.
      EXPECT_EQ(f.Points.size(), static_cast<std::size_t>(std::ceil(2 * yj / h)) + 1);
    }
  }
  EXPECT_EQ(walls, 1);
  // Exact cell: the disk less the cap beyond the wall; the polygon lacks only
  // the circular segments of its arc chords.
  const double exact = Pi * R * R - Cap(R, 0.5 * d);
  const std::vector<double> area = bubbleflow::RegionAreas(net);
  for (int k = 0; k < 2; ++k)
  {
    EXPECT_NEAR(area[k] + ArcDeficit(net, k, R), exact, 1e-9 * exact);
    EXPECT_LT(exact - area[k], exact * (h / R) * (h / R) / 6.0); // the stated discretisation error
    EXPECT_NEAR(net.TargetArea[k], area[k], 1e-12 * area[k]);
  }
}

TEST(FoamFromDisks, UnequalDoubleBubbleWallSitsOnTheRadicalAxis)
{
  const double r0 = 50.0, r1 = 30.0, d = 60.0;
  FoamNetwork net;
  std::string error;
  ASSERT_TRUE(bubbleflow::FoamFromDisks({ { 0, 0 }, { d, 0 } }, { r0, r1 }, { 0.0, 1234.5 }, 1.5, net, error)) << error;
  ExpectValid(net);
  const double a = (d * d + r0 * r0 - r1 * r1) / (2 * d); // radical axis x
  for (const auto& f : net.Films)
  {
    if (f.Right >= 0)
    {
      for (std::size_t id : f.Points)
      {
        EXPECT_NEAR(net.X[id].x, a, 1e-12);
      }
    }
  }
  const std::vector<double> area = bubbleflow::RegionAreas(net);
  const double exact0 = Pi * r0 * r0 - Cap(r0, a), exact1 = Pi * r1 * r1 - Cap(r1, d - a);
  EXPECT_NEAR(area[0] + ArcDeficit(net, 0, r0), exact0, 1e-9 * exact0);
  EXPECT_NEAR(area[1] + ArcDeficit(net, 1, r1), exact1, 1e-9 * exact1);
  EXPECT_NEAR(net.TargetArea[0], area[0], 1e-12 * area[0]); // 0: its own area
  EXPECT_DOUBLE_EQ(net.TargetArea[1], 1234.5);  // given
}

TEST(FoamFromDisks, SymmetricTripleBubble)
{
  const double R = 40.0, s = 60.0;
  const Vec2 o{ 200, 200 };
  std::vector<Vec2> c;
  for (int k = 0; k < 3; ++k)
  {
    const double t = Pi / 2 + 2 * Pi * k / 3;
    c.push_back({ o.x + s / std::sqrt(3.0) * std::cos(t), o.y + s / std::sqrt(3.0) * std::sin(t) });
  }
  FoamNetwork net;
  std::string error;
  ASSERT_TRUE(bubbleflow::FoamFromDisks(c, { R, R, R }, {}, 1.0, net, error)) << error;
  ExpectValid(net);
  const std::vector<std::size_t> j = Junctions(net);
  ASSERT_EQ(j.size(), 4u); // three on the outline, one power vertex inside
  const std::vector<int> deg = bubbleflow::JunctionDegrees(net);
  int centre = 0;
  for (std::size_t v : j)
  {
    EXPECT_EQ(deg[v], 3);
    centre += Norm(net.X[v] - o) < 1e-9 ? 1 : 0;
  }
  EXPECT_EQ(centre, 1);
  int walls = 0;
  for (const auto& f : net.Films)
  {
    walls += f.Right >= 0 ? 1 : 0;
  }
  EXPECT_EQ(walls, 3);
  const std::vector<double> area = bubbleflow::RegionAreas(net);
  // Exact cell: a third of the union, i.e. the disk less two caps beyond
  // the walls plus nothing (the walls meet inside the disk at the centre).
  for (int k = 0; k < 3; ++k)
  {
    EXPECT_NEAR(area[k], area[0], 1e-6 * area[0]); // the sampling is symmetric up to rounding
    EXPECT_GT(area[k], 0.0);
  }
}

TEST(FoamFromDisks, HexagonalClusterOf19HasOnlyDegree3Junctions)
{
  const double R = 40.0, d = 1.6 * R;
  const std::vector<Vec2> c = HexLattice(2, d, { 300, 300 });
  ASSERT_EQ(c.size(), 19u);
  FoamNetwork net;
  std::string error;
  ASSERT_TRUE(bubbleflow::FoamFromDisks(c, std::vector<double>(19, R), {}, 1.5, net, error)) << error;
  ExpectValid(net);
  ASSERT_EQ(net.RegionCount(), 19u);
  const std::vector<int> deg = bubbleflow::JunctionDegrees(net);
  const std::vector<std::size_t> j = Junctions(net);
  // The 24 lattice triangles each give a power vertex inside the cluster;
  // the other junctions are wall ends on the outline.
  int interior = 0;
  for (std::size_t v : j)
  {
    EXPECT_EQ(deg[v], 3) << "junction at " << net.X[v].x << ", " << net.X[v].y;
    interior += Norm(net.X[v] - Vec2{ 300, 300 }) < 2 * d ? 1 : 0;
  }
  EXPECT_GE(interior, 24);
  // The centre cell is the lattice's regular hexagon (circumradius d / sqrt 3
  // < R: no arc), of area sqrt(3) / 2 d^2 exactly.
  const double hexagon = std::sqrt(3.0) / 2.0 * d * d;
  EXPECT_NEAR(bubbleflow::RegionArea(net, 0), hexagon, 1e-9 * hexagon);
  int walls0 = 0;
  for (const auto& f : net.Films)
  {
    EXPECT_FALSE(f.Left == 0 && f.Right == bubbleflow::OutsideRegion);
    walls0 += (f.Left == 0 || f.Right == 0) ? 1 : 0;
  }
  EXPECT_EQ(walls0, 6);
}

TEST(FoamFromDisks, SeparateAndTouchingDisksAreClosedFilms)
{
  FoamNetwork net;
  std::string error;
  // Disks 1 and 2 touch exactly (distance = sum of radii): no wall.
  ASSERT_TRUE(bubbleflow::FoamFromDisks({ { 0, 0 }, { 200, 0 }, { 250, 0 } }, { 30, 20, 30 }, {}, 1.0, net, error)) << error;
  ExpectValid(net);
  ASSERT_EQ(net.Films.size(), 3u);
  EXPECT_TRUE(Junctions(net).empty());
  const std::vector<double> area = bubbleflow::RegionAreas(net);
  const double radii[3] = { 30, 20, 30 };
  for (int k = 0; k < 3; ++k)
  {
    EXPECT_TRUE(net.Films[k].Closed());
    EXPECT_EQ(net.Films[k].Left, k);
    const double exact = Pi * radii[k] * radii[k];
    EXPECT_NEAR(area[k] + ArcDeficit(net, k, radii[k]), exact, 1e-9 * exact);
  }
}

TEST(FoamFromDisks, SquareLatticeMakesFourFoldJunctions)
{
  // Four equal disks on a square: the power vertex is shared by four cells
  // (computed from different triples, merged by the tolerance).
  FoamNetwork net;
  std::string error;
  ASSERT_TRUE(bubbleflow::FoamFromDisks({ { 0, 0 }, { 50, 0 }, { 0, 50 }, { 50, 50 } }, { 40, 40, 40, 40 }, {}, 1.0, net, error)) << error;
  ExpectValid(net);
  const std::vector<int> deg = bubbleflow::JunctionDegrees(net);
  int four = 0;
  for (std::size_t v : Junctions(net))
  {
    four += deg[v] == 4 ? 1 : 0;
  }
  EXPECT_EQ(four, 1);
}

TEST(FoamFromDisks, BadInputsAreRefusedWithAReason)
{
  FoamNetwork net;
  std::string error;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto refuse = [&](const std::vector<Vec2>& c, const std::vector<double>& r, const std::vector<double>& a,
                  double h, const std::string& words) {
    error.clear();
    EXPECT_FALSE(bubbleflow::FoamFromDisks(c, r, a, h, net, error));
    EXPECT_NE(error.find(words), std::string::npos) << error;
    std::cout << "  [error] " << error << "\n";
    EXPECT_TRUE(net.Films.empty());
  };
  refuse({ { 0, 0 } }, { -1 }, {}, 1.0, "positive");
  refuse({ { 0, 0 } }, { 0 }, {}, 1.0, "positive");
  refuse({ { 0, 0 } }, { nan }, {}, 1.0, "positive");
  refuse({ { 0, 0 }, { 1, 0 } }, { 1 }, {}, 1.0, "one radius per centre");
  refuse({ { 0, 0 } }, { 1 }, { 1, 2 }, 1.0, "target areas");
  refuse({ { 0, 0 } }, { 1 }, { -3 }, 1.0, "target area of disk 0");
  refuse({ { nan, 0 } }, { 1 }, {}, 1.0, "finite");
  refuse({ { 5, 5 }, { 5, 5 } }, { 3, 4 }, {}, 1.0, "same centre");
  refuse({ { 0, 0 }, { 5, 0 } }, { 40, 10 }, {}, 1.0, "gives no bubble");
  refuse({ { 0, 0 } }, { 1e6 }, {}, 1e-3, "vertices");
  refuse({ { 0, 0 } }, { 1 }, {}, 0.0, "edge length");
  refuse({}, {}, {}, 1.0, "no disks");
  std::vector<Vec2> many(bubbleflow::MaximumFoamDisks + 1);
  for (std::size_t k = 0; k < many.size(); ++k)
  {
    many[k] = { 3.0 * static_cast<double>(k), 0.0 };
  }
  refuse(many, std::vector<double>(many.size(), 1.0), {}, 1.0, "fewer, larger");
}

namespace
{
bubbleflow::Grid2D Square(int n)
{
  bubbleflow::Grid2D g;
  g.nx = g.ny = n;
  return g;
}

std::vector<unsigned char> MaskOf(int n, bool (*inside)(int, int))
{
  std::vector<unsigned char> m(static_cast<std::size_t>(n) * n);
  for (int j = 0; j < n; ++j)
  {
    for (int i = 0; i < n; ++i)
    {
      m[static_cast<std::size_t>(j) * n + i] = inside(i, j) ? 1 : 0;
    }
  }
  return m;
}

void ExpectFillsMask(const FoamNetwork& net, const FoamFillReport& report, int n)
{
  ExpectValid(net);
  ASSERT_EQ(net.RegionCount(), static_cast<std::size_t>(n));
  double targets = 0.0, polygons = 0.0;
  const std::vector<double> area = bubbleflow::RegionAreas(net);
  for (int k = 0; k < n; ++k)
  {
    EXPECT_GT(area[k], 0.0);
    targets += net.TargetArea[k];
    polygons += area[k];
  }
  EXPECT_NEAR(targets, report.MaskArea, 0.01 * report.MaskArea);
  EXPECT_NEAR(polygons, report.MaskArea, 0.01 * report.MaskArea);
  std::cout << "  [measured] bubbles " << n << ", mask area " << report.MaskArea << ", sum TargetArea "
            << targets << ", sum polygon areas " << polygons << " ("
            << 100.0 * (polygons - report.MaskArea) / report.MaskArea << " %), Lloyd iterations "
            << report.Iterations << ", last shift " << report.LastShift << ", repaired pixels "
            << report.RepairedPixels << "\n";
}
} // namespace

TEST(FoamFillingMask, DiskFilledWith12BubblesIsACentroidalTessellation)
{
  const int n = 12;
  FoamNetwork net;
  FoamFillReport report;
  std::string error;
  const auto mask = MaskOf(200, [](int i, int j) { return std::hypot(i - 100.0, j - 100.0) <= 80.0; });
  ASSERT_TRUE(bubbleflow::FoamFillingMask(Square(200), mask, n, 1.5, 100, net, error, &report)) << error;
  ExpectFillsMask(net, report, n);
  double worst = 0.0;
  for (int k = 0; k < n; ++k)
  {
    worst = std::max(worst, Norm(report.Sites[k] - report.Centroids[k]));
  }
  std::cout << "  [measured] largest site-centroid distance " << worst << " px\n";
  EXPECT_LT(worst, 0.5);
  // A CVT of a disk has cells of similar area.
  const auto [lo, hi] = std::minmax_element(net.TargetArea.begin(), net.TargetArea.end());
  EXPECT_LT(*hi / *lo, 1.6);
  // Interior junctions of a Voronoi foam are triple points.
  const std::vector<int> deg = bubbleflow::JunctionDegrees(net);
  for (std::size_t v : Junctions(net))
  {
    EXPECT_LE(deg[v], 4);
  }
}

TEST(FoamFillingMask, SeparatePartsEachGetTheirOwnBubbles)
{
  FoamNetwork net;
  FoamFillReport report;
  std::string error;
  auto twoSquares = [](int i, int j) {
    return (i >= 10 && i < 60 && j >= 10 && j < 60) || (i >= 80 && i < 110 && j >= 10 && j < 40);
  };
  const auto mask = MaskOf(128, twoSquares);
  ASSERT_TRUE(bubbleflow::FoamFillingMask(Square(128), mask, 5, 1.0, 50, net, error, &report)) << error;
  ExpectFillsMask(net, report, 5);
  for (const auto& f : net.Films)
  {
    for (std::size_t id : f.Points)
    {
      EXPECT_FALSE(net.X[id].x > 61 && net.X[id].x < 79); // no film bridges the gap
    }
  }
  // One bubble for two parts cannot be.
  EXPECT_FALSE(bubbleflow::FoamFillingMask(Square(128), mask, 1, 1.0, 50, net, error));
  EXPECT_NE(error.find("separate parts"), std::string::npos) << error;
}

TEST(FoamFillingMask, ConcaveCombIsSplitIntoConnectedBubbles)
{
  // A comb: a spine and five 8 px teeth, where Voronoi cells straddle teeth.
  FoamNetwork net;
  FoamFillReport report;
  std::string error;
  auto comb = [](int i, int j) {
    return (j >= 10 && j < 30 && i >= 10 && i < 150) || (j >= 30 && j < 120 && i >= 10 && i < 150 && (i - 10) % 28 < 8);
  };
  const auto mask = MaskOf(160, comb);
  ASSERT_TRUE(bubbleflow::FoamFillingMask(Square(160), mask, 9, 1.5, 50, net, error, &report)) << error;
  ExpectFillsMask(net, report, 9);
}

TEST(FoamFillingMask, WorldUnitsFollowTheGrid)
{
  bubbleflow::Grid2D g = Square(100);
  g.origin[0] = -5.0;
  g.origin[1] = 7.0;
  g.spacing[0] = g.spacing[1] = 0.5;
  FoamNetwork net;
  FoamFillReport report;
  std::string error;
  const auto mask = MaskOf(100, [](int i, int j) { return std::hypot(i - 50.0, j - 50.0) <= 40.0; });
  ASSERT_TRUE(bubbleflow::FoamFillingMask(g, mask, 4, 0.75, 50, net, error, &report)) << error;
  ExpectFillsMask(net, report, 4);
  for (const Vec2& x : net.X)
  {
    EXPECT_LE(std::hypot(x.x - (-5.0 + 25.0), x.y - (7.0 + 25.0)), 20.5 + 1e-9);
  }
}

TEST(FoamFillingMask, BadInputsAreRefusedWithAReason)
{
  FoamNetwork net;
  std::string error;
  auto refuse = [&](const bubbleflow::Grid2D& g, const std::vector<unsigned char>& m, int n, double h,
                  int it, const std::string& words) {
    error.clear();
    EXPECT_FALSE(bubbleflow::FoamFillingMask(g, m, n, h, it, net, error));
    EXPECT_NE(error.find(words), std::string::npos) << error;
    std::cout << "  [error] " << error << "\n";
    EXPECT_TRUE(net.Films.empty());
  };
  const auto disk = MaskOf(64, [](int i, int j) { return std::hypot(i - 32.0, j - 32.0) <= 20.0; });
  refuse(Square(64), std::vector<unsigned char>(64 * 64, 0), 3, 1.0, 10, "no inside pixels");
  refuse(Square(64), disk, 0, 1.0, 10, "at least 1");
  refuse(Square(64), disk, -4, 1.0, 10, "at least 1");
  refuse(Square(64), MaskOf(64, [](int i, int j) { return i < 2 && j < 2; }), 5, 1.0, 10, "inside pixels");
  refuse(Square(64), std::vector<unsigned char>(10, 1), 3, 1.0, 10, "one value per pixel");
  refuse(Square(64), disk, 3, 0.0, 10, "edge length");
  refuse(Square(64), disk, 3, 1.0, -1, "iterations");
  // A hole far smaller than the bubbles lies inside one cell whatever the
  // count around it: that bubble would have a hole, so it is refused.
  const auto pinhole = MaskOf(64, [](int i, int j) {
    return std::hypot(i - 32.0, j - 32.0) <= 25.0 && !(i >= 44 && i < 46 && j >= 31 && j < 33);
  });
  refuse(Square(64), pinhole, 3, 1.0, 10, "hole");
}

namespace
{
/// The annulus of radii 10 and 25 about pixel (32, 32).
bool InRing(int i, int j)
{
  const double r = std::hypot(i - 32.0, j - 32.0);
  return r <= 25.0 && r >= 10.0;
}
} // namespace

TEST(FoamFillingMask, EveryHoleGetsBubblesAroundIt)
{
  // An annulus asked for 1 bubble gets 3 (BubblesPerHole): one bubble
  // cannot keep the hole open, three cut the ring into arcs.
  FoamNetwork net;
  FoamFillReport report;
  std::string error;
  const auto ring = MaskOf(64, [](int i, int j) { return InRing(i, j); });
  ASSERT_TRUE(bubbleflow::FoamFillingMask(Square(64), ring, 1, 1.0, 30, net, error, &report)) << error;
  EXPECT_EQ(report.Bubbles, bubbleflow::BubblesPerHole);
  ExpectFillsMask(net, report, bubbleflow::BubblesPerHole);
  // A word-like target: a bar four times the ring's area and the ring. By
  // area alone 4 bubbles would give the ring 1 (and fail); the ring gets
  // its 3 first and the bar the one left.
  const auto word = MaskOf(200, [](int i, int j) {
    return InRing(i, j) || (i >= 70 && i < 190 && j >= 12 && j < 52);
  });
  ASSERT_TRUE(bubbleflow::FoamFillingMask(Square(200), word, 4, 1.0, 30, net, error, &report)) << error;
  EXPECT_EQ(report.Bubbles, 4);
  ExpectFillsMask(net, report, 4);
  int onRing = 0;
  for (const Vec2& c : report.Centroids)
  {
    onRing += c.x < 64.0 ? 1 : 0;
  }
  EXPECT_EQ(onRing, 3) << "three bubbles around the ring's hole, one for the bar";
  // More than the holes need: shared by area, 1649 : 4800 pixels, so of
  // 20 bubbles the ring gets 5 (20 x 0.256 = 5.1) and the bar 15.
  ASSERT_TRUE(bubbleflow::FoamFillingMask(Square(200), word, 20, 1.0, 30, net, error, &report)) << error;
  EXPECT_EQ(report.Bubbles, 20);
  onRing = 0;
  for (const Vec2& c : report.Centroids)
  {
    onRing += c.x < 64.0 ? 1 : 0;
  }
  EXPECT_EQ(onRing, 5);
}

TEST(FoamFromLabels, StripesBecomeWallsAndCornerContactsAreFilled)
{
  // Three 10 x 12 stripes (bubbles 0, 1, 2) and, apart, a bubble 3 of two
  // pixels touching only at a corner: it must come out as one region.
  bubbleflow::Grid2D g;
  g.nx = 40;
  g.ny = 16;
  std::vector<int> labels(g.Size(), -1);
  for (int j = 2; j < 14; ++j)
  {
    for (int i = 2; i < 32; ++i)
    {
      labels[j * g.nx + i] = (i - 2) / 10;
    }
  }
  labels[5 * g.nx + 35] = 3;
  labels[6 * g.nx + 36] = 3;
  FoamNetwork net;
  std::string error;
  bubbleflow::LabelRepair repair;
  ASSERT_TRUE(bubbleflow::FoamFromLabels(g, labels, 4, 0.5, net, error, &repair)) << error;
  ExpectValid(net);
  EXPECT_EQ(repair.GrownPixels, 1u); // one outside pixel joined the corner contact
  EXPECT_DOUBLE_EQ(net.TargetArea[0], 120.0);
  EXPECT_DOUBLE_EQ(net.TargetArea[1], 120.0);
  EXPECT_DOUBLE_EQ(net.TargetArea[3], 3.0);
  // Two straight walls at x = 11.5 and 21.5 (pixel edges), four junctions.
  int walls = 0;
  for (const auto& f : net.Films)
  {
    if (f.Left >= 0 && f.Right >= 0)
    {
      ++walls;
      for (std::size_t id : f.Points)
      {
        EXPECT_TRUE(std::abs(net.X[id].x - 11.5) < 1e-12 || std::abs(net.X[id].x - 21.5) < 1e-12);
      }
    }
  }
  EXPECT_EQ(walls, 2);
  EXPECT_EQ(Junctions(net).size(), 4u);
  // Ids out of range are refused.
  labels[0] = 7;
  EXPECT_FALSE(bubbleflow::FoamFromLabels(g, labels, 4, 0.5, net, error));
  EXPECT_NE(error.find("has label 7"), std::string::npos) << error;
}
