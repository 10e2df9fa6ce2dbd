// bubbleflow::RigidMotionTrack: keyframed pose, Linear and Smooth
// interpolation, holds, rates, the target's velocity, bad keyframes.
#include "RigidMotion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace bubbleflow;

namespace
{
constexpr double Pi = 3.14159265358979323846;

RigidMotionTrack Track(MotionInterpolation mode)
{
  RigidMotionTrack track;
  std::string error;
  EXPECT_TRUE(track.Set({ 0, 2, 5, 9 }, { { 0, 0 }, { 4, 1 }, { 4, 7 }, { -2, 7 } }, { 0, 0.5, 1.5, 1.0 },
    { 1, 1.2, 0.8, 1 }, { 10, 20 }, mode, error))
    << error;
  return track;
}
} // namespace

TEST(RigidMotion, NoKeyframeIsTheIdentity)
{
  RigidMotionTrack track;
  std::string error;
  ASSERT_TRUE(track.Set({}, {}, {}, {}, { 3, 4 }, MotionInterpolation::Smooth, error));
  const Pose p = track.At(12.0);
  EXPECT_EQ(p.Offset.x, 0.0);
  EXPECT_EQ(p.Angle, 0.0);
  EXPECT_EQ(p.Scale, 1.0);
  const Vec2 y{ 7, -2 };
  EXPECT_EQ(track.Apply(p, y).x, y.x);
  EXPECT_EQ(track.VelocityAt(1.0, y).x, 0.0);
}

// Linear: values on the segments, constant rates, holds outside.
TEST(RigidMotion, LinearInterpolatesAndHolds)
{
  const RigidMotionTrack track = Track(MotionInterpolation::Linear);
  const Pose p = track.At(3.5); // half-way between keyframes 1 and 2
  EXPECT_NEAR(p.Offset.x, 4.0, 1e-12);
  EXPECT_NEAR(p.Offset.y, 4.0, 1e-12);
  EXPECT_NEAR(p.Angle, 1.0, 1e-12);
  EXPECT_NEAR(p.Scale, 1.0, 1e-12);
  const PoseRate r = track.RateAt(3.5);
  EXPECT_NEAR(r.Offset.y, 2.0, 1e-12);
  EXPECT_NEAR(r.Angle, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(r.Scale, -0.4 / 3.0, 1e-12);
  for (double t : { -5.0, 0.0 })
  {
    EXPECT_EQ(track.At(t).Offset.x, 0.0);
    EXPECT_EQ(track.RateAt(t).Offset.x, 0.0);
  }
  EXPECT_EQ(track.At(100.0).Offset.x, -2.0);
  EXPECT_EQ(track.At(100.0).Scale, 1.0);
  EXPECT_EQ(track.RateAt(100.0).Angle, 0.0);
}

// Smooth: through every keyframe, C1 (the rate is continuous across
// keyframes and is the value's derivative), zero rate at the ends, and no
// overshoot where the keyframes hold (offset y holds from t = 5 to 9).
TEST(RigidMotion, SmoothIsC1MonotoneAndHoldsAtTheEnds)
{
  const RigidMotionTrack track = Track(MotionInterpolation::Smooth);
  const std::vector<double> times = track.Times();
  const std::vector<Vec2> offsets = track.Offsets();
  for (std::size_t k = 0; k < times.size(); ++k)
  {
    EXPECT_NEAR(track.At(times[k]).Offset.x, offsets[k].x, 1e-12);
    EXPECT_NEAR(track.At(times[k]).Angle, track.Angles()[k], 1e-12);
  }
  const double h = 1e-6;
  for (double t = 0.05; t < 9; t += 0.1)
  {
    const double fd = (track.At(t + h).Angle - track.At(t - h).Angle) / (2 * h);
    EXPECT_NEAR(track.RateAt(t).Angle, fd, 1e-5) << t;
  }
  for (double k : { 2.0, 5.0 })
  {
    EXPECT_NEAR(track.RateAt(k - 1e-9).Scale, track.RateAt(k + 1e-9).Scale, 1e-6) << k;
  }
  EXPECT_NEAR(track.RateAt(1e-9).Offset.x, 0.0, 1e-6);
  EXPECT_NEAR(track.RateAt(9 - 1e-9).Offset.x, 0.0, 1e-6);
  for (double t = 5; t <= 9; t += 0.25)
  {
    EXPECT_NEAR(track.At(t).Offset.y, 7.0, 1e-12) << t; // a hold stays a hold
  }
  for (double t = 0; t <= 5; t += 0.1)
  {
    EXPECT_LE(track.At(t).Offset.y, 7.0 + 1e-12) << t;
    EXPECT_GE(track.At(t + 0.1).Offset.y, track.At(t).Offset.y - 1e-12) << t; // monotone
  }
}

// Apply and Invert are inverses; the velocity is the material derivative of
// a point of the still target (finite differences within 1e-5).
TEST(RigidMotion, VelocityIsTheMotionOfTheTargetsPoints)
{
  for (MotionInterpolation mode : { MotionInterpolation::Linear, MotionInterpolation::Smooth })
  {
    const RigidMotionTrack track = Track(mode);
    const Vec2 y{ 14, 23 };
    for (double t : { 0.7, 3.1, 6.4 })
    {
      const Pose p = track.At(t);
      const Vec2 x = track.Apply(p, y);
      const Vec2 back = track.Invert(p, x);
      EXPECT_NEAR(back.x, y.x, 1e-12);
      EXPECT_NEAR(back.y, y.y, 1e-12);
      const double h = 1e-6;
      const Vec2 d = (1.0 / (2 * h)) * (track.Apply(track.At(t + h), y) - track.Apply(track.At(t - h), y));
      const Vec2 u = track.VelocityAt(t, x);
      EXPECT_NEAR(u.x, d.x, 1e-5) << t;
      EXPECT_NEAR(u.y, d.y, 1e-5) << t;
    }
  }
  // a pure rotation about the centre at 0.05 rad per time unit
  RigidMotionTrack spin;
  std::string error;
  ASSERT_TRUE(spin.Set({ 0, 10 }, {}, { 0, 0.5 }, {}, { 0, 0 }, MotionInterpolation::Linear, error));
  const Vec2 u = spin.VelocityAt(5.0, { 20, 0 });
  EXPECT_NEAR(u.x, 0.0, 1e-12);
  EXPECT_NEAR(u.y, 0.05 * 20, 1e-12);
  EXPECT_NEAR(spin.At(5.0).Angle, 0.25, 1e-12);
  EXPECT_NEAR(spin.Apply(spin.At(10.0), { 1, 0 }).y, std::sin(0.5), 1e-12);
  (void)Pi;
}

TEST(RigidMotion, BadKeyframesAreRefused)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case
  {
    std::vector<double> Times;
    std::vector<Vec2> Offsets;
    std::vector<double> Angles, Scales;
    Vec2 Center;
    const char* Expected;
  };
  const std::vector<Case> cases = {
    { { 0, 2, 1 }, {}, {}, {}, {}, "increase strictly" },
    { { 0, 0 }, {}, {}, {}, {}, "increase strictly" },
    { { 0, 1 }, { { 0, 0 } }, {}, {}, {}, "KeyframeOffsets has 1 entries but KeyframeTimes has 2" },
    { { 0, 1 }, {}, { 1, 2, 3 }, {}, {}, "KeyframeAngles has 3" },
    { { 0, 1 }, {}, {}, { 1 }, {}, "KeyframeScales has 1" },
    { {}, {}, { 1 }, {}, {}, "KeyframeAngles has 1 entries but KeyframeTimes has 0" },
    { { nan, 1 }, {}, {}, {}, {}, "KeyframeTimes[0]" },
    { { 0, 1 }, { { 0, 0 }, { 1, nan } }, {}, {}, {}, "KeyframeOffsets[1]" },
    { { 0, 1 }, {}, { 0, std::numeric_limits<double>::infinity() }, {}, {}, "KeyframeAngles[1]" },
    { { 0, 1 }, {}, {}, { 1, -2 }, {}, "must be positive" },
    { { 0, 1 }, {}, {}, {}, { nan, 0 }, "Center" },
  };
  for (const Case& c : cases)
  {
    RigidMotionTrack track;
    std::string error;
    ASSERT_TRUE(track.Set({ 5 }, {}, {}, {}, {}, MotionInterpolation::Linear, error));
    EXPECT_FALSE(track.Set(c.Times, c.Offsets, c.Angles, c.Scales, c.Center, MotionInterpolation::Linear, error));
    EXPECT_NE(error.find(c.Expected), std::string::npos) << error;
    EXPECT_EQ(track.Size(), 1u); // left as it was
  }
}
