#include "vtkBubbleFlowFilter.h"
#include "vtkObjectFactory.h"
vtkStandardNewMacro(vtkBubbleFlowFilter);
