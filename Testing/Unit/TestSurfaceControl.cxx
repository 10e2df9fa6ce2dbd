/**
 * @file TestSurfaceControl.cxx
 * @brief 3D shape control: the Region force of SurfaceRegionDrive on the
 * exact signed distance of DriverField3D takes a small icosphere to a cube
 * and to an octahedron with the SolverParameters defaults (issue 13 goals:
 * voxel IoU >= 0.95, Hausdorff <= 2 voxels, volume exact), and the force
 * itself follows -w s(phi / w) n. The other force models (Gradient,
 * LogGradient, SignedDistance) apply DriveSampler's 2D rules to trilinear
 * samples, the Gradient force matches the closed-form blurred band of a
 * sphere, and the source paper's preset stays stable on a cube beside the
 * defaults.
 */
#include "DriverField3D.h"
#include "ShapeMetrics3D.h"
#include "SurfaceRegionDrive.h"
#include "SurfaceSolver.h"
#include "SurfaceVoxels.h"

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
  SurfaceDistances Distances;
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
  std::vector<std::uint8_t> inside;
  EXPECT_TRUE(RasteriseClosedSurface(s.Surface(), t.Grid, inside, error)) << error;
  out.IoU = VoxelIoU(inside, t.Mask);
  out.Distances = MeasureSurfaceDistances(s.Surface(), t.Grid, t.Mask.data());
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

// --- The other force models (Gradient, LogGradient, SignedDistance) ---------

namespace
{

// Standard normal density and the 3D Gaussian blur (std sigma) of a ball of
// radius a, at distance r from its centre: the chi distribution with three
// degrees of freedom, non-central.
double NormalDensity(double u)
{
  return std::exp(-0.5 * u * u) / std::sqrt(2.0 * M_PI);
}

double BlurredBall(double r, double a, double sigma)
{
  const double p = 0.5 * (std::erf((a - r) / (sigma * std::sqrt(2.0))) - std::erf((-a - r) / (sigma * std::sqrt(2.0))));
  return p - (sigma / r) * (NormalDensity((r - a) / sigma) - NormalDensity((r + a) / sigma));
}

// A drive on `t` with model p.Model (every array given), an icosphere seeded as
// RunControl does, run with `p` until `time`; every step must succeed.
struct ModelRun
{
  double IoU{ 0.0 };
  double Hausdorff{ 0.0 };
  double Mean{ 0.0 };
  double WorstVolumeError{ 0.0 };
  std::size_t Vertices{ 0 };
  std::size_t MaxVertices{ 0 };
  bool Completed{ false };
};

ModelRun RunModel(const Target& t, const SolverParameters& p, double time, const char* label)
{
  std::size_t deepest = 0;
  for (std::size_t i = 0; i < t.Grid.Size(); ++i)
  {
    deepest = t.Field.SignedDistance[i] < t.Field.SignedDistance[deepest] ? i : deepest;
  }
  const int nx = t.Grid.nx, ny = t.Grid.ny;
  const Vec3 centre{ double(deepest % nx), double((deepest / nx) % ny), double(deepest / (nx * ny)) };
  const double radius = 0.5 * std::abs(t.Field.SignedDistance[deepest]);
  SurfaceFieldArrays arrays;
  arrays.SignedDistance = t.Field.SignedDistance.data();
  arrays.Field = t.Field.Field.data();
  arrays.GradientX = t.Field.GradientX.data();
  arrays.GradientY = t.Field.GradientY.data();
  arrays.GradientZ = t.Field.GradientZ.data();
  SurfaceRegionDrive drive;
  std::string error;
  ModelRun out;
  EXPECT_TRUE(drive.SetFields(t.Grid, arrays, p, error)) << error;
  SurfaceSolver s;
  s.SetParameters(p);
  s.SetDrive(&drive);
  EXPECT_TRUE(s.SetSurface(MakeIcosphere(centre, radius, IcosphereFrequencyForEdgeLength(radius, 1.0)),
    { t.Field.TargetVolume }, error))
    << error;
  while (s.Time() < time - 1e-9)
  {
    const SurfaceSolver::Status st = s.Step();
    EXPECT_EQ(st, SurfaceSolver::Status::Ok) << label << ": " << s.LastError();
    if (st != SurfaceSolver::Status::Ok)
    {
      return out;
    }
    const double target = s.CurrentTargetVolume(0);
    out.WorstVolumeError = std::max(out.WorstVolumeError, std::abs(s.Volumes()[0] - target) / target);
    out.MaxVertices = std::max(out.MaxVertices, s.Surface().X.size());
  }
  out.Completed = true;
  out.Vertices = s.Surface().X.size();
  std::vector<std::uint8_t> inside;
  EXPECT_TRUE(RasteriseClosedSurface(s.Surface(), t.Grid, inside, error)) << label << ": " << error;
  out.IoU = VoxelIoU(inside, t.Mask);
  const SurfaceDistances d =
    MeasureSurfaceDistances(s.Surface(), t.Grid, t.Mask.data());
  out.Hausdorff = d.Hausdorff();
  out.Mean = d.Mean;
  std::printf("%s at t = %g: IoU %.4f, Hausdorff %.2f voxels, mean %.3f, worst volume error %.1e, "
              "%zu vertices (at most %zu)\n",
    label, time, out.IoU, out.Hausdorff, out.Mean, out.WorstVolumeError, out.Vertices, out.MaxVertices);
  return out;
}

} // namespace

// Every model samples its arrays trilinearly and applies the 2D rule of
// DriveSampler (without V_f, which the solver applies): on fields linear in
// x, y, z the trilinear sample is exact, so the drive is the formula itself.
TEST(SurfaceRegionDrive, ModelsFollowTheTwoDimensionalRules)
{
  Grid3D g;
  g.nx = 20;
  g.ny = 24;
  g.nz = 28;
  g.spacing[0] = g.spacing[1] = g.spacing[2] = 0.5;
  g.origin[0] = -5.0;
  g.origin[1] = -6.0;
  g.origin[2] = -7.0;
  // rho = 0.5 + 0.05 x - 0.02 y + 0.01 z, its gradient constant; phi = 0.3 x + 0.4 y - 1.2 z - 0.5.
  const Vec3 gradRho{ 0.05, -0.02, 0.01 };
  const Vec3 gradPhi{ 0.3, 0.4, -1.2 };
  std::vector<float> rho(g.Size()), gx(g.Size(), 0.05f), gy(g.Size(), -0.02f), gz(g.Size(), 0.01f), phi(g.Size());
  auto position = [&](std::size_t i) {
    return Vec3{ g.origin[0] + (i % g.nx) * g.spacing[0], g.origin[1] + ((i / g.nx) % g.ny) * g.spacing[1],
      g.origin[2] + (i / (std::size_t(g.nx) * g.ny)) * g.spacing[2] };
  };
  for (std::size_t i = 0; i < g.Size(); ++i)
  {
    const Vec3 x = position(i);
    rho[i] = static_cast<float>(0.5 + Dot(gradRho, x));
    phi[i] = static_cast<float>(Dot(gradPhi, x) - 0.5);
  }
  const SurfaceFieldArrays arrays{ phi.data(), rho.data(), gx.data(), gy.data(), gz.data() };
  const Vec3 n{ 0.0, 0.6, 0.8 };
  const Vec3 points[] = { { 0.1, 0.2, 0.3 }, { -4.9, 5.4, -6.9 }, { 4.3, -5.9, 6.4 }, { 1.7, 2.9, -3.3 } };
  std::string error;
  for (ForceModel model :
    { ForceModel::Gradient, ForceModel::LogGradient, ForceModel::SignedDistance, ForceModel::Region })
  {
    SolverParameters p;
    p.Model = model;
    p.LogEpsilon = 0.01;
    p.RegionWidth = 3.0;
    SurfaceRegionDrive drive;
    ASSERT_TRUE(drive.SetFields(g, arrays, p, error)) << error;
    EXPECT_EQ(drive.GetModel(), model);
    for (const Vec3& x : points)
    {
      const double r = 0.5 + Dot(gradRho, x), d = Dot(gradPhi, x) - 0.5;
      Vec3 expected{};
      switch (model)
      {
        case ForceModel::Gradient:
          expected = gradRho;
          break;
        case ForceModel::LogGradient:
          expected = (1.0 / (r + p.LogEpsilon)) * gradRho;
          break;
        case ForceModel::SignedDistance:
          expected = (-d) * gradPhi;
          break;
        case ForceModel::Region:
        {
          const double u = d / p.RegionWidth;
          expected = (-p.RegionWidth * u / std::sqrt(1.0 + u * u)) * n;
          break;
        }
      }
      Vec3 a{};
      drive.Acceleration(&x, &n, 1, 0.0, &a);
      // float storage of the arrays: relative 1e-6 of values up to ~10.
      const double tol = 1e-5 * std::max(1.0, Norm(expected));
      EXPECT_NEAR(a.x, expected.x, tol) << static_cast<int>(model);
      EXPECT_NEAR(a.y, expected.y, tol) << static_cast<int>(model);
      EXPECT_NEAR(a.z, expected.z, tol) << static_cast<int>(model);
    }
    // Outside the volume: no drive with any model.
    const Vec3 far{ 50.0, 0.0, 0.0 };
    Vec3 a{ 1.0, 1.0, 1.0 };
    drive.Acceleration(&far, &n, 1, 0.0, &a);
    EXPECT_EQ(Norm(a), 0.0);
  }
  // LogGradient with rho clamped at 0 (Fattal's form is for rho >= 0): grad / eps.
  std::vector<float> negative(g.Size(), -0.25f);
  SolverParameters p;
  p.Model = ForceModel::LogGradient;
  p.LogEpsilon = 0.5;
  SurfaceRegionDrive drive;
  ASSERT_TRUE(drive.SetFields(g, { nullptr, negative.data(), gx.data(), gy.data(), gz.data() }, p, error)) << error;
  Vec3 a{};
  drive.Acceleration(&points[0], &n, 1, 0.0, &a);
  EXPECT_NEAR(a.x, 0.05 / 0.5, 1e-6);
  double unused = 0.0;
  EXPECT_FALSE(drive.Sample(points[0], unused)); // no signed distance given
}

TEST(SurfaceRegionDrive, RefusesMissingArrays)
{
  Grid3D g;
  g.nx = g.ny = g.nz = 4;
  std::vector<float> a(g.Size(), 0.0f);
  SurfaceRegionDrive drive;
  std::string error;
  SolverParameters p;
  p.Model = ForceModel::Gradient;
  EXPECT_FALSE(drive.SetFields(g, { a.data(), a.data(), a.data(), a.data(), nullptr }, p, error));
  EXPECT_NE(error.find("gradient"), std::string::npos) << error;
  EXPECT_NE(error.find("Gradient"), std::string::npos) << error;
  p.Model = ForceModel::LogGradient;
  EXPECT_FALSE(drive.SetFields(g, { nullptr, nullptr, a.data(), a.data(), a.data() }, p, error));
  EXPECT_NE(error.find("band"), std::string::npos) << error;
  p.LogEpsilon = 0.0;
  EXPECT_FALSE(drive.SetFields(g, { nullptr, a.data(), a.data(), a.data(), a.data() }, p, error));
  EXPECT_NE(error.find("LogEpsilon"), std::string::npos) << error;
  p.Model = ForceModel::SignedDistance;
  EXPECT_FALSE(drive.SetFields(g, { nullptr, a.data(), a.data(), a.data(), a.data() }, p, error));
  EXPECT_NE(error.find("signed distance"), std::string::npos) << error;
  p.Model = ForceModel::Region;
  p.RegionWidth = -1.0;
  EXPECT_FALSE(drive.SetFields(g, { a.data(), nullptr, nullptr, nullptr, nullptr }, p, error));
  EXPECT_NE(error.find("RegionWidth"), std::string::npos) << error;
  g.nz = 1;
  p.RegionWidth = 4.0;
  EXPECT_FALSE(drive.SetFields(g, { a.data(), nullptr, nullptr, nullptr, nullptr }, p, error));
  EXPECT_NE(error.find("2 voxels"), std::string::npos) << error;
  EXPECT_FALSE(drive.HasField());
  g.nz = 4;
  EXPECT_TRUE(drive.SetFields(g, { a.data(), nullptr, nullptr, nullptr, nullptr }, p, error)) << error;
  EXPECT_TRUE(drive.HasField());
}

// The Gradient force in a sphere's band is the gradient of the band blurred
// in 3D: the shell Ri < r < Ro convolved with the Gaussian (BlurSigma) in
// closed form, normalised to a maximum of 1, along r. Ri and Ro are the radii
// of the balls with the volumes of the band's two sides (the band rebuilt by
// DriverField3D's rule |d| <= BandWidth / 2 from the signed distance): the
// voxel band is thicker along oblique directions than along the axes (an
// outside voxel's d counts from the nearest inside centre), a property of
// the field, not of the sampling under test. The drive runs 2 % to 9 % of
// the analytic peak gradient below the closed form, the same sign
// everywhere (measured 9.1 % at worst): the normalisation by the largest
// voxel (lifted by the band's staircase), the central difference (about
// -2 % at sigma 3 voxels) and the trilinear sample of a peaked profile all
// lower it. Tolerance 12 %.
TEST(SurfaceRegionDrive, GradientForceMatchesTheBlurredSphereBand)
{
  const int n = 72;
  const Vec3 c{ 35.3, 35.6, 35.45 };
  const double r0 = 18.0;
  const Target t = MakeTarget(n, [&](double x, double y, double z) {
    return (x - c.x) * (x - c.x) + (y - c.y) * (y - c.y) + (z - c.z) * (z - c.z) <= r0 * r0;
  });
  const DriverField3DParameters fp; // BandWidth 4, BlurSigma 3 (the paper preset's)
  const double b = 0.5 * fp.BandWidth, sigma = fp.BlurSigma;
  std::size_t core = 0, outer = 0; // inside voxels off the band; inside or band voxels
  for (std::size_t i = 0; i < t.Grid.Size(); ++i)
  {
    const bool band = std::abs(t.Field.SignedDistance[i]) <= b;
    core += t.Mask[i] && !band;
    outer += t.Mask[i] || band;
  }
  const double R = std::cbrt(3.0 * t.Field.InsideCount / (4.0 * M_PI));
  const double ri = std::cbrt(3.0 * core / (4.0 * M_PI)), ro = std::cbrt(3.0 * outer / (4.0 * M_PI));
  auto shell = [&](double r) { return BlurredBall(r, ro, sigma) - BlurredBall(r, ri, sigma); };
  double peak = 0.0;
  for (double r = R - 3.0 * b; r <= R + 3.0 * b; r += 1e-3)
  {
    peak = std::max(peak, shell(r));
  }
  auto slope = [&](double r) { return (shell(r + 1e-4) - shell(r - 1e-4)) / (2e-4 * peak); };
  double peakSlope = 0.0;
  for (double r = R - 3.0 * sigma; r <= R + 3.0 * sigma; r += 1e-2)
  {
    peakSlope = std::max(peakSlope, std::abs(slope(r)));
  }
  SolverParameters p;
  p.Model = ForceModel::Gradient;
  SurfaceRegionDrive drive;
  std::string error;
  ASSERT_TRUE(drive.SetFields(t.Grid,
    { nullptr, t.Field.Field.data(), t.Field.GradientX.data(), t.Field.GradientY.data(), t.Field.GradientZ.data() },
    p, error))
    << error;
  double worst = 0.0;
  const Vec3 dirs[] = { { 1.0, 0.0, 0.0 }, { 0.0, -1.0, 0.0 }, { 0.6, 0.0, -0.8 }, { 0.48, 0.6, 0.64 },
    { -0.577, 0.577, -0.578 } };
  for (Vec3 dir : dirs)
  {
    dir = (1.0 / Norm(dir)) * dir;
    for (double dr : { -5.0, -3.3, -2.1, -0.7, 0.0, 0.9, 2.4, 3.1, 5.2 })
    {
      const double r = R + dr;
      const Vec3 x = c + r * dir;
      Vec3 a{};
      drive.Acceleration(&x, &dir, 1, 0.0, &a);
      const Vec3 expected = slope(r) * dir;
      const double err = Norm(a - expected) / peakSlope;
      worst = std::max(worst, err);
      EXPECT_LE(err, 0.12) << "r - R = " << dr << " along (" << dir.x << ", " << dir.y << ", " << dir.z << ")";
    }
  }
  std::printf("R %.3f, band %.3f to %.3f, analytic peak |grad rho| %.4f per voxel, worst deviation %.2f %% of it\n",
    R, ri, ro, peakSlope, 100.0 * worst);
}

// The paper preset in 3D (bench_quality.py's "paper": the Gradient force on
// the blurred band, V_f = 10, no attenuation, the target volume at once)
// beside the defaults on a cube, at t = 20. Without attenuation nothing damps
// the drive's oscillation, so the preset is only required to stay stable:
// every step succeeds, the volume stays exact and the mesh does not blow up.
// The defaults must do better on both measures.
TEST(SurfaceControl, PaperPresetOnACube)
{
  const double c = 23.5;
  const Target t = MakeTarget(48, [&](double x, double y, double z) {
    return std::abs(x - c) < 15 && std::abs(y - c) < 15 && std::abs(z - c) < 15; // side 30
  });
  SolverParameters paper;
  paper.Model = ForceModel::Gradient;
  paper.DrivingStrength = 10.0;
  paper.Attenuation = 0.0;
  paper.AreaRampTime = 0.0;
  const ModelRun pr = RunModel(t, paper, 20.0, "paper preset");
  const ModelRun dr = RunModel(t, SolverParameters{}, 20.0, "defaults (Region)");
  ASSERT_TRUE(pr.Completed);
  ASSERT_TRUE(dr.Completed);
  EXPECT_LE(pr.WorstVolumeError, 1e-9);
  // A cube of side 30 has 6 x 30^2 voxel faces: a mesh of ~1 voxel edges has
  // a few thousand vertices; ten times that is a mesh out of control.
  EXPECT_LE(pr.MaxVertices, 10u * dr.Vertices);
  EXPECT_GE(dr.IoU, pr.IoU);
  EXPECT_LE(dr.Hausdorff, pr.Hausdorff);
}
