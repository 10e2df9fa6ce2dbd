#include "vtkTargetImageReader.h"
#include "vtkObjectFactory.h"
vtkStandardNewMacro(vtkTargetImageReader);
