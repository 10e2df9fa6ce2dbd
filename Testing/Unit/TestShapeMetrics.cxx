// Unit tests of the VTK-free shape metrics (Filters/Core/ShapeMetrics.h)
// against analytic shapes and the shipped target suite.
#include "ShapeMetrics.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <chrono>
#include <cmath>
#include <random>
#include <string>

namespace
{
using bubbleflow::ComputeShapeMetrics;
using bubbleflow::ConcaveCorners;
using bubbleflow::ConvexCorners;
using bubbleflow::Grid2D;
using bubbleflow::MaskOutlines;
using bubbleflow::RasterizeLoops;
using bubbleflow::Vec2;
using Loops = std::vector<std::vector<Vec2>>;

const double Pi = std::acos(-1.0);

Grid2D MakeGrid(int n, double spacing = 1.0, double ox = 0.0, double oy = 0.0)
{
  Grid2D g;
  g.nx = g.ny = n;
  g.spacing[0] = g.spacing[1] = spacing;
  g.origin[0] = ox;
  g.origin[1] = oy;
  return g;
}

std::vector<Vec2> CirclePolygon(Vec2 c, double r, int n = 1024)
{
  std::vector<Vec2> pts;
  for (int k = 0; k < n; ++k)
  {
    double a = 2.0 * Pi * k / n;
    pts.push_back({ c.x + r * std::cos(a), c.y + r * std::sin(a) });
  }
  return pts;
}

std::vector<std::uint8_t> DiskMask(const Grid2D& g, Vec2 c, double r)
{
  std::vector<std::uint8_t> m(g.Size(), 0);
  for (int j = 0; j < g.ny; ++j)
  {
    for (int i = 0; i < g.nx; ++i)
    {
      double x = g.origin[0] + i * g.spacing[0] - c.x;
      double y = g.origin[1] + j * g.spacing[1] - c.y;
      m[j * g.nx + i] = x * x + y * y <= r * r;
    }
  }
  return m;
}

/// Pixels i0..i1-1 x j0..j1-1 set: their edges are the lines i0 - 0.5 etc.
std::vector<std::uint8_t> BoxMask(const Grid2D& g, int i0, int j0, int i1, int j1)
{
  std::vector<std::uint8_t> m(g.Size(), 0);
  for (int j = j0; j < j1; ++j)
  {
    for (int i = i0; i < i1; ++i)
    {
      m[j * g.nx + i] = 1;
    }
  }
  return m;
}

/// Lens-area IoU of two equal disks of radius r whose centres are d apart.
double DiskIoU(double r, double d)
{
  double lens = 2.0 * r * r * std::acos(d / (2.0 * r)) - 0.5 * d * std::sqrt(4.0 * r * r - d * d);
  return lens / (2.0 * Pi * r * r - lens);
}

std::size_t Count(const std::vector<std::uint8_t>& m)
{
  std::size_t n = 0;
  for (auto v : m)
  {
    n += v != 0;
  }
  return n;
}

TEST(ShapeMetrics, CircleMatchesItsDisk)
{
  Grid2D g = MakeGrid(256);
  Vec2 c{ 128.3, 127.6 };
  auto mask = DiskMask(g, c, 60.0);
  auto r = ComputeShapeMetrics(g, mask.data(), { CirclePolygon(c, 60.0) });
  EXPECT_GT(r.IoU, 0.99);
  EXPECT_LT(r.Hausdorff, 1.0);
  EXPECT_LT(r.MeanDistance, 0.5);
  EXPECT_LT(r.AreaError, 0.01);
  EXPECT_EQ(r.CornerCount, 0);
  EXPECT_EQ(r.MaxCornerGap, 0.0);
}

TEST(ShapeMetrics, ShiftedCircleGivesShiftAndLensIoU)
{
  Grid2D g = MakeGrid(256);
  Vec2 c{ 128.0, 128.0 };
  const double radius = 60.0, shift = 5.0;
  auto mask = DiskMask(g, c, radius);
  auto r = ComputeShapeMetrics(g, mask.data(), { CirclePolygon({ c.x + shift, c.y }, radius) });
  EXPECT_NEAR(r.Hausdorff, shift, 0.75);
  const double expected = DiskIoU(radius, shift);
  EXPECT_LT(r.IoU, 0.95);
  EXPECT_NEAR(r.IoU, expected, 0.01 * expected);
  EXPECT_LT(r.AreaError, 0.01);
}

TEST(ShapeMetrics, DistancesAreInPixelsWhateverTheSpacing)
{
  // The shifted-circle case at 0.25 world units per pixel.
  const double h = 0.25;
  Grid2D g = MakeGrid(256, h, -10.0, 3.0);
  Vec2 c{ -10.0 + 128.0 * h, 3.0 + 128.0 * h };
  auto mask = DiskMask(g, c, 60.0 * h);
  auto r = ComputeShapeMetrics(g, mask.data(), { CirclePolygon({ c.x + 5.0 * h, c.y }, 60.0 * h) });
  EXPECT_NEAR(r.Hausdorff, 5.0, 0.75);
  EXPECT_NEAR(r.IoU, DiskIoU(60.0, 5.0), 0.01 * DiskIoU(60.0, 5.0));
}

TEST(ShapeMetrics, SquareHasFourConvexCornersCircleNone)
{
  Grid2D g = MakeGrid(200);
  auto square = BoxMask(g, 40, 50, 160, 150);
  auto corners = ConvexCorners(g, square.data());
  ASSERT_EQ(corners.size(), 4u);
  // Each sits on a true pixel-edge corner of the box.
  for (const Vec2& p : corners)
  {
    double dx = std::min(std::abs(p.x - 39.5), std::abs(p.x - 159.5));
    double dy = std::min(std::abs(p.y - 49.5), std::abs(p.y - 149.5));
    EXPECT_LT(std::hypot(dx, dy), 0.2) << p.x << " " << p.y;
  }
  EXPECT_TRUE(ConcaveCorners(g, square.data()).empty());

  auto disk = DiskMask(g, { 100.0, 100.0 }, 70.0);
  EXPECT_TRUE(ConvexCorners(g, disk.data()).empty());
  EXPECT_TRUE(ConcaveCorners(g, disk.data()).empty());
  auto small = DiskMask(g, { 100.0, 100.0 }, 12.0);
  EXPECT_TRUE(ConvexCorners(g, small.data()).empty());
}

TEST(ShapeMetrics, RoundedCornerGap)
{
  Grid2D g = MakeGrid(200);
  auto square = BoxMask(g, 40, 40, 160, 160); // edges at 39.5 and 159.5
  for (double rho : { 4.0, 10.0, 20.0 })
  {
    // The same square with its upper right corner rounded to radius rho.
    const double lo = 39.5, hi = 159.5;
    std::vector<Vec2> poly{ { lo, lo }, { hi, lo } };
    for (int k = 0; k <= 64; ++k)
    {
      double a = 0.5 * Pi * k / 64.0;
      poly.push_back({ hi - rho + rho * std::cos(a), hi - rho + rho * std::sin(a) });
    }
    poly.push_back({ lo, hi });
    auto r = ComputeShapeMetrics(g, square.data(), { poly });
    EXPECT_EQ(r.CornerCount, 4);
    EXPECT_NEAR(r.MaxCornerGap, rho * (std::sqrt(2.0) - 1.0), 0.5) << "rho " << rho;
  }
}

TEST(ShapeMetrics, AreaErrorScalesWithTheCurve)
{
  // A 100 x 100 px box at 2 world units per pixel against squares of side
  // s * 200 world units: AreaError = |s^2 - 1|.
  Grid2D g = MakeGrid(200, 2.0, 5.0, -7.0);
  auto mask = BoxMask(g, 50, 50, 150, 150);
  const Vec2 c{ 5.0 + 2.0 * 99.5, -7.0 + 2.0 * 99.5 };
  for (double s : { 0.8, 1.0, 1.1, 1.5 })
  {
    double h = 100.0 * s;
    // Clockwise on purpose: the area is taken as an absolute value.
    std::vector<Vec2> sq{ { c.x - h, c.y - h }, { c.x - h, c.y + h }, { c.x + h, c.y + h }, { c.x + h, c.y - h } };
    auto r = ComputeShapeMetrics(g, mask.data(), { sq });
    EXPECT_NEAR(r.AreaError, std::abs(s * s - 1.0), 1e-9) << "scale " << s;
    EXPECT_NEAR(bubbleflow::LoopsArea({ sq }), 4.0 * h * h, 1e-6);
  }
}

TEST(ShapeMetrics, RasterizedCircleCountMatchesArea)
{
  Grid2D g = MakeGrid(300);
  for (double r : { 20.0, 50.0, 120.0 })
  {
    auto raster = RasterizeLoops(g, { CirclePolygon({ 150.2, 149.7 }, r, 2000) });
    double area = Pi * r * r;
    EXPECT_NEAR(static_cast<double>(Count(raster)), area, 0.01 * area) << "r " << r;
  }
}

TEST(ShapeMetrics, RasterizerIsEvenOddAndUsesPixelCentres)
{
  Grid2D g = MakeGrid(20);
  // Square from 2.5 to 9.5: pixels 3..9 inclusive (centres inside).
  std::vector<Vec2> outer{ { 2.5, 2.5 }, { 9.5, 2.5 }, { 9.5, 9.5 }, { 2.5, 9.5 } };
  std::vector<Vec2> hole{ { 4.5, 4.5 }, { 4.5, 7.5 }, { 7.5, 7.5 }, { 7.5, 4.5 } };
  auto raster = RasterizeLoops(g, { outer, hole });
  EXPECT_EQ(Count(raster), 49u - 9u);
  EXPECT_EQ(raster[3 * 20 + 3], 1);
  EXPECT_EQ(raster[6 * 20 + 6], 0);
  EXPECT_EQ(raster[2 * 20 + 2], 0);
  // Loops partly outside the grid are clipped, not rejected.
  auto clipped = RasterizeLoops(g, { { { -5.0, -5.0 }, { 4.5, -5.0 }, { 4.5, 4.5 }, { -5.0, 4.5 } } });
  EXPECT_EQ(Count(clipped), 25u);
}

TEST(ShapeMetrics, OutlinesBoundTheMaskExactly)
{
  // Random blobs with holes: the outline loops lie on pixel edges, are dense,
  // and rasterise back to exactly the mask (inside on the left).
  Grid2D g = MakeGrid(64, 0.5, 1.0, 2.0);
  std::mt19937 rng(7);
  std::vector<std::uint8_t> mask(g.Size(), 0);
  for (int blob = 0; blob < 12; ++blob)
  {
    double cx = 8 + rng() % 48, cy = 8 + rng() % 48, r = 2 + rng() % 8;
    bool hole = blob % 3 == 2;
    for (int j = 0; j < g.ny; ++j)
    {
      for (int i = 0; i < g.nx; ++i)
      {
        if ((i - cx) * (i - cx) + (j - cy) * (j - cy) <= r * r)
        {
          mask[j * g.nx + i] = !hole;
        }
      }
    }
  }
  auto outlines = MaskOutlines(g, mask.data());
  ASSERT_FALSE(outlines.empty());
  for (const auto& loop : outlines)
  {
    for (std::size_t k = 0; k < loop.size(); ++k)
    {
      const Vec2 a = loop[k], b = loop[(k + 1) % loop.size()];
      EXPECT_LE(std::hypot(b.x - a.x, b.y - a.y), 0.5 * 0.5 + 1e-12);
    }
  }
  EXPECT_EQ(RasterizeLoops(g, outlines), mask);
}

TEST(ShapeMetrics, DegenerateInputDoesNotThrow)
{
  Grid2D g = MakeGrid(32);
  std::vector<std::uint8_t> empty(g.Size(), 0);
  auto disk = DiskMask(g, { 16.0, 16.0 }, 8.0);
  auto a = ComputeShapeMetrics(g, empty.data(), { CirclePolygon({ 16.0, 16.0 }, 5.0) });
  EXPECT_EQ(a.IoU, 0.0);
  EXPECT_TRUE(std::isnan(a.Hausdorff));
  EXPECT_TRUE(std::isnan(a.AreaError));
  auto b = ComputeShapeMetrics(g, disk.data(), {});
  EXPECT_EQ(b.IoU, 0.0);
  EXPECT_EQ(b.AreaError, 1.0);
  EXPECT_TRUE(std::isnan(b.Hausdorff));
  auto c = ComputeShapeMetrics(g, disk.data(), { { { 1.0, 1.0 }, { NAN, 2.0 }, { 3.0, 1.0 } }, { { 1.0, 1.0 } } });
  EXPECT_EQ(c.IoU, 0.0);
  Grid2D bad = MakeGrid(0);
  EXPECT_TRUE(RasterizeLoops(bad, { CirclePolygon({ 0, 0 }, 1) }).empty());
  EXPECT_TRUE(MaskOutlines(bad, nullptr).empty());
}

TEST(ShapeMetrics, LargeGridIsFast)
{
  Grid2D g = MakeGrid(1024);
  auto mask = DiskMask(g, { 512.0, 512.0 }, 400.0);
  auto start = std::chrono::steady_clock::now();
  auto r = ComputeShapeMetrics(g, mask.data(), { CirclePolygon({ 530.0, 500.0 }, 300.0, 4096) });
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_NEAR(r.Hausdorff, 100.0 + std::hypot(18.0, 12.0), 1.0);
  EXPECT_LT(seconds, 10.0);
}

// ---- The shipped target suite (Data/Targets, see its README) ----

struct TargetCase
{
  const char* Name;
  int Convex;
  int Concave;
};

std::vector<std::uint8_t> ReadTarget(const std::string& name, Grid2D& g)
{
  cv::Mat img = cv::imread(std::string(BUBBLEFLOW_DATA_DIR) + "/Targets/" + name + ".png", cv::IMREAD_GRAYSCALE);
  if (img.empty())
  {
    return {};
  }
  cv::flip(img, img, 0); // row 0 = bottom of the picture (y up)
  g = MakeGrid(img.cols);
  g.ny = img.rows;
  std::vector<std::uint8_t> mask(g.Size());
  for (int j = 0; j < img.rows; ++j)
  {
    for (int i = 0; i < img.cols; ++i)
    {
      mask[j * g.nx + i] = img.at<std::uint8_t>(j, i) < 128; // dark shape
    }
  }
  return mask;
}

class ShapeMetricsTargets : public testing::TestWithParam<TargetCase>
{
};

TEST_P(ShapeMetricsTargets, CountsMatchTheDrawing)
{
  const TargetCase& t = GetParam();
  Grid2D g;
  auto mask = ReadTarget(t.Name, g);
  ASSERT_FALSE(mask.empty()) << t.Name;
  EXPECT_EQ(g.nx, 256);
  EXPECT_EQ(g.ny, 256);
  EXPECT_EQ(MaskOutlines(g, mask.data()).size(), 1u) << "one outline, no holes";
  EXPECT_EQ(static_cast<int>(ConvexCorners(g, mask.data()).size()), t.Convex);
  EXPECT_EQ(static_cast<int>(ConcaveCorners(g, mask.data()).size()), t.Concave);
}

INSTANTIATE_TEST_SUITE_P(Shipped, ShapeMetricsTargets,
  testing::Values(TargetCase{ "circle", 0, 0 }, TargetCase{ "ellipse", 0, 0 }, TargetCase{ "square", 4, 0 },
    TargetCase{ "star", 5, 5 }, TargetCase{ "heart", 1, 1 }, TargetCase{ "crescent", 0, 0 },
    TargetCase{ "plus", 8, 4 }, TargetCase{ "letter_L", 5, 1 }, TargetCase{ "letter_S", 0, 0 },
    TargetCase{ "comb", 14, 10 }, TargetCase{ "spiral", 0, 0 }, TargetCase{ "bar", 4, 0 },
    TargetCase{ "hand", 0, 7 }),
  [](const testing::TestParamInfo<TargetCase>& info) { return std::string(info.param.Name); });

TEST(ShapeMetrics, StarTipPointsUpAfterTheFlip)
{
  Grid2D g;
  auto mask = ReadTarget("star", g);
  ASSERT_FALSE(mask.empty());
  auto tips = ConvexCorners(g, mask.data());
  ASSERT_EQ(tips.size(), 5u);
  Vec2 top = tips[0];
  for (const Vec2& p : tips)
  {
    top = p.y > top.y ? p : top;
  }
  // Drawn at picture (128, 37.5), y down: pixel centre index (127.5, 255.5 - 37.5).
  // The mask's corner is where its pixels end: a 36-degree tip loses up to
  // 0.5 / tan(18 deg) = 1.5 px to rasterisation, so it lies up to 2.5 px below.
  EXPECT_NEAR(top.x, 127.5, 1.5);
  EXPECT_GT(top.y, 218.0 - 2.5);
  EXPECT_LT(top.y, 218.0 + 0.5);
}

} // namespace

// A disk cut into two half-disk bubbles by a shared straight wall (the same
// points walked both ways, as Bubble Flow's Bubbles output writes a foam):
// the metrics judge the union's boundary, so the inner wall, 60 px from the
// outline at its middle, does not count as a distance.
TEST(ShapeMetrics, FoamIsJudgedByItsOuterBoundary)
{
  Grid2D g = MakeGrid(256);
  const Vec2 c{ 128.3, 127.6 };
  const double R = 60.0;
  auto mask = DiskMask(g, c, R);
  const int n = 200, w = 40; // arc vertices per half, wall vertices
  std::vector<Vec2> wall; // bottom to top along x = c.x
  for (int k = 0; k <= w; ++k)
    wall.push_back({ c.x, c.y - R + 2.0 * R * k / w });
  Loops halves(2);
  for (int k = 0; k < n; ++k) // right half: the arc from the top down to the bottom, then the wall up
  {
    const double t = 0.5 * M_PI - M_PI * k / n;
    halves[0].push_back({ c.x + R * std::cos(t), c.y + R * std::sin(t) });
  }
  halves[0].back() = { c.x, c.y - R };
  for (int k = 1; k < w; ++k)
    halves[0].push_back(wall[k]);
  // Left half: the wall walked back, top to bottom, then the arc.
  for (int k = w; k > 0; --k)
    halves[1].push_back(wall[k]);
  for (int k = 0; k < n; ++k)
  {
    const double t = -0.5 * M_PI - M_PI * k / n;
    halves[1].push_back({ c.x + R * std::cos(t), c.y + R * std::sin(t) });
  }
  halves[1][0] = { c.x, c.y + R };
  halves[1][w] = { c.x, c.y - R };
  const Loops boundary = bubbleflow::UnionBoundary(halves);
  ASSERT_EQ(boundary.size(), 1u);
  EXPECT_GT(boundary[0].size(), static_cast<std::size_t>(n));
  auto r = ComputeShapeMetrics(g, mask.data(), halves);
  EXPECT_GT(r.IoU, 0.99);
  EXPECT_LT(r.Hausdorff, 1.5);
  EXPECT_LT(r.AreaError, 0.01);
  // Separate loops (no shared wall) are measured as they are.
  EXPECT_EQ(bubbleflow::UnionBoundary({ halves[0] }).size(), 1u);
}
