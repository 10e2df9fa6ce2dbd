// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file vtkMotion3DConversion.h
 * @brief A moving 3D target in VTK terms (private): Target Motion's work on
 * a volume, and its 3D track in field data for Bubble Flow (issue 20
 * section 3; the core is RigidMotion3D.h).
 *
 * Field data a moved volume carries (besides the input's): TargetMotionTime
 * (1), TargetMotion3DPose (5: offset x, y, z, angle in radians, scale),
 * TargetMotion3DVelocity (5: their rates), TargetMotion3DCenter (3),
 * TargetMotion3DAxis (3, unit), TargetMotion3DKeyframeTimes (1 per
 * keyframe), TargetMotion3DKeyframeOffsets (3), TargetMotion3DKeyframeAngles
 * (radians), TargetMotion3DKeyframeScales, TargetMotion3DInterpolation
 * (0 Linear, 1 Smooth). Image To Driver Field passes them through.
 */
#ifndef vtkMotion3DConversion_h
#define vtkMotion3DConversion_h

#include "RigidMotion3D.h"

#include <string>

class vtkFieldData;
class vtkImageData;
class vtkObject;

namespace bubbleflow
{
/// Writes `track` and its pose at `time` (replacing them).
void WriteMotionTrack3D(vtkFieldData* fd, const RigidMotionTrack3D& track, double time);
/// Reads WriteMotionTrack3D's arrays: false with an empty `error` when there
/// are none, false with `error` when they are incomplete or invalid; true
/// with `time`, the time the data was made for.
bool ReadMotionTrack3D(vtkFieldData* fd, RigidMotionTrack3D& track, double& time, std::string& error);

/// Target Motion on a volume: `output` is `input` (with a one-component
/// TargetMask) moved by `track` to time t: the mask as a thresholded
/// trilinear coverage, other one-component point arrays trilinear, the
/// input's field data with TargetVolume (if any) times s^3, and the track.
/// `clippedPercent` is the share of the target beyond the lattice at t.
void MoveTargetVolume(vtkImageData* input, vtkImageData* output, const RigidMotionTrack3D& track, double t,
  double& clippedPercent, std::string& droppedArrays);
} // namespace bubbleflow

#endif
