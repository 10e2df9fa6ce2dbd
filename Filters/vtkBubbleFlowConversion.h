// BubbleFlow: conversions between VTK data and the VTK-free core (private).
//
// One home for each representation the bubble flow reads or writes:
//  - bubbles: vtkPolyData loops <-> core loops (the solver's state);
//  - driver fields: vtkImageData from vtkImageToDriverField -> FieldArrays;
//  - a target's rigid motion: RigidMotionTrack <-> field data arrays
//    (written by vtkTargetMotion, passed on by vtkImageToDriverField, read
//    by the bubble flow).
// The functions report problems as text for the calling filter to print.
#ifndef vtkBubbleFlowConversion_h
#define vtkBubbleFlowConversion_h

#include "BubbleSolver.h"
#include "DriverFieldView.h"
#include "FoamSolver.h"
#include "RigidMotion.h"

#include <string>
#include <vector>

class vtkFieldData;
class vtkImageData;
class vtkPolyData;

namespace bubbleflow
{
/// Cleaned counter-clockwise loops, one per polygon then per polyline of
/// `input` (vtkBubbleFlowFilter's rules). False with `error` on a loop that
/// cannot be a bubble; `warnings` collects what was repaired.
/// With `targetAreas`, it receives each loop's value of the input's cell
/// array TargetArea (Bubble Seed writes one per bubble), or is left empty
/// when the input has none.
bool LoopsFromPolyData(vtkPolyData* input, std::vector<std::vector<Vec2>>& loops,
  std::string& error, std::vector<std::string>& warnings, std::vector<double>* targetAreas = nullptr);

/// The solver's bubbles as closed polylines with their point, cell and
/// field data arrays (see vtkBubbleFlowFilter.h).
void PolyDataFromSolver(BubbleSolver& solver, vtkPolyData* output);

/// The solver's separate bubbles as a film network without junctions (one
/// closed film per bubble): Bubble Flow's OutputMode Films for loops.
void FilmsFromSolver(BubbleSolver& solver, vtkPolyData* output);

/// The foam solver's network: films (one polyline per film, junctions
/// shared) or bubbles (one closed polyline per bubble), with the point
/// arrays Velocity, Curvature and DrivingForce, the per-bubble current
/// TargetArea and the field data SimulationTime and StepCount.
void PolyDataFromFoam(FoamSolver& solver, bool films, vtkPolyData* output);

/// What a driver field must hold for the flow.
struct DriverFieldNeeds
{
  ForceModel Model{ ForceModel::Region };
  bool TargetArea{ true };     ///< a positive TargetArea field data value
  bool WarnNoCoarse{ false };  ///< warn when the coarse arrays are missing
  bool AllArrays{ true };      ///< false: only what Model reads, plus SignedDistance
};

/// Copies the arrays of a vtkImageToDriverField output into `out` (NaN
/// becomes 0, values clamped to the float range). False with `error` when
/// the image cannot drive the flow; `warning` is set for a usable field
/// missing something optional.
bool FieldArraysFromImage(vtkImageData* field, const DriverFieldNeeds& needs, FieldArrays& out,
  std::string& error, std::string& warning);

/// Field data names of a target's motion (vtkTargetMotion's output).
namespace MotionArrays
{
constexpr const char* Time = "TargetMotionTime";         ///< 1: the time of this pose
constexpr const char* Pose = "TargetMotionPose";         ///< 4: offset x, y, angle (rad), scale
constexpr const char* Velocity = "TargetMotionVelocity"; ///< 4: their rates per time unit
constexpr const char* Center = "TargetMotionCenter";     ///< 2: centre of rotation and scale
constexpr const char* Times = "TargetMotionKeyframeTimes";
constexpr const char* Offsets = "TargetMotionKeyframeOffsets"; ///< 2 components
constexpr const char* Angles = "TargetMotionKeyframeAngles";   ///< radians
constexpr const char* Scales = "TargetMotionKeyframeScales";
constexpr const char* Interpolation = "TargetMotionInterpolation"; ///< 0 Linear, 1 Smooth
}

/// Writes `track` and its pose at `time` into field data (replacing them).
void WriteMotionTrack(vtkFieldData* fd, const RigidMotionTrack& track, double time);
/// Reads a track written by WriteMotionTrack. False with an empty `error`
/// when `fd` has none; false with `error` set when it is incomplete or
/// invalid; true with `time`, the time the data was made for.
bool ReadMotionTrack(vtkFieldData* fd, RigidMotionTrack& track, double& time, std::string& error);
} // namespace bubbleflow

#endif
