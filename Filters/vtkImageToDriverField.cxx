#include "vtkImageToDriverField.h"
#include "vtkObjectFactory.h"
vtkStandardNewMacro(vtkImageToDriverField);
