#include "vtkBubbleSeedSource.h"
#include "vtkObjectFactory.h"
vtkStandardNewMacro(vtkBubbleSeedSource);
