// SPDX-FileCopyrightText: Copyright (c) BubbleFlow contributors
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkBubbleShapeMetrics.h"
#include "vtkBubbleFlowPipelineHelpers.h"

#include "ShapeMetrics.h"
#include "ShapeMetrics3D.h"
#include "vtkFoamSurfaceConversion.h"
#include "vtkSurfaceConversion.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkMatrix3x3.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTable.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkBubbleShapeMetrics);

namespace
{
const char* const DefaultMaskArray = "TargetMask";

/// Closed loops (x, y) of every polygon and polyline cell with >= 3 points.
std::vector<std::vector<bubbleflow::Vec2>> ExtractLoops(vtkPolyData* poly)
{
  std::vector<std::vector<bubbleflow::Vec2>> loops;
  vtkPoints* points = poly->GetPoints();
  if (!points)
  {
    return loops;
  }
  for (vtkCellArray* cells : { poly->GetPolys(), poly->GetLines() })
  {
    if (!cells)
    {
      continue;
    }
    auto it = vtk::TakeSmartPointer(cells->NewIterator());
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
    {
      vtkIdType n = 0;
      const vtkIdType* ids = nullptr;
      it->GetCurrentCell(n, ids);
      if (n > 1 && ids[0] == ids[n - 1])
      {
        --n; // explicitly closed polyline
      }
      std::vector<bubbleflow::Vec2> loop;
      loop.reserve(static_cast<std::size_t>(n));
      for (vtkIdType k = 0; k < n; ++k)
      {
        double p[3];
        points->GetPoint(ids[k], p);
        loop.push_back({ p[0], p[1] });
      }
      if (loop.size() >= 3)
      {
        loops.push_back(std::move(loop));
      }
    }
  }
  return loops;
}

void AddColumn(vtkTable* table, const char* name, double value)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->InsertNextValue(value);
  table->AddColumn(a);
}

void AddSimulationTime(vtkPolyData* poly, vtkTable* table)
{
  vtkFieldData* fd = poly->GetFieldData();
  vtkDataArray* time = fd ? fd->GetArray("SimulationTime") : nullptr;
  if (time && time->GetNumberOfTuples() > 0 && time->GetNumberOfComponents() > 0)
  {
    AddColumn(table, "SimulationTime", time->GetComponent(0, 0));
  }
}

/// The polygons' triangles as they are (points not merged).
bubbleflow::SurfaceMesh RawTriangles(vtkPolyData* poly)
{
  bubbleflow::SurfaceMesh m;
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i)
  {
    double x[3];
    poly->GetPoint(i, x);
    m.X.push_back({ x[0], x[1], x[2] });
  }
  auto it = vtk::TakeSmartPointer(poly->GetPolys()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    vtkIdType n = 0;
    const vtkIdType* ids = nullptr;
    it->GetCurrentCell(n, ids);
    for (vtkIdType k = 1; k + 1 < n; ++k)
    {
      m.Triangles.push_back({ std::size_t(ids[0]), std::size_t(ids[k]), std::size_t(ids[k + 1]) });
    }
  }
  return m;
}

/// Whether the polydata holds several bubbles by a BubbleId cell array.
bool HasSeveralBubbles(vtkPolyData* poly)
{
  vtkDataArray* ids = poly->GetCellData()->GetArray("BubbleId");
  if (!ids || ids->GetNumberOfTuples() == 0)
  {
    return false;
  }
  double range[2];
  ids->GetRange(range, 0);
  return range[1] > range[0];
}

/// The surface a 3D row judges: a closed bubble as it is; a foam (Bubble
/// Flow's Films output with Regions, or its Bubbles output repeating the
/// shared walls) by the union of its bubbles, its outer films.
bool JudgedSurface(vtkPolyData* poly, bubbleflow::SurfaceMesh& surface, std::string& error)
{
  if (bubbleflow::IsFoamSurfaceInput(poly))
  {
    bubbleflow::FoamSurface foam;
    if (!bubbleflow::FoamSurfaceFromPolyData(poly, foam, error))
    {
      error = "The foam cannot be judged: " + error;
      return false;
    }
    surface = bubbleflow::FoamUnionSurface(foam);
    return true;
  }
  std::vector<std::string> warnings;
  if (bubbleflow::SurfaceFromPolyData(poly, surface, error, warnings))
  {
    return true;
  }
  if (HasSeveralBubbles(poly))
  {
    surface = bubbleflow::UnionOfTouchingSurfaces(RawTriangles(poly));
    error.clear();
    return true;
  }
  error = "The bubble is not a closed surface: " + error;
  return false;
}

/// The worst relative volume error of a foam's bubbles against their
/// targets (field data Volume and TargetVolume), or -1 without them.
double WorstBubbleVolumeError(vtkPolyData* poly)
{
  vtkDataArray* v = poly->GetFieldData()->GetArray("Volume");
  vtkDataArray* t = poly->GetFieldData()->GetArray("TargetVolume");
  if (!v || !t || v->GetNumberOfTuples() != t->GetNumberOfTuples() || v->GetNumberOfTuples() == 0)
  {
    return -1.0;
  }
  double worst = 0.0;
  for (vtkIdType b = 0; b < v->GetNumberOfTuples(); ++b)
  {
    const double target = t->GetComponent(b, 0);
    worst = std::max(worst, std::abs(v->GetComponent(b, 0) - target) / std::abs(target));
  }
  return worst;
}

/// The 3D row: a closed surface (or a foam's union) against a volume mask
/// (ShapeMetrics3D.h).
bool Metrics3D(vtkPolyData* poly, vtkImageData* image, const std::vector<std::uint8_t>& mask, vtkTable* table,
  std::string& error)
{
  bubbleflow::SurfaceMesh surface;
  if (!JudgedSurface(poly, surface, error))
  {
    return false;
  }
  const bubbleflow::Grid3D grid = bubbleflow::VolumeGrid(image);
  bubbleflow::ShapeMetrics3DResult r;
  if (!bubbleflow::ComputeShapeMetrics3D(grid, mask.data(), surface, r, error))
  {
    error = "3D shape metrics: " + error;
    return false;
  }
  AddColumn(table, "IoU", r.IoU);
  AddColumn(table, "HausdorffDistance", r.Hausdorff);
  AddColumn(table, "MeanDistance", r.MeanDistance);
  AddColumn(table, "VolumeError", r.VolumeError);
  AddColumn(table, "MaxCornerGap", r.CornerGap);
  vtkNew<vtkIntArray> corners;
  corners->SetName("CornerCount");
  corners->InsertNextValue(static_cast<int>(r.CornerVoxels));
  table->AddColumn(corners);
  const double worst = WorstBubbleVolumeError(poly);
  if (worst >= 0.0)
  {
    AddColumn(table, "WorstBubbleVolumeError", worst);
  }
  return true;
}
} // namespace

//------------------------------------------------------------------------------
vtkBubbleShapeMetrics::vtkBubbleShapeMetrics()
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(1);
  this->SetInputArrayToProcess(0, 1, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, DefaultMaskArray);
}

//------------------------------------------------------------------------------
void vtkBubbleShapeMetrics::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "CornerAngle: " << this->CornerAngle << " degrees\n";
}

//------------------------------------------------------------------------------
int vtkBubbleShapeMetrics::FillInputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), port == 0 ? "vtkPolyData" : "vtkImageData");
  return 1;
}

//------------------------------------------------------------------------------
int vtkBubbleShapeMetrics::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  // The metrics compare against the whole target, whatever piece is asked for.
  vtkInformation* imageInfo = inputVector[1]->GetInformationObject(0);
  if (imageInfo && imageInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    imageInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
      imageInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()), 6);
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkBubbleShapeMetrics::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* poly = vtkPolyData::GetData(inputVector[0], 0);
  vtkImageData* image = vtkImageData::GetData(inputVector[1], 0);
  vtkTable* output = vtkTable::GetData(outputVector, 0);
  if (!poly || !image || !output)
  {
    vtkErrorMacro("Needs a bubble vtkPolyData on port 0 and a target vtkImageData on port 1.");
    return 0;
  }

  int extent[6];
  image->GetExtent(extent);
  const int nx = extent[1] - extent[0] + 1;
  const int ny = extent[3] - extent[2] + 1;
  const int nz = extent[5] - extent[4] + 1;
  const bool volume = nz > 1; // a 3D target: the bubble must be a closed surface
  if (nx <= 0 || ny <= 0 || nz <= 0)
  {
    vtkErrorMacro("The target image is empty.");
    return 0;
  }
  if (!image->GetDirectionMatrix()->IsIdentity())
  {
    vtkErrorMacro("The target image is oriented (non-identity direction matrix); only "
                  "axis-aligned images are supported.");
    return 0;
  }

  // The array name comes from SetInputArrayToProcess; it is always looked up
  // in the target image's point data.
  std::string name = DefaultMaskArray;
  if (vtkInformation* arrayInfo = this->GetInputArrayInformation(0))
  {
    // An empty name (ParaView before its array domain has filled the
    // property in) means the default.
    if (arrayInfo->Has(vtkDataObject::FIELD_NAME()) && arrayInfo->Get(vtkDataObject::FIELD_NAME()) &&
      *arrayInfo->Get(vtkDataObject::FIELD_NAME()) != '\0')
    {
      name = arrayInfo->Get(vtkDataObject::FIELD_NAME());
    }
  }
  vtkDataArray* maskArray = image->GetPointData()->GetArray(name.c_str());
  if (!maskArray)
  {
    vtkErrorMacro("The target image has no point array '"
      << name << "'. Choose the mask array (MaskArray), e.g. TargetMask from Target Image Reader.");
    return 0;
  }
  const vtkIdType count = static_cast<vtkIdType>(nx) * ny * nz;
  if (maskArray->GetNumberOfComponents() != 1 || maskArray->GetNumberOfTuples() != count)
  {
    vtkErrorMacro("Mask array '" << name << "' must have one component and one value per "
                                 << (volume ? "voxel" : "pixel") << " ("
                                 << maskArray->GetNumberOfComponents() << " components, "
                                 << maskArray->GetNumberOfTuples() << " values for " << count
                                 << (volume ? " voxels)." : " pixels)."));
    return 0;
  }

  try
  {
    std::string error;
    const bubbleflow::InputDimension dimension = bubbleflow::ClassifyBubbleInput(poly, error);
    if (!error.empty())
    {
      vtkErrorMacro(<< error);
      return 0;
    }
    if (volume && dimension != bubbleflow::InputDimension::Surface)
    {
      vtkErrorMacro("The target is a 3D volume (" << nz << " z slices) but the bubble is not a closed 3D "
                                                  << "surface (2D loops or nothing). Compare 2D loops with a 2D "
                                                  << "target image, or run the bubble in 3D (Bubble Seed with "
                                                  << "Dimension 3).");
      return 0;
    }
    if (!volume && dimension == bubbleflow::InputDimension::Surface)
    {
      vtkErrorMacro("The bubble is a closed 3D surface but the target image is 2D (one z slice). Compare it "
                    "with a 3D target volume (e.g. Surface To Target Volume, or a .vti mask).");
      return 0;
    }
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(count));
    for (vtkIdType k = 0; k < count; ++k)
    {
      mask[static_cast<std::size_t>(k)] = maskArray->GetComponent(k, 0) > 0.5 ? 1 : 0;
    }
    vtkNew<vtkTable> table;
    if (volume)
    {
      if (!Metrics3D(poly, image, mask, table, error))
      {
        vtkErrorMacro(<< error);
        return 0;
      }
      AddSimulationTime(poly, table);
      output->ShallowCopy(table);
      return 1;
    }

    const auto loops = ExtractLoops(poly);
    if (loops.empty())
    {
      vtkErrorMacro("The bubble polydata holds no closed loop (polygon or polyline of at least 3 points).");
      return 0;
    }

    const bubbleflow::Grid2D grid = bubbleflow::ImageGrid(image);
    if (!(grid.spacing[0] > 0.0) || !(grid.spacing[1] > 0.0))
    {
      vtkErrorMacro("The target image spacing must be positive along x and y.");
      return 0;
    }

    const bubbleflow::ShapeMetricsResult r =
      bubbleflow::ComputeShapeMetrics(grid, mask.data(), loops, this->CornerAngle);

    AddColumn(table, "IoU", r.IoU);
    AddColumn(table, "HausdorffDistance", r.Hausdorff);
    AddColumn(table, "MeanDistance", r.MeanDistance);
    AddColumn(table, "AreaError", r.AreaError);
    AddColumn(table, "MaxCornerGap", r.MaxCornerGap);
    vtkNew<vtkIntArray> corners;
    corners->SetName("CornerCount");
    corners->InsertNextValue(r.CornerCount);
    table->AddColumn(corners);
    AddSimulationTime(poly, table);
    output->ShallowCopy(table);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Shape metrics failed: " << e.what());
    return 0;
  }
  return 1;
}
