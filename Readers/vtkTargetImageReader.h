// stub: being written
#ifndef vtkTargetImageReader_h
#define vtkTargetImageReader_h
#include "BubbleFlowReadersModule.h"
#include "vtkImageAlgorithm.h"
class BUBBLEFLOWREADERS_EXPORT vtkTargetImageReader : public vtkImageAlgorithm
{
public:
  static vtkTargetImageReader* New();
  vtkTypeMacro(vtkTargetImageReader, vtkImageAlgorithm);
protected:
  vtkTargetImageReader() = default;
  ~vtkTargetImageReader() override = default;
private:
  vtkTargetImageReader(const vtkTargetImageReader&) = delete;
  void operator=(const vtkTargetImageReader&) = delete;
};
#endif
