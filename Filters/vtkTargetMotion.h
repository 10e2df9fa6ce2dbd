// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkTargetMotion
 * @brief   Moves a target image along a keyframed rigid motion with uniform
 * scale: a still target in, a moving (temporal) target out.
 *
 * Input: a single-slice vtkImageData with a one-component point array
 * `TargetMask` (nonzero inside), as vtkTargetImageReader writes, and
 * optionally `Intensity` and field data `TargetArea`. The input is read at
 * its own state (any time it publishes is ignored).
 *
 * Pose at time t (bubbleflow::RigidMotionTrack, Filters/Core/RigidMotion.h):
 * a point y of the still target is at x = c + o(t) + s(t) R(theta(t)) (y - c),
 * with c the Center, o the offset (KeyframeOffsets, world units), theta the
 * angle about RotationAxis (KeyframeAngles, degrees; counter-clockwise about
 * the default z) and s the scale
 * (KeyframeScales, > 0), each interpolated through the keyframes
 * (KeyframeTimes, strictly increasing, time units) Linearly or Smoothly (a
 * C1 monotone cubic spline that eases into and out of the holds). Before
 * the first and after the last keyframe the pose holds. An empty list of
 * offsets, angles or scales means 0, 0 or 1 at every keyframe; otherwise
 * each list has one entry (one x, y, z triple for offsets; z is ignored for
 * a single-slice image) per keyframe time.
 *
 * Output at the requested time t: the input's lattice (extent, origin,
 * spacing); every one-component point array moved by the pose: TargetMask
 * as a bilinear coverage thresholded at 0.5 (unsigned char 0/1, active
 * scalars), other arrays bilinear with the border value continued
 * (Intensity: the background continues). A target that leaves the extent is
 * clipped, with a warning. Field data: the input's, TargetArea = the input's
 * TargetArea (or its inside pixels times the pixel area) times s(t)^2, and
 * the pose: TargetMotionTime, TargetMotionPose (offset x, y, angle in
 * radians, scale), TargetMotionVelocity (their rates), TargetMotionCenter,
 * and the whole track (TargetMotionKeyframeTimes, ...Offsets, ...Angles in
 * radians, ...Scales, TargetMotionInterpolation). DATA_TIME_STEP is t.
 *
 * Time: TIME_RANGE is [first keyframe, last keyframe] and there are no
 * TIME_STEPS: the pose is continuous, so any time is valid, and ParaView's
 * animation plays the Bubble Flow's frames (its TIME_STEPS) with the target
 * computed for each (alone, the scene plays the range in Sequence mode).
 * Keyframe times as TIME_STEPS would make a consumer snap to them and read
 * the motion as a sequence of held shapes. Without keyframes the output is
 * the input's, static (no time).
 *
 * Pipeline: Target Image Reader -> Target Motion -> Image To Driver Field
 * -> Bubble Flow (DriverField). Image To Driver Field passes the pose
 * through; Bubble Flow recognises it and asks for the field only once, at
 * the first keyframe time, then moves that still field rigidly (samples it
 * at inverse-transformed points), with the target's velocity known exactly
 * for its feed-forward: no field is recomputed per frame, and the moving
 * field is not clipped by the image border. This order keeps the user's
 * natural chain (the motion is a property of the target, the field a view
 * of it) while costing one field computation. As for any VTK output, one
 * output asked for two times in one update gives both consumers the last
 * time asked: to compare the bubble with the moving mask (Bubble Shape
 * Metrics) in the same update, use a second Target Motion with the same
 * keyframes.
 *
 * Volumes (more than one slice, issue 20): the same pose in 3D,
 * x = c + o + s R_a(theta) (y - c) with o = (x, y, z) and a the unit
 * RotationAxis; the centre is the mask's volume centroid (or Center); the
 * mask is a trilinear coverage thresholded at 0.5, other arrays trilinear;
 * TargetVolume (if the input has it) times s^3; the 3D track in field data
 * (vtkMotion3DConversion.h), which Bubble Flow reads to move one still 3D
 * field (RigidMotion3D.h).
 *
 * Errors (vtkErrorMacro, the request fails, no output): no input, a
 * RotationAxis of zero length or not finite (or, for an image, not along z),
 * no TargetMask array, KeyframeTimes not strictly increasing, lists
 * of the wrong length, NaN or infinite keyframe values or Center,
 * non-positive scales. No exception escapes.
 */
#ifndef vtkTargetMotion_h
#define vtkTargetMotion_h

#include "BubbleFlowFiltersModule.h"
#include "vtkImageAlgorithm.h"

#include <string> // for errors
#include <vector> // for the keyframe lists

class BUBBLEFLOWFILTERS_EXPORT vtkTargetMotion : public vtkImageAlgorithm
{
public:
  static vtkTargetMotion* New();
  vtkTypeMacro(vtkTargetMotion, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum InterpolationType
  {
    LINEAR = 0, ///< piecewise linear pose
    SMOOTH = 1  ///< C1 monotone cubic spline through the keyframes
  };
  enum CenterModeType
  {
    TARGET_CENTROID = 0, ///< the centre is the input mask's area centroid
    CUSTOM_CENTER = 1    ///< the centre is Center
  };

  ///@{
  /// Keyframe times, time units, strictly increasing. Default: none (no motion).
  void SetNumberOfKeyframeTimes(int n);
  int GetNumberOfKeyframeTimes() const { return static_cast<int>(this->KeyframeTimes.size()); }
  void SetKeyframeTime(int i, double t);
  double GetKeyframeTime(int i) const;
  ///@}

  ///@{
  /// Keyframe offsets (x, y, z), world units: none, or one triple per
  /// keyframe time (z is ignored for a single-slice image).
  void SetNumberOfKeyframeOffsets(int n);
  int GetNumberOfKeyframeOffsets() const { return static_cast<int>(this->KeyframeOffsets.size() / 3); }
  void SetKeyframeOffset(int i, double x, double y, double z);
  void GetKeyframeOffset(int i, double offset[3]) const;
  ///@}

  ///@{
  /// Keyframe angles, degrees counter-clockwise: none, or one per keyframe time.
  void SetNumberOfKeyframeAngles(int n);
  int GetNumberOfKeyframeAngles() const { return static_cast<int>(this->KeyframeAngles.size()); }
  void SetKeyframeAngle(int i, double degrees);
  double GetKeyframeAngle(int i) const;
  ///@}

  ///@{
  /// Keyframe scales (uniform, > 0): none, or one per keyframe time.
  void SetNumberOfKeyframeScales(int n);
  int GetNumberOfKeyframeScales() const { return static_cast<int>(this->KeyframeScales.size()); }
  void SetKeyframeScale(int i, double scale);
  double GetKeyframeScale(int i) const;
  ///@}

  /// Removes every keyframe (times, offsets, angles and scales).
  void RemoveAllKeyframes();

  ///@{
  /// How the pose moves between keyframes (InterpolationType). Default LINEAR.
  vtkSetClampMacro(Interpolation, int, LINEAR, SMOOTH);
  vtkGetMacro(Interpolation, int);
  ///@}

  ///@{
  /// Where the centre of rotation and scale is (CenterModeType). Default
  /// TARGET_CENTROID: the area centroid of the input's mask.
  vtkSetClampMacro(CenterMode, int, TARGET_CENTROID, CUSTOM_CENTER);
  vtkGetMacro(CenterMode, int);
  ///@}

  ///@{
  /// The axis KeyframeAngles turn about (right-handed), through the centre;
  /// any finite nonzero length. Default (0, 0, 1): counter-clockwise in the
  /// XY plane. An image turns in its plane only: the axis must be +z or -z.
  vtkSetVector3Macro(RotationAxis, double);
  vtkGetVector3Macro(RotationAxis, double);
  ///@}

  ///@{
  /// The centre of rotation and scale with CenterMode CUSTOM_CENTER, world
  /// units (z ignored for an image). Default (0, 0, 0).
  vtkSetVector3Macro(Center, double);
  vtkGetVector3Macro(Center, double);
  ///@}

protected:
  vtkTargetMotion();
  ~vtkTargetMotion() override = default;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::vector<double> KeyframeTimes;
  std::vector<double> KeyframeOffsets; ///< x, y, z per keyframe
  std::vector<double> KeyframeAngles;  ///< degrees
  std::vector<double> KeyframeScales;
  int Interpolation = LINEAR;
  int CenterMode = TARGET_CENTROID;
  double Center[3] = { 0.0, 0.0, 0.0 };
  double RotationAxis[3] = { 0.0, 0.0, 1.0 };

private:
  int Execute(vtkInformationVector** inputVector, vtkInformationVector* outputVector);
  /// Execute for a volume (more than one slice).
  int ExecuteVolume(vtkImageData* input, vtkImageData* output, vtkInformation* outInfo);
  /// The angles in radians as an image turns them (the axis' z sign); false
  /// with `error` for an axis that is not finite, zero, or not along z.
  bool PlaneAngles(std::vector<double>& degrees, std::string& error) const;
  /// Sets a list's size (new entries take `fill`); Modified when it changed.
  void ResizeList(std::vector<double>& list, std::size_t n, double fill);
  /// Sets one entry; Modified when it changed; an index out of range is an error.
  void SetListValue(std::vector<double>& list, std::size_t i, double value, const char* name);

  vtkTargetMotion(const vtkTargetMotion&) = delete;
  void operator=(const vtkTargetMotion&) = delete;
};

#endif
