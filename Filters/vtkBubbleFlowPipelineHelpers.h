// BubbleFlow: small pipeline helpers shared by the module's filters (private).
#ifndef vtkBubbleFlowPipelineHelpers_h
#define vtkBubbleFlowPipelineHelpers_h

#include "DriverField3D.h"
#include "Grid2D.h"

#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkStreamingDemandDrivenPipeline.h"

namespace bubbleflow
{
/// Asks an image input for its whole extent as one piece, so that every MPI
/// rank (and every streamed request) sees the whole target: the blur, the
/// signed distance and the seed placement all depend on the whole image.
inline void RequestWholeImage(vtkInformation* inInfo)
{
  if (!inInfo || !inInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    return;
  }
  int whole[6];
  inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
  inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), whole, 6);
  inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
  inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
}
/// A seed's optional target is read where the simulation starts: at the
/// first of its TIME_STEPS, or its TIME_RANGE's start (Bubble Seed, Foam
/// Seed). From RequestInformation: whether the target input `inInfo` is
/// temporal and that start time; the seed itself publishes no time.
inline bool TargetStartTime(vtkInformation* inInfo, vtkInformation* outInfo, double& start)
{
  using SDDP = vtkStreamingDemandDrivenPipeline;
  bool temporal = false;
  if (inInfo && inInfo->Has(SDDP::TIME_STEPS()) && inInfo->Length(SDDP::TIME_STEPS()) > 0)
  {
    const double* steps = inInfo->Get(SDDP::TIME_STEPS());
    start = steps[0];
    for (int k = 1; k < inInfo->Length(SDDP::TIME_STEPS()); ++k)
    {
      start = steps[k] < start ? steps[k] : start;
    }
    temporal = true;
  }
  else if (inInfo && inInfo->Has(SDDP::TIME_RANGE()) && inInfo->Length(SDDP::TIME_RANGE()) >= 2)
  {
    start = inInfo->Get(SDDP::TIME_RANGE())[0];
    temporal = true;
  }
  outInfo->Remove(SDDP::TIME_STEPS());
  outInfo->Remove(SDDP::TIME_RANGE());
  return temporal;
}

/// From RequestUpdateExtent: asks the target for the whole image at its
/// start time (TargetStartTime), or at no particular time if it is static.
inline void RequestTargetAtStart(vtkInformation* inInfo, bool temporal, double start)
{
  if (!inInfo)
  {
    return;
  }
  if (temporal)
  {
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP(), start);
  }
  else
  {
    inInfo->Remove(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
  }
  RequestWholeImage(inInfo);
}

/// The core's description of a 3D image's lattice: its point (i, j, k) is
/// at origin + (extent min + (i, j, k)) x spacing, in vtkImageData point order.
inline Grid3D VolumeGrid(vtkImageData* image)
{
  int extent[6];
  image->GetExtent(extent);
  const double* origin = image->GetOrigin();
  const double* spacing = image->GetSpacing();
  Grid3D grid;
  grid.nx = extent[1] - extent[0] + 1;
  grid.ny = extent[3] - extent[2] + 1;
  grid.nz = extent[5] - extent[4] + 1;
  for (int a = 0; a < 3; ++a)
  {
    grid.spacing[a] = spacing[a];
    grid.origin[a] = origin[a] + extent[2 * a] * spacing[a];
  }
  return grid;
}

/// The core's description of a 2D image's lattice: its point (i, j) is at
/// origin + (extent min + (i, j)) x spacing, in vtkImageData point order
/// (VolumeGrid's x and y).
inline Grid2D ImageGrid(vtkImageData* image)
{
  const Grid3D volume = VolumeGrid(image);
  Grid2D grid;
  grid.nx = volume.nx;
  grid.ny = volume.ny;
  for (int a = 0; a < 2; ++a)
  {
    grid.spacing[a] = volume.spacing[a];
    grid.origin[a] = volume.origin[a];
  }
  return grid;
}
} // namespace bubbleflow

#endif
