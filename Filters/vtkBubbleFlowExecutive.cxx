// BubbleFlow: the bubble flow's executive. See vtkBubbleFlowExecutive.h.
#include "vtkBubbleFlowExecutive.h"

#include "vtkBubbleFlowFilter.h"

#include "vtkInformation.h"
#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkBubbleFlowExecutive);

int vtkBubbleFlowExecutive::ForwardUpstream(vtkInformation* request)
{
  const int ok = this->Superclass::ForwardUpstream(request);
  if (!ok && this->ContinueExecuting && request->Has(REQUEST_DATA()))
  {
    this->ContinueExecuting = 0;
    if (vtkBubbleFlowFilter* flow = vtkBubbleFlowFilter::SafeDownCast(this->GetAlgorithm()))
    {
      flow->FieldRequestFailed();
    }
  }
  return ok;
}
