/**
 * @file TestKeyframedSurfaceDrive.cxx
 * @brief 3D driver fields in time (KeyframedSurfaceDrive.h): which keyframes
 * the steps need, Hold and Linear blends of the signed distance, and the
 * ramped target volume (each jump reached over the ramp, as in 2D).
 */
#include "KeyframedSurfaceDrive.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace bubbleflow;

namespace
{
/// phi = x - offset on a 8^3 lattice (a plane), TargetVolume `volume`.
std::shared_ptr<FieldArrays3D> Plane(double offset, double volume)
{
  auto f = std::make_shared<FieldArrays3D>();
  f->Grid.nx = f->Grid.ny = f->Grid.nz = 8;
  f->SignedDistance.resize(f->Grid.Size());
  for (std::size_t i = 0; i < f->SignedDistance.size(); ++i)
    f->SignedDistance[i] = static_cast<float>(static_cast<double>(i % 8) - offset);
  f->TargetVolume = volume;
  return f;
}

double DriveAt(const KeyframedSurfaceDrive& d, double x, double t)
{
  const Vec3 p{ x, 3.0, 3.0 }, n{ 1.0, 0.0, 0.0 };
  Vec3 a;
  d.Acceleration(&p, &n, 1, t, &a);
  return a.x;
}
} // namespace

TEST(KeyframedSurfaceDrive, AsksForTheKeyframesTheStepsNeed)
{
  KeyframedSurfaceDrive d(TimeGrid::List({ 0.0, 10.0, 20.0 }), true, 4.0, true);
  std::string error;
  double time = -1.0;
  EXPECT_TRUE(d.NeedsField(0.0, 1.0, 5.0, time));
  EXPECT_EQ(time, 0.0);
  ASSERT_TRUE(d.Insert(0, Plane(2.0, 100.0), 0.0, error)) << error;
  EXPECT_TRUE(d.NeedsField(0.0, 1.0, 5.0, time)) << "Linear blends toward the next keyframe";
  EXPECT_EQ(time, 10.0);
  ASSERT_TRUE(d.Insert(1, Plane(4.0, 200.0), 10.0, error)) << error;
  EXPECT_FALSE(d.NeedsField(0.0, 9.0, 5.0, time));
  EXPECT_TRUE(d.NeedsField(10.0, 11.0, 5.0, time));
  EXPECT_EQ(time, 20.0);
}

TEST(KeyframedSurfaceDrive, HoldAndLinearBlendTheSignedDistance)
{
  std::string error;
  KeyframedSurfaceDrive hold(TimeGrid::List({ 0.0, 10.0 }), false, 4.0, true);
  KeyframedSurfaceDrive linear(TimeGrid::List({ 0.0, 10.0 }), true, 4.0, true);
  for (KeyframedSurfaceDrive* d : { &hold, &linear })
  {
    ASSERT_TRUE(d->Insert(0, Plane(2.0, 100.0), 0.0, error)) << error;
    ASSERT_TRUE(d->Insert(1, Plane(4.0, 200.0), 10.0, error)) << error;
  }
  // At x = 3: phi = 1 held, 1 - 2 w blended (w = 0.25 at t = 2.5); the
  // drive is -W s(phi / W) along the normal, W = 4.
  auto region = [](double phi) { const double u = phi / 4.0; return -4.0 * u / std::sqrt(1.0 + u * u); };
  EXPECT_NEAR(DriveAt(hold, 3.0, 2.5), region(1.0), 1e-6);
  EXPECT_NEAR(DriveAt(linear, 3.0, 2.5), region(0.5), 1e-6);
  EXPECT_NEAR(DriveAt(hold, 3.0, 10.0), region(-1.0), 1e-6);
  EXPECT_NEAR(DriveAt(linear, 3.0, 5.0), 0.0, 1e-6) << "half way the zero level is at x = 3";
  EXPECT_NEAR(hold.VolumeAt(5.0), 100.0, 1e-12);
  EXPECT_NEAR(linear.VolumeAt(5.0), 150.0, 1e-12);
  EXPECT_EQ(DriveAt(hold, 20.0, 1.0), 0.0) << "no drive beyond the lattice";
}

TEST(KeyframedSurfaceDrive, HeldVolumeJumpsAreRampedEachOverItsOwnRamp)
{
  std::string error;
  KeyframedSurfaceDrive d(TimeGrid::List({ 0.0, 10.0 }), false, 4.0, true);
  ASSERT_TRUE(d.Insert(0, Plane(2.0, 100.0), 0.0, error));
  ASSERT_TRUE(d.Insert(1, Plane(4.0, 200.0), 10.0, error));
  const double T = 4.0, start = 40.0;
  EXPECT_NEAR(d.RampedTargetVolume(0.0, start, T), start, 1e-12);
  EXPECT_NEAR(d.RampedTargetVolume(2.0, start, T), 70.0, 1e-12) << "half way up the first ramp (smoothstep 0.5)";
  EXPECT_NEAR(d.RampedTargetVolume(9.0, start, T), 100.0, 1e-12);
  EXPECT_NEAR(d.RampedTargetVolume(10.0, start, T), 100.0, 1e-12) << "the jump at t = 10 starts smoothly";
  EXPECT_NEAR(d.RampedTargetVolume(12.0, start, T), 150.0, 1e-12);
  EXPECT_NEAR(d.RampedTargetVolume(14.0, start, T), 200.0, 1e-12);
  EXPECT_TRUE(d.FollowsTargetVolume());
}

TEST(KeyframedSurfaceDrive, AVolumeOfAnotherSizeIsRefused)
{
  std::string error;
  KeyframedSurfaceDrive d(TimeGrid::List({ 0.0, 10.0 }), false, 4.0, true);
  ASSERT_TRUE(d.Insert(0, Plane(2.0, 100.0), 0.0, error));
  auto other = Plane(2.0, 100.0);
  other->Grid.spacing[0] = 0.5;
  EXPECT_FALSE(d.Insert(1, other, 10.0, error));
  EXPECT_NE(error.find("same size, origin and spacing"), std::string::npos) << error;
  EXPECT_FALSE(d.HasField(1));
}
