/**
 * @file RigidMotion.h
 * @brief A keyframed rigid motion with uniform scale: the pose of a moving
 * target (VTK-free; vtkTargetMotion and the bubble flow share it).
 *
 * A point y of the still target is at
 *     x(t) = c + o(t) + s(t) R(theta(t)) (y - c)
 * at time t: c the fixed centre of rotation and scale, o the offset, theta
 * the counter-clockwise angle (radians), s the scale (> 0). Each of o_x, o_y,
 * theta and s is interpolated through its keyframes on its own:
 *  - Linear: piecewise linear (constant rates between keyframes);
 *  - Smooth: a C1 monotone cubic Hermite spline (Fritsch-Carlson slopes as in
 *    PCHIP: a weighted harmonic mean of the neighbouring secants, 0 where the
 *    value turns or holds) with zero slope at the first and last keyframe, so
 *    it never overshoots a keyframe and joins the holds smoothly.
 * Before the first and after the last keyframe the pose holds. Angles are
 * plain numbers (720 degrees is two turns). Times and lengths are the
 * project's units (simulation time units, world units).
 *
 * The target's velocity at a world point x follows from the pose rates:
 *     u(x, t) = o'(t) + theta'(t) z x (x - c_t) + (s'(t) / s(t)) (x - c_t),
 * with c_t = c + o(t) the centre's current position (METHOD.md section 5).
 */
#ifndef bubbleflow_RigidMotion_h
#define bubbleflow_RigidMotion_h

#include "Grid2D.h"

#include <string>
#include <vector>

namespace bubbleflow
{

/// Where the still target is at one time (see the file comment).
struct Pose
{
  Vec2 Offset;         ///< o, world units
  double Angle{ 0.0 }; ///< theta, radians, counter-clockwise
  double Scale{ 1.0 }; ///< s, > 0
};

/// Time derivative of a Pose (per time unit).
struct PoseRate
{
  Vec2 Offset;
  double Angle{ 0.0 };
  double Scale{ 0.0 };
};

enum class MotionInterpolation : int
{
  Linear = 0, ///< piecewise linear
  Smooth = 1, ///< C1 monotone cubic Hermite, zero slope at the ends
};

class RigidMotionTrack
{
public:
  /**
   * Sets the keyframes. `times` must be finite and strictly increasing;
   * `offsets`, `angles` (radians) and `scales` either empty (0, 0 and 1 at
   * every keyframe) or one per time; scales > 0; everything finite. No
   * keyframe at all is the identity, always. False, with a message naming
   * the offending list (the words of vtkTargetMotion's properties), on bad
   * input; the track is then left as it was.
   */
  bool Set(const std::vector<double>& times, const std::vector<Vec2>& offsets,
    const std::vector<double>& angles, const std::vector<double>& scales, Vec2 center,
    MotionInterpolation interpolation, std::string& error);

  /// The pose at time t (held outside the keyframes).
  Pose At(double t) const;
  /// The pose's rate at time t (0 outside the keyframes).
  PoseRate RateAt(double t) const;
  /// x = c + o + s R(theta) (y - c): a still-target point y at pose `p`.
  Vec2 Apply(const Pose& p, Vec2 y) const;
  /// The still-target point at world point x under pose `p` (inverse of Apply).
  Vec2 Invert(const Pose& p, Vec2 x) const;
  /// The target's velocity at world point x at time t (file comment).
  Vec2 VelocityAt(double t, Vec2 x) const;

  Vec2 Center() const { return this->CenterPoint; }
  MotionInterpolation Interpolation() const { return this->Mode; }
  const std::vector<double>& Times() const { return this->KeyTimes; }
  std::size_t Size() const { return this->KeyTimes.size(); }
  /// The keyframe values as given (angles in radians).
  std::vector<Vec2> Offsets() const;
  const std::vector<double>& Angles() const { return this->Channels[2].Values; }
  const std::vector<double>& Scales() const { return this->Channels[3].Values; }

private:
  /// One interpolated quantity: its keyframe values and Hermite slopes.
  struct Channel
  {
    std::vector<double> Values;
    std::vector<double> Slopes;
  };
  void Evaluate(double t, double* values, double* rates) const;
  static void ComputeSlopes(const std::vector<double>& times, Channel& c);

  std::vector<double> KeyTimes;
  Channel Channels[4]; ///< offset x, offset y, angle, scale
  Vec2 CenterPoint;
  MotionInterpolation Mode{ MotionInterpolation::Linear };
};

} // namespace bubbleflow

#endif
