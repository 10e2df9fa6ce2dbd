// BubbleFlow: small pipeline helpers shared by the module's filters (private).
#ifndef vtkBubbleFlowPipelineHelpers_h
#define vtkBubbleFlowPipelineHelpers_h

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
} // namespace bubbleflow

#endif
