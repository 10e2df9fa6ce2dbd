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
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include "DriverField.h"

#include <cstring>
#include <exception>
#include <string>

vtkStandardNewMacro(vtkImageToDriverField);

namespace
{
/// A mask value above this is inside the target.
constexpr double kMaskInsideThreshold = 0.5;
constexpr const char* kDefaultMaskArray = "TargetMask";
constexpr const char* kFieldName = "DriverField";
constexpr const char* kGradientName = "DriverGradient";
constexpr const char* kSignedDistanceName = "SignedDistance";
constexpr const char* kFieldCoarseName = "DriverFieldCoarse";
constexpr const char* kGradientCoarseName = "DriverGradientCoarse";
constexpr const char* kTargetAreaName = "TargetArea";
}

//------------------------------------------------------------------------------
vtkImageToDriverField::vtkImageToDriverField()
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
  // to the whole image: always ask for the whole input.
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  if (inInfo && inInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    int whole[6];
    inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), whole, 6);
  }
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
  if (nz != 1)
  {
    vtkErrorMacro(<< "the input is a 3D image (" << nz
                  << " slices); the driver field needs a single-slice XY image");
    return 0;
  }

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

  cv::Mat mask;
  std::string error;
  if (!vtkOpenCVImageBridge::ArrayToMask(maskArray, nx, ny, kMaskInsideThreshold, mask, error))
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
  const char* maskName = maskArray->GetName();
  const bool maskNameClashes = maskName &&
    (std::strcmp(maskName, kFieldName) == 0 || std::strcmp(maskName, kGradientName) == 0 ||
      std::strcmp(maskName, kSignedDistanceName) == 0 ||
      (coarse &&
        (std::strcmp(maskName, kFieldCoarseName) == 0 ||
          std::strcmp(maskName, kGradientCoarseName) == 0)));
  if (!maskNameClashes)
  {
    pd->AddArray(maskArray);
  }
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
  auto area = vtkSmartPointer<vtkDoubleArray>::New();
  area->SetName(kTargetAreaName);
  area->SetNumberOfTuples(1);
  area->SetValue(0, result.TargetArea);
  fd->AddArray(area);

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
  this->UpdateProgress(1.0);
  return 1;
}
