// stub: being written
#ifndef vtkBubbleSeedSource_h
#define vtkBubbleSeedSource_h
#include "BubbleFlowFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"
class BUBBLEFLOWFILTERS_EXPORT vtkBubbleSeedSource : public vtkPolyDataAlgorithm
{
public:
  static vtkBubbleSeedSource* New();
  vtkTypeMacro(vtkBubbleSeedSource, vtkPolyDataAlgorithm);
protected:
  vtkBubbleSeedSource() = default;
  ~vtkBubbleSeedSource() override = default;
private:
  vtkBubbleSeedSource(const vtkBubbleSeedSource&) = delete;
  void operator=(const vtkBubbleSeedSource&) = delete;
};
#endif
