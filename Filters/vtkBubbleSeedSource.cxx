#include "vtkBubbleSeedSource.h"

#include "SeedPlacement.h"
#include "vtkBubbleFlowPipelineHelpers.h"

#include "vtkCellArray.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkBubbleSeedSource);

namespace
{
/// Points per unit length along the circle with automatic resolution.
constexpr double AutoPointSpacingInPixels = 0.75;
constexpr int AutoMinimumPoints = 32;
}

vtkBubbleSeedSource::vtkBubbleSeedSource()
{
  this->SetNumberOfInputPorts(1);
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "TargetMask");
}

int vtkBubbleSeedSource::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

int vtkBubbleSeedSource::RequestInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  outInfo->Set(CAN_HANDLE_PIECE_REQUEST(), 1);
  // The seed is where the bubble starts: a temporal target is read at its
  // first time, and the seed itself is static.
  using SDDP = vtkStreamingDemandDrivenPipeline;
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  this->TargetIsTemporal = false;
  if (inInfo && inInfo->Has(SDDP::TIME_STEPS()) && inInfo->Length(SDDP::TIME_STEPS()) > 0)
  {
    const double* steps = inInfo->Get(SDDP::TIME_STEPS());
    this->TargetStartTime = *std::min_element(steps, steps + inInfo->Length(SDDP::TIME_STEPS()));
    this->TargetIsTemporal = true;
  }
  else if (inInfo && inInfo->Has(SDDP::TIME_RANGE()) && inInfo->Length(SDDP::TIME_RANGE()) >= 2)
  {
    this->TargetStartTime = inInfo->Get(SDDP::TIME_RANGE())[0];
    this->TargetIsTemporal = true;
  }
  outInfo->Remove(SDDP::TIME_STEPS());
  outInfo->Remove(SDDP::TIME_RANGE());
  return 1;
}

int vtkBubbleSeedSource::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  if (inInfo && this->TargetIsTemporal)
  {
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP(), this->TargetStartTime);
  }
  else if (inInfo)
  {
    inInfo->Remove(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
  }
  bubbleflow::RequestWholeImage(inInfo);
  return 1;
}

int vtkBubbleSeedSource::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkPolyData* output = vtkPolyData::GetData(outInfo);
  const int piece = outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    : 0;
  if (piece > 0)
  {
    return 1; // the one bubble lives on piece 0
  }
  double center[2] = { this->Center[0], this->Center[1] };
  double radius = this->Radius;
  double pointSpacing = AutoPointSpacingInPixels;

  vtkImageData* target = inputVector[0]->GetNumberOfInformationObjects() > 0
    ? vtkImageData::GetData(inputVector[0], 0)
    : nullptr;
  if (target && target->GetNumberOfPoints() > 0)
  {
    double spacing[3];
    int dims[3];
    target->GetSpacing(spacing);
    target->GetDimensions(dims);
    pointSpacing = AutoPointSpacingInPixels * std::min(std::abs(spacing[0]), std::abs(spacing[1]));
    if (this->PlaceOnTarget)
    {
      vtkDataArray* maskArray = this->GetInputArrayToProcess(0, inputVector);
      if (!maskArray)
      {
        vtkErrorMacro(<< "The Target input has no mask point array (default 'TargetMask'); "
                         "connect the Target Image Reader or Image To Driver Field output.");
        return 0;
      }
      if (dims[2] != 1)
      {
        vtkErrorMacro(<< "The Target input must be a 2D image (it has " << dims[2] << " slices).");
        return 0;
      }
      const bubbleflow::Grid2D grid = bubbleflow::ImageGrid(target);
      std::vector<std::uint8_t> mask(grid.Size());
      for (std::size_t k = 0; k < mask.size(); ++k)
      {
        mask[k] = maskArray->GetComponent(static_cast<vtkIdType>(k), 0) > 0.5 ? 1 : 0;
      }
      bubbleflow::SeedPlacement placed;
      std::string error;
      if (!bubbleflow::PlaceSeed(grid, mask.data(), placed, error))
      {
        vtkErrorMacro(<< "Cannot place the bubble: " << error << ".");
        return 0;
      }
      center[0] = placed.Center.x;
      center[1] = placed.Center.y;
      radius = placed.Radius;
    }
  }
  if (!std::isfinite(center[0]) || !std::isfinite(center[1]) || !std::isfinite(radius) ||
    !(radius > 0.0))
  {
    vtkErrorMacro(<< "Center and Radius must be finite and Radius positive.");
    return 0;
  }
  vtkIdType n = this->Resolution;
  if (n == 0)
  {
    n = std::max<vtkIdType>(AutoMinimumPoints,
      static_cast<vtkIdType>(std::ceil(2.0 * vtkMath::Pi() * radius / pointSpacing)));
  }
  else if (n < 3)
  {
    vtkErrorMacro(<< "Resolution must be at least 3 (or 0 for automatic).");
    return 0;
  }
  this->PlacedCenter[0] = center[0];
  this->PlacedCenter[1] = center[1];
  this->PlacedCenter[2] = 0.0;
  this->PlacedRadius = radius;

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  vtkNew<vtkCellArray> polys;
  polys->InsertNextCell(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double t = 2.0 * vtkMath::Pi() * static_cast<double>(i) / static_cast<double>(n);
    points->SetPoint(i, center[0] + radius * std::cos(t), center[1] + radius * std::sin(t), 0.0);
    polys->InsertCellPoint(i);
  }
  output->SetPoints(points);
  output->SetPolys(polys);
  return 1;
}

void vtkBubbleSeedSource::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Center: (" << this->Center[0] << ", " << this->Center[1] << ", "
     << this->Center[2] << ")\n";
  os << indent << "Radius: " << this->Radius << "\n";
  os << indent << "Resolution: " << this->Resolution << "\n";
  os << indent << "PlaceOnTarget: " << this->PlaceOnTarget << "\n";
  os << indent << "PlacedCenter: (" << this->PlacedCenter[0] << ", " << this->PlacedCenter[1]
     << ")\n";
  os << indent << "PlacedRadius: " << this->PlacedRadius << "\n";
}
