/**
 * @file TestInsetSeed.cxx
 * @brief The inset seed (Filters/Core/InsetSeed.h): level sets of the inside
 * distance, their depth, their topology, the connected components.
 */
#include "InsetSeed.h"
#include "LoopChecks.h"
#include "ShapeMetrics.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace
{
using namespace bubbleflow;

Grid2D MakeGrid(int nx, int ny, double h = 1.0)
{
  Grid2D g;
  g.nx = nx;
  g.ny = ny;
  g.spacing[0] = g.spacing[1] = h;
  return g;
}

/// Pixel centres (i, j) with (i - cx)^2 + (j - cy)^2 <= r^2 are inside.
void AddDisk(const Grid2D& g, std::vector<std::uint8_t>& m, double cx, double cy, double r)
{
  for (int j = 0; j < g.ny; ++j)
  {
    for (int i = 0; i < g.nx; ++i)
    {
      if ((i - cx) * (i - cx) + (j - cy) * (j - cy) <= r * r)
      {
        m[static_cast<std::size_t>(j) * g.nx + i] = 1;
      }
    }
  }
}

void AddBox(const Grid2D& g, std::vector<std::uint8_t>& m, int i0, int j0, int i1, int j1)
{
  for (int j = j0; j <= j1; ++j)
  {
    for (int i = i0; i <= i1; ++i)
    {
      m[static_cast<std::size_t>(j) * g.nx + i] = 1;
    }
  }
}

/// Signed area: positive for a counter-clockwise loop.
double Area(const std::vector<Vec2>& x)
{
  double a = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k)
  {
    const Vec2& p = x[k];
    const Vec2& q = x[(k + 1) % x.size()];
    a += 0.5 * (p.x * q.y - q.x * p.y);
  }
  return a;
}

/// Pixels the loop encloses that are outside the mask: background a bubble
/// seeded there could never expel.
std::size_t EnclosedBackground(const Grid2D& g, const std::uint8_t* mask, const std::vector<Vec2>& loop)
{
  const std::vector<std::uint8_t> in = RasterizeLoops(g, { loop });
  std::size_t n = 0;
  for (std::size_t k = 0; k < in.size(); ++k)
  {
    n += in[k] && !mask[k];
  }
  return n;
}

TEST(InsetSeed, DiskInsetIsTheConcentricCircle)
{
  // A disk of pixel centres within R = 40.3. The distance transform measures
  // to the nearest outside pixel centre, which lies between R and R + 1 from
  // the disk's centre in every direction, and the level of depth 2 is 2.5 px
  // from it (the outline is half a pixel before that centre): the level set
  // is a circle of radius between R - 2.5 and R + 1 - 2.5.
  Grid2D g = MakeGrid(120, 110);
  std::vector<std::uint8_t> m(g.Size(), 0);
  AddDisk(g, m, 60.0, 54.0, 40.3);
  const auto loops = InsetOutlines(g, m.data(), 2.0);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_GT(Area(loops[0]), 0.0) << "counter-clockwise";
  double mean = 0.0;
  for (const Vec2& p : loops[0])
  {
    const double r = std::hypot(p.x - 60.0, p.y - 54.0);
    EXPECT_GT(r, 40.3 - 2.5 - 0.05);
    EXPECT_LT(r, 40.3 + 1.0 - 2.5 + 0.05);
    mean += r / loops[0].size();
  }
  EXPECT_NEAR(Area(loops[0]), M_PI * mean * mean, 0.01 * M_PI * mean * mean);
  EXPECT_FALSE(LoopSelfIntersects(loops[0]));
}

TEST(InsetSeed, WorldCoordinatesFollowOriginAndSpacing)
{
  Grid2D g = MakeGrid(60, 60);
  std::vector<std::uint8_t> m(g.Size(), 0);
  AddDisk(g, m, 30.0, 30.0, 20.3);
  Grid2D w = g;
  w.origin[0] = -7.0;
  w.origin[1] = 3.0;
  w.spacing[0] = w.spacing[1] = 0.25;
  const auto a = InsetOutlines(g, m.data(), 2.0);
  const auto b = InsetOutlines(w, m.data(), 0.5); // the same 2 pixels
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  ASSERT_EQ(a[0].size(), b[0].size());
  for (std::size_t k = 0; k < a[0].size(); ++k)
  {
    EXPECT_NEAR(b[0][k].x, -7.0 + 0.25 * a[0][k].x, 1e-12);
    EXPECT_NEAR(b[0][k].y, 3.0 + 0.25 * a[0][k].y, 1e-12);
  }
  // A mirrored grid (negative spacing) still gives a counter-clockwise loop.
  w.spacing[1] = -0.25;
  const auto c = InsetOutlines(w, m.data(), 0.5);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_GT(Area(c[0]), 0.0);
}

TEST(InsetSeed, ThinNeckMakesTheDepthShallower)
{
  // Two 30 px squares joined by a neck 3 px wide: at depth 2 the level set
  // splits in two; the seed halves the depth until it is one loop again.
  Grid2D g = MakeGrid(100, 50);
  std::vector<std::uint8_t> m(g.Size(), 0);
  AddBox(g, m, 5, 10, 34, 39);
  AddBox(g, m, 65, 10, 94, 39);
  AddBox(g, m, 35, 24, 64, 26);
  ASSERT_EQ(InsetOutlines(g, m.data(), 2.0).size(), 2u);
  InsetSeed seed;
  std::string error;
  ASSERT_TRUE(PlaceInsetSeed(g, m.data(), 2.0, seed, error)) << error;
  EXPECT_LT(seed.Depth, 1.5); // the neck is 3 px: a level deeper than 1.5 px cannot pass it
  EXPECT_GT(seed.Depth, 0.0);
  EXPECT_FALSE(seed.Split);
  // It reaches into both squares.
  double xmin = 1e9, xmax = -1e9;
  for (const Vec2& p : seed.Loop)
  {
    xmin = std::min(xmin, p.x);
    xmax = std::max(xmax, p.x);
  }
  EXPECT_LT(xmin, 10.0);
  EXPECT_GT(xmax, 89.0);
  EXPECT_EQ(EnclosedBackground(g, m.data(), seed.Loop), 0u);
  EXPECT_FALSE(LoopSelfIntersects(seed.Loop));
}

TEST(InsetSeed, DiagonalOnlyContactKeepsTheLargestPart)
{
  // Two squares touching at one pixel corner: 8-connected (one component),
  // but no level set above the outline joins them.
  Grid2D g = MakeGrid(60, 40);
  std::vector<std::uint8_t> m(g.Size(), 0);
  AddBox(g, m, 5, 5, 24, 24);
  AddBox(g, m, 25, 25, 34, 34);
  InsetSeed seed;
  std::string error;
  ASSERT_TRUE(PlaceInsetSeed(g, m.data(), 2.0, seed, error)) << error;
  EXPECT_TRUE(seed.Split);
  EXPECT_NEAR(Area(seed.Loop), 20.0 * 20.0, 0.1 * 400.0); // the big square's
  EXPECT_EQ(EnclosedBackground(g, m.data(), seed.Loop), 0u);
}

TEST(InsetSeed, HoleIsReportedAndTheOuterLoopKept)
{
  // A ring: the level set has an outer loop (counter-clockwise) and the
  // hole's (clockwise). One simple loop cannot leave the hole out.
  Grid2D g = MakeGrid(100, 100);
  std::vector<std::uint8_t> m(g.Size(), 0);
  AddDisk(g, m, 50.0, 50.0, 40.0);
  for (int j = 0; j < g.ny; ++j)
  {
    for (int i = 0; i < g.nx; ++i)
    {
      if (std::hypot(i - 50.0, j - 50.0) <= 20.0)
      {
        m[static_cast<std::size_t>(j) * g.nx + i] = 0;
      }
    }
  }
  const auto loops = InsetOutlines(g, m.data(), 2.0);
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_LT(Area(loops[0]) * Area(loops[1]), 0.0) << "one of each orientation";
  InsetSeed seed;
  std::string error;
  ASSERT_TRUE(PlaceInsetSeed(g, m.data(), 2.0, seed, error)) << error;
  EXPECT_EQ(seed.Holes, 1u);
  EXPECT_FALSE(seed.Split);
  EXPECT_GT(Area(seed.Loop), M_PI * 37.0 * 37.0);
}

TEST(InsetSeed, MaskOnTheImageBorderStaysInside)
{
  // The image border counts as outside: the loop lies within the image.
  Grid2D g = MakeGrid(40, 30);
  std::vector<std::uint8_t> m(g.Size(), 1);
  InsetSeed seed;
  std::string error;
  ASSERT_TRUE(PlaceInsetSeed(g, m.data(), 2.0, seed, error)) << error;
  for (const Vec2& p : seed.Loop)
  {
    EXPECT_GE(p.x, 1.5 - 1e-9);
    EXPECT_LE(p.x, 37.5 + 1e-9);
    EXPECT_GE(p.y, 1.5 - 1e-9);
    EXPECT_LE(p.y, 27.5 + 1e-9);
  }
}

TEST(InsetSeed, BadInputIsAnErrorWithAMessage)
{
  Grid2D g = MakeGrid(20, 20);
  std::vector<std::uint8_t> empty(g.Size(), 0);
  InsetSeed seed;
  std::string error;
  EXPECT_FALSE(PlaceInsetSeed(g, empty.data(), 2.0, seed, error));
  EXPECT_NE(error.find("no inside pixels"), std::string::npos) << error;
  std::vector<std::uint8_t> m(g.Size(), 0);
  AddDisk(g, m, 10, 10, 5);
  error.clear();
  EXPECT_FALSE(PlaceInsetSeed(g, m.data(), -1.0, seed, error));
  EXPECT_NE(error.find("depth"), std::string::npos) << error;
  error.clear();
  EXPECT_FALSE(PlaceInsetSeed(g, m.data(), std::nan(""), seed, error));
  EXPECT_FALSE(error.empty());
  error.clear();
  EXPECT_FALSE(PlaceInsetSeed(MakeGrid(0, 0), nullptr, 2.0, seed, error));
  EXPECT_FALSE(error.empty());
  EXPECT_TRUE(InsetOutlines(g, m.data(), 50.0).empty()) << "nothing that deep";
  EXPECT_TRUE(SplitComponents(g, empty.data()).empty());
}

TEST(InsetSeed, ResampleKeepsTheLoopAndSpacesPointsEvenly)
{
  const std::vector<Vec2> square{ { 0, 0 }, { 10, 0 }, { 10, 10 }, { 0, 10 } };
  const auto r = ResampleLoop(square, 40);
  ASSERT_EQ(r.size(), 40u);
  for (std::size_t k = 0; k < r.size(); ++k)
  {
    const Vec2& p = r[k];
    const Vec2& q = r[(k + 1) % r.size()];
    EXPECT_NEAR(std::hypot(q.x - p.x, q.y - p.y), 1.0, 1e-12); // perimeter 40, corners on samples
  }
  EXPECT_NEAR(Area(r), 100.0, 1e-9);
}

TEST(InsetSeed, ComponentsInReadingOrderWithTheirAreas)
{
  // Three parts: a speck (dropped), a disk on the right, a box on the left.
  Grid2D g = MakeGrid(100, 60, 0.5);
  g.origin[0] = 10.0;
  std::vector<std::uint8_t> m(g.Size(), 0);
  AddDisk(g, m, 75.0, 30.0, 15.0);
  AddBox(g, m, 5, 10, 24, 49);
  m[55 * g.nx + 50] = 1;
  std::size_t disk = 0;
  for (int j = 0; j < g.ny; ++j)
  {
    for (int i = 0; i < g.nx; ++i)
    {
      disk += (i - 75.0) * (i - 75.0) + (j - 30.0) * (j - 30.0) <= 225.0;
    }
  }
  std::size_t dropped = 0;
  const auto parts = SplitComponents(g, m.data(), &dropped);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(dropped, 1u);
  EXPECT_EQ(parts[0].PixelCount, 20u * 40u); // the box, on the left, first
  EXPECT_EQ(parts[1].PixelCount, disk);
  EXPECT_DOUBLE_EQ(parts[1].Area, disk * 0.25);
  // Each part's own grid holds it with one outside pixel all round, in the
  // same world position.
  const MaskComponent& box = parts[0];
  EXPECT_EQ(box.Grid.nx, 22);
  EXPECT_EQ(box.Grid.ny, 42);
  EXPECT_DOUBLE_EQ(box.Grid.origin[0], 10.0 + 4 * 0.5);
  EXPECT_DOUBLE_EQ(box.Grid.origin[1], 9 * 0.5);
  // Each part's seed lies in that part and nowhere else.
  for (const MaskComponent& part : parts)
  {
    InsetSeed seed;
    std::string error;
    ASSERT_TRUE(PlaceInsetSeed(part.Grid, part.Mask.data(), 1.0, seed, error)) << error;
    EXPECT_EQ(EnclosedBackground(part.Grid, part.Mask.data(), seed.Loop), 0u);
    const double a = Area(seed.Loop);
    EXPECT_GT(a, 0.7 * part.Area);
    EXPECT_LT(a, part.Area);
  }
}

// ---- The shipped targets: one loop, simple, inside, close to the outline ----

class InsetSeedTargets : public testing::TestWithParam<std::string>
{
};

TEST_P(InsetSeedTargets, OneSimpleLoopInsideTheShape)
{
  cv::Mat img =
    cv::imread(std::string(BUBBLEFLOW_DATA_DIR) + "/Targets/" + GetParam() + ".png", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(img.empty());
  cv::flip(img, img, 0);
  Grid2D g = MakeGrid(img.cols, img.rows);
  std::vector<std::uint8_t> m(g.Size());
  std::size_t count = 0;
  for (int j = 0; j < img.rows; ++j)
  {
    for (int i = 0; i < img.cols; ++i)
    {
      count += m[static_cast<std::size_t>(j) * g.nx + i] = img.at<std::uint8_t>(j, i) < 128;
    }
  }
  InsetSeed seed;
  std::string error;
  ASSERT_TRUE(PlaceInsetSeed(g, m.data(), DefaultInsetDepthPixels, seed, error)) << error;
  // Every shipped part is at least 10 px thick: the default depth fits.
  EXPECT_EQ(seed.Depth, DefaultInsetDepthPixels);
  EXPECT_FALSE(seed.Split);
  EXPECT_FALSE(LoopSelfIntersects(seed.Loop));
  EXPECT_EQ(EnclosedBackground(g, m.data(), seed.Loop), 0u);
  // The loop has the target's branches: it covers all but a band of about
  // depth + the half pixel of the outline along the perimeter, and nothing
  // of it is far from the outline. A convex tip of angle 2a retreats by
  // (depth + 0.5) / sin a along its axis: the star's 36-degree tips, the
  // sharpest of the suite, by 8.1 px; elsewhere the band is 2.5 px.
  const ShapeMetricsResult r = ComputeShapeMetrics(g, m.data(), { seed.Loop });
  const double tip = (DefaultInsetDepthPixels + 0.5) / std::sin(18.0 * M_PI / 180.0);
  EXPECT_LT(r.Hausdorff, GetParam() == "star" ? tip + 0.5 : DefaultInsetDepthPixels + 2.0);
  EXPECT_GT(Area(seed.Loop), 0.55 * count);
}

INSTANTIATE_TEST_SUITE_P(Shipped, InsetSeedTargets,
  testing::Values("circle", "ellipse", "square", "star", "heart", "crescent", "plus", "letter_L", "letter_S",
    "comb", "spiral", "bar", "hand"),
  [](const testing::TestParamInfo<std::string>& info) { return info.param; });

} // namespace
