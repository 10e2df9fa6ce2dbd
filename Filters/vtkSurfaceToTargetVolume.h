// SPDX-FileCopyrightText: Copyright (c) BubbleFlow contributors
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkSurfaceToTargetVolume
 * @brief A closed triangle mesh (STL, OBJ, PLY, a source) as a 3D target
 * volume: the voxels whose centre is inside the mesh.
 *
 * Input: vtkPolyData with polygons (triangulated here: quads and other
 * polygons by vtkCell::Triangulate, strips decomposed) forming a closed,
 * manifold, consistently oriented surface. Exactly coincident points are
 * merged first (an STL repeats every point per triangle). Vertex and line
 * cells are ignored with a warning. The whole input is requested on every
 * rank, so any number of MPI ranks give the same volume (each rank outputs
 * its piece of it).
 *
 * Output: vtkImageData with cubic voxels around the mesh's bounds
 * (bubbleflow::ChooseSurfaceGrid): voxel size Spacing, or with Spacing 0
 * the size at which the largest side has Dimensions voxels; Padding voxels
 * of room on every side. Point array `TargetMask` (unsigned char, 1 inside,
 * 0 outside; active scalars) from the exact winding-number inside test
 * (bubbleflow::RasteriseClosedSurface), ready for Image To Driver Field and
 * Bubble Seed. Field data `TargetGenus` (int: the mesh's genus, 0 for a
 * sphere, 1 for a torus) and `MeshVolume` (double: the mesh's enclosed
 * volume, world units cubed).
 *
 * Errors (vtkErrorMacro, return 0, nothing allocated for the volume): an
 * empty input, a NaN point, an open mesh (with the number of boundary
 * edges), a non-manifold mesh, flipped triangles, no voxel inside, a grid
 * over MaximumVoxels (checked in RequestInformation, before allocation).
 * No exception escapes.
 *
 * @sa vtkImageToDriverField vtkBubbleSeedSource
 */
#ifndef vtkSurfaceToTargetVolume_h
#define vtkSurfaceToTargetVolume_h

#include "BubbleFlowFiltersModule.h"
#include "vtkImageAlgorithm.h"

#include <string>

class vtkPolyData;

namespace bubbleflow
{
struct SurfaceMesh;
struct SurfaceGridParameters;
}

class BUBBLEFLOWFILTERS_EXPORT vtkSurfaceToTargetVolume : public vtkImageAlgorithm
{
public:
  static vtkSurfaceToTargetVolume* New();
  vtkTypeMacro(vtkSurfaceToTargetVolume, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Voxel size, world units. 0 (default): from Dimensions.
  vtkSetClampMacro(Spacing, double, 0.0, 1e300);
  vtkGetMacro(Spacing, double);
  ///@}

  ///@{
  /// Voxels along the largest side of the output, padding included, when
  /// Spacing is 0. Default 96.
  vtkSetClampMacro(Dimensions, int, 3, 32767);
  vtkGetMacro(Dimensions, int);
  ///@}

  ///@{
  /// Voxels of room around the mesh's bounds on every side. Default 4.
  vtkSetClampMacro(Padding, int, 0, 8192);
  vtkGetMacro(Padding, int);
  ///@}

  ///@{
  /// Largest accepted voxel count (default bubbleflow::kDefaultMaximumVoxels, 2^26).
  vtkSetClampMacro(MaximumVoxels, vtkIdType, 1, VTK_ID_MAX);
  vtkGetMacro(MaximumVoxels, vtkIdType);
  ///@}

protected:
  vtkSurfaceToTargetVolume();
  ~vtkSurfaceToTargetVolume() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double Spacing{ 0.0 };
  int Dimensions{ 96 };
  int Padding{ 4 };
  vtkIdType MaximumVoxels;

private:
  vtkSurfaceToTargetVolume(const vtkSurfaceToTargetVolume&) = delete;
  void operator=(const vtkSurfaceToTargetVolume&) = delete;

  /// The input's triangles with coincident points merged; false with a message.
  bool MeshFromInput(vtkPolyData* input, bubbleflow::SurfaceMesh& mesh, std::string& error);
  /// Spacing, Dimensions, Padding and MaximumVoxels for the core.
  bubbleflow::SurfaceGridParameters GridParameters() const;
};

#endif
