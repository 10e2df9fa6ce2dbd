// BubbleFlow: the bubble flow's executive (private).
/**
 * @class vtkBubbleFlowExecutive
 * @brief ParaView's composite data pipeline, with an end to a
 * CONTINUE_EXECUTING loop whose upstream fails.
 *
 * vtkBubbleFlowFilter asks its DriverField input for one field time per
 * pass and repeats the request with CONTINUE_EXECUTING (as
 * vtkTemporalStatistics does). In VTK 9.2, when the upstream fails during
 * such a pass the filter's RequestData is not called again, so nothing
 * clears the flag and vtkStreamingDemandDrivenPipeline::Update loops
 * forever. This executive clears it when forwarding a data request upstream
 * fails, and tells the filter (which reports the error and forgets the
 * failed request). Everything else is vtkPVCompositeDataPipeline's: ParaView
 * replaces an algorithm's executive by one of that class unless it already is
 * one (vtkSISourceProxy), and adds its post filters only then, so the guard
 * derives from it and survives in ParaView as in plain VTK.
 */
#ifndef vtkBubbleFlowExecutive_h
#define vtkBubbleFlowExecutive_h

#include "vtkPVCompositeDataPipeline.h"

class vtkBubbleFlowExecutive : public vtkPVCompositeDataPipeline
{
public:
  static vtkBubbleFlowExecutive* New();
  vtkTypeMacro(vtkBubbleFlowExecutive, vtkPVCompositeDataPipeline);

protected:
  vtkBubbleFlowExecutive() = default;
  ~vtkBubbleFlowExecutive() override = default;

  int ForwardUpstream(vtkInformation* request) override;

private:
  vtkBubbleFlowExecutive(const vtkBubbleFlowExecutive&) = delete;
  void operator=(const vtkBubbleFlowExecutive&) = delete;
};

#endif
