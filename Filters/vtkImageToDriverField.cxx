// SPDX-License-Identifier: BSD-3-Clause
#include "vtkImageToDriverField.h"
#include "vtkBubbleFlowPipelineHelpers.h"

#include "vtkOpenCVImageBridge.h"

#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkDataSetAttributes.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnsignedCharArray.h"

#include "DriverField.h"
#include "DriverField3D.h"
#include "MaskTopology.h"

#include <algorithm>
#include <array>
#include <climits>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkImageToDriverField);

namespace
{
/// A mask value above this is inside the target.
constexpr const char* kTargetMaskName = "TargetMask";
constexpr const char* kDefaultMaskArray = "TargetMask";
constexpr const char* kFieldName = "DriverField";
constexpr const char* kGradientName = "DriverGradient";
constexpr const char* kSignedDistanceName = "SignedDistance";
constexpr const char* kFieldCoarseName = "DriverFieldCoarse";
constexpr const char* kGradientCoarseName = "DriverGradientCoarse";
constexpr const char* kTargetAreaName = "TargetArea";
constexpr const char* kTargetVolumeName = "TargetVolume";
constexpr const char* kTargetGenusName = "TargetGenus";

/// True when the mask array's name is one of the output arrays (it is then
/// replaced by them instead of passed through).
bool MaskNameClashes(const char* maskName, bool coarse)
{
  return maskName &&
    (std::strcmp(maskName, kFieldName) == 0 || std::strcmp(maskName, kGradientName) == 0 ||
      std::strcmp(maskName, kSignedDistanceName) == 0 ||
      (coarse &&
        (std::strcmp(maskName, kFieldCoarseName) == 0 ||
          std::strcmp(maskName, kGradientCoarseName) == 0)));
}

vtkSmartPointer<vtkDoubleArray> OneDouble(const char* name, double value)
{
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfTuples(1);
  a->SetValue(0, value);
  return a;
}

vtkSmartPointer<vtkFloatArray> FloatArray(const char* name, const std::vector<float>& values)
{
  auto a = vtkSmartPointer<vtkFloatArray>::New();
  a->SetName(name);
  a->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  std::memcpy(a->GetPointer(0), values.data(), values.size() * sizeof(float));
  return a;
}

/// The output arrays kept between runs, one pool per kind.
enum ArrayKind
{
  kFieldArray,
  kGradientArray,
  kDistanceArray,
  kFieldCoarseArray,
  kGradientCoarseArray,
  kMaskArray,
  kArrayKinds
};
}

//------------------------------------------------------------------------------
// Reuse between runs: fresh memory is expensive here (each first touch of a
// page faults; at 2048² the 2D outputs are 80 MB), so a re-run writes into
// the arrays of an earlier run. Only into arrays nobody else holds: per kind,
// slot 0 is the array handed out last, slot 1 a spare, typically the one
// before it, still held by a downstream shallow copy (ParaView's post
// filter) when this run starts and free again by the next: two arrays per
// kind then alternate.
struct vtkImageToDriverField::vtkInternals
{
  std::array<std::array<vtkSmartPointer<vtkDataArray>, 2>, kArrayKinds> Arrays;
  bubbleflow::DriverFieldResult Result; ///< its Scratch: the core's working images
  cv::Mat Mask;                         ///< the thresholded mask, when not read in place

  /// An array of `kind` with that shape that nobody else holds: a kept one
  /// when there is one, else a new one (values unset either way).
  template <typename ArrayT>
  ArrayT* Acquire(ArrayKind kind, const char* name, int components, vtkIdType tuples)
  {
    auto& slots = this->Arrays[kind];
    auto shaped = [&](vtkDataArray* a) {
      return a && ArrayT::FastDownCast(a) && a->GetNumberOfComponents() == components &&
        a->GetNumberOfTuples() == tuples;
    };
    auto free = [&](vtkDataArray* a) { return shaped(a) && a->GetReferenceCount() == 1; };
    if (free(slots[0]))
    {
      // Nobody kept the last output: no spare needed (unless it is held).
      if (slots[1] && slots[1]->GetReferenceCount() == 1)
      {
        slots[1] = nullptr;
      }
    }
    else if (free(slots[1]))
    {
      std::swap(slots[0], slots[1]);
    }
    else
    {
      vtkSmartPointer<ArrayT> fresh = vtkSmartPointer<ArrayT>::New();
      fresh->SetNumberOfComponents(components);
      fresh->SetNumberOfTuples(tuples);
      // The last one stays as the spare if it can serve a later run.
      slots[1] = shaped(slots[0]) ? slots[0] : nullptr;
      slots[0] = fresh;
    }
    slots[0]->SetName(name);
    return ArrayT::FastDownCast(slots[0]);
  }

  void Release(ArrayKind kind)
  {
    for (auto& a : this->Arrays[kind])
    {
      a = nullptr;
    }
  }
};

//------------------------------------------------------------------------------
vtkImageToDriverField::vtkImageToDriverField()
  : MaximumVoxels(static_cast<vtkIdType>(bubbleflow::kDefaultMaximumVoxels))
  , Internals(new vtkInternals)
{
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, kDefaultMaskArray);
}

//------------------------------------------------------------------------------
vtkImageToDriverField::~vtkImageToDriverField() = default;

//------------------------------------------------------------------------------
void vtkImageToDriverField::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "BandWidth: " << this->BandWidth << "\n";
  os << indent << "BlurSigma: " << this->BlurSigma << "\n";
  os << indent << "CoarseBlurSigma: " << this->CoarseBlurSigma << "\n";
  os << indent << "MaximumVoxels: " << this->MaximumVoxels << "\n";
  os << indent << "Threshold: " << this->Threshold << "\n";
  os << indent << "InvertMask: " << this->InvertMask << "\n";
}

//------------------------------------------------------------------------------
int vtkImageToDriverField::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  // WHOLE_EXTENT, origin and spacing are the input's (copied by the executive).
  // Any sub-extent can be produced: it is cropped from the whole-image field.
  outInfo->Set(vtkAlgorithm::CAN_PRODUCE_SUB_EXTENT(), 1);
  vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_FLOAT, 1);
  return 1;
}

//------------------------------------------------------------------------------
int vtkImageToDriverField::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  // The blur couples every pixel to its neighbourhood and the signed distance
  // to the whole image: always ask for the whole input, as piece 0 of 1 (a
  // piece-aware reader such as XMLImageDataReader under mpiexec would
  // otherwise give each rank its own slab).
  bubbleflow::RequestWholeImage(inputVector[0]->GetInformationObject(0));
  return 1;
}

//------------------------------------------------------------------------------
int vtkImageToDriverField::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  try
  {
    return this->Execute(inputVector, outputVector);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "computing the driver field failed: " << e.what());
  }
  catch (...)
  {
    vtkErrorMacro(<< "computing the driver field failed with an unknown exception");
  }
  return 0;
}

//------------------------------------------------------------------------------
int vtkImageToDriverField::Execute(
  vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  vtkImageData* output = vtkImageData::GetData(outputVector);
  if (!output)
  {
    vtkErrorMacro(<< "the output is not a vtkImageData");
    return 0;
  }
  output->Initialize();
  if (!input)
  {
    vtkErrorMacro(<< "no input image; connect a vtkImageData with a mask point array");
    return 0;
  }
  if (input->GetNumberOfPoints() == 0)
  {
    return 1; // an empty piece: empty output, not an error
  }

  int extent[6];
  input->GetExtent(extent);
  const int nz = extent[5] - extent[4] + 1;

  vtkDataArray* maskArray = this->GetInputArrayToProcess(0, inputVector);
  const char* name = nullptr;
  if (vtkInformation* arrayInfo = this->GetInputArrayInformation(0))
  {
    name = arrayInfo->Get(vtkDataObject::FIELD_NAME());
  }
  if (!maskArray && (!name || !*name))
  {
    // No array chosen (pvpython sets the property before the input has
    // data): use TargetMask, the reader's mask.
    maskArray = input->GetPointData()->GetArray("TargetMask");
    name = "TargetMask";
  }
  if (!maskArray)
  {
    vtkErrorMacro(<< "the input has no point array '" << (name ? name : "") << "'"
                  << "; choose the mask array in MaskArray");
    return 0;
  }

  this->SetProgressText("Driver field");
  this->UpdateProgress(0.0);
  if (!(nz > 1 ? this->Execute3D(input, maskArray, output)
               : this->Execute2D(input, maskArray, output)))
  {
    output->Initialize();
    return 0;
  }
  CropToUpdateExtent(output, extent, outputVector);
  this->UpdateProgress(1.0);
  return 1;
}

//------------------------------------------------------------------------------
int vtkImageToDriverField::Execute2D(
  vtkImageData* input, vtkDataArray* maskArray, vtkImageData* output)
{
  int extent[6];
  input->GetExtent(extent);
  const int nx = extent[1] - extent[0] + 1;
  const int ny = extent[3] - extent[2] + 1;
  vtkInternals& internals = *this->Internals;

  cv::Mat mask;
  bool binary = false;
  std::string error;
  if (!vtkOpenCVImageBridge::ArrayToMaskView(maskArray, nx, ny, this->Threshold,
        this->InvertMask != 0, internals.Mask, mask, binary, error))
  {
    vtkErrorMacro(<< error << "; choose the mask array in MaskArray");
    return 0;
  }

  const bubbleflow::Grid2D grid = bubbleflow::ImageGrid(input);
  bubbleflow::DriverFieldParameters params;
  params.BandWidth = this->BandWidth;
  params.BlurSigma = this->BlurSigma;
  params.CoarseBlurSigma = this->CoarseBlurSigma;
  params.ComputeSignedDistance = true;
  const bool coarse = params.CoarseBlurSigma > 0.0;

  // The core writes every value of these arrays (kept ones need no clearing).
  const vtkIdType points = static_cast<vtkIdType>(nx) * ny;
  vtkFloatArray* field = internals.Acquire<vtkFloatArray>(kFieldArray, kFieldName, 1, points);
  vtkFloatArray* gradient =
    internals.Acquire<vtkFloatArray>(kGradientArray, kGradientName, 3, points);
  vtkFloatArray* distance =
    internals.Acquire<vtkFloatArray>(kDistanceArray, kSignedDistanceName, 1, points);
  vtkFloatArray* fieldCoarse = nullptr;
  vtkFloatArray* gradientCoarse = nullptr;
  if (coarse)
  {
    fieldCoarse =
      internals.Acquire<vtkFloatArray>(kFieldCoarseArray, kFieldCoarseName, 1, points);
    gradientCoarse =
      internals.Acquire<vtkFloatArray>(kGradientCoarseArray, kGradientCoarseName, 3, points);
  }
  else
  {
    internals.Release(kFieldCoarseArray);
    internals.Release(kGradientCoarseArray);
  }
  bubbleflow::DriverFieldBuffers buffers;
  buffers.Field = field->GetPointer(0);
  buffers.Gradient = gradient->GetPointer(0);
  buffers.SignedDistance = distance->GetPointer(0);
  buffers.FieldCoarse = coarse ? fieldCoarse->GetPointer(0) : nullptr;
  buffers.GradientCoarse = coarse ? gradientCoarse->GetPointer(0) : nullptr;
  if (field->GetNumberOfTuples() != points || gradient->GetNumberOfTuples() != points ||
    distance->GetNumberOfTuples() != points ||
    (coarse &&
      (fieldCoarse->GetNumberOfTuples() != points || gradientCoarse->GetNumberOfTuples() != points)))
  {
    vtkErrorMacro(<< "out of memory allocating the driver field arrays of a " << nx << " x " << ny
                  << " image (" << (coarse ? 36 : 20) * points / (1 << 20) << " MB)");
    return 0;
  }

  if (!bubbleflow::ComputeDriverField(
        grid, mask.ptr<std::uint8_t>(), params, buffers, internals.Result, error))
  {
    vtkErrorMacro(<< error);
    return 0;
  }
  // New values: drop cached ranges (vtkDataArray::Modified) of kept arrays.
  field->Modified();
  gradient->Modified();
  distance->Modified();
  this->UpdateProgress(0.8);

  output->CopyStructure(input);
  vtkPointData* pd = output->GetPointData();
  this->AddMaskArrays(pd, maskArray, mask.ptr<std::uint8_t>(), binary, coarse);
  pd->SetScalars(field);
  pd->SetVectors(gradient);
  pd->AddArray(distance);
  if (coarse)
  {
    fieldCoarse->Modified();
    gradientCoarse->Modified();
    pd->AddArray(fieldCoarse);
    pd->AddArray(gradientCoarse);
  }

  vtkFieldData* fd = output->GetFieldData();
  if (vtkFieldData* inFd = input->GetFieldData())
  {
    fd->ShallowCopy(inFd);
  }
  fd->RemoveArray(kTargetAreaName);
  fd->AddArray(OneDouble(kTargetAreaName, internals.Result.TargetArea));
  return 1;
}

//------------------------------------------------------------------------------
void vtkImageToDriverField::AddMaskArrays(
  vtkPointData* pd, vtkDataArray* maskArray, const std::uint8_t* mask, bool binary, bool coarse)
{
  const char* name = maskArray->GetName();
  const bool isTargetMask = name && std::strcmp(name, kTargetMaskName) == 0;
  if (!isTargetMask && !MaskNameClashes(name, coarse))
  {
    pd->AddArray(maskArray); // the user's array, unchanged
  }
  if (isTargetMask && this->Threshold == 0.5 && !this->InvertMask)
  {
    pd->AddArray(maskArray); // already what consumers read as the mask
    this->Internals->Release(kMaskArray);
    return;
  }
  // The mask this field was computed from, as 0/1 "TargetMask", so Bubble
  // Seed, Foam Seed and Bubble Shape Metrics downstream read the same inside.
  const vtkIdType n = maskArray->GetNumberOfTuples();
  vtkUnsignedCharArray* out =
    this->Internals->Acquire<vtkUnsignedCharArray>(kMaskArray, kTargetMaskName, 1, n);
  std::uint8_t* values = out->GetPointer(0);
  if (binary)
  {
    std::memcpy(values, mask, static_cast<std::size_t>(n));
  }
  else
  {
    for (vtkIdType p = 0; p < n; ++p)
    {
      values[p] = mask[p] != 0 ? 1 : 0;
    }
  }
  out->Modified();
  pd->AddArray(out);
}

//------------------------------------------------------------------------------
void vtkImageToDriverField::CropToUpdateExtent(
  vtkImageData* output, const int extent[6], vtkInformationVector* outputVector)
{
  // Deliver what was asked: the field was computed on the whole image, so a
  // cropped piece has the same values as the whole run.
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT()))
  {
    int update[6];
    outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), update);
    bool inside = true;
    bool same = true;
    for (int a = 0; a < 3; ++a)
    {
      inside = inside && update[2 * a] >= extent[2 * a] && update[2 * a + 1] <= extent[2 * a + 1] &&
        update[2 * a] <= update[2 * a + 1];
      same = same && update[2 * a] == extent[2 * a] && update[2 * a + 1] == extent[2 * a + 1];
    }
    if (inside && !same)
    {
      output->Crop(update);
    }
  }
}

//------------------------------------------------------------------------------
int vtkImageToDriverField::Execute3D(
  vtkImageData* input, vtkDataArray* maskArray, vtkImageData* output)
{
  const bubbleflow::Grid3D grid = bubbleflow::VolumeGrid(input);
  // The cap is checked before the mask, the field or the topology allocate
  // anything (the core checks it again for its own callers).
  const std::size_t voxels = grid.Size();
  if (voxels > static_cast<std::size_t>(this->MaximumVoxels))
  {
    vtkErrorMacro(<< "the input volume has " << voxels << " voxels (" << grid.nx << " x "
                  << grid.ny << " x " << grid.nz << "), over MaximumVoxels = "
                  << this->MaximumVoxels
                  << "; resample it to fewer voxels (vtkImageResample, ParaView's Resample To "
                     "Image) or raise MaximumVoxels if the machine has the memory (about 35 "
                     "bytes per voxel)");
    return 0;
  }
  if (static_cast<long long>(grid.ny) * grid.nz > INT_MAX)
  {
    vtkErrorMacro(<< "the input volume " << grid.nx << " x " << grid.ny << " x " << grid.nz
                  << " has too many rows; resample it to fewer voxels");
    return 0;
  }
  if (this->CoarseBlurSigma > 0.0)
  {
    vtkWarningMacro(<< "CoarseBlurSigma " << this->CoarseBlurSigma
                    << " is ignored for a 3D input: the coarse field is 2D-only, so no "
                       "DriverFieldCoarse/DriverGradientCoarse arrays are made; set it to 0 "
                       "to silence this warning");
  }

  // The 2D arrays and working images are not needed for a volume.
  vtkInternals& internals = *this->Internals;
  for (ArrayKind kind : { kFieldArray, kGradientArray, kDistanceArray, kFieldCoarseArray,
         kGradientCoarseArray })
  {
    internals.Release(kind);
  }
  internals.Result = bubbleflow::DriverFieldResult();

  // One row of the cv::Mat per (j, k) line of voxels: vtkImageData point order.
  cv::Mat mask;
  bool binary = false;
  std::string error;
  if (!vtkOpenCVImageBridge::ArrayToMaskView(maskArray, grid.nx, grid.ny * grid.nz,
        this->Threshold, this->InvertMask != 0, internals.Mask, mask, binary, error))
  {
    vtkErrorMacro(<< error << "; choose the mask array in MaskArray");
    return 0;
  }
  const std::uint8_t* maskData = mask.ptr<std::uint8_t>();

  bubbleflow::DriverField3DParameters params;
  params.BandWidth = this->BandWidth;
  params.BlurSigma = this->BlurSigma;
  params.ComputeSignedDistance = true;
  params.MaximumVoxels = static_cast<std::size_t>(this->MaximumVoxels);
  bubbleflow::DriverField3DResult result;
  if (!bubbleflow::ComputeDriverField3D(grid, maskData, params, result, error))
  {
    vtkErrorMacro(<< error);
    return 0;
  }
  result.Scratch.reset(); // the working arrays are not needed any more
  this->UpdateProgress(0.7);

  bubbleflow::MaskTopology topology;
  const bool haveTopology =
    bubbleflow::ComputeMaskTopology(grid, maskData, topology, error, params.MaximumVoxels);
  if (!haveTopology)
  {
    vtkWarningMacro(<< "the target's genus was not computed (" << error
                    << "); the field is complete, only TargetGenus is missing");
  }
  else if (topology.Genus > 0)
  {
    vtkWarningMacro(<< "the target has " << topology.Genus << " handle(s) (genus "
                    << topology.Genus
                    << ", e.g. a torus); a bubble that starts as a sphere cannot take it: the "
                       "flow keeps the sphere's topology, so each hole stays covered by a film. "
                       "Fill it with connected bubbles instead (Foam Seed On Target: a foam goes around "
                       "every hole), or fill the holes for a target one bubble can take");
  }
  this->UpdateProgress(0.8);

  vtkSmartPointer<vtkFloatArray> field = FloatArray(kFieldName, result.Field);
  vtkSmartPointer<vtkFloatArray> distance = FloatArray(kSignedDistanceName, result.SignedDistance);
  result.Field = std::vector<float>();
  result.SignedDistance = std::vector<float>();
  auto gradient = vtkSmartPointer<vtkFloatArray>::New();
  gradient->SetName(kGradientName);
  gradient->SetNumberOfComponents(3);
  gradient->SetNumberOfTuples(static_cast<vtkIdType>(voxels));
  float* g = gradient->GetPointer(0);
  for (std::size_t v = 0; v < voxels; ++v)
  {
    g[3 * v] = result.GradientX[v];
    g[3 * v + 1] = result.GradientY[v];
    g[3 * v + 2] = result.GradientZ[v];
  }

  output->CopyStructure(input);
  vtkPointData* pd = output->GetPointData();
  this->AddMaskArrays(pd, maskArray, maskData, binary, false);
  pd->SetScalars(field);
  pd->SetVectors(gradient);
  pd->AddArray(distance);

  vtkFieldData* fd = output->GetFieldData();
  if (vtkFieldData* inFd = input->GetFieldData())
  {
    fd->ShallowCopy(inFd);
  }
  // A volume has no area; TargetVolume and TargetGenus are this target's.
  fd->RemoveArray(kTargetAreaName);
  fd->RemoveArray(kTargetVolumeName);
  fd->RemoveArray(kTargetGenusName);
  fd->AddArray(OneDouble(kTargetVolumeName, result.TargetVolume));
  if (haveTopology)
  {
    auto genus = vtkSmartPointer<vtkIntArray>::New();
    genus->SetName(kTargetGenusName);
    genus->SetNumberOfTuples(1);
    genus->SetValue(0, static_cast<int>(std::min<long long>(topology.Genus, INT_MAX)));
    fd->AddArray(genus);
  }
  return 1;
}
