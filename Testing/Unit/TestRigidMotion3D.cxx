/**
 * @file TestRigidMotion3D.cxx
 * @brief The 3D rigid track and the moved surface drive (RigidMotion3D.h):
 * Apply and Invert are inverses, the velocity is the pose's time derivative,
 * a turn about z is the 2D track's, bad axes are refused, and a moved drive
 * is the still drive carried along by the pose.
 */
#include "RigidMotion3D.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace bubbleflow;

namespace
{
RigidMotionTrack3D Track(Vec3 axis, MotionInterpolation mode = MotionInterpolation::Smooth)
{
  RigidMotionTrack3D track;
  std::string error;
  const bool ok = track.Set({ 0.0, 4.0, 10.0 }, { { 0, 0, 0 }, { 3, -1, 2 }, { 5, 2, -4 } }, { 0.0, 0.7, -0.4 },
    { 1.0, 1.3, 0.8 }, { 1.0, 2.0, 3.0 }, axis, mode, error);
  EXPECT_TRUE(ok) << error;
  return track;
}

double Distance(Vec3 a, Vec3 b)
{
  return Norm(a - b);
}

/// A drive toward the point P: a = P - x (its normal ignored).
struct Attractor : SurfaceDrive
{
  Vec3 P;
  void Acceleration(const Vec3* x, const Vec3*, std::size_t count, double, Vec3* out) const override
  {
    for (std::size_t i = 0; i < count; ++i)
      out[i] = this->P - x[i];
  }
};
} // namespace

TEST(RigidMotion3D, ApplyAndInvertAreInverses)
{
  const RigidMotionTrack3D track = Track({ 1.0, -2.0, 0.5 });
  for (double t : { -1.0, 1.0, 4.0, 6.5, 12.0 })
  {
    const Pose3 p = track.At(t);
    const Vec3 y{ 4.0, -3.0, 7.5 };
    EXPECT_LT(Distance(track.Invert(p, track.Apply(p, y)), y), 1e-12) << "t = " << t;
  }
  // The keyframe poses are reached: at t = 4 the centre is offset by (3, -1, 2).
  const Vec3 c = track.Center();
  EXPECT_LT(Distance(track.Apply(track.At(4.0), c), c + Vec3{ 3, -1, 2 }), 1e-12);
}

TEST(RigidMotion3D, VelocityIsTheTimeDerivativeOfTheMotion)
{
  for (MotionInterpolation mode : { MotionInterpolation::Linear, MotionInterpolation::Smooth })
  {
    const RigidMotionTrack3D track = Track({ 0.3, 1.0, -0.2 }, mode);
    const Vec3 y{ 2.0, 5.0, -1.0 };
    for (double t : { 1.0, 2.5, 6.0, 8.0 })
    {
      const double h = 1e-6;
      const Vec3 x = track.Apply(track.At(t), y);
      const Vec3 fd = (0.5 / h) * (track.Apply(track.At(t + h), y) - track.Apply(track.At(t - h), y));
      EXPECT_LT(Distance(track.VelocityAt(t, x), fd), 1e-6) << "t = " << t;
    }
  }
}

TEST(RigidMotion3D, ATurnAboutZIsTheTwoDimensionalOne)
{
  const RigidMotionTrack3D track = Track({ 0.0, 0.0, 2.0 }); // any length
  RigidMotionTrack plane;
  std::string error;
  ASSERT_TRUE(plane.Set({ 0.0, 4.0, 10.0 }, { { 0, 0 }, { 3, -1 }, { 5, 2 } }, { 0.0, 0.7, -0.4 }, { 1.0, 1.3, 0.8 },
    { 1.0, 2.0 }, MotionInterpolation::Smooth, error));
  for (double t : { 2.0, 7.0 })
  {
    const Vec3 x = track.Apply(track.At(t), { 4.0, -2.0, 3.0 });
    const Vec2 x2 = plane.Apply(plane.At(t), { 4.0, -2.0 });
    EXPECT_NEAR(x.x, x2.x, 1e-12);
    EXPECT_NEAR(x.y, x2.y, 1e-12);
  }
}

TEST(RigidMotion3D, BadAxesAreRefused)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (Vec3 axis : { Vec3{ 0, 0, 0 }, Vec3{ nan, 0, 1 }, Vec3{ 0, std::numeric_limits<double>::infinity(), 0 } })
  {
    RigidMotionTrack3D track;
    std::string error;
    EXPECT_FALSE(track.Set({ 0.0, 1.0 }, {}, { 0.0, 1.0 }, {}, {}, axis, MotionInterpolation::Linear, error));
    EXPECT_NE(error.find("RotationAxis"), std::string::npos) << error;
  }
  RigidMotionTrack3D track;
  std::string error;
  EXPECT_FALSE(track.Set({ 0.0, 1.0 }, { { 0, 0, 0 } }, {}, {}, {}, { 0, 0, 1 }, MotionInterpolation::Linear, error));
  EXPECT_NE(error.find("KeyframeOffsets has 1"), std::string::npos) << error;
}

// The moved drive at the moved point is the still drive's, turned: an
// attractor to P pulls toward P's moved position.
TEST(RigidMotion3D, AMovedDriveFollowsThePose)
{
  RigidMotionTrack3D track;
  std::string error;
  ASSERT_TRUE(track.Set({ 0.0, 10.0 }, { { 0, 0, 0 }, { 4, -2, 6 } }, { 0.0, 1.2 }, {}, { 1.0, 1.0, 1.0 },
    { 1.0, 1.0, 0.0 }, MotionInterpolation::Linear, error))
    << error;
  Attractor still;
  still.P = { 3.0, -1.0, 2.0 };
  const MovingSurfaceDrive moved(&still, track, 0.0); // the field is at the first pose
  for (double t : { 0.0, 3.0, 10.0 })
  {
    const Vec3 p = track.Apply(track.At(t), still.P);
    const Vec3 x{ 0.5, 7.0, -2.0 }, n{ 0.0, 0.0, 1.0 };
    Vec3 a;
    moved.Acceleration(&x, &n, 1, t, &a);
    EXPECT_LT(Distance(a, p - x), 1e-12) << "t = " << t;
  }
  EXPECT_TRUE(moved.HasTargetVelocity(1.0));
  EXPECT_LT(Distance(moved.TargetVelocity(5.0, { 1, 2, 3 }), track.VelocityAt(5.0, { 1, 2, 3 })), 1e-15);
}
