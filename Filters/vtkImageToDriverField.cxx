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
}

//------------------------------------------------------------------------------
vtkImageToDriverField::vtkImageToDriverField()
  : MaximumVoxels(static_cast<vtkIdType>(bubbleflow::kDefaultMaximumVoxels))
{
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, kDefaultMaskArray);
}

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
  const int nx = extent[1] - extent[0] + 1;
  const int ny = extent[3] - extent[2] + 1;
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
  if (nz > 1)
  {
    if (!this->Execute3D(input, maskArray, output))
    {
      output->Initialize();
      return 0;
    }
    CropToUpdateExtent(output, extent, outputVector);
    this->UpdateProgress(1.0);
    return 1;
  }

  cv::Mat mask;
  std::string error;
  if (!vtkOpenCVImageBridge::ArrayToMask(maskArray, nx, ny, this->Threshold, mask, error, this->InvertMask != 0))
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

  bubbleflow::DriverFieldResult result;
  if (!bubbleflow::ComputeDriverField(grid, mask.ptr<std::uint8_t>(), params, result, error))
  {
    vtkErrorMacro(<< error);
    return 0;
  }
  this->UpdateProgress(0.8);

  // Result vectors are in Grid2D order, which is vtkImageData point order.
  const cv::Mat fieldMat(ny, nx, CV_32F, result.Field.data());
  const cv::Mat gxMat(ny, nx, CV_32F, result.GradientX.data());
  const cv::Mat gyMat(ny, nx, CV_32F, result.GradientY.data());
  const cv::Mat sdMat(ny, nx, CV_32F, result.SignedDistance.data());
  vtkSmartPointer<vtkDataArray> field = vtkOpenCVImageBridge::MatToArray(fieldMat, kFieldName);
  vtkSmartPointer<vtkFloatArray> gradient =
    vtkOpenCVImageBridge::MatsToVectorArray(gxMat, gyMat, kGradientName);
  vtkSmartPointer<vtkDataArray> distance =
    vtkOpenCVImageBridge::MatToArray(sdMat, kSignedDistanceName);
  vtkSmartPointer<vtkDataArray> fieldCoarse;
  vtkSmartPointer<vtkFloatArray> gradientCoarse;
  const bool coarse = !result.FieldCoarse.empty();
  if (coarse)
  {
    const cv::Mat fieldCoarseMat(ny, nx, CV_32F, result.FieldCoarse.data());
    const cv::Mat gxCoarseMat(ny, nx, CV_32F, result.GradientCoarseX.data());
    const cv::Mat gyCoarseMat(ny, nx, CV_32F, result.GradientCoarseY.data());
    fieldCoarse = vtkOpenCVImageBridge::MatToArray(fieldCoarseMat, kFieldCoarseName);
    gradientCoarse =
      vtkOpenCVImageBridge::MatsToVectorArray(gxCoarseMat, gyCoarseMat, kGradientCoarseName);
  }
  if (!field || !gradient || !distance || (coarse && (!fieldCoarse || !gradientCoarse)))
  {
    vtkErrorMacro(<< "could not convert the driver field to VTK arrays");
    return 0;
  }

  output->CopyStructure(input);
  vtkPointData* pd = output->GetPointData();
  this->AddMaskArrays(pd, maskArray, mask.ptr<std::uint8_t>(), coarse);
  pd->SetScalars(field);
  pd->SetVectors(gradient);
  pd->AddArray(distance);
  if (coarse)
  {
    pd->AddArray(fieldCoarse);
    pd->AddArray(gradientCoarse);
  }

  vtkFieldData* fd = output->GetFieldData();
  if (vtkFieldData* inFd = input->GetFieldData())
  {
    fd->ShallowCopy(inFd);
  }
  fd->RemoveArray(kTargetAreaName);
  fd->AddArray(OneDouble(kTargetAreaName, result.TargetArea));

  CropToUpdateExtent(output, extent, outputVector);
  this->UpdateProgress(1.0);
  return 1;
}

//------------------------------------------------------------------------------
void vtkImageToDriverField::AddMaskArrays(
  vtkPointData* pd, vtkDataArray* maskArray, const std::uint8_t* mask, bool coarse) const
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
    return;
  }
  // The mask this field was computed from, as 0/1 "TargetMask", so Bubble
  // Seed, Foam Seed and Bubble Shape Metrics downstream read the same inside.
  auto out = vtkSmartPointer<vtkUnsignedCharArray>::New();
  out->SetName(kTargetMaskName);
  out->SetNumberOfTuples(maskArray->GetNumberOfTuples());
  std::memcpy(out->GetPointer(0), mask, static_cast<std::size_t>(maskArray->GetNumberOfTuples()));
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

  // One row of the cv::Mat per (j, k) line of voxels: vtkImageData point order.
  cv::Mat mask;
  std::string error;
  if (!vtkOpenCVImageBridge::ArrayToMask(maskArray, grid.nx, grid.ny * grid.nz, this->Threshold, mask,
        error, this->InvertMask != 0))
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
                       "Fill the holes, or cut each ring open, for a target a bubble can take");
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
  this->AddMaskArrays(pd, maskArray, maskData, false);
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
