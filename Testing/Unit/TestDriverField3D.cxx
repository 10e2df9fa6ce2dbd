/**
 * @file TestDriverField3D.cxx
 * @brief The 3D driver field: the signed distance against brute force (exact)
 * and against the analytic distance of a ball and a cube, translation
 * invariance, the band, blur and gradient against a direct computation, and
 * the bad inputs.
 */
#include "DriverField3D.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

using namespace bubbleflow;

namespace
{

Grid3D MakeGrid(int nx, int ny, int nz, double h = 1.0)
{
  Grid3D g;
  g.nx = nx;
  g.ny = ny;
  g.nz = nz;
  g.spacing[0] = g.spacing[1] = g.spacing[2] = h;
  return g;
}

std::size_t Index(const Grid3D& g, int i, int j, int k)
{
  return (static_cast<std::size_t>(k) * g.ny + j) * g.nx + i;
}

std::vector<std::uint8_t> MakeMask(const Grid3D& g, const std::function<bool(double, double, double)>& inside)
{
  std::vector<std::uint8_t> m(g.Size());
  for (int k = 0; k < g.nz; ++k)
  {
    for (int j = 0; j < g.ny; ++j)
    {
      for (int i = 0; i < g.nx; ++i)
      {
        m[Index(g, i, j, k)] = inside(i, j, k) ? 1 : 0;
      }
    }
  }
  return m;
}

DriverField3DResult Compute(const Grid3D& g, const std::vector<std::uint8_t>& m,
  DriverField3DParameters p = {})
{
  DriverField3DResult r;
  std::string error;
  EXPECT_TRUE(ComputeDriverField3D(g, m.data(), p, r, error)) << error;
  return r;
}

// The definition, by brute force: squared distance to the nearest voxel centre
// of the other class (the layer around the volume counts as outside when
// nothing inside is outside).
std::vector<float> BruteForceSignedDistance(const Grid3D& g, const std::vector<std::uint8_t>& m)
{
  const bool allInside = std::all_of(m.begin(), m.end(), [](std::uint8_t v) { return v != 0; });
  std::vector<float> sd(g.Size());
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
      {
        const bool c = m[Index(g, i, j, k)] != 0;
        long long best = -1;
        for (int kk = -1; kk <= g.nz; ++kk)
          for (int jj = -1; jj <= g.ny; ++jj)
            for (int ii = -1; ii <= g.nx; ++ii)
            {
              const bool outsideVolume = ii < 0 || jj < 0 || kk < 0 || ii >= g.nx || jj >= g.ny || kk >= g.nz;
              if (outsideVolume ? !allInside : (m[Index(g, ii, jj, kk)] != 0) == c)
              {
                continue;
              }
              const long long d2 = 1LL * (ii - i) * (ii - i) + 1LL * (jj - j) * (jj - j) + 1LL * (kk - k) * (kk - k);
              best = best < 0 ? d2 : std::min(best, d2);
            }
        const float dist = std::sqrt(static_cast<float>(best)) - 0.5f;
        const float h = static_cast<float>(g.spacing[0]);
        sd[Index(g, i, j, k)] = c ? -dist * h : dist * h;
      }
  return sd;
}

} // namespace

TEST(DriverField3D, SignedDistanceEqualsBruteForceOnRandomMasks)
{
  std::mt19937 rng(7);
  const int sizes[][3] = { { 9, 7, 8 }, { 1, 12, 5 }, { 13, 1, 1 }, { 6, 6, 11 } };
  for (const auto& n : sizes)
  {
    for (double density : { 0.05, 0.5, 0.95 })
    {
      const Grid3D g = MakeGrid(n[0], n[1], n[2], 0.25);
      DriverField3DParameters p;
      p.BlurSigma = 0.2; // under one side in voxels
      std::bernoulli_distribution in(density);
      std::vector<std::uint8_t> m(g.Size());
      for (auto& v : m)
      {
        v = in(rng) ? 255 : 0;
      }
      m[0] = 3; // any nonzero byte is inside
      const DriverField3DResult r = Compute(g, m, p);
      const std::vector<float> expected = BruteForceSignedDistance(g, m);
      ASSERT_EQ(r.SignedDistance.size(), expected.size());
      for (std::size_t i = 0; i < expected.size(); ++i)
      {
        ASSERT_EQ(r.SignedDistance[i], expected[i]) << "voxel " << i << " of " << n[0] << "x" << n[1] << "x" << n[2];
      }
    }
  }
}

TEST(DriverField3D, AllInsideHasItsSurfaceJustBeyondTheFaces)
{
  const Grid3D g = MakeGrid(7, 5, 6);
  const std::vector<std::uint8_t> m(g.Size(), 1);
  const DriverField3DResult r = Compute(g, m);
  EXPECT_EQ(r.SignedDistance, BruteForceSignedDistance(g, m));
  EXPECT_FLOAT_EQ(r.SignedDistance[Index(g, 0, 0, 0)], -0.5f);
  EXPECT_FLOAT_EQ(r.SignedDistance[Index(g, 3, 2, 2)], -2.5f); // 3 voxels to the layer at j = -1
  EXPECT_EQ(r.InsideCount, g.Size());
  EXPECT_FLOAT_EQ(*std::max_element(r.Field.begin(), r.Field.end()), 1.0f);
}

// A ball of radius R about a non-lattice centre: |SD - (|x - c| - R)| is
// bounded by the voxelisation (the surface half-way between voxel centres
// departs from the sphere by at most half a voxel), and small on average.
TEST(DriverField3D, BallMatchesTheAnalyticDistance)
{
  const Grid3D g = MakeGrid(64, 64, 64);
  const double cx = 31.3, cy = 32.6, cz = 30.9, R = 19.7;
  auto dist = [&](double x, double y, double z) {
    return std::sqrt((x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz));
  };
  const auto m = MakeMask(g, [&](double x, double y, double z) { return dist(x, y, z) <= R; });
  const DriverField3DResult r = Compute(g, m);
  double worst = 0.0, sum = 0.0, signedSum = 0.0, near = 0.0, nearSigned = 0.0;
  std::size_t n = 0, nNear = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
      {
        const double analytic = dist(i, j, k) - R;
        const double e = r.SignedDistance[Index(g, i, j, k)] - analytic;
        worst = std::max(worst, std::abs(e));
        sum += std::abs(e);
        signedSum += e;
        ++n;
        if (std::abs(analytic) <= 3.0)
        {
          near += std::abs(e);
          nearSigned += e;
          ++nNear;
        }
      }
  std::printf("ball: max |error| %.3f, mean |error| %.3f (signed %.3f); within 3 voxels of the "
              "sphere: mean |error| %.3f (signed %.3f) voxels\n",
    worst, sum / n, signedSum / n, near / nNear, nearSigned / nNear);
  // Measured: max 0.499, mean 0.314 (signed -0.238: far away the half-voxel
  // offset overshoots, the voxelised ball's outermost centres sit less than
  // half a voxel inside the sphere on average), near the sphere mean 0.208,
  // signed -0.020.
  EXPECT_LE(worst, 0.5);
  EXPECT_LE(sum / n, 0.35);
  EXPECT_LE(near / nNear, 0.25);
  EXPECT_LE(std::abs(nearSigned / nNear), 0.05);
}

// An axis-aligned cube: inside, and outside in front of a face, the distance
// is the exact distance to the face plane half-way between voxel centres;
// beyond edges and corners it is the distance to the corner voxel's centre
// less half a voxel, within half a voxel of the analytic box distance.
TEST(DriverField3D, CubeMatchesTheAnalyticDistance)
{
  const double h = 0.5;
  Grid3D g = MakeGrid(40, 40, 40, h);
  g.origin[0] = -3.0;
  g.origin[1] = 1.0;
  g.origin[2] = 2.0;
  const int lo = 6, hi = 35; // inside voxels lo .. hi - 1 on every axis
  const auto m = MakeMask(g, [&](double x, double y, double z) {
    return x >= lo && x < hi && y >= lo && y < hi && z >= lo && z < hi;
  });
  const DriverField3DResult r = Compute(g, m);
  EXPECT_EQ(r.InsideCount, static_cast<std::size_t>(29 * 29 * 29));
  EXPECT_DOUBLE_EQ(r.TargetVolume, 29.0 * 29.0 * 29.0 * h * h * h);
  double worst = 0.0;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
      {
        // Per-axis signed offsets from the faces at lo - 0.5 and hi - 0.5.
        const double q[3] = { std::abs(i - 0.5 * (lo + hi - 1)) - 0.5 * (hi - lo),
          std::abs(j - 0.5 * (lo + hi - 1)) - 0.5 * (hi - lo), std::abs(k - 0.5 * (lo + hi - 1)) - 0.5 * (hi - lo) };
        const double out = std::sqrt(std::pow(std::max(q[0], 0.0), 2) + std::pow(std::max(q[1], 0.0), 2) +
          std::pow(std::max(q[2], 0.0), 2));
        const double analytic = (out + std::min(std::max({ q[0], q[1], q[2] }), 0.0)) * h;
        const float got = r.SignedDistance[Index(g, i, j, k)];
        const int outsideAxes = (q[0] > 0) + (q[1] > 0) + (q[2] > 0);
        if (outsideAxes <= 1)
        {
          ASSERT_NEAR(got, analytic, 1e-6) << i << " " << j << " " << k;
        }
        worst = std::max(worst, std::abs(got - analytic) / h);
      }
  EXPECT_LE(worst, 0.5);
}

// The distance belongs to the shape, not to where it sits: a shifted mask in
// a larger volume (and another origin) gives the same values voxel for voxel.
TEST(DriverField3D, InvariantToTranslation)
{
  const Grid3D a = MakeGrid(50, 46, 46, 0.7);
  auto shape = [](double x, double y, double z) {
    x -= 10; // far enough from the faces for the blur's replicated border
    y -= 10;
    z -= 10;
    const bool ball = (x - 12) * (x - 12) + (y - 13) * (y - 13) + (z - 12) * (z - 12) <= 64;
    const bool bar = std::abs(x - 15) < 11 && std::abs(y - 13) < 2.5 && std::abs(z - 12) < 3.5;
    return ball || bar;
  };
  const auto ma = MakeMask(a, shape);
  Grid3D b = MakeGrid(57, 51, 60, 0.7);
  b.origin[0] = -2.1;
  b.origin[1] = 3.5;
  b.origin[2] = 10.0;
  const int s[3] = { 4, 3, 9 };
  const auto mb = MakeMask(b, [&](double x, double y, double z) { return shape(x - s[0], y - s[1], z - s[2]); });
  const DriverField3DResult ra = Compute(a, ma), rb = Compute(b, mb);
  EXPECT_EQ(ra.InsideCount, rb.InsideCount);
  EXPECT_DOUBLE_EQ(ra.TargetVolume, rb.TargetVolume);
  for (int k = 0; k < a.nz; ++k)
    for (int j = 0; j < a.ny; ++j)
      for (int i = 0; i < a.nx; ++i)
      {
        const std::size_t ia = Index(a, i, j, k), ib = Index(b, i + s[0], j + s[1], k + s[2]);
        ASSERT_EQ(ra.SignedDistance[ia], rb.SignedDistance[ib]) << i << " " << j << " " << k;
        ASSERT_NEAR(ra.Field[ia], rb.Field[ib], 1e-6f);
        if (k > 0 && k + 1 < a.nz) // a's faces have one-sided differences
        {
          ASSERT_NEAR(ra.GradientZ[ia], rb.GradientZ[ib], 1e-6f);
        }
      }
}

// Band, blur and gradient against a direct (non-separable-aware) computation.
TEST(DriverField3D, FieldIsTheBlurredBandAndItsGradient)
{
  const double h = 0.5;
  const Grid3D g = MakeGrid(18, 16, 20, h);
  const auto m = MakeMask(g, [](double x, double y, double z) {
    return (x - 8) * (x - 8) / 25.0 + (y - 7) * (y - 7) / 16.0 + (z - 11) * (z - 11) / 36.0 <= 1.0;
  });
  DriverField3DParameters p;
  p.BandWidth = 1.5; // 1.5 voxels each side
  p.BlurSigma = 0.8; // 1.6 voxels: 2 ceil(4.8) + 1 = 11 taps
  const DriverField3DResult r = Compute(g, m, p);
  // Band: squared centre distance to the other class <= (1.5 + 0.5)^2.
  std::vector<double> band(g.Size());
  for (std::size_t i = 0; i < g.Size(); ++i)
  {
    const double d = std::abs(r.SignedDistance[i]) / h + 0.5;
    band[i] = d * d <= 4.0 + 1e-3 ? 1.0 : 0.0;
  }
  const double sigma = p.BlurSigma / h;
  const int radius = 5;
  std::vector<double> w(2 * radius + 1);
  double total = 0.0;
  for (int t = -radius; t <= radius; ++t)
  {
    w[t + radius] = std::exp(-0.5 * t * t / (sigma * sigma));
    total += w[t + radius];
  }
  for (double& v : w)
  {
    v /= total;
  }
  auto clampAt = [&](int i, int j, int k) {
    return Index(g, std::min(std::max(i, 0), g.nx - 1), std::min(std::max(j, 0), g.ny - 1),
      std::min(std::max(k, 0), g.nz - 1));
  };
  std::vector<double> blurred(g.Size());
  double maximum = 0.0;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
      {
        double v = 0.0;
        for (int c = -radius; c <= radius; ++c)
          for (int b = -radius; b <= radius; ++b)
            for (int a = -radius; a <= radius; ++a)
            {
              v += w[a + radius] * w[b + radius] * w[c + radius] * band[clampAt(i + a, j + b, k + c)];
            }
        blurred[Index(g, i, j, k)] = v;
        maximum = std::max(maximum, v);
      }
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
      {
        const std::size_t at = Index(g, i, j, k);
        ASSERT_NEAR(r.Field[at], blurred[at] / maximum, 1e-5) << i << " " << j << " " << k;
        const double gx = (blurred[clampAt(i + 1, j, k)] - blurred[clampAt(i - 1, j, k)]) / (2 * h * maximum);
        const double gy = (blurred[clampAt(i, j + 1, k)] - blurred[clampAt(i, j - 1, k)]) / (2 * h * maximum);
        const double gz = (blurred[clampAt(i, j, k + 1)] - blurred[clampAt(i, j, k - 1)]) / (2 * h * maximum);
        ASSERT_NEAR(r.GradientX[at], gx, 2e-5);
        ASSERT_NEAR(r.GradientY[at], gy, 2e-5);
        ASSERT_NEAR(r.GradientZ[at], gz, 2e-5);
      }
  EXPECT_FLOAT_EQ(*std::max_element(r.Field.begin(), r.Field.end()), 1.0f);
}

TEST(DriverField3D, ReusedResultGivesTheSameField)
{
  const Grid3D g = MakeGrid(20, 21, 22);
  const auto m1 = MakeMask(g, [](double x, double y, double z) { return x + y + z < 30; });
  const auto m2 = MakeMask(g, [](double x, double, double z) { return x > 5 && z < 12; });
  DriverField3DResult reused;
  std::string error;
  ASSERT_TRUE(ComputeDriverField3D(g, m1.data(), {}, reused, error)) << error;
  ASSERT_TRUE(ComputeDriverField3D(g, m2.data(), {}, reused, error)) << error;
  const DriverField3DResult fresh = Compute(g, m2);
  EXPECT_EQ(reused.SignedDistance, fresh.SignedDistance);
  EXPECT_EQ(reused.Field, fresh.Field);
  EXPECT_EQ(reused.GradientY, fresh.GradientY);
}

TEST(DriverField3DBadInput, RefusedWithAMessage)
{
  DriverField3DResult r;
  std::string error;
  const Grid3D g = MakeGrid(8, 8, 8);
  const std::vector<std::uint8_t> empty(g.Size(), 0);
  EXPECT_FALSE(ComputeDriverField3D(g, empty.data(), {}, r, error));
  EXPECT_NE(error.find("no inside voxels"), std::string::npos) << error;

  const std::vector<std::uint8_t> one(1, 1);
  EXPECT_FALSE(ComputeDriverField3D(MakeGrid(0, 4, 4), one.data(), {}, r, error));
  EXPECT_NE(error.find("empty"), std::string::npos) << error;
  EXPECT_FALSE(ComputeDriverField3D(MakeGrid(4, 4, -1), one.data(), {}, r, error));
  EXPECT_FALSE(ComputeDriverField3D(g, nullptr, {}, r, error));

  // The cap is checked before the mask is read or anything allocated: a
  // one-byte buffer stands for a 4096^3 volume.
  DriverField3DResult untouched;
  EXPECT_FALSE(ComputeDriverField3D(MakeGrid(4096, 4096, 4096), one.data(), {}, untouched, error));
  EXPECT_NE(error.find("MaximumVoxels"), std::string::npos) << error;
  EXPECT_TRUE(untouched.Field.empty() && untouched.SignedDistance.empty() && !untouched.Scratch);
  DriverField3DParameters small;
  small.MaximumVoxels = 511;
  const std::vector<std::uint8_t> full(g.Size(), 1);
  EXPECT_FALSE(ComputeDriverField3D(g, full.data(), small, r, error));
  EXPECT_NE(error.find("512 voxels"), std::string::npos) << error;
  small.MaximumVoxels = 512;
  EXPECT_TRUE(ComputeDriverField3D(g, full.data(), small, r, error)) << error;

  EXPECT_FALSE(ComputeDriverField3D(MakeGrid(kMaximumSideVoxels, 1, 2), one.data(), {}, r, error));
  EXPECT_NE(error.find("side"), std::string::npos) << error;

  Grid3D aniso = g;
  aniso.spacing[2] = 2.0;
  EXPECT_FALSE(ComputeDriverField3D(aniso, full.data(), {}, r, error));
  EXPECT_NE(error.find("anisotropic"), std::string::npos) << error;
  Grid3D zero = g;
  zero.spacing[1] = 0.0;
  EXPECT_FALSE(ComputeDriverField3D(zero, full.data(), {}, r, error));
  Grid3D nan = g;
  nan.origin[0] = std::nan("");
  EXPECT_FALSE(ComputeDriverField3D(nan, full.data(), {}, r, error));

  DriverField3DParameters p;
  p.BandWidth = -1.0;
  EXPECT_FALSE(ComputeDriverField3D(g, full.data(), p, r, error));
  EXPECT_NE(error.find("BandWidth"), std::string::npos) << error;
  p = {};
  p.BlurSigma = std::nan("");
  EXPECT_FALSE(ComputeDriverField3D(g, full.data(), p, r, error));
  p.BlurSigma = 9.0; // larger than the 8-voxel volume
  EXPECT_FALSE(ComputeDriverField3D(g, full.data(), p, r, error));
  EXPECT_NE(error.find("flat"), std::string::npos) << error;
}
