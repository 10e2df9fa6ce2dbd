/**
 * @file TargetField.h
 * @brief A target that changes in time, as the solver sees it (VTK-free):
 * "the field at time t" (METHOD.md section 5).
 *
 * The solver asks a TargetFieldProvider for a TargetFrame at a time and
 * samples that; it does not know where the fields come from. Two providers:
 *  - KeyframedTargetField: driver fields given at a grid of times (a file
 *    series, a sampled animation), loaded lazily by the caller (the filter
 *    fetches them from its pipeline), held (Hold) or blended (Linear)
 *    between keyframes. A blend of two signed distances is a morph whose
 *    zero level moves continuously; the band fields and the target area are
 *    blended the same way.
 *  - RigidMotionTargetField: one still field moved by a RigidMotionTrack:
 *    the field at time t is the still field sampled at inverse-transformed
 *    points, so nothing is recomputed per step and the target's velocity is
 *    exact.
 * Both are pure: the same time gives the same frame whatever was asked
 * before, so results never depend on the order frames are requested in.
 *
 * Target velocity (the feed-forward of METHOD.md section 5): exact for a
 * rigid motion, u = o' + theta' z x (x - c_t) + (s'/s)(x - c_t); for keyframes
 * blended Linearly it is measured from the field's time derivative, the
 * normal velocity of the level set through x:
 *     u = -(d phi / dt) grad phi / |grad phi|^2,
 * d phi / dt = (phi_1 - phi_0) / (T_1 - T_0). Held keyframes have none.
 */
#ifndef bubbleflow_TargetField_h
#define bubbleflow_TargetField_h

#include "DriverFieldView.h"
#include "RigidMotion.h"

#include <cstddef>
#include <map>
#include <memory>
#include <utility>
#include <vector>

namespace bubbleflow
{

/// The times at which a target's fields exist: an explicit sorted list (a
/// pipeline's TIME_STEPS) or a regular grid over a range.
class TimeGrid
{
public:
  /// Sorted, duplicates and non-finite values dropped.
  static TimeGrid List(std::vector<double> times);
  /// start, start + step, ..., and `end` itself when the steps miss it.
  static TimeGrid Regular(double start, double end, double step);

  std::size_t Size() const { return this->Count; }
  bool Empty() const { return this->Count == 0; }
  double At(std::size_t i) const;
  /// Index of the last time at or before t (relative tolerance 1e-9); 0 when
  /// t precedes every time.
  std::size_t Floor(double t) const;
  /// The index of time t (same tolerance); false when t is not on the grid.
  bool Find(double t, std::size_t& index) const;

private:
  std::vector<double> Times; ///< the list, or empty for a regular grid
  double Start{ 0.0 }, End{ 0.0 }, Step{ 0.0 };
  std::size_t Regulars{ 0 }; ///< regular samples (the end may add one)
  std::size_t Count{ 0 };
};

/// The target at one time: what the solver samples.
struct TargetFrame
{
  /// The field, or two fields blended: (1 - Weight) Fields[0] + Weight Fields[1].
  const DriverFieldView* Fields[2]{ nullptr, nullptr };
  double Weight{ 0.0 };
  /// 1 / (T_1 - T_0) of a Linear blend (the measured time derivative), else 0.
  double Rate{ 0.0 };
  /// World points are mapped into the fields' frame: y = A x + B.
  bool Mapped{ false };
  double A[4]{ 1.0, 0.0, 0.0, 1.0 }; ///< row-major 2 x 2
  Vec2 B;
  /// SignedDistance in world units is DistanceScale times the field's.
  double DistanceScale{ 1.0 };
  /// The target's area at this time, world units squared (0: unknown).
  double Area{ 0.0 };
  /// Exact rigid velocity: Linear + AngularRate z x (x - Center) + Dilation (x - Center).
  bool Rigid{ false };
  Vec2 Center, Linear;
  double AngularRate{ 0.0 }, Dilation{ 0.0 };

  /// The blended, mapped sample at world point x, in world units (gradients
  /// per world unit); false (no force) where a field does not reach.
  bool Sample(Vec2 x, DriverFieldView::Sample& s, unsigned want) const;
  /// True when Velocity() knows the target's velocity (rigid, or measured).
  bool HasVelocity() const;
  /// The target's velocity at world point x (zero where it is not known).
  Vec2 Velocity(Vec2 x) const;
  /// True when every field has the coarse arrays of a blur anneal.
  bool HasCoarse() const;
};

/// "The field at time t": what the solver needs of a target that changes.
class TargetFieldProvider
{
public:
  virtual ~TargetFieldProvider() = default;
  /// The target at time t; false when a field it needs is not loaded.
  virtual bool FrameAt(double t, TargetFrame& frame) const = 0;
  /// The first field time to load before the flow can step through
  /// [t0, t1] (its area ramps, which look back rampTime, included); false
  /// when everything needed is loaded.
  virtual bool NeedsField(double t0, double t1, double rampTime, double& time) const = 0;
  /// The target's area at time t, world units squared (from the right at a jump).
  virtual double AreaAt(double t) const = 0;
  /// Jumps of AreaAt at times in (t0, t1]: (time, A(t+) - A(t-)).
  virtual void AreaJumps(double t0, double t1, std::vector<std::pair<double, double>>& out) const;
  /// The grid of a field (the first one), for the solver's scale; null if none.
  virtual const Grid2D* ReferenceGrid() const = 0;

  /**
   * The area a bubble follows: AreaAt(t), with the change from startArea at
   * t = 0 and every later jump of the target's area reached smoothly, each
   * along its own smoothstep over rampTime (superposed):
   *   A(t) = AreaAt(t) + (startArea - AreaAt(0)) (1 - S(t / T))
   *          + sum over jumps t_j in (0, t] of -J_j (1 - S((t - t_j) / T)).
   * With one static area this is SolverParameters::AreaRampTime's ramp.
   */
  double RampedArea(double t, double startArea, double rampTime) const;
};

/// Driver fields at a grid of times, held or blended between them.
class KeyframedTargetField : public TargetFieldProvider
{
public:
  enum class Interpolation : int
  {
    Hold = 0,   ///< the latest field at or before t
    Linear = 1, ///< the two bracketing fields blended
  };
  /// Fields beyond budgetBytes are dropped (farthest from where the flow
  /// works first) and loaded again when needed.
  KeyframedTargetField(TimeGrid times, Interpolation interpolation, std::size_t budgetBytes);

  const TimeGrid& Times() const { return this->Grid; }
  Interpolation GetInterpolation() const { return this->Mode; }
  bool HasField(std::size_t index) const { return this->Fields.count(index) > 0; }
  bool HasArea(std::size_t index) const { return this->Areas.count(index) > 0; }
  /// Stores keyframe `index`; fields needed for [keepFrom, keepTo] are never dropped.
  void Insert(std::size_t index, std::shared_ptr<const FieldArrays> field, double keepFrom, double keepTo);

  bool FrameAt(double t, TargetFrame& frame) const override;
  bool NeedsField(double t0, double t1, double rampTime, double& time) const override;
  double AreaAt(double t) const override;
  void AreaJumps(double t0, double t1, std::vector<std::pair<double, double>>& out) const override;
  const Grid2D* ReferenceGrid() const override;

private:
  struct Slot
  {
    std::shared_ptr<const FieldArrays> Arrays;
    DriverFieldView View;
  };
  /// The keyframes blended at t: (k0, k1, weight of k1); k1 == k0 when held.
  void Bracket(double t, std::size_t& k0, std::size_t& k1, double& weight) const;
  /// Keyframe indices whose fields the steps in [t0, t1] read.
  void FieldRange(double t0, double t1, std::size_t& first, std::size_t& last) const;

  TimeGrid Grid;
  Interpolation Mode;
  std::size_t Budget;
  std::map<std::size_t, Slot> Fields;
  std::map<std::size_t, double> Areas; ///< kept when a field is dropped
  Grid2D FirstGrid;
  bool HaveGrid{ false };
};

/// One still field moved by a keyframed rigid motion.
class RigidMotionTargetField : public TargetFieldProvider
{
public:
  /// `reference` is the field at `referenceTime`, i.e. at track.At(referenceTime).
  RigidMotionTargetField(std::shared_ptr<const FieldArrays> reference, double referenceTime,
    RigidMotionTrack track);

  bool FrameAt(double t, TargetFrame& frame) const override;
  bool NeedsField(double, double, double, double&) const override { return false; }
  double AreaAt(double t) const override;
  const Grid2D* ReferenceGrid() const override { return &this->Reference->Grid; }

private:
  std::shared_ptr<const FieldArrays> Reference;
  DriverFieldView View;
  RigidMotionTrack Motion;
  Pose ReferencePose;
};

} // namespace bubbleflow

#endif
