// stub: being written
#ifndef vtkBubbleFlowFilter_h
#define vtkBubbleFlowFilter_h
#include "BubbleFlowFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"
class BUBBLEFLOWFILTERS_EXPORT vtkBubbleFlowFilter : public vtkPolyDataAlgorithm
{
public:
  static vtkBubbleFlowFilter* New();
  vtkTypeMacro(vtkBubbleFlowFilter, vtkPolyDataAlgorithm);
protected:
  vtkBubbleFlowFilter() = default;
  ~vtkBubbleFlowFilter() override = default;
private:
  vtkBubbleFlowFilter(const vtkBubbleFlowFilter&) = delete;
  void operator=(const vtkBubbleFlowFilter&) = delete;
};
#endif
