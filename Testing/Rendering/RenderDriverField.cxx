// Regression image of the driver field of Data/Targets/star.png:
// vtkTargetImageReader -> vtkImageToDriverField, the DriverField array shown
// as an image slice with a fixed viridis-like lookup table over [0, 1].
// Baseline: Data/Baselines/RenderDriverField.png.
#include "RegressionCompare.h"

#include "vtkImageToDriverField.h"
#include "vtkTargetImageReader.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkImageProperty.h"
#include "vtkImageSlice.h"
#include "vtkImageSliceMapper.h"
#include "vtkLookupTable.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"

#include <cmath>
#include <iostream>
#include <string>

namespace
{
/// 256 colours interpolated linearly between viridis control points; fixed
/// here so the picture does not depend on any colour map library.
void BuildViridisLike(vtkLookupTable* lut)
{
  static const double anchors[5][3] = {
    { 0.267, 0.005, 0.329 }, // 0.00
    { 0.229, 0.322, 0.546 }, // 0.25
    { 0.128, 0.567, 0.551 }, // 0.50
    { 0.369, 0.789, 0.383 }, // 0.75
    { 0.993, 0.906, 0.144 }, // 1.00
  };
  const int n = 256;
  lut->SetNumberOfTableValues(n);
  for (int i = 0; i < n; ++i)
  {
    const double s = 4.0 * i / (n - 1);
    const int k = s >= 4.0 ? 3 : static_cast<int>(std::floor(s));
    const double f = s - k;
    double rgb[3];
    for (int c = 0; c < 3; ++c)
    {
      rgb[c] = (1.0 - f) * anchors[k][c] + f * anchors[k + 1][c];
    }
    lut->SetTableValue(i, rgb[0], rgb[1], rgb[2], 1.0);
  }
  lut->SetTableRange(0.0, 1.0); // explicit, not the data range
  lut->SetNanColor(1.0, 0.0, 1.0, 1.0);
}
} // namespace

int main(int, char*[])
{
  const std::string file = std::string(BUBBLEFLOW_DATA_DIR) + "/Targets/star.png";
  vtkNew<vtkTargetImageReader> reader;
  reader->SetFileName(file.c_str());
  vtkNew<vtkImageToDriverField> field;
  field->SetInputConnection(reader->GetOutputPort());
  field->Update();

  vtkImageData* out = field->GetOutput();
  vtkDataArray* driver = out ? out->GetPointData()->GetArray("DriverField") : nullptr;
  int dims[3] = { 0, 0, 0 };
  if (out)
  {
    out->GetDimensions(dims);
  }
  if (!driver || dims[0] != 256 || dims[1] != 256)
  {
    std::cerr << "ERROR: no 256x256 DriverField from " << file << std::endl;
    return 1;
  }

  // Show exactly the DriverField array, whatever the active scalars are.
  vtkNew<vtkImageData> image;
  image->ShallowCopy(out);
  image->GetPointData()->SetActiveScalars("DriverField");

  vtkNew<vtkLookupTable> lut;
  BuildViridisLike(lut);

  vtkNew<vtkImageSliceMapper> mapper;
  mapper->SetInputData(image);
  vtkNew<vtkImageSlice> slice;
  slice->SetMapper(mapper);
  vtkImageProperty* prop = slice->GetProperty();
  prop->SetLookupTable(lut);
  prop->UseLookupTableScalarRangeOn();
  prop->SetInterpolationTypeToNearest();

  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(1.0, 1.0, 1.0);
  renderer->AddViewProp(slice);
  vtkNew<vtkRenderWindow> window;
  bubbleflow_rendering::ConfigureWindow(window);
  window->AddRenderer(renderer);
  bubbleflow_rendering::ConfigureCamera(renderer, dims[1]);

  return bubbleflow_rendering::CompareWithBaseline(window, "RenderDriverField") ? 0 : 1;
}
