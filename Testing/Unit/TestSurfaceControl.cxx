/**
 * @file TestSurfaceControl.cxx
 * @brief 3D shape control: the Region force of SurfaceRegionDrive on the
 * exact signed distance of DriverField3D takes a small icosphere to a cube
 * and to an octahedron with the SolverParameters defaults (issue 13 goals:
 * voxel IoU >= 0.95, Hausdorff <= 2 voxels, volume exact), and the force
 * itself follows -w s(phi / w) n.
 */
#include "DriverField3D.h"
#include "SurfaceControlMetrics.h"
#include "SurfaceRegionDrive.h"
#include "SurfaceSolver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

using namespace bubbleflow;

namespace
{

struct Target
{
  Grid3D Grid;
  std::vector<std::uint8_t> Mask;
  DriverField3DResult Field;
};

Target MakeTarget(int n, const std::function<bool(double, double, double)>& inside)
{
  Target t;
  t.Grid.nx = t.Grid.ny = t.Grid.nz = n;
  t.Mask.resize(t.Grid.Size());
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        t.Mask[(static_cast<std::size_t>(k) * n + j) * n + i] = inside(i, j, k) ? 1 : 0;
  std::string error;
  EXPECT_TRUE(ComputeDriverField3D(t.Grid, t.Mask.data(), {}, t.Field, error)) << error;
  return t;
}

struct Outcome
{
  double IoU{ 0.0 };
  surfacemetrics::SurfaceDistances Distances;
  double WorstVolumeError{ 0.0 }; ///< relative, against the ramped target, over every step
};

// Seeds an icosphere of half the largest inside distance at the deepest inside
// voxel (edge ~1 voxel), ramps its volume to the mask's (AreaRampTime) and runs
// the defaults until `time`.
Outcome RunControl(const Target& t, double time)
{
  std::size_t deepest = 0;
  for (std::size_t i = 0; i < t.Grid.Size(); ++i)
  {
    deepest = t.Field.SignedDistance[i] < t.Field.SignedDistance[deepest] ? i : deepest;
  }
  const int nx = t.Grid.nx, ny = t.Grid.ny;
  const Vec3 centre{ double(deepest % nx), double((deepest / nx) % ny), double(deepest / (nx * ny)) };
  const double radius = 0.5 * std::abs(t.Field.SignedDistance[deepest]);
  const SolverParameters p; // the defaults
  SurfaceRegionDrive drive;
  std::string error;
  EXPECT_TRUE(drive.SetField(t.Grid, t.Field.SignedDistance.data(), p.RegionWidth, error)) << error;
  SurfaceSolver s;
  s.SetParameters(p);
  s.SetDrive(&drive);
  EXPECT_TRUE(s.SetSurface(MakeIcosphere(centre, radius, IcosphereFrequencyForEdgeLength(radius, 1.0)),
    { t.Field.TargetVolume }, error))
    << error;
  Outcome out;
  while (s.Time() < time - 1e-9)
  {
    const SurfaceSolver::Status st = s.Step();
    EXPECT_EQ(st, SurfaceSolver::Status::Ok) << s.LastError();
    if (st != SurfaceSolver::Status::Ok)
    {
      return out;
    }
    const double target = s.CurrentTargetVolume(0);
    out.WorstVolumeError = std::max(out.WorstVolumeError, std::abs(s.Volumes()[0] - target) / target);
  }
  EXPECT_DOUBLE_EQ(s.CurrentTargetVolume(0), t.Field.TargetVolume); // the ramp is over
  out.IoU = surfacemetrics::VoxelIoU(surfacemetrics::RasteriseSurface(s.Surface(), t.Grid), t.Mask);
  out.Distances = surfacemetrics::MeasureSurfaceDistances(s.Surface(), t.Grid, t.Mask, drive);
  std::printf("IoU %.4f, Hausdorff %.2f voxels (surface to target %.2f, target to surface %.2f), "
              "mean %.3f, worst volume error %.1e, %zu vertices\n",
    out.IoU, out.Distances.Hausdorff(), out.Distances.MeshToTarget, out.Distances.TargetToMesh,
    out.Distances.Mean, out.WorstVolumeError, s.Surface().X.size());
  return out;
}

// The ramp ends at AreaRampTime = 20; measured IoU >= 0.999 and Hausdorff
// <= 0.6 voxels from t = 20 on for both targets. Checked at t = 25.
constexpr double kSettleTime = 25.0;

} // namespace

TEST(SurfaceControl, IcosphereTakesACube)
{
  const double c = 23.5;
  const Target t = MakeTarget(48, [&](double x, double y, double z) {
    return std::abs(x - c) < 15 && std::abs(y - c) < 15 && std::abs(z - c) < 15; // side 30
  });
  ASSERT_EQ(t.Field.InsideCount, 27000u);
  const Outcome o = RunControl(t, kSettleTime);
  EXPECT_GE(o.IoU, 0.95);
  EXPECT_LE(o.Distances.Hausdorff(), 2.0);
  EXPECT_LE(o.WorstVolumeError, 1e-9);
}

TEST(SurfaceControl, IcosphereTakesAnOctahedron)
{
  const double c = 23.5;
  const Target t = MakeTarget(48, [&](double x, double y, double z) {
    return std::abs(x - c) + std::abs(y - c) + std::abs(z - c) <= 20; // sharp vertices
  });
  const Outcome o = RunControl(t, kSettleTime);
  EXPECT_GE(o.IoU, 0.95);
  EXPECT_LE(o.Distances.Hausdorff(), 2.0);
  EXPECT_LE(o.WorstVolumeError, 1e-9);
}

// The force: -w s(phi / w) along the normal, the sigmoid's two regimes.
TEST(SurfaceRegionDrive, FollowsTheRegionLaw)
{
  Grid3D g;
  g.nx = g.ny = g.nz = 40;
  g.spacing[0] = g.spacing[1] = g.spacing[2] = 0.5;
  g.origin[0] = -10.0;
  g.origin[1] = -10.0;
  g.origin[2] = -10.0;
  // phi = x - 1 exactly (trilinear reproduces a linear field).
  std::vector<float> phi(g.Size());
  for (std::size_t i = 0; i < phi.size(); ++i)
  {
    phi[i] = static_cast<float>(g.origin[0] + (i % g.nx) * g.spacing[0] - 1.0);
  }
  const double w = 4.0;
  SurfaceRegionDrive drive;
  std::string error;
  ASSERT_TRUE(drive.SetField(g, phi.data(), w, error)) << error;
  const Vec3 n{ 0.0, 0.6, 0.8 };
  for (double x : { -8.3, -1.0, 0.7, 1.0, 1.2, 3.0, 9.0 })
  {
    const Vec3 p{ x, 0.3, -2.2 };
    Vec3 a{};
    drive.Acceleration(&p, &n, 1, 0.0, &a);
    const double u = (x - 1.0) / w;
    const double expected = -w * u / std::sqrt(1.0 + u * u);
    EXPECT_NEAR(a.y, expected * n.y, 1e-6) << x;
    EXPECT_NEAR(a.z, expected * n.z, 1e-6) << x;
    EXPECT_NEAR(a.x, 0.0, 1e-12) << x;
    double sampled = 0.0;
    Vec3 grad{};
    ASSERT_TRUE(drive.Sample(p, sampled, &grad));
    EXPECT_NEAR(sampled, x - 1.0, 1e-5);
    EXPECT_NEAR(grad.x, 1.0, 1e-5);
    EXPECT_NEAR(grad.y, 0.0, 1e-5);
  }
  // Along grad phi (+x) instead of the normal.
  drive.SetDirection(SurfaceRegionDrive::Direction::DistanceGradient);
  const Vec3 p{ 3.0, 0.0, 0.0 };
  Vec3 a{};
  drive.Acceleration(&p, &n, 1, 0.0, &a);
  EXPECT_NEAR(a.x, -w * 0.5 / std::sqrt(1.25), 1e-6);
  EXPECT_NEAR(a.y, 0.0, 1e-12);
  // Outside the volume: no drive.
  const Vec3 far{ 20.0, 0.0, 0.0 };
  a = { 1.0, 1.0, 1.0 };
  drive.Acceleration(&far, &n, 1, 0.0, &a);
  EXPECT_EQ(a.x, 0.0);
  EXPECT_EQ(a.z, 0.0);
}

TEST(SurfaceRegionDrive, RefusesBadFields)
{
  Grid3D g;
  g.nx = g.ny = 8;
  g.nz = 1;
  std::vector<float> phi(64, 0.0f);
  SurfaceRegionDrive drive;
  std::string error;
  EXPECT_FALSE(drive.SetField(g, phi.data(), 4.0, error));
  EXPECT_NE(error.find("2 voxels"), std::string::npos) << error;
  g.nz = 2;
  EXPECT_FALSE(drive.SetField(g, nullptr, 4.0, error));
  EXPECT_NE(error.find("signed distance"), std::string::npos) << error;
  phi.resize(128);
  EXPECT_FALSE(drive.SetField(g, phi.data(), 0.0, error));
  EXPECT_NE(error.find("RegionWidth"), std::string::npos) << error;
  EXPECT_FALSE(drive.HasField());
  EXPECT_TRUE(drive.SetField(g, phi.data(), 4.0, error)) << error;
  EXPECT_TRUE(drive.HasField());
}
