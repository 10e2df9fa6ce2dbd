// Regression image of the final bubble on one target:
//   vtkTargetImageReader(Data/Targets/<name>.png) -> vtkImageToDriverField
//   -> vtkBubbleSeedSource (Target input: placed on the target)
//   -> vtkBubbleFlowFilter (defaults, last frame)
// drawn as the target mask in light grey (0.78) on white, with the bubble
// curve in blue on top (width 2).
// Usage: RenderBubbleOnTarget <target name without .png>, e.g. star.
// Baseline: Data/Baselines/RenderBubbleOnTarget_<name>.png.
#include "RegressionCompare.h"

#include "vtkBubbleFlowFilter.h"
#include "vtkBubbleSeedSource.h"
#include "vtkImageToDriverField.h"
#include "vtkTargetImageReader.h"

#include "vtkActor.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkImageProperty.h"
#include "vtkImageSlice.h"
#include "vtkImageSliceMapper.h"
#include "vtkLookupTable.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"

#include <iostream>
#include <string>

int main(int argc, char* argv[])
{
  if (argc != 2 || std::string(argv[1]).empty())
  {
    std::cerr << "ERROR: usage: " << argv[0] << " <target name, e.g. star>" << std::endl;
    return 1;
  }
  const std::string name = argv[1];
  const std::string file = std::string(BUBBLEFLOW_DATA_DIR) + "/Targets/" + name + ".png";
  if (!bubbleflow_rendering::FileExists(file))
  {
    std::cerr << "ERROR: no target image " << file << std::endl;
    return 1;
  }

  vtkNew<vtkTargetImageReader> reader;
  reader->SetFileName(file.c_str());
  vtkNew<vtkImageToDriverField> field;
  field->SetInputConnection(reader->GetOutputPort());
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetInputConnection(field->GetOutputPort()); // placed and sized on the target
  vtkNew<vtkBubbleFlowFilter> flow; // all defaults
  flow->SetInputConnection(0, seed->GetOutputPort());
  flow->SetInputConnection(1, field->GetOutputPort());
  flow->UpdateTimeStep(1e30); // clamped to the last frame

  vtkPolyData* bubble = flow->GetOutput();
  if (bubble->GetNumberOfPoints() < 3 || bubble->GetNumberOfLines() != 1)
  {
    std::cerr << "ERROR: expected one closed bubble, got " << bubble->GetNumberOfLines()
              << " lines / " << bubble->GetNumberOfPoints() << " points" << std::endl;
    return 1;
  }

  // For the log: where the seed went and how the final bubble compares.
  const double* c = seed->GetPlacedCenter();
  vtkDataArray* area = bubble->GetCellData()->GetArray("Area");
  vtkDataArray* targetArea = bubble->GetCellData()->GetArray("TargetArea");
  std::cout << name << ": seed centre (" << c[0] << ", " << c[1] << ") radius "
            << seed->GetPlacedRadius() << "; final bubble " << bubble->GetNumberOfPoints()
            << " points, area " << (area ? area->GetComponent(0, 0) : -1.0) << " (target "
            << (targetArea ? targetArea->GetComponent(0, 0) : -1.0) << ")" << std::endl;

  vtkImageData* target = field->GetOutput();
  int dims[3];
  target->GetDimensions(dims);
  if (dims[0] != 256 || dims[1] != 256 || !target->GetPointData()->GetArray("TargetMask"))
  {
    std::cerr << "ERROR: expected a 256x256 TargetMask from " << file << std::endl;
    return 1;
  }
  vtkNew<vtkImageData> mask;
  mask->ShallowCopy(target);
  mask->GetPointData()->SetActiveScalars("TargetMask");

  // Mask: 0 -> white (like the background), 1 -> light grey.
  vtkNew<vtkLookupTable> lut;
  lut->SetNumberOfTableValues(2);
  lut->SetTableValue(0, 1.0, 1.0, 1.0, 1.0);
  lut->SetTableValue(1, 0.78, 0.78, 0.78, 1.0);
  lut->SetTableRange(0.0, 1.0);

  vtkNew<vtkImageSliceMapper> imageMapper;
  imageMapper->SetInputData(mask);
  vtkNew<vtkImageSlice> maskSlice;
  maskSlice->SetMapper(imageMapper);
  maskSlice->GetProperty()->SetLookupTable(lut);
  maskSlice->GetProperty()->UseLookupTableScalarRangeOn();
  maskSlice->GetProperty()->SetInterpolationTypeToNearest();
  maskSlice->SetPosition(0.0, 0.0, -1.0); // behind the curve (z = 0)

  vtkNew<vtkPolyDataMapper> curveMapper;
  curveMapper->SetInputData(bubble);
  curveMapper->ScalarVisibilityOff();
  vtkNew<vtkActor> curve;
  curve->SetMapper(curveMapper);
  curve->GetProperty()->SetColor(0.05, 0.25, 0.85);
  curve->GetProperty()->SetLineWidth(2.0);
  curve->GetProperty()->LightingOff();
  curve->SetPosition(0.0, 0.0, 1.0); // in front of the mask

  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(1.0, 1.0, 1.0);
  renderer->AddViewProp(maskSlice);
  renderer->AddActor(curve);
  vtkNew<vtkRenderWindow> window;
  bubbleflow_rendering::ConfigureWindow(window);
  window->AddRenderer(renderer);
  bubbleflow_rendering::ConfigureCamera(renderer, dims[1]);

  return bubbleflow_rendering::CompareWithBaseline(window, "RenderBubbleOnTarget_" + name) ? 0 : 1;
}
