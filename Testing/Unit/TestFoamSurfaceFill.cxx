/**
 * @file TestFoamSurfaceFill.cxx
 * @brief Connected 3D bubbles filling a 3D target (issue 19):
 * FillVolumeWithFoam's centroidal Voronoi foam (target volumes add up to the
 * mask's, every bubble a ball, separate parts separate, a torus takeable
 * and given three bubbles when asked for one),
 * its refusals, and control: the foam seeded at SeedScale 0.9 grows back
 * into elongated targets with the SolverParameters defaults, the driver
 * field on its outer films (goals: union IoU >= 0.95, Hausdorff <= 2
 * voxels, every volume within 1e-9 of its ramped target at every step, no
 * bubble crossing another).
 */
#include "DriverField3D.h"
#include "FoamSurfaceBuild.h"
#include "FoamSurfaceSolver.h"
#include "ShapeMetrics3D.h"
#include "SurfaceRegionDrive.h"
#include "SurfaceVoxels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <numeric>
#include <string>
#include <vector>

using namespace bubbleflow;

namespace
{

struct Target
{
  Grid3D Grid;
  std::vector<unsigned char> Mask;
};

Target MakeTarget(int nx, int ny, int nz, const std::function<bool(double, double, double)>& inside)
{
  Target t;
  t.Grid.nx = nx;
  t.Grid.ny = ny;
  t.Grid.nz = nz;
  t.Mask.resize(t.Grid.Size());
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        t.Mask[(std::size_t(k) * ny + j) * nx + i] = inside(i, j, k) ? 1 : 0;
  return t;
}

std::size_t Inside(const Target& t) { return std::size_t(std::count(t.Mask.begin(), t.Mask.end(), 1)); }

/// A torus about the z axis through (c, c, c): tube radius r, ring radius R.
Target Torus(int n, double R, double r)
{
  const double c = 0.5 * (n - 1);
  return MakeTarget(n, n, n, [&](double x, double y, double z) {
    const double q = std::hypot(x - c, y - c) - R;
    return q * q + (z - c) * (z - c) <= r * r;
  });
}

} // namespace

TEST(FoamSurfaceFill, BoxFilledByEightBubbles)
{
  const Target t = MakeTarget(32, 32, 32, [](double x, double y, double z) {
    return std::abs(x - 15.5) < 12 && std::abs(y - 15.5) < 12 && std::abs(z - 15.5) < 12;
  });
  FoamSurface foam;
  std::vector<double> targets;
  std::string error;
  VolumeFoamReport report;
  VolumeFoamOptions o;
  o.NumberOfBubbles = 8;
  ASSERT_TRUE(FillVolumeWithFoam(t.Grid, t.Mask, o, foam, targets, error, &report)) << error;
  ASSERT_EQ(targets.size(), 8u);
  EXPECT_EQ(FoamBubbleCount(foam), 8);
  EXPECT_TRUE(ValidateFoam(foam, error)) << error;
  // The targets add up to the mask exactly; a CVT of a cube into 8 has equal cells.
  EXPECT_DOUBLE_EQ(std::accumulate(targets.begin(), targets.end(), 0.0), double(Inside(t)));
  for (const double v : targets)
    EXPECT_NEAR(v, Inside(t) / 8.0, 0.02 * Inside(t) / 8.0);
  // The extracted films enclose each bubble's voxels within the smoothing's change.
  const std::vector<double> volumes = FoamVolumes(foam);
  for (std::size_t b = 0; b < 8; ++b)
    EXPECT_NEAR(volumes[b], targets[b], 0.05 * targets[b]) << "bubble " << b;
  EXPECT_EQ(report.UnresolvedBlocks, 0u);
  std::printf("8 bubbles: %d Lloyd iterations, %zu voxels relabelled, %zu vertices\n", report.Iterations,
    report.RelabelledVoxels, foam.X.size());
}

TEST(FoamSurfaceFill, TorusGetsBubblesAroundItsHole)
{
  const Target t = Torus(40, 12.0, 5.0);
  FoamSurface foam;
  std::vector<double> targets;
  std::string error;
  VolumeFoamOptions o;
  o.NumberOfBubbles = 6;
  ASSERT_TRUE(FillVolumeWithFoam(t.Grid, t.Mask, o, foam, targets, error)) << error;
  EXPECT_TRUE(ValidateFoam(foam, error)) << error;
  EXPECT_EQ(FoamBubbleCount(foam), 6);
  // One bubble cannot go around the hole: a ring gets three (its genus
  // times three), each a ball, as a 2D ring does.
  o.NumberOfBubbles = 1;
  VolumeFoamReport report;
  ASSERT_TRUE(FillVolumeWithFoam(t.Grid, t.Mask, o, foam, targets, error, &report)) << error;
  EXPECT_EQ(report.Bubbles, 3);
  EXPECT_EQ(FoamBubbleCount(foam), 3);
  EXPECT_EQ(targets.size(), 3u);
  EXPECT_TRUE(ValidateFoam(foam, error)) << error;
}

TEST(FoamSurfaceFill, SeparatePartsStaySeparate)
{
  // Two boxes one voxel apart: their bubbles never share a film.
  const Target t = MakeTarget(40, 20, 20, [](double x, double y, double z) {
    const bool yz = std::abs(y - 9.5) < 7 && std::abs(z - 9.5) < 7;
    return yz && ((x >= 2 && x <= 18) || (x >= 20 && x <= 37));
  });
  FoamSurface foam;
  std::vector<double> targets;
  std::string error;
  VolumeFoamOptions o;
  o.NumberOfBubbles = 1;
  EXPECT_FALSE(FillVolumeWithFoam(t.Grid, t.Mask, o, foam, targets, error));
  EXPECT_NE(error.find("2 separate parts"), std::string::npos) << error;
  o.NumberOfBubbles = 4;
  VolumeFoamReport report;
  ASSERT_TRUE(FillVolumeWithFoam(t.Grid, t.Mask, o, foam, targets, error, &report)) << error;
  EXPECT_EQ(report.Parts, 2u);
  for (std::size_t tr = 0; tr < foam.Regions.size(); ++tr)
  {
    const RegionPair& r = foam.Regions[tr];
    if (r[0] >= 0 && r[1] >= 0)
    {
      const double x0 = report.Sites[std::size_t(r[0])].x, x1 = report.Sites[std::size_t(r[1])].x;
      EXPECT_EQ(x0 < 19, x1 < 19) << "a wall joins bubbles of both boxes";
    }
  }
}

TEST(FoamSurfaceFill, RefusesBadInputs)
{
  const Target box = MakeTarget(8, 8, 8, [](double x, double y, double z) {
    return x >= 2 && x <= 5 && y >= 2 && y <= 5 && z >= 2 && z <= 5;
  });
  FoamSurface foam;
  std::vector<double> targets;
  std::string error;
  auto refused = [&](const Target& t, VolumeFoamOptions o, const char* expected) {
    const bool ok = FillVolumeWithFoam(t.Grid, t.Mask, o, foam, targets, error);
    EXPECT_FALSE(ok) << expected;
    EXPECT_NE(error.find(expected), std::string::npos) << error;
  };
  VolumeFoamOptions o;
  o.NumberOfBubbles = 0;
  refused(box, o, "ask for at least 1");
  o.NumberOfBubbles = 65;
  refused(box, o, "more than the 64 inside voxels");
  o.NumberOfBubbles = 2;
  Target empty = box;
  std::fill(empty.Mask.begin(), empty.Mask.end(), 0);
  refused(empty, o, "no inside voxels");
  Target stretched = box;
  stretched.Grid.spacing[2] = 2.0;
  refused(stretched, o, "not cubes");
  o.SeedScale = 0.0;
  refused(box, o, "SeedScale");
  o.SeedScale = 1.0;
  o.EdgeLength = -1.0;
  refused(box, o, "edge length");
  Target wrong = box;
  wrong.Mask.pop_back();
  o.EdgeLength = 0.0;
  refused(wrong, o, "one value per voxel");
}

namespace
{
struct ControlOutcome
{
  double IoU{ 0.0 };
  double Hausdorff{ 0.0 };
  double WorstVolumeError{ 0.0 };
  std::size_t Vertices{ 0 };
};

/// Fills the target with `bubbles` at SeedScale 0.9 and runs the defaults
/// with the Region force until `time`.
ControlOutcome RunFoamControl(const Target& t, int bubbles, double time)
{
  std::string error;
  DriverField3DResult field;
  EXPECT_TRUE(ComputeDriverField3D(t.Grid, t.Mask.data(), {}, field, error)) << error;
  VolumeFoamOptions o;
  o.NumberOfBubbles = bubbles;
  o.SeedScale = 0.9;
  FoamSurface foam;
  std::vector<double> targets;
  EXPECT_TRUE(FillVolumeWithFoam(t.Grid, t.Mask, o, foam, targets, error)) << error;
  const SolverParameters p; // the defaults
  SurfaceRegionDrive drive;
  EXPECT_TRUE(drive.SetField(t.Grid, field.SignedDistance.data(), p.RegionWidth, error)) << error;
  FoamSurfaceSolver s;
  s.SetParameters(p);
  s.SetDrive(&drive);
  EXPECT_TRUE(s.SetFoam(foam, targets, error)) << error;
  ControlOutcome out;
  while (s.Time() < time - 1e-9)
  {
    const FoamSurfaceSolver::Status st = s.Step();
    EXPECT_EQ(st, FoamSurfaceSolver::Status::Ok) << s.LastError();
    if (st != FoamSurfaceSolver::Status::Ok)
      return out;
    const std::vector<double> v = s.Volumes();
    for (int b = 0; b < s.BubbleCount(); ++b)
    {
      const double target = s.CurrentTargetVolume(b);
      out.WorstVolumeError = std::max(out.WorstVolumeError, std::abs(v[std::size_t(b)] - target) / target);
    }
  }
  EXPECT_TRUE(ValidateFoam(s.Foam(), error)) << "bubbles cross: " << error;
  const SurfaceMesh outer = FoamUnionSurface(s.Foam());
  std::vector<std::uint8_t> inside;
  EXPECT_TRUE(RasteriseClosedSurface(outer, t.Grid, inside, error)) << error;
  const std::vector<std::uint8_t> mask(t.Mask.begin(), t.Mask.end());
  out.IoU = VoxelIoU(inside, mask);
  out.Hausdorff = MeasureSurfaceDistances(outer, t.Grid, mask.data()).Hausdorff();
  out.Vertices = s.Foam().X.size();
  std::printf("%d bubbles: union IoU %.4f, Hausdorff %.2f voxels, worst volume error %.1e, %zu vertices, %lld steps\n",
    bubbles, out.IoU, out.Hausdorff, out.WorstVolumeError, out.Vertices, s.StepCount());
  return out;
}
} // namespace

TEST(FoamSurfaceFill, FoamTakesALongBar)
{
  const Target t = MakeTarget(56, 20, 20, [](double x, double y, double z) {
    return std::abs(x - 27.5) < 24 && std::abs(y - 9.5) < 6 && std::abs(z - 9.5) < 6;
  });
  const ControlOutcome o = RunFoamControl(t, 4, 25.0);
  EXPECT_GE(o.IoU, 0.95);
  EXPECT_LE(o.Hausdorff, 2.0);
  EXPECT_LE(o.WorstVolumeError, 1e-9);
}

TEST(FoamSurfaceFill, FoamTakesATorus)
{
  const ControlOutcome o = RunFoamControl(Torus(40, 12.0, 5.5), 6, 25.0);
  EXPECT_GE(o.IoU, 0.95);
  EXPECT_LE(o.Hausdorff, 2.0);
  EXPECT_LE(o.WorstVolumeError, 1e-9);
}
