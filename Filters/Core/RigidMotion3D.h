/**
 * @file RigidMotion3D.h
 * @brief A keyframed rigid motion of a 3D target and what the surface solver
 * needs of it (VTK-free; issue 20 section 3).
 *
 * A point y of the still volume is at
 *     x(t) = c + o(t) + s(t) R_a(theta(t)) (y - c)
 * at time t: c the centre, o = (o_x, o_y, o_z) the offset, R_a(theta) the
 * rotation by theta (radians, right-handed) about the unit axis a through
 * c, s the uniform scale. Each channel is interpolated through its
 * keyframes as RigidMotionTrack does (Linear or Smooth: the same C1
 * monotone spline); with a = z and o_z = 0 this is the 2D motion.
 * The target's velocity at world point x:
 *     u(x, t) = o'(t) + theta'(t) a x (x - c_t) + (s'/s)(x - c_t), c_t = c + o(t).
 *
 * MovingSurfaceDrive moves a still 3D field rigidly (METHOD.md section 5 in
 * 3D): the drive at a world point x is the still drive's at the point x
 * maps to in the field's frame, with the normal carried into that frame and
 * the acceleration carried back. Nothing is resampled, so a rigid move is
 * exact (no resampling blur) and the field never leaves its lattice. The
 * drive also gives the target's velocity, for the solver's feed-forward.
 * Scales must be 1 here (a scaled distance field is not a distance field of
 * the same width; the filter refuses scaled volumes).
 */
#ifndef bubbleflow_RigidMotion3D_h
#define bubbleflow_RigidMotion3D_h

#include "DriverField3D.h"
#include "RigidMotion.h"
#include "SurfaceSolver.h"

#include <cstdint>
#include <string>
#include <vector>

namespace bubbleflow
{

/// Where the still volume is at one time.
struct Pose3
{
  Vec3 Offset;
  double Angle{ 0.0 }; ///< radians about the track's axis
  double Scale{ 1.0 };
};

struct PoseRate3
{
  Vec3 Offset;
  double Angle{ 0.0 };
  double Scale{ 0.0 };
};

/// Rotation of v by `angle` about the unit axis a (Rodrigues).
Vec3 RotateAbout(Vec3 a, double angle, Vec3 v);

class RigidMotionTrack3D
{
public:
  /**
   * The keyframes as RigidMotionTrack::Set takes them, offsets (x, y, z)
   * and an axis (any finite nonzero length; normalised). False with a
   * message naming the property on bad input (a zero, NaN or infinite
   * axis: "RotationAxis ..."); the track is then left as it was.
   */
  bool Set(const std::vector<double>& times, const std::vector<Vec3>& offsets,
    const std::vector<double>& angles, const std::vector<double>& scales, Vec3 center, Vec3 axis,
    MotionInterpolation interpolation, std::string& error);

  Pose3 At(double t) const;
  PoseRate3 RateAt(double t) const;
  Vec3 Apply(const Pose3& p, Vec3 y) const;
  Vec3 Invert(const Pose3& p, Vec3 x) const;
  Vec3 VelocityAt(double t, Vec3 x) const;

  Vec3 Center() const { return this->CenterPoint; }
  Vec3 Axis() const { return this->UnitAxis; }
  std::size_t Size() const { return this->Plane.Size(); }
  /// True when every keyframe scale is 1.
  bool Unscaled() const;
  const std::vector<double>& Times() const { return this->Plane.Times(); }
  /// The keyframe offsets as given (empty: none).
  std::vector<Vec3> Offsets() const;
  const std::vector<double>& Angles() const { return this->Plane.Angles(); }
  const std::vector<double>& Scales() const { return this->Plane.Scales(); }
  MotionInterpolation Interpolation() const { return this->Plane.Interpolation(); }

private:
  RigidMotionTrack Plane; ///< o_x, o_y, theta, s
  RigidMotionTrack Depth; ///< o_z in its x channel
  Vec3 CenterPoint;
  Vec3 UnitAxis{ 0.0, 0.0, 1.0 };
};

/// A still SurfaceDrive moved by a rigid track (see the file comment).
class MovingSurfaceDrive : public SurfaceDrive
{
public:
  /// `still` (not owned) is the field at referenceTime, i.e. at track.At(referenceTime).
  MovingSurfaceDrive(const SurfaceDrive* still, RigidMotionTrack3D track, double referenceTime);

  void Acceleration(const Vec3* x, const Vec3* n, std::size_t count, double t, Vec3* out) const override;
  bool HasTargetVelocity(double) const override { return true; }
  Vec3 TargetVelocity(double t, Vec3 x) const override { return this->Motion.VelocityAt(t, x); }
  const RigidMotionTrack3D& Track() const { return this->Motion; }

private:
  const SurfaceDrive* Still;
  RigidMotionTrack3D Motion;
  Pose3 Reference;
  mutable std::vector<Vec3> Points, Normals;
};

/// Volume centroid of the inside voxels (nonzero), world units; false if none.
bool VolumeMaskCentroid(const Grid3D& grid, const std::uint8_t* mask, Vec3& centroid);

/// The mask moved by pose p: a voxel is inside when at least half of its
/// 3 x 3 x 3 sample points, moved back by the inverse pose, fall in the still
/// mask's voxel cubes (its coverage, thresholded at 0.5; no target beyond
/// the lattice). The identity and whole-voxel translations are exact.
void MoveVolumeMask(const RigidMotionTrack3D& track, const Pose3& p, const Grid3D& grid,
  const std::uint8_t* mask, std::vector<std::uint8_t>& out);

/// Values moved by pose p, trilinear, clamped to the border.
void MoveVolumeValues(const RigidMotionTrack3D& track, const Pose3& p, const Grid3D& grid,
  const std::vector<double>& values, std::vector<double>& out);

/// Inside voxels of the still mask that land more than half a voxel beyond the lattice.
std::size_t CountClippedVoxels(
  const RigidMotionTrack3D& track, const Pose3& p, const Grid3D& grid, const std::uint8_t* mask);

} // namespace bubbleflow

#endif
