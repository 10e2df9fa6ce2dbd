// Regression image of connected 3D bubbles taking a target with a hole
// (issue 19):
//   a torus volume (TargetMask, 40^3 voxels: ring radius 12, tube 5.5) ->
//   vtkImageToDriverField -> vtkFoamSeedSource (Target: 6 bubbles,
//   SeedScale 0.9) -> vtkBubbleFlowFilter (DriverField, OutputMode Bubbles,
//   the last frame of the defaults) -> the bubbles coloured by BubbleId,
//   translucent, over the target's translucent gray surface (its TargetMask
//   contour), as the 3D foam demo draws them.
// Before the picture it checks what the picture shows: six bubbles, every
// volume within 1e-9 of its target, and the union taking the torus
// (vtkBubbleShapeMetrics: IoU >= 0.95, Hausdorff <= 2 voxels) with its hole
// open. Baseline: Data/Baselines/RenderFoamOnTarget3D.png.
#include "RegressionCompare.h"

#include "vtkBubbleFlowFilter.h"
#include "vtkBubbleShapeMetrics.h"
#include "vtkFoamSeedSource.h"
#include "vtkImageToDriverField.h"

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkContourFilter.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkLookupTable.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTable.h"
#include "vtkUnsignedCharArray.h"

#include <cmath>
#include <iostream>

namespace
{
constexpr int N = 40;
constexpr double Ring = 12.0, Tube = 5.5, Centre = 0.5 * (N - 1);

void MakeTorus(vtkImageData* image)
{
  image->SetDimensions(N, N, N);
  vtkNew<vtkUnsignedCharArray> mask;
  mask->SetName("TargetMask");
  mask->SetNumberOfTuples(vtkIdType(N) * N * N);
  for (int k = 0; k < N; ++k)
    for (int j = 0; j < N; ++j)
      for (int i = 0; i < N; ++i)
      {
        const double q = std::hypot(i - Centre, j - Centre) - Ring;
        mask->SetValue((vtkIdType(k) * N + j) * N + i, q * q + (k - Centre) * (k - Centre) <= Tube * Tube ? 1 : 0);
      }
  image->GetPointData()->SetScalars(mask);
}

double Column(vtkTable* t, const char* name)
{
  vtkAbstractArray* a = t->GetColumnByName(name);
  return a ? a->GetVariantValue(0).ToDouble() : std::nan("");
}
} // namespace

int main()
{
  vtkNew<vtkImageData> torus;
  MakeTorus(torus);
  vtkNew<vtkImageToDriverField> field;
  field->SetInputData(torus);
  vtkNew<vtkFoamSeedSource> seed;
  seed->SetInputConnection(field->GetOutputPort());
  seed->SetNumberOfBubbles(6);
  seed->SetSeedScale(0.9);
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(seed->GetOutputPort());
  flow->SetInputConnection(1, field->GetOutputPort());
  flow->SetOutputMode(vtkBubbleFlowFilter::BUBBLES);
  flow->UpdateTimeStep(1e30); // clamped to the last frame
  vtkPolyData* foam = flow->GetOutput();
  vtkDataArray* volume = foam->GetFieldData()->GetArray("Volume");
  vtkDataArray* target = foam->GetFieldData()->GetArray("TargetVolume");
  if (!volume || !target || volume->GetNumberOfTuples() != 6)
  {
    std::cerr << "ERROR: Bubble Flow gave no foam of six bubbles on the torus" << std::endl;
    return 1;
  }
  for (vtkIdType b = 0; b < 6; ++b)
  {
    const double v = volume->GetComponent(b, 0), t = target->GetComponent(b, 0);
    if (!(std::abs(v - t) <= 1e-9 * t))
    {
      std::cerr << "ERROR: bubble " << b << " has volume " << v << " for " << t << std::endl;
      return 1;
    }
  }
  double nearest = 1e30;
  for (vtkIdType i = 0; i < foam->GetNumberOfPoints(); ++i)
  {
    double x[3];
    foam->GetPoint(i, x);
    nearest = std::min(nearest, std::hypot(x[0] - Centre, x[1] - Centre));
  }
  vtkNew<vtkBubbleShapeMetrics> metrics;
  metrics->SetInputConnection(flow->GetOutputPort());
  metrics->SetInputConnection(1, field->GetOutputPort());
  metrics->UpdateTimeStep(1e30);
  vtkTable* row = metrics->GetOutput();
  const double iou = Column(row, "IoU"), hausdorff = Column(row, "HausdorffDistance");
  std::cout << foam->GetNumberOfPoints() << " points; union IoU " << iou << ", Hausdorff " << hausdorff
            << " voxels; nearest film to the ring's axis " << nearest << std::endl;
  if (!(iou >= 0.95) || !(hausdorff <= 2.0) || !(nearest >= Ring - Tube - 2.0))
  {
    std::cerr << "ERROR: the foam should take the torus (IoU >= 0.95, Hausdorff <= 2) with its hole open"
              << std::endl;
    return 1;
  }

  vtkNew<vtkLookupTable> palette; // the demo's first six bubble colours
  const double colours[6][3] = { { 0.89, 0.10, 0.11 }, { 0.20, 0.63, 0.17 }, { 1.00, 0.50, 0.00 },
    { 0.60, 0.20, 0.75 }, { 0.00, 0.60, 0.60 }, { 0.85, 0.10, 0.60 } };
  palette->SetNumberOfTableValues(6);
  for (int k = 0; k < 6; ++k)
    palette->SetTableValue(k, colours[k][0], colours[k][1], colours[k][2], 1.0);
  palette->SetTableRange(0.0, 5.0);
  palette->Build();
  vtkNew<vtkPolyDataMapper> bubbleMapper;
  bubbleMapper->SetInputData(foam);
  bubbleMapper->SetLookupTable(palette);
  bubbleMapper->SetScalarModeToUseCellFieldData();
  bubbleMapper->SelectColorArray("BubbleId");
  bubbleMapper->SetScalarRange(0.0, 5.0);
  vtkNew<vtkActor> bubbles;
  bubbles->SetMapper(bubbleMapper);
  bubbles->GetProperty()->SetOpacity(0.5);
  bubbles->GetProperty()->SetSpecular(1.0);
  bubbles->GetProperty()->SetSpecularPower(100.0);

  vtkNew<vtkContourFilter> outline;
  outline->SetInputData(torus);
  outline->SetValue(0, 0.5);
  outline->ComputeScalarsOff();
  vtkNew<vtkPolyDataMapper> targetMapper;
  targetMapper->SetInputConnection(outline->GetOutputPort());
  targetMapper->ScalarVisibilityOff();
  vtkNew<vtkActor> targetActor;
  targetActor->SetMapper(targetMapper);
  targetActor->GetProperty()->SetColor(0.78, 0.78, 0.78);
  targetActor->GetProperty()->SetOpacity(0.25);

  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(0.08, 0.09, 0.12);
  renderer->AddActor(targetActor);
  renderer->AddActor(bubbles);
  vtkNew<vtkRenderWindow> window;
  bubbleflow_rendering::ConfigureWindow(window);
  window->AddRenderer(renderer);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(Centre, Centre, Centre);
  camera->SetPosition(Centre + 36.0, Centre - 50.0, Centre + 34.0);
  camera->SetViewUp(0.0, 0.0, 1.0);
  camera->SetViewAngle(30.0);
  renderer->ResetCameraClippingRange();
  return bubbleflow_rendering::CompareWithBaseline(window, "RenderFoamOnTarget3D",
           bubbleflow_rendering::ImageErrorThreshold, bubbleflow_rendering::NoHistogramGate)
    ? 0
    : 1;
}
