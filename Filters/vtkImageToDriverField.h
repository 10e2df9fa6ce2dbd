// stub: being written
#ifndef vtkImageToDriverField_h
#define vtkImageToDriverField_h
#include "BubbleFlowFiltersModule.h"
#include "vtkImageAlgorithm.h"
class BUBBLEFLOWFILTERS_EXPORT vtkImageToDriverField : public vtkImageAlgorithm
{
public:
  static vtkImageToDriverField* New();
  vtkTypeMacro(vtkImageToDriverField, vtkImageAlgorithm);
protected:
  vtkImageToDriverField() = default;
  ~vtkImageToDriverField() override = default;
private:
  vtkImageToDriverField(const vtkImageToDriverField&) = delete;
  void operator=(const vtkImageToDriverField&) = delete;
};
#endif
