// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTargetMotion.h"

#include "MovedImage.h"
#include "RigidMotion.h"
#include "RigidMotion3D.h"
#include "vtkBubbleFlowConversion.h"
#include "vtkBubbleFlowPipelineHelpers.h"
#include "vtkMotion3DConversion.h"

#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnsignedCharArray.h"

#include <cmath>
#include <cstdint>
#include <exception>
#include <sstream>
#include <string>

vtkStandardNewMacro(vtkTargetMotion);

namespace
{
constexpr const char* kMaskName = "TargetMask";
constexpr const char* kTargetAreaName = "TargetArea";

/// False with `error` unless `offsets` holds one x, y, z triple per time (or none).
bool OffsetsFit(const std::vector<double>& times, const std::vector<double>& offsets, std::string& error)
{
  if (offsets.empty() || offsets.size() == 3 * times.size())
  {
    return true;
  }
  std::ostringstream msg;
  msg << "KeyframeOffsets has " << offsets.size() / 3 << " (x, y, z) triples but KeyframeTimes has "
      << times.size() << " keyframes; give one x, y, z triple per keyframe time (" << 3 * times.size()
      << " numbers; z is ignored for an image), or none for no translation";
  error = msg.str();
  return false;
}

/// The core track of the keyframe lists about `center`; false with `error`.
bool BuildTrack(const std::vector<double>& times, const std::vector<double>& offsets,
  const std::vector<double>& degrees, const std::vector<double>& scales, bubbleflow::Vec2 center,
  int interpolation, bubbleflow::RigidMotionTrack& track, std::string& error)
{
  // Offsets are x, y, z triples; an image moves in its plane (z ignored).
  if (!OffsetsFit(times, offsets, error))
  {
    return false;
  }
  std::vector<bubbleflow::Vec2> xy(offsets.size() / 3);
  for (std::size_t k = 0; k < xy.size(); ++k)
  {
    xy[k] = { offsets[3 * k], offsets[3 * k + 1] };
  }
  std::vector<double> radians(degrees.size());
  for (std::size_t k = 0; k < degrees.size(); ++k)
  {
    radians[k] = vtkMath::RadiansFromDegrees(degrees[k]);
  }
  return track.Set(times, xy, radians, scales, center,
    interpolation == vtkTargetMotion::SMOOTH ? bubbleflow::MotionInterpolation::Smooth
                                             : bubbleflow::MotionInterpolation::Linear,
    error);
}

/// A one-component point array moved by the pose, in the input's type
/// (integer types rounded).
vtkSmartPointer<vtkDataArray> MoveArray(vtkDataArray* in, const bubbleflow::RigidMotionTrack& track,
  const bubbleflow::Pose& pose, const bubbleflow::Grid2D& grid)
{
  const vtkIdType n = in->GetNumberOfTuples();
  std::vector<double> values(static_cast<std::size_t>(n)), moved;
  for (vtkIdType i = 0; i < n; ++i)
  {
    values[static_cast<std::size_t>(i)] = in->GetComponent(i, 0);
  }
  bubbleflow::MoveValues(track, pose, grid, values, moved);
  vtkSmartPointer<vtkDataArray> out = vtkSmartPointer<vtkDataArray>::Take(in->NewInstance());
  out->SetName(in->GetName());
  out->SetNumberOfComponents(1);
  out->SetNumberOfTuples(n);
  const bool integral = in->GetDataType() != VTK_FLOAT && in->GetDataType() != VTK_DOUBLE;
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double v = moved[static_cast<std::size_t>(i)];
    out->SetComponent(i, 0, integral ? std::round(v) : v);
  }
  return out;
}

/// The input's field data with TargetArea scaled by the pose's scale
/// squared (the input's TargetArea, or `maskArea` without one) and the pose.
void WriteMovedFieldData(vtkImageData* input, vtkImageData* output,
  const bubbleflow::RigidMotionTrack& track, double t, double maskArea)
{
  vtkFieldData* fd = output->GetFieldData();
  fd->ShallowCopy(input->GetFieldData());
  vtkDataArray* inArea = input->GetFieldData()->GetArray(kTargetAreaName);
  double area = maskArea;
  if (inArea && inArea->GetNumberOfTuples() > 0 && std::isfinite(inArea->GetComponent(0, 0)))
  {
    area = inArea->GetComponent(0, 0);
  }
  vtkNew<vtkDoubleArray> movedArea;
  movedArea->SetName(kTargetAreaName);
  movedArea->InsertNextValue(area * track.At(t).Scale * track.At(t).Scale);
  fd->RemoveArray(kTargetAreaName);
  fd->AddArray(movedArea);
  bubbleflow::WriteMotionTrack(fd, track, t);
}

/// Every one-component point array of `input` moved into `output` (the mask
/// as a thresholded coverage); warnings are reported on `self`.
void MovePointData(vtkTargetMotion* self, vtkImageData* input, vtkImageData* output,
  vtkDataArray* mask, const bubbleflow::RigidMotionTrack& track, const bubbleflow::Pose& pose,
  const bubbleflow::Grid2D& grid, const std::vector<std::uint8_t>& still)
{
  std::vector<std::uint8_t> moved;
  bubbleflow::MoveMask(track, pose, grid, still.data(), moved);
  vtkNew<vtkUnsignedCharArray> movedMask;
  movedMask->SetName(kMaskName);
  movedMask->SetNumberOfTuples(static_cast<vtkIdType>(moved.size()));
  std::copy(moved.begin(), moved.end(), movedMask->GetPointer(0));
  vtkPointData* pd = output->GetPointData();
  pd->SetScalars(movedMask);
  std::string dropped;
  for (int a = 0; a < input->GetPointData()->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* in = input->GetPointData()->GetArray(a);
    if (!in || in == mask || !in->GetName())
    {
      continue;
    }
    if (in->GetNumberOfComponents() != 1)
    {
      dropped += (dropped.empty() ? "" : ", ") + std::string(in->GetName());
      continue;
    }
    pd->AddArray(MoveArray(in, track, pose, grid));
  }
  if (!dropped.empty())
  {
    vtkWarningWithObjectMacro(
      self, << "point arrays with several components are not moved and were dropped: " << dropped << ".");
  }
}
} // namespace

//------------------------------------------------------------------------------
vtkTargetMotion::vtkTargetMotion() = default;

bool vtkTargetMotion::PlaneAngles(std::vector<double>& degrees, std::string& error) const
{
  const double* a = this->RotationAxis;
  const double length = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  if (!std::isfinite(length) || !(length > 0.0))
  {
    std::ostringstream msg;
    msg << "RotationAxis (" << a[0] << ", " << a[1] << ", " << a[2]
        << ") must be a finite vector of nonzero length (the axis the KeyframeAngles turn about; "
           "default 0 0 1)";
    error = msg.str();
    return false;
  }
  degrees = this->KeyframeAngles;
  if (std::hypot(a[0], a[1]) > 1e-12 * length)
  {
    return true; // not along z: only a volume can turn about it (checked there)
  }
  if (a[2] < 0.0)
  {
    for (double& d : degrees)
    {
      d = -d; // about -z: clockwise in the image plane
    }
  }
  return true;
}

void vtkTargetMotion::ResizeList(std::vector<double>& list, std::size_t n, double fill)
{
  if (list.size() != n)
  {
    list.resize(n, fill);
    this->Modified();
  }
}

void vtkTargetMotion::SetListValue(std::vector<double>& list, std::size_t i, double value, const char* name)
{
  if (i >= list.size())
  {
    vtkErrorMacro(<< name << " index " << i << " is beyond the list's " << list.size()
                  << " entries; set their number first.");
    return;
  }
  // NaN compares unequal to itself: setting it again still marks a change.
  if (!(list[i] == value))
  {
    list[i] = value;
    this->Modified();
  }
}

void vtkTargetMotion::SetNumberOfKeyframeTimes(int n)
{
  this->ResizeList(this->KeyframeTimes, static_cast<std::size_t>(std::max(0, n)), 0.0);
}

void vtkTargetMotion::SetKeyframeTime(int i, double t)
{
  this->SetListValue(this->KeyframeTimes, static_cast<std::size_t>(std::max(0, i)), t, "KeyframeTimes");
}

double vtkTargetMotion::GetKeyframeTime(int i) const
{
  return i >= 0 && i < this->GetNumberOfKeyframeTimes() ? this->KeyframeTimes[i] : 0.0;
}

void vtkTargetMotion::SetNumberOfKeyframeOffsets(int n)
{
  this->ResizeList(this->KeyframeOffsets, 3 * static_cast<std::size_t>(std::max(0, n)), 0.0);
}

void vtkTargetMotion::SetKeyframeOffset(int i, double x, double y, double z)
{
  const std::size_t k = 3 * static_cast<std::size_t>(std::max(0, i));
  this->SetListValue(this->KeyframeOffsets, k, x, "KeyframeOffsets");
  this->SetListValue(this->KeyframeOffsets, k + 1, y, "KeyframeOffsets");
  this->SetListValue(this->KeyframeOffsets, k + 2, z, "KeyframeOffsets");
}

void vtkTargetMotion::GetKeyframeOffset(int i, double offset[3]) const
{
  const bool in = i >= 0 && i < this->GetNumberOfKeyframeOffsets();
  for (int c = 0; c < 3; ++c)
  {
    offset[c] = in ? this->KeyframeOffsets[3 * i + c] : 0.0;
  }
}

void vtkTargetMotion::SetNumberOfKeyframeAngles(int n)
{
  this->ResizeList(this->KeyframeAngles, static_cast<std::size_t>(std::max(0, n)), 0.0);
}

void vtkTargetMotion::SetKeyframeAngle(int i, double degrees)
{
  this->SetListValue(this->KeyframeAngles, static_cast<std::size_t>(std::max(0, i)), degrees, "KeyframeAngles");
}

double vtkTargetMotion::GetKeyframeAngle(int i) const
{
  return i >= 0 && i < this->GetNumberOfKeyframeAngles() ? this->KeyframeAngles[i] : 0.0;
}

void vtkTargetMotion::SetNumberOfKeyframeScales(int n)
{
  this->ResizeList(this->KeyframeScales, static_cast<std::size_t>(std::max(0, n)), 1.0);
}

void vtkTargetMotion::SetKeyframeScale(int i, double scale)
{
  this->SetListValue(this->KeyframeScales, static_cast<std::size_t>(std::max(0, i)), scale, "KeyframeScales");
}

double vtkTargetMotion::GetKeyframeScale(int i) const
{
  return i >= 0 && i < this->GetNumberOfKeyframeScales() ? this->KeyframeScales[i] : 1.0;
}

void vtkTargetMotion::RemoveAllKeyframes()
{
  if (!this->KeyframeTimes.empty() || !this->KeyframeOffsets.empty() || !this->KeyframeAngles.empty() ||
    !this->KeyframeScales.empty())
  {
    this->KeyframeTimes.clear();
    this->KeyframeOffsets.clear();
    this->KeyframeAngles.clear();
    this->KeyframeScales.clear();
    this->Modified();
  }
}

//------------------------------------------------------------------------------
int vtkTargetMotion::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  bubbleflow::RigidMotionTrack track;
  std::string error;
  const bubbleflow::Vec2 center = this->CenterMode == CUSTOM_CENTER
    ? bubbleflow::Vec2{ this->Center[0], this->Center[1] }
    : bubbleflow::Vec2{};
  std::vector<double> degrees;
  if (!this->PlaneAngles(degrees, error) ||
    !BuildTrack(this->KeyframeTimes, this->KeyframeOffsets, degrees, this->KeyframeScales, center,
      this->Interpolation, track, error))
  {
    vtkErrorMacro(<< error << ".");
    return 0;
  }
  // A continuous pose: a time range and no time steps (see the class comment).
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  outInfo->Remove(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
  if (this->KeyframeTimes.empty())
  {
    outInfo->Remove(vtkStreamingDemandDrivenPipeline::TIME_RANGE());
  }
  else
  {
    double range[2] = { this->KeyframeTimes.front(), this->KeyframeTimes.back() };
    outInfo->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
  }
  return 1;
}

int vtkTargetMotion::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  // The still target: its own state, whole.
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  if (inInfo)
  {
    inInfo->Remove(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
    bubbleflow::RequestWholeImage(inInfo);
  }
  return 1;
}

int vtkTargetMotion::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  try
  {
    return this->Execute(inputVector, outputVector);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "moving the target failed: " << e.what());
  }
  catch (...)
  {
    vtkErrorMacro(<< "moving the target failed with an unknown exception");
  }
  return 0;
}

int vtkTargetMotion::Execute(vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkImageData* output = vtkImageData::GetData(outInfo);
  output->Initialize();
  if (!input)
  {
    vtkErrorMacro(<< "no input image; connect a target image (for example Target Image Reader).");
    return 0;
  }
  if (input->GetNumberOfPoints() == 0)
  {
    return 1; // an empty piece
  }
  int dims[3];
  input->GetDimensions(dims);
  vtkDataArray* mask = input->GetPointData()->GetArray(kMaskName);
  if (!mask || mask->GetNumberOfComponents() != 1)
  {
    vtkErrorMacro(<< "the input has no one-component point array 'TargetMask'; connect Target Image "
                     "Reader (or another image with a TargetMask array).");
    return 0;
  }
  if (dims[2] != 1)
  {
    return this->ExecuteVolume(input, output, outInfo);
  }
  const double* axis = this->RotationAxis;
  if (std::hypot(axis[0], axis[1]) > 1e-12 * std::abs(axis[2]) && !this->KeyframeAngles.empty())
  {
    vtkErrorMacro(<< "RotationAxis (" << axis[0] << ", " << axis[1] << ", " << axis[2]
                  << ") is not along z: a single-slice image turns in its plane only; set RotationAxis "
                     "to 0 0 1 (or give a 3D volume).");
    return 0;
  }

  const bubbleflow::Grid2D grid = bubbleflow::ImageGrid(input);
  std::vector<std::uint8_t> still(grid.Size());
  for (std::size_t i = 0; i < still.size(); ++i)
  {
    still[i] = mask->GetComponent(static_cast<vtkIdType>(i), 0) > 0.5 ? 1 : 0;
  }
  bubbleflow::Vec2 center{ this->Center[0], this->Center[1] };
  if (this->CenterMode == TARGET_CENTROID && !bubbleflow::MaskCentroid(grid, still.data(), center))
  {
    center = { grid.origin[0] + 0.5 * (grid.nx - 1) * grid.spacing[0],
      grid.origin[1] + 0.5 * (grid.ny - 1) * grid.spacing[1] }; // an empty mask: the image centre
  }
  bubbleflow::RigidMotionTrack track;
  std::string error;
  std::vector<double> degrees;
  if (!this->PlaneAngles(degrees, error) ||
    !BuildTrack(this->KeyframeTimes, this->KeyframeOffsets, degrees, this->KeyframeScales, center,
      this->Interpolation, track, error))
  {
    vtkErrorMacro(<< error << ".");
    return 0;
  }
  double t = this->KeyframeTimes.empty() ? 0.0 : this->KeyframeTimes.front();
  if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()) && !this->KeyframeTimes.empty())
  {
    t = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
  }
  const bubbleflow::Pose pose = track.At(t);

  output->CopyStructure(input);
  MovePointData(this, input, output, mask, track, pose, grid, still);
  std::size_t inside = 0;
  for (std::uint8_t v : still)
  {
    inside += v;
  }
  WriteMovedFieldData(input, output, track, t, static_cast<double>(inside) * grid.PixelArea());
  const std::size_t clipped = bubbleflow::CountClippedPixels(track, pose, grid, still.data());
  if (clipped > 0)
  {
    vtkWarningMacro(<< "at t = " << t << " " << (100.0 * clipped) / std::max<std::size_t>(inside, 1)
                    << " % of the target lies outside the image and is clipped; pad the target "
                       "image or keep the motion inside it.");
  }
  if (!this->KeyframeTimes.empty())
  {
    output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), t);
  }
  return 1;
}

int vtkTargetMotion::ExecuteVolume(vtkImageData* input, vtkImageData* output, vtkInformation* outInfo)
{
  const bubbleflow::Grid3D grid = bubbleflow::VolumeGrid(input);
  vtkDataArray* mask = input->GetPointData()->GetArray(kMaskName);
  std::vector<std::uint8_t> still(grid.Size());
  for (std::size_t i = 0; i < still.size(); ++i)
  {
    still[i] = mask->GetComponent(static_cast<vtkIdType>(i), 0) > 0.5 ? 1 : 0;
  }
  bubbleflow::Vec3 center{ this->Center[0], this->Center[1], this->Center[2] };
  if (this->CenterMode == TARGET_CENTROID && !bubbleflow::VolumeMaskCentroid(grid, still.data(), center))
  {
    center = { grid.origin[0] + 0.5 * (grid.nx - 1) * grid.spacing[0],
      grid.origin[1] + 0.5 * (grid.ny - 1) * grid.spacing[1],
      grid.origin[2] + 0.5 * (grid.nz - 1) * grid.spacing[2] }; // an empty mask: the volume's centre
  }
  std::string error;
  if (!OffsetsFit(this->KeyframeTimes, this->KeyframeOffsets, error))
  {
    vtkErrorMacro(<< error << ".");
    return 0;
  }
  std::vector<bubbleflow::Vec3> offsets(this->KeyframeOffsets.size() / 3);
  for (std::size_t k = 0; k < offsets.size(); ++k)
  {
    offsets[k] = { this->KeyframeOffsets[3 * k], this->KeyframeOffsets[3 * k + 1],
      this->KeyframeOffsets[3 * k + 2] };
  }
  std::vector<double> radians(this->KeyframeAngles.size());
  for (std::size_t k = 0; k < radians.size(); ++k)
  {
    radians[k] = vtkMath::RadiansFromDegrees(this->KeyframeAngles[k]);
  }
  bubbleflow::RigidMotionTrack3D track;
  const bubbleflow::Vec3 axis{ this->RotationAxis[0], this->RotationAxis[1], this->RotationAxis[2] };
  if (!track.Set(this->KeyframeTimes, offsets, radians, this->KeyframeScales, center, axis,
        this->Interpolation == SMOOTH ? bubbleflow::MotionInterpolation::Smooth
                                      : bubbleflow::MotionInterpolation::Linear,
        error))
  {
    vtkErrorMacro(<< error << ".");
    return 0;
  }
  double t = this->KeyframeTimes.empty() ? 0.0 : this->KeyframeTimes.front();
  if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()) && !this->KeyframeTimes.empty())
  {
    t = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
  }
  double clipped = 0.0;
  std::string dropped;
  bubbleflow::MoveTargetVolume(input, output, track, t, clipped, dropped);
  if (!dropped.empty())
  {
    vtkWarningMacro(<< "point arrays with several components are not moved and were dropped: " << dropped << ".");
  }
  if (clipped > 0.0)
  {
    vtkWarningMacro(<< "at t = " << t << " " << clipped
                    << " % of the target lies outside the volume and is clipped; pad the target "
                       "volume or keep the motion inside it.");
  }
  if (!this->KeyframeTimes.empty())
  {
    output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), t);
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkTargetMotion::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  auto list = [&os, indent](const char* name, const std::vector<double>& v) {
    os << indent << name << ":";
    for (double x : v)
    {
      os << " " << x;
    }
    os << "\n";
  };
  list("KeyframeTimes", this->KeyframeTimes);
  list("KeyframeOffsets", this->KeyframeOffsets);
  list("KeyframeAngles", this->KeyframeAngles);
  list("KeyframeScales", this->KeyframeScales);
  os << indent << "Interpolation: " << this->Interpolation << "\n";
  os << indent << "CenterMode: " << this->CenterMode << "\n";
  os << indent << "RotationAxis: " << this->RotationAxis[0] << ", " << this->RotationAxis[1] << ", "
     << this->RotationAxis[2] << "\n";
  os << indent << "Center: " << this->Center[0] << ", " << this->Center[1] << ", " << this->Center[2]
     << "\n";
}
