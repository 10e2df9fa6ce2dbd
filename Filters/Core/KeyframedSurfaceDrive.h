/**
 * @file KeyframedSurfaceDrive.h
 * @brief 3D targets that change (issue 20 section 3): driver fields given at
 * a grid of times (a .vti series, a morph's keyframe volumes), held or
 * blended between them, as the surface solver's drive (VTK-free).
 *
 * The Region model of SurfaceRegionDrive.h on the field of time t: with
 * Hold the latest keyframe's signed distance, with Linear the blend
 * phi = (1 - w) phi_0 + w phi_1 of the two bracketing ones, whose zero level
 * moves continuously from one shape to the next (a morph, METHOD.md 5):
 * a = -W s(phi / W) n, s(u) = u / sqrt(1 + u^2), n the vertex normal. The
 * target volume follows the keyframes' TargetVolume the same way (held or
 * blended), every change reached smoothly over the ramp time as a 2D
 * target's area does (TargetFieldProvider::RampedArea). Fields are loaded by
 * the caller (NeedsField says which) and kept: all keyframes of one lattice.
 */
#ifndef bubbleflow_KeyframedSurfaceDrive_h
#define bubbleflow_KeyframedSurfaceDrive_h

#include "FieldArrays3D.h"
#include "SurfaceRegionDrive.h"
#include "TargetField.h"

#include <map>
#include <memory>
#include <string>

namespace bubbleflow
{

class KeyframedSurfaceDrive : public SurfaceDrive
{
public:
  /// `linear`: blend (else hold); `regionWidth`: SolverParameters::RegionWidth;
  /// `followVolume`: the surfaces' volumes follow the keyframes' TargetVolume.
  KeyframedSurfaceDrive(TimeGrid times, bool linear, double regionWidth, bool followVolume);

  /// Stores keyframe `index`; false with `error` when its lattice is not the
  /// first keyframe's (a series of volumes of different sizes) or it has no
  /// signed distance.
  bool Insert(std::size_t index, std::shared_ptr<const FieldArrays3D> field, double time, std::string& error);
  bool HasField(std::size_t index) const { return this->Fields.count(index) > 0; }
  const TimeGrid& Times() const { return this->Grid; }
  /// The first keyframe time the steps through [t0, t1] need and is not
  /// loaded (their volume ramps, looking back rampTime, included); false
  /// when everything needed is loaded.
  bool NeedsField(double t0, double t1, double rampTime, double& time) const;

  void Acceleration(const Vec3* x, const Vec3* n, std::size_t count, double t, Vec3* out) const override;
  bool FollowsTargetVolume() const override { return this->Follow; }
  double RampedTargetVolume(double t, double startVolume, double rampTime) const override;
  /// The target's volume at time t (held or blended; from the right at a jump).
  double VolumeAt(double t) const;

private:
  struct Slot
  {
    std::shared_ptr<const FieldArrays3D> Arrays;
    SurfaceRegionDrive Drive;
  };
  void Bracket(double t, std::size_t& k0, std::size_t& k1, double& w) const;
  double KeyVolume(std::size_t k) const;

  TimeGrid Grid;
  bool Linear;
  double Width;
  bool Follow;
  std::map<std::size_t, Slot> Fields;
};

} // namespace bubbleflow

#endif
