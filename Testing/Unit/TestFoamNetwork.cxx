// The foam network's bookkeeping (FoamNetwork.h): areas, junction degrees,
// loop conversions, and ValidateNetwork on bad inputs (each one named).
#include "FoamNetwork.h"
#include "FoamTestNetworks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace bubbleflow;
using foamtest::Pi;

namespace
{
std::vector<Vec2> Circle(Vec2 c, double r, int n)
{
  std::vector<Vec2> x(n);
  for (int i = 0; i < n; ++i)
  {
    const double t = 2.0 * Pi * i / n;
    x[i] = { c.x + r * std::cos(t), c.y + r * std::sin(t) };
  }
  return x;
}

/// Area of a lens-cut disk: the part of a disk of radius r beyond a chord at
/// distance -d (d > 0: the centre is on the kept side) from its centre.
double DiskBeyondChord(double r, double d)
{
  // Disk minus the circular segment on the far side of the chord.
  const double segment = r * r * std::acos(d / r) - d * std::sqrt(r * r - d * d);
  return Pi * r * r - segment;
}

void ExpectInvalid(const FoamNetwork& net, const std::string& fragment)
{
  std::string error;
  EXPECT_FALSE(ValidateNetwork(net, error));
  EXPECT_NE(error.find(fragment), std::string::npos) << "error was: " << error;
}
} // namespace

TEST(FoamNetwork, DoubleBubbleAreasAndDegrees)
{
  // Two circles of radii 1.2 and 0.9 crossing at (0, +-0.8): each cell is its
  // disk beyond the straight wall on the y axis; the polygon converges at
  // second order in the spacing (error ~ area x (h / r)^2 / 12 < 2e-5).
  const double r1 = 1.2, r2 = 0.9, c = 0.8, h = 0.01;
  const FoamNetwork net = foamtest::DoubleBubble(r1, r2, c, h);
  std::string error;
  ASSERT_TRUE(ValidateNetwork(net, error)) << error;
  ASSERT_EQ(net.Films.size(), 3u);
  const std::vector<double> a = RegionAreas(net);
  const double a1 = DiskBeyondChord(r1, std::sqrt(r1 * r1 - c * c));
  const double a2 = DiskBeyondChord(r2, std::sqrt(r2 * r2 - c * c));
  EXPECT_NEAR(a[0] / a1, 1.0, 2e-5);
  EXPECT_NEAR(a[1] / a2, 1.0, 2e-5);
  EXPECT_DOUBLE_EQ(RegionArea(net, 0), a[0]);
  const std::vector<int> deg = JunctionDegrees(net);
  int junctions = 0;
  for (std::size_t i = 0; i < deg.size(); ++i)
  {
    EXPECT_TRUE(deg[i] == 2 || deg[i] == 3) << "vertex " << i << " degree " << deg[i];
    junctions += deg[i] == 3;
  }
  EXPECT_EQ(junctions, 2);
  // Bubbles output: each loop closes and has its region's area.
  const std::vector<std::vector<Vec2>> loops = RegionLoops(net);
  ASSERT_EQ(loops.size(), 2u);
  for (int r = 0; r < 2; ++r)
  {
    FoamNetwork one = NetworkFromLoops({ loops[r] });
    EXPECT_NEAR(RegionArea(one, 0), a[r], 1e-12 * a[r]);
  }
}

TEST(FoamNetwork, LoopsRoundTrip)
{
  const std::vector<std::vector<Vec2>> loops = { Circle({ 0, 0 }, 1.0, 64), Circle({ 5, 0 }, 2.0, 100) };
  const FoamNetwork net = NetworkFromLoops(loops, { 0.0, 7.0 });
  std::string error;
  ASSERT_TRUE(ValidateNetwork(net, error)) << error;
  EXPECT_NEAR(net.TargetArea[0], 0.5 * 64 * std::sin(2 * Pi / 64), 1e-12); // own area when 0
  EXPECT_EQ(net.TargetArea[1], 7.0);
  for (int d : JunctionDegrees(net))
  {
    EXPECT_EQ(d, 2);
  }
  const std::vector<std::vector<Vec2>> back = RegionLoops(net);
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k)
  {
    ASSERT_EQ(back[k].size(), loops[k].size());
    for (std::size_t i = 0; i < loops[k].size(); ++i)
    {
      EXPECT_EQ(back[k][i].x, loops[k][i].x);
      EXPECT_EQ(back[k][i].y, loops[k][i].y);
    }
  }
}

TEST(FoamNetwork, HoneycombIsValid)
{
  const FoamNetwork net = foamtest::Honeycomb(2, 0, 1.0, 0.1, 0.1);
  std::string error;
  ASSERT_TRUE(ValidateNetwork(net, error)) << error;
  EXPECT_EQ(net.RegionCount(), 19u);
  // 19 hexagons: 42 walls and outer films between 42 + 12 junctions... count
  // junctions instead: every corner shared by 3 cells or on the rim with 2.
  int junctions = 0;
  for (int d : JunctionDegrees(net))
  {
    junctions += d >= 3;
  }
  EXPECT_EQ(junctions, 36); // 54 corners of the patch minus its 18 rim corners of one cell
}

TEST(FoamNetwork, BadInputsAreNamed)
{
  const FoamNetwork good = foamtest::DoubleBubble(1.0, 1.0, 0.8, 0.05);
  std::string error;
  ASSERT_TRUE(ValidateNetwork(good, error)) << error;

  { // a film end that does not meet the others: its own copy of the junction
    FoamNetwork net = good;
    net.X.push_back(net.X[net.Films[0].Points.back()]);
    net.Films[0].Points.back() = net.X.size() - 1;
    net.V.push_back({});
    ExpectInvalid(net, "must end at a junction");
  }
  { // the wall's Regions reversed: neither bubble's boundary closes
    FoamNetwork net = good;
    for (FoamFilm& f : net.Films)
    {
      if (f.Left >= 0 && f.Right >= 0)
      {
        std::swap(f.Left, f.Right);
      }
    }
    ExpectInvalid(net, "does not close up");
  }
  { // a clockwise lone bubble: negative area
    FoamNetwork net = NetworkFromLoops({ Circle({ 0, 0 }, 1.0, 32) });
    std::swap(net.Films[0].Left, net.Films[0].Right);
    net.Films[0].Left = OutsideRegion;
    net.Films[0].Right = 0;
    ExpectInvalid(net, "Left and Right are probably swapped");
  }
  { // a region without a boundary
    FoamNetwork net = good;
    net.TargetArea.push_back(1.0);
    ExpectInvalid(net, "region 2 has no boundary");
  }
  { // two overlapping lone bubbles cross
    const FoamNetwork net = NetworkFromLoops({ Circle({ 0, 0 }, 1.0, 32), Circle({ 1, 0 }, 1.0, 32) });
    ExpectInvalid(net, "cross");
  }
  { // a NaN coordinate
    FoamNetwork net = good;
    net.X[5].x = std::numeric_limits<double>::quiet_NaN();
    ExpectInvalid(net, "NaN");
  }
  { // Left == Right
    FoamNetwork net = good;
    net.Films[0].Right = net.Films[0].Left;
    ExpectInvalid(net, "Left == Right");
  }
  { // a region id beyond TargetArea
    FoamNetwork net = good;
    net.Films[0].Left = 5;
    ExpectInvalid(net, "outside [-1, 2)");
  }
  { // a vertex id beyond X
    FoamNetwork net = good;
    net.Films[1].Points[1] = net.X.size() + 3;
    ExpectInvalid(net, "refers to vertex");
  }
  { // a film of one point
    FoamNetwork net = good;
    net.Films[1].Points.resize(1);
    ExpectInvalid(net, "point ids");
  }
  { // velocities of the wrong size
    FoamNetwork net = good;
    net.V.pop_back();
    ExpectInvalid(net, "velocities");
  }
  { // a non-positive target area
    FoamNetwork net = good;
    net.TargetArea[1] = 0.0;
    ExpectInvalid(net, "positive finite target area");
  }
  { // two films sharing an interior vertex
    FoamNetwork net = NetworkFromLoops({ Circle({ 0, 0 }, 1.0, 32), Circle({ 5, 0 }, 1.0, 32) });
    net.Films[1].Points[3] = net.Films[0].Points[3];
    ExpectInvalid(net, "may share only their end points");
  }
  { // no films
    ExpectInvalid(FoamNetwork{}, "no films");
  }
}
