// SPDX-FileCopyrightText: Copyright (c) BubbleFlow contributors
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkSurfaceToTargetVolume.h"

#include "SurfaceVoxels.h"

#include "vtkAlgorithmOutput.h"
#include "vtkCell.h"
#include "vtkCellArray.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkIdList.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTriangleStrip.h"
#include "vtkUnsignedCharArray.h"

#include <cmath>
#include <cstring>
#include <exception>
#include <sstream>

vtkStandardNewMacro(vtkSurfaceToTargetVolume);

namespace
{
void RequestWholeInput(vtkInformation* inInfo)
{
  inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
  inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
  inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
}
} // namespace

//------------------------------------------------------------------------------
vtkSurfaceToTargetVolume::vtkSurfaceToTargetVolume()
  : MaximumVoxels(static_cast<vtkIdType>(bubbleflow::kDefaultMaximumVoxels))
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(1);
}

//------------------------------------------------------------------------------
void vtkSurfaceToTargetVolume::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Spacing: " << this->Spacing << "\n";
  os << indent << "Dimensions: " << this->Dimensions << "\n";
  os << indent << "Padding: " << this->Padding << "\n";
  os << indent << "MaximumVoxels: " << this->MaximumVoxels << "\n";
}

//------------------------------------------------------------------------------
int vtkSurfaceToTargetVolume::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  return 1;
}

//------------------------------------------------------------------------------
bool vtkSurfaceToTargetVolume::MeshFromInput(vtkPolyData* input, bubbleflow::SurfaceMesh& mesh, std::string& error)
{
  mesh = bubbleflow::SurfaceMesh();
  vtkPoints* points = input ? input->GetPoints() : nullptr;
  if (!input || !points || input->GetNumberOfPolys() + input->GetNumberOfStrips() == 0)
  {
    error = "The input has no polygons: Surface To Target Volume needs a closed triangle surface (an STL, OBJ "
            "or PLY mesh, or a source such as Sphere).";
    return false;
  }
  if (input->GetNumberOfVerts() + input->GetNumberOfLines() > 0)
  {
    vtkWarningMacro("Ignoring " << input->GetNumberOfVerts() + input->GetNumberOfLines()
                                << " vertex and line cells; only polygons and strips bound the volume.");
  }
  mesh.X.resize(static_cast<std::size_t>(points->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i)
  {
    double p[3];
    points->GetPoint(i, p);
    mesh.X[static_cast<std::size_t>(i)] = { p[0], p[1], p[2] };
  }
  auto add = [&](vtkIdType a, vtkIdType b, vtkIdType c) {
    mesh.Triangles.push_back(
      { static_cast<std::size_t>(a), static_cast<std::size_t>(b), static_cast<std::size_t>(c) });
  };
  // Polygons: triangles as they are, others through the cell's own
  // triangulation (a quad's diagonal, ear cutting for a general polygon).
  vtkNew<vtkIdList> ids;
  vtkNew<vtkPoints> scratch;
  vtkIdType cellId = input->GetNumberOfVerts() + input->GetNumberOfLines();
  vtkCellArray* polys = input->GetPolys();
  vtkIdType npts = 0;
  const vtkIdType* pts = nullptr;
  for (polys->InitTraversal(); polys->GetNextCell(npts, pts); ++cellId)
  {
    if (npts == 3)
    {
      add(pts[0], pts[1], pts[2]);
      continue;
    }
    if (npts < 3)
    {
      continue; // a degenerate polygon bounds nothing
    }
    vtkCell* cell = input->GetCell(cellId);
    ids->Reset();
    if (!cell || !cell->Triangulate(0, ids, scratch) || ids->GetNumberOfIds() % 3 != 0)
    {
      std::ostringstream os;
      os << "Polygon " << cellId << " (" << npts << " points) could not be triangulated; apply Triangulate "
         << "first or repair it.";
      error = os.str();
      return false;
    }
    for (vtkIdType k = 0; k + 2 < ids->GetNumberOfIds(); k += 3)
    {
      add(ids->GetId(k), ids->GetId(k + 1), ids->GetId(k + 2));
    }
  }
  vtkCellArray* strips = input->GetStrips();
  for (strips->InitTraversal(); strips->GetNextCell(npts, pts);)
  {
    vtkNew<vtkCellArray> triangles;
    vtkTriangleStrip::DecomposeStrip(static_cast<int>(npts), pts, triangles);
    vtkIdType n = 0;
    const vtkIdType* t = nullptr;
    for (triangles->InitTraversal(); triangles->GetNextCell(n, t);)
    {
      add(t[0], t[1], t[2]);
    }
  }
  mesh.Component.assign(mesh.Triangles.size(), 0);
  const std::size_t merged = bubbleflow::MergeCoincidentPoints(mesh);
  vtkDebugMacro("Merged " << merged << " coincident points.");
  return true;
}

//------------------------------------------------------------------------------
bubbleflow::SurfaceGridParameters vtkSurfaceToTargetVolume::GridParameters() const
{
  bubbleflow::SurfaceGridParameters params;
  params.Spacing = this->Spacing;
  params.Dimensions = this->Dimensions;
  params.Padding = this->Padding;
  params.MaximumVoxels = static_cast<std::size_t>(this->MaximumVoxels);
  return params;
}

//------------------------------------------------------------------------------
int vtkSurfaceToTargetVolume::RequestInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // The grid depends on the mesh's bounds, which the pipeline's information
  // does not carry: bring the whole input up to date now (the request is the
  // one RequestUpdateExtent makes, so the later data pass reuses it).
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  try
  {
    vtkExecutive* upstream = this->GetExecutive()->GetInputExecutive(0, 0);
    vtkStreamingDemandDrivenPipeline* sddp = vtkStreamingDemandDrivenPipeline::SafeDownCast(upstream);
    vtkAlgorithmOutput* connection = this->GetInputConnection(0, 0);
    if (!sddp || !connection || !inInfo)
    {
      vtkErrorMacro("Surface To Target Volume needs a polydata input.");
      return 0;
    }
    RequestWholeInput(inInfo);
    if (!sddp->Update(connection->GetIndex()))
    {
      vtkErrorMacro("The input mesh could not be updated.");
      return 0;
    }
    bubbleflow::SurfaceMesh mesh;
    std::string error;
    if (!this->MeshFromInput(vtkPolyData::SafeDownCast(inInfo->Get(vtkDataObject::DATA_OBJECT())), mesh, error))
    {
      vtkErrorMacro(<< error);
      return 0;
    }
    const bubbleflow::SurfaceGridParameters params = this->GridParameters();
    bubbleflow::Grid3D grid;
    if (!bubbleflow::ChooseSurfaceGrid(mesh, params, grid, error))
    {
      vtkErrorMacro("Cannot make the target volume: " << error << ".");
      return 0;
    }
    const int extent[6] = { 0, grid.nx - 1, 0, grid.ny - 1, 0, grid.nz - 1 };
    outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
    outInfo->Set(vtkDataObject::SPACING(), grid.spacing, 3);
    outInfo->Set(vtkDataObject::ORIGIN(), grid.origin, 3);
    vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_UNSIGNED_CHAR, 1);
    outInfo->Set(vtkAlgorithm::CAN_PRODUCE_SUB_EXTENT(), 1);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Surface To Target Volume failed: " << e.what());
    return 0;
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkSurfaceToTargetVolume::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  if (vtkInformation* inInfo = inputVector[0]->GetInformationObject(0))
  {
    RequestWholeInput(inInfo);
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkSurfaceToTargetVolume::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  if (!output)
  {
    vtkErrorMacro("No image output.");
    return 0;
  }
  try
  {
    bubbleflow::SurfaceMesh mesh;
    std::string error;
    if (!this->MeshFromInput(input, mesh, error))
    {
      vtkErrorMacro(<< error);
      return 0;
    }
    bubbleflow::ClosedMeshReport report;
    if (!bubbleflow::CheckClosedMesh(mesh, error, &report))
    {
      vtkErrorMacro("The input cannot be a target volume: " << error << ".");
      return 0;
    }
    const bubbleflow::SurfaceGridParameters params = this->GridParameters();
    bubbleflow::Grid3D grid;
    std::vector<std::uint8_t> mask;
    if (!bubbleflow::SurfaceToVoxelMask(mesh, params, grid, mask, error))
    {
      vtkErrorMacro("Cannot make the target volume: " << error << ".");
      return 0;
    }
    output->SetExtent(0, grid.nx - 1, 0, grid.ny - 1, 0, grid.nz - 1);
    output->SetSpacing(grid.spacing);
    output->SetOrigin(grid.origin);
    vtkNew<vtkUnsignedCharArray> values;
    values->SetName("TargetMask");
    values->SetNumberOfTuples(static_cast<vtkIdType>(mask.size()));
    std::memcpy(values->GetPointer(0), mask.data(), mask.size());
    output->GetPointData()->SetScalars(values);
    vtkNew<vtkIntArray> genus;
    genus->SetName("TargetGenus");
    genus->InsertNextValue(report.Genus);
    output->GetFieldData()->AddArray(genus);
    vtkNew<vtkDoubleArray> volume;
    volume->SetName("MeshVolume");
    volume->InsertNextValue(std::abs(report.Volume));
    output->GetFieldData()->AddArray(volume);
    // Each MPI rank keeps the piece it was asked for (the volume itself is
    // the same on every rank: the whole mesh is voxelised everywhere).
    vtkInformation* outInfo = outputVector->GetInformationObject(0);
    if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT()))
    {
      output->Crop(outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT()));
    }
    if (report.Genus > 0)
    {
      vtkWarningMacro("The target mesh has genus " << report.Genus << " (" << report.Genus
                                                   << " handles or tunnels): a bubble grown from a sphere "
                                                      "cannot take this shape exactly.");
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Surface To Target Volume failed: " << e.what());
    return 0;
  }
  return 1;
}
