// Unit tests of bubbleflow::ComputeDriverField (VTK-free core).
#include "DriverField.h"
#include "TargetImageDecoder.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace
{
using bubbleflow::ComputeDriverField;
using bubbleflow::DriverFieldParameters;
using bubbleflow::DriverFieldResult;
using bubbleflow::Grid2D;

constexpr double kPi = 3.14159265358979323846;

Grid2D MakeGrid(int nx, int ny, double spacing = 1.0)
{
  Grid2D grid;
  grid.nx = nx;
  grid.ny = ny;
  grid.spacing[0] = spacing;
  grid.spacing[1] = spacing;
  return grid;
}

// Disk of radius r (pixels) centred at (cx, cy) (pixel index coordinates).
std::vector<std::uint8_t> Disk(int nx, int ny, double cx, double cy, double r)
{
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(nx) * ny, 0);
  for (int j = 0; j < ny; ++j)
  {
    for (int i = 0; i < nx; ++i)
    {
      const double dx = i - cx;
      const double dy = j - cy;
      mask[static_cast<std::size_t>(j) * nx + i] = dx * dx + dy * dy <= r * r ? 1 : 0;
    }
  }
  return mask;
}

// Bilinear sample at pixel index coordinates (x, y).
double Sample(const std::vector<float>& v, int nx, double x, double y)
{
  const int i = static_cast<int>(std::floor(x));
  const int j = static_cast<int>(std::floor(y));
  const double fx = x - i;
  const double fy = y - j;
  auto at = [&](int a, int b) { return static_cast<double>(v[static_cast<std::size_t>(b) * nx + a]); };
  return (1 - fx) * (1 - fy) * at(i, j) + fx * (1 - fy) * at(i + 1, j) +
    (1 - fx) * fy * at(i, j + 1) + fx * fy * at(i + 1, j + 1);
}

class DriverFieldDisk : public ::testing::Test
{
protected:
  static constexpr int N = 256;
  static constexpr double C = 128.0;
  static constexpr double R = 40.0;

  void SetUp() override
  {
    this->Grid = MakeGrid(N, N);
    this->Mask = Disk(N, N, C, C, R);
    std::string error;
    ASSERT_TRUE(ComputeDriverField(this->Grid, this->Mask.data(), {}, this->Result, error)) << error;
  }

  Grid2D Grid;
  std::vector<std::uint8_t> Mask;
  DriverFieldResult Result;
};

TEST_F(DriverFieldDisk, OutputsHaveGridSizeAndMaximumOne)
{
  const std::size_t n = this->Grid.Size();
  ASSERT_EQ(this->Result.Field.size(), n);
  ASSERT_EQ(this->Result.GradientX.size(), n);
  ASSERT_EQ(this->Result.GradientY.size(), n);
  ASSERT_EQ(this->Result.SignedDistance.size(), n);
  EXPECT_FLOAT_EQ(*std::max_element(this->Result.Field.begin(), this->Result.Field.end()), 1.0f);
  EXPECT_GE(*std::min_element(this->Result.Field.begin(), this->Result.Field.end()), 0.0f);
}

TEST_F(DriverFieldDisk, RidgeLiesOnTheOutline)
{
  for (int k = 0; k < 64; ++k)
  {
    const double a = 2.0 * kPi * k / 64.0;
    double best = -1.0;
    double bestRadius = 0.0;
    for (double rho = R - 15.0; rho <= R + 15.0; rho += 0.05)
    {
      const double v = Sample(this->Result.Field, N, C + rho * std::cos(a), C + rho * std::sin(a));
      if (v > best)
      {
        best = v;
        bestRadius = rho;
      }
    }
    EXPECT_NEAR(bestRadius, R, 1.0) << "ray angle " << a;
  }
}

TEST_F(DriverFieldDisk, GradientPointsTowardTheOutline)
{
  for (int k = 0; k < 64; ++k)
  {
    const double a = 2.0 * kPi * k / 64.0;
    const double ux = std::cos(a);
    const double uy = std::sin(a);
    for (double offset : { 4.0, 6.0, 9.0 })
    {
      const double rin = R - offset;
      const double rout = R + offset;
      const double radialIn = ux * Sample(this->Result.GradientX, N, C + rin * ux, C + rin * uy) +
        uy * Sample(this->Result.GradientY, N, C + rin * ux, C + rin * uy);
      const double radialOut =
        ux * Sample(this->Result.GradientX, N, C + rout * ux, C + rout * uy) +
        uy * Sample(this->Result.GradientY, N, C + rout * ux, C + rout * uy);
      EXPECT_GT(radialIn, 1e-4) << "inside, angle " << a << " offset " << offset;
      EXPECT_LT(radialOut, -1e-4) << "outside, angle " << a << " offset " << offset;
    }
  }
}

TEST_F(DriverFieldDisk, GradientIsTheDerivativePerWorldUnit)
{
  // Sobel is a smoothed central difference: compare with the plain one.
  const auto& f = this->Result.Field;
  double worst = 0.0;
  double largest = 0.0;
  for (int j = 1; j < N - 1; ++j)
  {
    for (int i = 1; i < N - 1; ++i)
    {
      const std::size_t p = static_cast<std::size_t>(j) * N + i;
      const double cdx = 0.5 * (f[p + 1] - f[p - 1]);
      const double cdy = 0.5 * (f[p + N] - f[p - N]);
      worst = std::max({ worst, std::abs(this->Result.GradientX[p] - cdx),
        std::abs(this->Result.GradientY[p] - cdy) });
      largest = std::max({ largest, std::abs(cdx), std::abs(cdy) });
    }
  }
  EXPECT_GT(largest, 0.05);
  EXPECT_LT(worst, 0.05 * largest);
}

TEST_F(DriverFieldDisk, TargetAreaMatchesTheDisk)
{
  const double expected = kPi * R * R;
  EXPECT_NEAR(this->Result.TargetArea, expected, 0.01 * expected);
  EXPECT_DOUBLE_EQ(this->Result.TargetArea, static_cast<double>(this->Result.InsideCount));
}

TEST_F(DriverFieldDisk, SignedDistanceIsDistanceToTheCircle)
{
  double worst = 0.0;
  for (int j = 0; j < N; ++j)
  {
    for (int i = 0; i < N; ++i)
    {
      const double exact = std::hypot(i - C, j - C) - R;
      const std::size_t p = static_cast<std::size_t>(j) * N + i;
      worst = std::max(worst, std::abs(this->Result.SignedDistance[p] - exact));
      if (this->Mask[p])
      {
        ASSERT_LT(this->Result.SignedDistance[p], 0.0f);
      }
      else
      {
        ASSERT_GT(this->Result.SignedDistance[p], 0.0f);
      }
    }
  }
  EXPECT_LT(worst, 0.75);
}

TEST(DriverField, SignedDistanceIsZeroHalfWayBetweenPixelCentres)
{
  // Left half inside: the outline is at x = 31.5.
  const int nx = 64, ny = 16;
  std::vector<std::uint8_t> mask(nx * ny, 0);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < 32; ++i)
      mask[j * nx + i] = 255; // any nonzero value is inside
  DriverFieldResult result;
  std::string error;
  ASSERT_TRUE(ComputeDriverField(MakeGrid(nx, ny, 0.5), mask.data(), {}, result, error)) << error;
  // World units: spacing 0.5.
  EXPECT_FLOAT_EQ(result.SignedDistance[5 * nx + 31], -0.25f);
  EXPECT_FLOAT_EQ(result.SignedDistance[5 * nx + 32], 0.25f);
  // The image border is not an outline when outside pixels exist.
  EXPECT_FLOAT_EQ(result.SignedDistance[5 * nx + 0], -15.75f);
  EXPECT_FLOAT_EQ(result.SignedDistance[5 * nx + 63], 15.75f);
  // Gradient points from both sides toward x = 31.5 and has no y part.
  EXPECT_GT(result.GradientX[5 * nx + 26], 0.0f);
  EXPECT_LT(result.GradientX[5 * nx + 37], 0.0f);
  EXPECT_NEAR(result.GradientY[5 * nx + 26], 0.0f, 1e-6f);
}

TEST(DriverField, AllInsideTreatsTheImageBorderAsOutside)
{
  const int nx = 40, ny = 30;
  std::vector<std::uint8_t> mask(nx * ny, 1);
  for (bool sd : { true, false })
  {
    DriverFieldParameters params;
    params.ComputeSignedDistance = sd;
    DriverFieldResult result;
    std::string error;
    ASSERT_TRUE(ComputeDriverField(MakeGrid(nx, ny), mask.data(), params, result, error)) << error;
    EXPECT_DOUBLE_EQ(result.TargetArea, nx * ny);
    // The ridge runs along the border, not in the middle.
    EXPECT_GT(result.Field[0], result.Field[15 * nx + 20]);
    // Nearest border of pixel (8, 15) is the left one: the gradient points to -x.
    EXPECT_LT(result.GradientX[15 * nx + 8], 0.0f);
    EXPECT_GT(result.GradientX[15 * nx + 31], 0.0f);
    if (sd)
    {
      // Pixel (i, j): nearest outside centre is at index -1 or n.
      EXPECT_FLOAT_EQ(result.SignedDistance[0], -0.5f);
      EXPECT_FLOAT_EQ(result.SignedDistance[15 * nx + 20], -(15.0f - 0.5f));
      EXPECT_FLOAT_EQ(result.SignedDistance[15 * nx + 3], -(4.0f - 0.5f));
    }
  }
}

TEST(DriverField, BandWiderThanTheImageGivesAFlatField)
{
  const int n = 64;
  auto mask = Disk(n, n, 32, 32, 10);
  DriverFieldParameters params;
  params.BandWidth = 1000.0;
  DriverFieldResult result;
  std::string error;
  ASSERT_TRUE(ComputeDriverField(MakeGrid(n, n), mask.data(), params, result, error)) << error;
  for (std::size_t p = 0; p < result.Field.size(); ++p)
  {
    ASSERT_FLOAT_EQ(result.Field[p], 1.0f);
    ASSERT_NEAR(result.GradientX[p], 0.0f, 1e-6f);
    ASSERT_NEAR(result.GradientY[p], 0.0f, 1e-6f);
  }
}

TEST(DriverField, ThinBandKeepsThePixelsTouchingTheOutline)
{
  const int n = 64;
  auto mask = Disk(n, n, 32, 32, 10);
  DriverFieldParameters params;
  params.BandWidth = 0.01;
  params.BlurSigma = 1.0;
  DriverFieldResult result;
  std::string error;
  ASSERT_TRUE(ComputeDriverField(MakeGrid(n, n), mask.data(), params, result, error)) << error;
  EXPECT_FLOAT_EQ(*std::max_element(result.Field.begin(), result.Field.end()), 1.0f);
  EXPECT_LT(result.Field[32 * n + 32], 1e-6f);
}

TEST(DriverField, SignedDistanceOptionDoesNotChangeTheField)
{
  const int n = 200;
  auto mask = Disk(n, n, 90.3, 101.7, 55);
  for (double bandWidth : { 0.5, 4.0, 7.0, 9.0, 12.0, 30.0 })
  {
    DriverFieldParameters with;
    with.BandWidth = bandWidth;
    DriverFieldParameters without = with;
    without.ComputeSignedDistance = false;
    DriverFieldResult a, b;
    std::string error;
    ASSERT_TRUE(ComputeDriverField(MakeGrid(n, n), mask.data(), with, a, error)) << error;
    ASSERT_TRUE(ComputeDriverField(MakeGrid(n, n), mask.data(), without, b, error)) << error;
    EXPECT_EQ(a.Field, b.Field) << "BandWidth " << bandWidth;
    EXPECT_EQ(a.GradientX, b.GradientX);
    EXPECT_EQ(a.GradientY, b.GradientY);
    EXPECT_EQ(a.InsideCount, b.InsideCount);
    EXPECT_TRUE(b.SignedDistance.empty());
  }
}

TEST(DriverField, ScalingTheSpacingScalesOnlyTheGradient)
{
  const int n = 128;
  auto mask = Disk(n, n, 60, 70, 30);
  DriverFieldResult reference;
  std::string error;
  ASSERT_TRUE(ComputeDriverField(MakeGrid(n, n), mask.data(), {}, reference, error)) << error;
  for (double s : { 0.25, 2.0, 0.1, 3.7 })
  {
    DriverFieldParameters params;
    params.BandWidth = 4.0 * s;
    params.BlurSigma = 3.0 * s;
    DriverFieldResult scaled;
    ASSERT_TRUE(ComputeDriverField(MakeGrid(n, n, s), mask.data(), params, scaled, error)) << error;
    EXPECT_NEAR(scaled.TargetArea, reference.TargetArea * s * s, 1e-9 * reference.TargetArea * s * s);
    for (std::size_t p = 0; p < reference.Field.size(); ++p)
    {
      // Bit-identical for powers of two; rounding of sigma / spacing otherwise.
      ASSERT_NEAR(scaled.Field[p], reference.Field[p], 1e-5f) << "s " << s;
      ASSERT_NEAR(scaled.GradientX[p] * s, reference.GradientX[p], 1e-5f) << "s " << s;
      ASSERT_NEAR(scaled.GradientY[p] * s, reference.GradientY[p], 1e-5f) << "s " << s;
      if (s == 0.25 || s == 2.0)
      {
        ASSERT_EQ(scaled.Field[p], reference.Field[p]) << "s " << s;
      }
      ASSERT_NEAR(scaled.SignedDistance[p] / s, reference.SignedDistance[p], 1e-4f) << "s " << s;
    }
  }
}

TEST(DriverField, ResultsAreReusedAcrossCalls)
{
  auto mask = Disk(64, 64, 32, 32, 12);
  DriverFieldResult result;
  std::string error;
  ASSERT_TRUE(ComputeDriverField(MakeGrid(64, 64), mask.data(), {}, result, error));
  const std::vector<float> first = result.Field;
  ASSERT_TRUE(ComputeDriverField(MakeGrid(64, 64), mask.data(), {}, result, error));
  EXPECT_EQ(first, result.Field);
}

TEST(DriverField, AReusedResultEqualsAFreshOne)
{
  // The sparse blur writes zeros where the field cannot reach only into
  // reused vectors (fresh ones are zero): a result reused for another mask,
  // size and coarse setting must equal a fresh one.
  const auto first = Disk(120, 90, 30, 40, 20);
  const auto second = Disk(120, 90, 85, 50, 25);
  DriverFieldParameters params;
  params.CoarseBlurSigma = 6.0;
  DriverFieldResult reused, fresh;
  std::string error;
  ASSERT_TRUE(ComputeDriverField(MakeGrid(120, 90), first.data(), params, reused, error)) << error;
  ASSERT_TRUE(ComputeDriverField(MakeGrid(120, 90), second.data(), params, reused, error)) << error;
  ASSERT_TRUE(ComputeDriverField(MakeGrid(120, 90), second.data(), params, fresh, error)) << error;
  EXPECT_EQ(reused.Field, fresh.Field);
  EXPECT_EQ(reused.GradientX, fresh.GradientX);
  EXPECT_EQ(reused.GradientY, fresh.GradientY);
  EXPECT_EQ(reused.SignedDistance, fresh.SignedDistance);
  EXPECT_EQ(reused.FieldCoarse, fresh.FieldCoarse);
  EXPECT_EQ(reused.GradientCoarseX, fresh.GradientCoarseX);
  EXPECT_EQ(reused.GradientCoarseY, fresh.GradientCoarseY);
  // Smaller grid into the larger vectors, then back.
  const auto small = Disk(50, 40, 25, 20, 10);
  DriverFieldResult smallFresh;
  ASSERT_TRUE(ComputeDriverField(MakeGrid(50, 40), small.data(), params, reused, error)) << error;
  ASSERT_TRUE(ComputeDriverField(MakeGrid(50, 40), small.data(), params, smallFresh, error)) << error;
  EXPECT_EQ(reused.Field, smallFresh.Field);
  EXPECT_EQ(reused.GradientY, smallFresh.GradientY);
  ASSERT_TRUE(ComputeDriverField(MakeGrid(120, 90), second.data(), params, reused, error)) << error;
  EXPECT_EQ(reused.Field, fresh.Field);
  EXPECT_EQ(reused.GradientX, fresh.GradientX);
  EXPECT_EQ(reused.GradientCoarseY, fresh.GradientCoarseY);
}

// ---------------------------------------------------------------------------
struct BadCase
{
  const char* name;
  Grid2D grid;
  DriverFieldParameters params;
  bool nullMask;
  bool emptyMask;
  const char* expected; // substring of the error
};

TEST_F(DriverFieldDisk, NoCoarseFieldByDefault)
{
  EXPECT_TRUE(this->Result.FieldCoarse.empty());
  EXPECT_TRUE(this->Result.GradientCoarseX.empty());
  EXPECT_TRUE(this->Result.GradientCoarseY.empty());
}

TEST_F(DriverFieldDisk, CoarseFieldIsWiderWithItsRidgeNearTheOutline)
{
  DriverFieldParameters params;
  params.CoarseBlurSigma = 12.0;
  DriverFieldResult coarse;
  std::string error;
  ASSERT_TRUE(ComputeDriverField(this->Grid, this->Mask.data(), params, coarse, error)) << error;
  const std::size_t n = this->Grid.Size();
  ASSERT_EQ(coarse.FieldCoarse.size(), n);
  ASSERT_EQ(coarse.GradientCoarseX.size(), n);
  ASSERT_EQ(coarse.GradientCoarseY.size(), n);
  EXPECT_FLOAT_EQ(*std::max_element(coarse.FieldCoarse.begin(), coarse.FieldCoarse.end()), 1.0f);
  EXPECT_GE(*std::min_element(coarse.FieldCoarse.begin(), coarse.FieldCoarse.end()), 0.0f);
  for (int k = 0; k < 64; ++k)
  {
    const double a = 2.0 * kPi * k / 64.0;
    const double ca = std::cos(a), sa = std::sin(a);
    double best = -1.0;
    double bestRadius = 0.0;
    for (double rho = R - 30.0; rho <= R + 30.0; rho += 0.05)
    {
      const double v = Sample(coarse.FieldCoarse, N, C + rho * ca, C + rho * sa);
      if (v > best)
      {
        best = v;
        bestRadius = rho;
      }
    }
    // A ring of radius R blurred with sigma peaks at about R - sigma^2 / (2 R)
    // (the 1/sqrt(r) of the Bessel profile): 38.2 px here, within 1 px.
    EXPECT_NEAR(bestRadius, R - 12.0 * 12.0 / (2.0 * R), 1.0) << "ray angle " << a;
    // Wider: 25 px outside the outline the fine field (sigma 3, support 9 px
    // beyond the band) is zero, the coarse one still pulls inward.
    const double x = C + (R + 25.0) * ca, y = C + (R + 25.0) * sa;
    EXPECT_EQ(Sample(this->Result.Field, N, x, y), 0.0) << "ray angle " << a;
    EXPECT_GT(Sample(coarse.FieldCoarse, N, x, y), 0.01) << "ray angle " << a;
    const double radial =
      Sample(coarse.GradientCoarseX, N, x, y) * ca + Sample(coarse.GradientCoarseY, N, x, y) * sa;
    EXPECT_LT(radial, 0.0) << "ray angle " << a;
  }
}

TEST_F(DriverFieldDisk, CoarseFieldLeavesTheOtherOutputsIdentical)
{
  for (const bool distance : { true, false })
  {
    DriverFieldParameters fineOnly;
    fineOnly.ComputeSignedDistance = distance;
    DriverFieldParameters withCoarse = fineOnly;
    withCoarse.CoarseBlurSigma = 9.0;
    DriverFieldResult a, b;
    std::string error;
    ASSERT_TRUE(ComputeDriverField(this->Grid, this->Mask.data(), fineOnly, a, error)) << error;
    ASSERT_TRUE(ComputeDriverField(this->Grid, this->Mask.data(), withCoarse, b, error)) << error;
    EXPECT_EQ(a.Field, b.Field);
    EXPECT_EQ(a.GradientX, b.GradientX);
    EXPECT_EQ(a.GradientY, b.GradientY);
    EXPECT_EQ(a.SignedDistance, b.SignedDistance);
    EXPECT_EQ(a.InsideCount, b.InsideCount);
    EXPECT_EQ(a.TargetArea, b.TargetArea);
    EXPECT_EQ(b.FieldCoarse.size(), this->Grid.Size());
    // The fixture's result (the defaults, coarse off) is the same again.
    if (distance)
    {
      EXPECT_EQ(a.Field, this->Result.Field);
      EXPECT_EQ(a.GradientX, this->Result.GradientX);
      EXPECT_EQ(a.SignedDistance, this->Result.SignedDistance);
    }
    // Reusing a result with coarse on for coarse off empties the coarse vectors.
    ASSERT_TRUE(ComputeDriverField(this->Grid, this->Mask.data(), fineOnly, b, error)) << error;
    EXPECT_TRUE(b.FieldCoarse.empty());
    EXPECT_TRUE(b.GradientCoarseX.empty());
    EXPECT_TRUE(b.GradientCoarseY.empty());
    EXPECT_EQ(a.Field, b.Field);
  }
}

TEST(DriverField, RefusesBadInput)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto params = [](double bw, double sigma) {
    DriverFieldParameters p;
    p.BandWidth = bw;
    p.BlurSigma = sigma;
    return p;
  };
  auto coarse = [](double sigma) {
    DriverFieldParameters p;
    p.CoarseBlurSigma = sigma;
    return p;
  };
  Grid2D nonSquare = MakeGrid(32, 32);
  nonSquare.spacing[1] = 2.0;
  Grid2D zeroSpacing = MakeGrid(32, 32, 0.0);
  Grid2D nanSpacing = MakeGrid(32, 32, nan);
  const std::vector<BadCase> cases = {
    { "empty grid", MakeGrid(0, 32), {}, false, false, "empty" },
    { "negative size", MakeGrid(-3, 32), {}, false, false, "empty" },
    { "null mask", MakeGrid(32, 32), {}, true, false, "mask" },
    { "no inside pixel", MakeGrid(32, 32), {}, false, true,
      "the target mask has no inside pixels; check Threshold/InvertMask" },
    { "zero band", MakeGrid(32, 32), params(0.0, 3.0), false, false, "BandWidth" },
    { "negative band", MakeGrid(32, 32), params(-1.0, 3.0), false, false, "BandWidth" },
    { "NaN band", MakeGrid(32, 32), params(nan, 3.0), false, false, "BandWidth" },
    { "infinite band", MakeGrid(32, 32), params(inf, 3.0), false, false, "BandWidth" },
    { "zero sigma", MakeGrid(32, 32), params(4.0, 0.0), false, false, "BlurSigma" },
    { "NaN sigma", MakeGrid(32, 32), params(4.0, nan), false, false, "BlurSigma" },
    { "sigma beyond the image", MakeGrid(32, 32), params(4.0, 33.0), false, false, "BlurSigma" },
    { "negative coarse sigma", MakeGrid(32, 32), coarse(-1.0), false, false, "CoarseBlurSigma" },
    { "NaN coarse sigma", MakeGrid(32, 32), coarse(nan), false, false, "CoarseBlurSigma" },
    { "coarse sigma beyond the image", MakeGrid(32, 32), coarse(33.0), false, false,
      "CoarseBlurSigma" },
    { "zero spacing", zeroSpacing, {}, false, false, "spacing" },
    { "NaN spacing", nanSpacing, {}, false, false, "spacing" },
    { "non-square pixels", nonSquare, {}, false, false, "non-square" },
  };
  for (const BadCase& c : cases)
  {
    const int nx = std::max(c.grid.nx, 0);
    const int ny = std::max(c.grid.ny, 0);
    std::vector<std::uint8_t> mask = c.emptyMask
      ? std::vector<std::uint8_t>(static_cast<std::size_t>(nx) * ny, 0)
      : Disk(std::max(nx, 1), std::max(ny, 1), nx / 2.0, ny / 2.0, 8);
    DriverFieldResult result;
    std::string error;
    EXPECT_FALSE(ComputeDriverField(c.grid, c.nullMask ? nullptr : mask.data(), c.params, result, error))
      << c.name;
    EXPECT_NE(error.find(c.expected), std::string::npos) << c.name << ": " << error;
  }
}

// ---------------------------------------------------------------------------
// Accuracy of the signed distance against exact references, and the sparse
// blur against the whole-image one.

// The signed distance as the definitions in DriverField.h give it, from two
// exact OpenCV transforms (DIST_MASK_PRECISE, Felzenszwalb): the previous
// implementation, exact in float.
std::vector<float> OpenCvSignedDistance(const std::vector<std::uint8_t>& mask, int nx, int ny, float h)
{
  cv::Mat inside(ny, nx, CV_8U);
  for (int p = 0; p < nx * ny; ++p)
    inside.data[p] = mask[p] != 0 ? 1 : 0;
  const bool allInside = cv::countNonZero(inside) == nx * ny;
  cv::Mat distIn, distOut, outside;
  if (allInside)
  {
    cv::Mat padded;
    cv::copyMakeBorder(inside, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::distanceTransform(padded, distIn, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    distIn = distIn(cv::Rect(1, 1, nx, ny)).clone();
  }
  else
  {
    cv::distanceTransform(inside, distIn, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    cv::compare(inside, 0, outside, cv::CMP_EQ);
    cv::distanceTransform(outside, distOut, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  }
  std::vector<float> sd(static_cast<std::size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
    {
      const bool in = inside.at<std::uint8_t>(j, i) != 0;
      const float d = in ? 0.5f - distIn.at<float>(j, i) : distOut.at<float>(j, i) - 0.5f;
      sd[static_cast<std::size_t>(j) * nx + i] = d * h;
    }
  return sd;
}

// Brute force in double, pixel units: distance to the nearest pixel centre of
// the other class (the ring beyond the border for an all-inside mask), less 0.5.
std::vector<double> BruteForceSignedDistance(const std::vector<std::uint8_t>& mask, int nx, int ny)
{
  bool allInside = true;
  for (std::uint8_t v : mask)
    allInside = allInside && v != 0;
  std::vector<double> sd(mask.size());
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
    {
      const bool in = mask[static_cast<std::size_t>(j) * nx + i] != 0;
      double best2 = std::numeric_limits<double>::infinity();
      for (int b = allInside ? -1 : 0; b < (allInside ? ny + 1 : ny); ++b)
        for (int a = allInside ? -1 : 0; a < (allInside ? nx + 1 : nx); ++a)
        {
          const bool ring = a < 0 || b < 0 || a >= nx || b >= ny;
          const bool otherIn = !ring && mask[static_cast<std::size_t>(b) * nx + a] != 0;
          if (otherIn != in)
            best2 = std::min(best2, double(a - i) * (a - i) + double(b - j) * (b - j));
        }
      const double d = std::sqrt(best2) - 0.5;
      sd[static_cast<std::size_t>(j) * nx + i] = in ? -d : d;
    }
  return sd;
}

struct MaskCase
{
  std::string Name;
  int nx, ny;
  std::vector<std::uint8_t> Mask;
};

// Random 0/1 pixels with probability p of inside, optionally smoothed into blobs.
MaskCase RandomMask(const std::string& name, int nx, int ny, double p, int seed, double blobSigma = 0.0)
{
  cv::RNG rng(seed);
  cv::Mat noise(ny, nx, CV_32F);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
  if (blobSigma > 0.0)
  {
    cv::GaussianBlur(noise, noise, cv::Size(), blobSigma, blobSigma, cv::BORDER_REFLECT);
    cv::Scalar mean, dev;
    cv::meanStdDev(noise, mean, dev);
    noise = (noise - mean[0]) / dev[0];
  }
  MaskCase c{ name, nx, ny, std::vector<std::uint8_t>(static_cast<std::size_t>(nx) * ny) };
  for (int k = 0; k < nx * ny; ++k)
  {
    const float v = noise.ptr<float>()[k];
    c.Mask[k] = blobSigma > 0.0 ? (v < (p - 0.5) * 2.0 ? 7 : 0) : (v < p ? 1 : 0);
  }
  return c;
}

std::vector<MaskCase> AccuracyCases()
{
  std::vector<MaskCase> cases;
  cases.push_back(RandomMask("sparse noise", 61, 47, 0.03, 1));
  cases.push_back(RandomMask("half noise", 64, 64, 0.5, 2));
  cases.push_back(RandomMask("dense noise", 53, 71, 0.97, 3));
  cases.push_back(RandomMask("blobs", 96, 80, 0.5, 4, 4.0));
  cases.push_back(RandomMask("large blobs", 300, 211, 0.45, 5, 12.0));
  cases.push_back({ "disk 256", 256, 256, Disk(256, 256, 128.3, 127.6, 70.2) });
  {
    MaskCase c{ "checkerboard", 40, 33, std::vector<std::uint8_t>(40 * 33) };
    for (int j = 0; j < 33; ++j)
      for (int i = 0; i < 40; ++i)
        c.Mask[j * 40 + i] = (i + j) % 2;
    cases.push_back(c);
  }
  {
    MaskCase c{ "one inside pixel", 50, 30, std::vector<std::uint8_t>(50 * 30, 0) };
    c.Mask[17 * 50 + 3] = 1;
    cases.push_back(c);
    MaskCase d{ "one outside pixel", 50, 30, std::vector<std::uint8_t>(50 * 30, 1) };
    d.Mask[29 * 50 + 49] = 0;
    cases.push_back(d);
  }
  {
    MaskCase c{ "thin diagonal", 70, 45, std::vector<std::uint8_t>(70 * 45, 0) };
    for (int k = 0; k < 45; ++k)
      c.Mask[k * 70 + (k * 3) / 2] = 1;
    cases.push_back(c);
  }
  {
    MaskCase c{ "touches the border", 60, 40, Disk(60, 40, 2.0, 39.0, 18.0) };
    cases.push_back(c);
  }
  cases.push_back(RandomMask("one row", 200, 1, 0.1, 6));
  cases.push_back(RandomMask("one column", 1, 150, 0.8, 7));
  cases.push_back({ "all inside", 9, 5, std::vector<std::uint8_t>(45, 1) });
  cases.push_back({ "one pixel", 1, 1, std::vector<std::uint8_t>(1, 1) });
  return cases;
}

TEST(DriverFieldAccuracy, SignedDistanceIsExactAgainstBruteForce)
{
  for (const MaskCase& c : AccuracyCases())
  {
    if (c.nx * c.ny > 100 * 100)
      continue; // brute force is O(N^2)
    const double h = 0.75;
    DriverFieldParameters params;
    params.BlurSigma = 0.5 * h; // fits the one-pixel image
    DriverFieldResult result;
    std::string error;
    ASSERT_TRUE(ComputeDriverField(MakeGrid(c.nx, c.ny, h), c.Mask.data(), params, result, error))
      << c.Name << ": " << error;
    const std::vector<double> exact = BruteForceSignedDistance(c.Mask, c.nx, c.ny);
    double worst = 0.0;
    for (std::size_t p = 0; p < exact.size(); ++p)
    {
      // Float rounding only: a few ulps of the distance.
      worst = std::max(worst, std::abs(result.SignedDistance[p] / h - exact[p]) / (1.0 + std::abs(exact[p])));
      ASSERT_EQ(result.SignedDistance[p] < 0.0f, c.Mask[p] != 0) << c.Name << " pixel " << p;
    }
    EXPECT_LT(worst, 1e-6) << c.Name;
  }
}

TEST(DriverFieldAccuracy, SignedDistanceEqualsTwoExactOpenCvTransforms)
{
  std::vector<MaskCase> cases = AccuracyCases();
  // The shipped targets, and one scaled to 1024 px (distances of hundreds of pixels).
  for (const char* name :
    { "circle", "crescent", "ellipse", "heart", "letter_L", "letter_S", "plus", "square", "star" })
  {
    bubbleflow::TargetImage image;
    std::string error;
    ASSERT_TRUE(bubbleflow::DecodeTargetImage(
      std::string(BUBBLEFLOW_DATA_DIR) + "/Targets/" + name + ".png", {}, image, error))
      << name << ": " << error;
    cases.push_back({ name, image.Width, image.Height, image.Mask });
    if (std::string(name) == "star")
    {
      cv::Mat small(image.Height, image.Width, CV_8U, image.Mask.data()), large;
      cv::resize(small, large, cv::Size(1024, 1024), 0, 0, cv::INTER_NEAREST);
      cases.push_back({ "star 1024", 1024, 1024, std::vector<std::uint8_t>(large.datastart, large.dataend) });
    }
  }
  // Taller than 65534 rows: the column pass's 32-bit path.
  cases.push_back(RandomMask("tall blobs", 3, 70000, 0.5, 8, 3.0));
  for (const MaskCase& c : cases)
  {
    const float h = 0.5f;
    DriverFieldParameters params;
    params.BlurSigma = 0.5 * h;
    DriverFieldResult result;
    std::string error;
    ASSERT_TRUE(ComputeDriverField(MakeGrid(c.nx, c.ny, h), c.Mask.data(), params, result, error))
      << c.Name << ": " << error;
    const std::vector<float> reference = OpenCvSignedDistance(c.Mask, c.nx, c.ny, h);
    std::size_t mismatches = 0;
    double worst = 0.0;
    for (std::size_t p = 0; p < reference.size(); ++p)
    {
      mismatches += result.SignedDistance[p] != reference[p];
      worst = std::max(worst, std::abs(static_cast<double>(result.SignedDistance[p]) - reference[p]));
    }
    EXPECT_EQ(mismatches, 0u) << c.Name << ": max difference " << worst / h << " px";
  }
}

TEST(DriverFieldAccuracy, VeryWideImagesStayExact)
{
  // 2^20 + 3 columns: the row pass's 128-bit products (OpenCV's exact
  // transform itself fails on rows this long: it gives 0 far from the shape).
  const int nx = (1 << 20) + 3;
  std::vector<std::uint8_t> mask(nx, 0);
  for (int i = 100; i < 200; ++i)
    mask[i] = 1;
  for (int i = nx - 5; i < nx; ++i)
    mask[i] = 1;
  DriverFieldResult result;
  std::string error;
  ASSERT_TRUE(ComputeDriverField(MakeGrid(nx, 1), mask.data(), {}, result, error)) << error;
  EXPECT_FLOAT_EQ(result.SignedDistance[0], 99.5f);
  EXPECT_FLOAT_EQ(result.SignedDistance[150], -49.5f);
  EXPECT_FLOAT_EQ(result.SignedDistance[200], 0.5f);
  EXPECT_FLOAT_EQ(result.SignedDistance[nx - 6], 0.5f);
  EXPECT_FLOAT_EQ(result.SignedDistance[nx - 1], -4.5f);
  EXPECT_FLOAT_EQ(result.SignedDistance[300000], 300000.0f - 199.0f - 0.5f);
  EXPECT_EQ(result.Field.size(), mask.size());
}

// The field as DriverField.h defines it, computed on the whole image with
// OpenCV: the band from the exact distances, sepFilter2D, normalised, Sobel.
struct DenseField
{
  cv::Mat Field, Gx, Gy;
};

DenseField DenseReference(const MaskCase& c, double h, const DriverFieldParameters& params, double sigmaWorld)
{
  const std::vector<float> sd = OpenCvSignedDistance(c.Mask, c.nx, c.ny, 1.0f);
  const double halfWidth = std::max(0.5 * params.BandWidth / h, 0.5);
  cv::Mat band(c.ny, c.nx, CV_8U);
  for (int p = 0; p < c.nx * c.ny; ++p)
    band.data[p] = std::abs(sd[p]) <= halfWidth + 1e-4 ? 1 : 0;
  DenseField d;
  const double sigma = sigmaWorld / h;
  if (sigma < bubbleflow::kMinimumBlurSigmaPixels)
  {
    band.convertTo(d.Field, CV_32F);
  }
  else
  {
    const int ksize = 2 * static_cast<int>(std::ceil(3.0 * sigma - 1e-9)) + 1;
    const cv::Mat k = cv::getGaussianKernel(ksize, sigma, CV_32F);
    cv::sepFilter2D(band, d.Field, CV_32F, k, k, cv::Point(-1, -1), 0.0, cv::BORDER_REPLICATE);
  }
  double maximum = 0.0;
  cv::minMaxIdx(d.Field, nullptr, &maximum);
  for (int p = 0; p < c.nx * c.ny; ++p)
    d.Field.ptr<float>()[p] /= static_cast<float>(maximum); // float division: the maximum is 1
  cv::Sobel(d.Field, d.Gx, CV_32F, 1, 0, 3, 1.0 / (8.0 * h), 0.0, cv::BORDER_REPLICATE);
  cv::Sobel(d.Field, d.Gy, CV_32F, 0, 1, 3, 1.0 / (8.0 * h), 0.0, cv::BORDER_REPLICATE);
  return d;
}

TEST(DriverFieldAccuracy, SparseBlurEqualsTheWholeImageBlur)
{
  std::vector<MaskCase> cases;
  cases.push_back({ "disk", 300, 260, Disk(300, 260, 151.0, 127.0, 90.0) });
  cases.push_back({ "corner disk", 200, 150, Disk(200, 150, 1.0, 148.0, 60.0) });
  cases.push_back(RandomMask("blobs", 333, 257, 0.5, 9, 6.0));
  cases.push_back(RandomMask("noise", 120, 90, 0.3, 10));
  cases.push_back({ "all inside", 80, 70, std::vector<std::uint8_t>(80 * 70, 1) });
  const double h = 0.5;
  for (const MaskCase& c : cases)
  {
    for (double sigma : { 3.0, 0.01, 20.0 }) // pixels: 6, none, 40 (reach beyond a strip)
    {
      for (double bandWidth : { 4.0, 30.0 })
      {
        DriverFieldParameters params;
        params.BandWidth = bandWidth * h;
        params.BlurSigma = sigma * h;
        params.CoarseBlurSigma = 2.0 * sigma * h;
        DriverFieldResult result;
        std::string error;
        ASSERT_TRUE(ComputeDriverField(MakeGrid(c.nx, c.ny, h), c.Mask.data(), params, result, error))
          << c.Name << ": " << error;
        const std::string what =
          c.Name + " sigma " + std::to_string(sigma) + " band " + std::to_string(bandWidth);
        for (int coarse = 0; coarse < 2; ++coarse)
        {
          const DenseField d =
            DenseReference(c, h, params, coarse ? params.CoarseBlurSigma : params.BlurSigma);
          const std::vector<float>& f = coarse ? result.FieldCoarse : result.Field;
          const std::vector<float>& gx = coarse ? result.GradientCoarseX : result.GradientX;
          const std::vector<float>& gy = coarse ? result.GradientCoarseY : result.GradientY;
          double worstField = 0.0, worstGradient = 0.0, largestGradient = 0.0;
          for (int p = 0; p < c.nx * c.ny; ++p)
          {
            worstField = std::max(worstField, std::abs(double(f[p]) - d.Field.ptr<float>()[p]));
            worstGradient = std::max({ worstGradient, std::abs(double(gx[p]) - d.Gx.ptr<float>()[p]),
              std::abs(double(gy[p]) - d.Gy.ptr<float>()[p]) });
            largestGradient = std::max({ largestGradient, std::abs(double(d.Gx.ptr<float>()[p])),
              std::abs(double(d.Gy.ptr<float>()[p])) });
          }
          // Same filter on the same pixels: equal; the gradient's own 3x3
          // loop rounds in another order than cv::Sobel.
          EXPECT_EQ(worstField, 0.0) << what << (coarse ? " coarse" : "");
          EXPECT_LE(worstGradient, 1e-6 * std::max(1.0, largestGradient))
            << what << (coarse ? " coarse" : "");
        }
      }
    }
  }
}

} // namespace
