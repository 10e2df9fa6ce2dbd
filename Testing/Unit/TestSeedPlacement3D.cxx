/**
 * @file TestSeedPlacement3D.cxx
 * @brief Starting spheres in 3D masks (SeedPlacement3D.h): one per
 * 26-connected part at its deepest voxel, radius half the depth there (at
 * most the part's equivalent-sphere radius), each with its part's volume;
 * specks skipped, the largest part alone on request.
 */
#include "DriverField3D.h"
#include "SeedPlacement3D.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

using namespace bubbleflow;

namespace
{
struct Volume
{
  Grid3D Grid;
  std::vector<std::uint8_t> Mask;
  DriverField3DResult Field;
  std::size_t Inside{ 0 };
};

Volume Make(int nx, int ny, int nz, double h, const std::function<bool(double, double, double)>& inside)
{
  Volume v;
  v.Grid.nx = nx;
  v.Grid.ny = ny;
  v.Grid.nz = nz;
  for (double& s : v.Grid.spacing)
  {
    s = h;
  }
  v.Grid.origin[0] = -3.0; // not at 0, so centres are world positions
  v.Mask.resize(v.Grid.Size());
  std::size_t id = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i, ++id)
      {
        v.Mask[id] = inside(v.Grid.origin[0] + i * h, j * h, k * h) ? 1 : 0;
        v.Inside += v.Mask[id];
      }
  std::string error;
  EXPECT_TRUE(ComputeDriverField3D(v.Grid, v.Mask.data(), {}, v.Field, error)) << error;
  return v;
}

double Ball(double x, double y, double z, double cx, double cy, double cz)
{
  return std::sqrt((x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz));
}
} // namespace

TEST(SeedPlacement3D, OneBallGetsASphereAtItsCentreOfHalfItsDepth)
{
  // A ball of radius 10 about (12, 15, 15): the deepest voxel is its centre
  // voxel, at distance R - 0.5 voxels from the surface (the half-voxel
  // convention), within the voxel discretisation of the sphere (0.5).
  const Volume v = Make(36, 30, 30, 1.0, [](double x, double y, double z) { return Ball(x, y, z, 12, 15, 15) < 10.0; });
  SphereSeeds seeds;
  std::string error;
  ASSERT_TRUE(PlaceSpheres(v.Grid, v.Mask.data(), v.Field.SignedDistance.data(), {}, seeds, error)) << error;
  ASSERT_EQ(seeds.Seeds.size(), 1u);
  const SphereSeed& s = seeds.Seeds[0];
  EXPECT_NEAR(s.Center.x, 12.0, 1e-12);
  EXPECT_NEAR(s.Center.y, 15.0, 1e-12);
  EXPECT_NEAR(s.Center.z, 15.0, 1e-12);
  EXPECT_NEAR(s.Depth, 9.5, 0.5);
  EXPECT_NEAR(s.Radius, 0.5 * s.Depth, 1e-12);
  EXPECT_EQ(s.Voxels, v.Inside);
  EXPECT_DOUBLE_EQ(s.TargetVolume, static_cast<double>(v.Inside));
  EXPECT_EQ(seeds.Specks, 0u);
}

TEST(SeedPlacement3D, SeparatePartsGetOneSphereEachWithTheirOwnVolume)
{
  // Two balls (radii 5 and 8, spacing 0.5) and a 1-voxel speck; sorted by x.
  const double h = 0.5;
  const Volume v = Make(80, 40, 40, h, [](double x, double y, double z) {
    return Ball(x, y, z, 26, 10, 10) < 8.0 || Ball(x, y, z, 6, 10, 10) < 5.0 ||
      (std::abs(x - 34.0) < 0.1 && std::abs(y - 1.0) < 0.1 && std::abs(z - 1.0) < 0.1);
  });
  SphereSeeds seeds;
  std::string error;
  ASSERT_TRUE(PlaceSpheres(v.Grid, v.Mask.data(), v.Field.SignedDistance.data(), {}, seeds, error)) << error;
  ASSERT_EQ(seeds.Seeds.size(), 2u);
  EXPECT_EQ(seeds.Components, 3u);
  EXPECT_EQ(seeds.Specks, 1u);
  EXPECT_NEAR(seeds.Seeds[0].Center.x, 6.0, 1e-9);
  EXPECT_NEAR(seeds.Seeds[1].Center.x, 26.0, 1e-9);
  const double cell = h * h * h;
  // Each part's volume: its voxel count x voxel volume, which approximates
  // 4/3 pi r^3 to the surface-voxel error (a few percent at r = 10 and 16 voxels).
  EXPECT_NEAR(seeds.Seeds[0].TargetVolume / (4.0 / 3.0 * M_PI * 125.0), 1.0, 0.03);
  EXPECT_NEAR(seeds.Seeds[1].TargetVolume / (4.0 / 3.0 * M_PI * 512.0), 1.0, 0.03);
  EXPECT_EQ(seeds.Seeds[0].Voxels + seeds.Seeds[1].Voxels + 1, v.Inside);
  EXPECT_DOUBLE_EQ(seeds.Seeds[1].TargetVolume, seeds.Seeds[1].Voxels * cell);
  EXPECT_NEAR(seeds.Seeds[1].Depth, 8.0 - 0.5 * h, 0.5 * h);

  SphereSeedOptions largestOnly;
  largestOnly.OnePerComponent = false;
  ASSERT_TRUE(PlaceSpheres(v.Grid, v.Mask.data(), v.Field.SignedDistance.data(), largestOnly, seeds, error));
  ASSERT_EQ(seeds.Seeds.size(), 1u);
  EXPECT_NEAR(seeds.Seeds[0].Center.x, 26.0, 1e-9) << "in the largest part";
  EXPECT_DOUBLE_EQ(seeds.Seeds[0].TargetVolume, v.Inside * cell) << "with the whole volume";
}

TEST(SeedPlacement3D, PartsTouchingAtACornerAreOne)
{
  // Two cubes sharing only a corner are one 26-connected part (the
  // connectivity of MaskTopology's InsideComponents).
  const Volume v = Make(20, 20, 20, 1.0, [](double x, double y, double z) {
    const bool a = x >= 2 && x <= 8 && y >= 2 && y <= 8 && z >= 2 && z <= 8;
    const bool b = x >= 9 && x <= 15 && y >= 9 && y <= 15 && z >= 9 && z <= 15;
    return a || b;
  });
  SphereSeeds seeds;
  std::string error;
  ASSERT_TRUE(PlaceSpheres(v.Grid, v.Mask.data(), v.Field.SignedDistance.data(), {}, seeds, error)) << error;
  EXPECT_EQ(seeds.Components, 1u);
  EXPECT_EQ(seeds.Seeds.size(), 1u);
}

TEST(SeedPlacement3D, AnEmptyMaskIsAnError)
{
  Grid3D g;
  g.nx = g.ny = g.nz = 4;
  std::vector<std::uint8_t> mask(g.Size(), 0);
  std::vector<float> phi(g.Size(), 1.0f);
  SphereSeeds seeds;
  std::string error;
  EXPECT_FALSE(PlaceSpheres(g, mask.data(), phi.data(), {}, seeds, error));
  EXPECT_NE(error.find("no inside voxels"), std::string::npos) << error;
  EXPECT_TRUE(seeds.Seeds.empty());
}
