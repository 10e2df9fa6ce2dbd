// SPDX-License-Identifier: BSD-3-Clause
#include "vtkMotion3DConversion.h"

#include "vtkBubbleFlowPipelineHelpers.h"

#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace bubbleflow
{
namespace
{
constexpr const char* kTime = "TargetMotionTime";
constexpr const char* kPose = "TargetMotion3DPose";
constexpr const char* kVelocity = "TargetMotion3DVelocity";
constexpr const char* kCenter = "TargetMotion3DCenter";
constexpr const char* kAxis = "TargetMotion3DAxis";
constexpr const char* kTimes = "TargetMotion3DKeyframeTimes";
constexpr const char* kOffsets = "TargetMotion3DKeyframeOffsets";
constexpr const char* kAngles = "TargetMotion3DKeyframeAngles";
constexpr const char* kScales = "TargetMotion3DKeyframeScales";
constexpr const char* kInterpolation = "TargetMotion3DInterpolation";

void SetArray(vtkFieldData* fd, const char* name, int components, const std::vector<double>& values)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(static_cast<vtkIdType>(values.size() / components));
  std::copy(values.begin(), values.end(), a->GetPointer(0));
  fd->RemoveArray(name);
  fd->AddArray(a);
}

vtkDataArray* GetArray(vtkFieldData* fd, const char* name, int components, vtkIdType tuples)
{
  vtkDataArray* a = fd ? fd->GetArray(name) : nullptr;
  return a && a->GetNumberOfComponents() == components && a->GetNumberOfTuples() == tuples ? a : nullptr;
}
} // namespace

void WriteMotionTrack3D(vtkFieldData* fd, const RigidMotionTrack3D& track, double time)
{
  const Pose3 p = track.At(time);
  const PoseRate3 r = track.RateAt(time);
  const Vec3 c = track.Center(), a = track.Axis();
  SetArray(fd, kTime, 1, { time });
  SetArray(fd, kPose, 5, { p.Offset.x, p.Offset.y, p.Offset.z, p.Angle, p.Scale });
  SetArray(fd, kVelocity, 5, { r.Offset.x, r.Offset.y, r.Offset.z, r.Angle, r.Scale });
  SetArray(fd, kCenter, 3, { c.x, c.y, c.z });
  SetArray(fd, kAxis, 3, { a.x, a.y, a.z });
  SetArray(fd, kTimes, 1, track.Times());
  std::vector<double> offsets;
  for (const Vec3& o : track.Offsets())
  {
    offsets.insert(offsets.end(), { o.x, o.y, o.z });
  }
  SetArray(fd, kOffsets, 3, offsets);
  SetArray(fd, kAngles, 1, track.Angles());
  SetArray(fd, kScales, 1, track.Scales());
  SetArray(fd, kInterpolation, 1, { static_cast<double>(track.Interpolation()) });
}

bool ReadMotionTrack3D(vtkFieldData* fd, RigidMotionTrack3D& track, double& time, std::string& error)
{
  error.clear();
  vtkDataArray* times = fd ? fd->GetArray(kTimes) : nullptr;
  if (!times)
  {
    return false;
  }
  const vtkIdType n = times->GetNumberOfTuples();
  vtkDataArray* t = GetArray(fd, kTime, 1, 1);
  vtkDataArray* center = GetArray(fd, kCenter, 3, 1);
  vtkDataArray* axis = GetArray(fd, kAxis, 3, 1);
  vtkDataArray* offsets = GetArray(fd, kOffsets, 3, n);
  vtkDataArray* angles = GetArray(fd, kAngles, 1, n);
  vtkDataArray* scales = GetArray(fd, kScales, 1, n);
  vtkDataArray* mode = GetArray(fd, kInterpolation, 1, 1);
  if (!t || !center || !axis || !offsets || !angles || !scales || !mode)
  {
    error = std::string("The 3D DriverField input carries an incomplete Target Motion pose (field data ") +
      kTimes + " without the other TargetMotion3D arrays); connect Target Motion's output through Image "
               "To Driver Field unchanged.";
    return false;
  }
  std::vector<double> kt(static_cast<std::size_t>(n)), ka(kt.size()), ks(kt.size());
  std::vector<Vec3> ko(kt.size());
  for (vtkIdType k = 0; k < n; ++k)
  {
    const std::size_t i = static_cast<std::size_t>(k);
    kt[i] = times->GetComponent(k, 0);
    ko[i] = { offsets->GetComponent(k, 0), offsets->GetComponent(k, 1), offsets->GetComponent(k, 2) };
    ka[i] = angles->GetComponent(k, 0);
    ks[i] = scales->GetComponent(k, 0);
  }
  const MotionInterpolation interp =
    mode->GetComponent(0, 0) == 1.0 ? MotionInterpolation::Smooth : MotionInterpolation::Linear;
  const Vec3 c{ center->GetComponent(0, 0), center->GetComponent(0, 1), center->GetComponent(0, 2) };
  const Vec3 a{ axis->GetComponent(0, 0), axis->GetComponent(0, 1), axis->GetComponent(0, 2) };
  if (!track.Set(kt, ko, ka, ks, c, a, interp, error))
  {
    error = "The 3D DriverField input's Target Motion pose is invalid: " + error + ".";
    return false;
  }
  time = t->GetComponent(0, 0);
  return true;
}

void MoveTargetVolume(vtkImageData* input, vtkImageData* output, const RigidMotionTrack3D& track, double t,
  double& clippedPercent, std::string& droppedArrays)
{
  const Grid3D grid = VolumeGrid(input);
  vtkDataArray* mask = input->GetPointData()->GetArray("TargetMask");
  std::vector<std::uint8_t> still(grid.Size());
  std::size_t inside = 0;
  for (std::size_t i = 0; i < still.size(); ++i)
  {
    still[i] = mask->GetComponent(static_cast<vtkIdType>(i), 0) > 0.5 ? 1 : 0;
    inside += still[i];
  }
  const Pose3 pose = track.At(t);
  output->CopyStructure(input);
  std::vector<std::uint8_t> moved;
  MoveVolumeMask(track, pose, grid, still.data(), moved);
  vtkNew<vtkUnsignedCharArray> movedMask;
  movedMask->SetName("TargetMask");
  movedMask->SetNumberOfTuples(static_cast<vtkIdType>(moved.size()));
  std::copy(moved.begin(), moved.end(), movedMask->GetPointer(0));
  vtkPointData* pd = output->GetPointData();
  pd->SetScalars(movedMask);
  droppedArrays.clear();
  for (int a = 0; a < input->GetPointData()->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* in = input->GetPointData()->GetArray(a);
    if (!in || in == mask || !in->GetName())
    {
      continue;
    }
    if (in->GetNumberOfComponents() != 1)
    {
      droppedArrays += (droppedArrays.empty() ? "" : ", ") + std::string(in->GetName());
      continue;
    }
    std::vector<double> values(grid.Size()), out;
    for (std::size_t i = 0; i < values.size(); ++i)
    {
      values[i] = in->GetComponent(static_cast<vtkIdType>(i), 0);
    }
    MoveVolumeValues(track, pose, grid, values, out);
    auto array = vtkSmartPointer<vtkDataArray>::Take(in->NewInstance());
    array->SetName(in->GetName());
    array->SetNumberOfTuples(static_cast<vtkIdType>(out.size()));
    const bool integral = in->GetDataType() != VTK_FLOAT && in->GetDataType() != VTK_DOUBLE;
    for (std::size_t i = 0; i < out.size(); ++i)
    {
      array->SetComponent(static_cast<vtkIdType>(i), 0, integral ? std::round(out[i]) : out[i]);
    }
    pd->AddArray(array);
  }
  vtkFieldData* fd = output->GetFieldData();
  fd->ShallowCopy(input->GetFieldData());
  if (vtkDataArray* volume = input->GetFieldData()->GetArray("TargetVolume"))
  {
    if (volume->GetNumberOfTuples() > 0)
    {
      const double s = pose.Scale;
      SetArray(fd, "TargetVolume", 1, { volume->GetComponent(0, 0) * s * s * s });
    }
  }
  WriteMotionTrack3D(fd, track, t);
  clippedPercent = 100.0 * static_cast<double>(CountClippedVoxels(track, pose, grid, still.data())) /
    static_cast<double>(std::max<std::size_t>(inside, 1));
}
} // namespace bubbleflow
