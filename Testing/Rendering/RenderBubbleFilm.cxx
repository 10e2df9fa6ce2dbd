// Regression image of the soap-film look (issue 22):
//   vtkBubbleSeedSource (by hand, Dimension 3, radius 12) -> vtkBubbleFlowFilter
//   (SimulateFilm, 600 nm at mid-height thinning 40 nm per unit of height
//   upward, Gravity 0 0 -0.5, frame 8 of 8 x 10 steps)
// drawn as the demo's soap-film preset draws it (scripts/demo3d.py): the
// FilmColor array as the colour itself (no colour map), opacity 0.45,
// specular 1 with power 100, on the dark background. The film's
// interference bands run around the bubble, thinner (first orders) at the
// top, higher orders toward the bottom.
// Before the picture it checks what the picture shows: the liquid is kept
// (1e-9), the top is thinner than the bottom and FilmColor is RGB bytes.
// Baseline: Data/Baselines/RenderBubbleFilm.png.
#include "RegressionCompare.h"

#include "vtkBubbleFlowFilter.h"
#include "vtkBubbleSeedSource.h"

#include "vtkActor.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnsignedCharArray.h"

#include <cmath>
#include <iostream>

namespace
{
double Liquid(vtkPolyData* pd)
{
  vtkDataArray* a = pd->GetFieldData()->GetArray("LiquidVolume");
  return a && a->GetNumberOfTuples() > 0 ? a->GetComponent(0, 0) : NAN;
}

/// Mean thickness of the points above z > 8 (top) and below z < -8.
void TopBottom(vtkPolyData* pd, double& top, double& bottom)
{
  vtkDataArray* h = pd->GetPointData()->GetArray("FilmThickness");
  double sum[2] = { 0, 0 };
  int n[2] = { 0, 0 };
  for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i)
  {
    double x[3];
    pd->GetPoint(i, x);
    if (std::abs(x[2]) > 8.0)
    {
      const int k = x[2] > 0 ? 0 : 1;
      sum[k] += h->GetComponent(i, 0);
      ++n[k];
    }
  }
  top = n[0] ? sum[0] / n[0] : NAN;
  bottom = n[1] ? sum[1] / n[1] : NAN;
}
} // namespace

int main()
{
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetDimension(3);
  seed->SetRadius(12.0);
  seed->SetCenter(0.0, 0.0, 0.0);
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(seed->GetOutputPort());
  flow->SimulateFilmOn();
  flow->SetInitialThickness(600.0); // at mid-height
  flow->SetInitialThicknessGradient(-40.0);
  flow->SetGravity(0.0, 0.0, -0.5);
  flow->SetNumberOfFrames(8);
  flow->UpdateTimeStep(0.0);
  const double liquid0 = Liquid(flow->GetOutput());
  flow->UpdateTimeStep(1e30); // clamped to the last frame
  vtkPolyData* bubble = flow->GetOutput();
  auto* rgb = vtkUnsignedCharArray::SafeDownCast(bubble->GetPointData()->GetArray("FilmColor"));
  if (!rgb || rgb->GetNumberOfComponents() != 3 || !bubble->GetPointData()->GetArray("FilmThickness"))
  {
    std::cerr << "ERROR: the last frame has no FilmColor (3 unsigned chars) and FilmThickness" << std::endl;
    return 1;
  }
  const double liquid1 = Liquid(bubble);
  double top = 0.0, bottom = 0.0;
  TopBottom(bubble, top, bottom);
  std::cout << "liquid " << liquid0 << " -> " << liquid1 << ", film " << top << " nm at the top, " << bottom
            << " nm at the bottom, " << bubble->GetNumberOfPoints() << " points" << std::endl;
  if (!(std::abs(liquid1 - liquid0) <= 1e-9 * liquid0))
  {
    std::cerr << "ERROR: the liquid changed by " << (liquid1 - liquid0) / liquid0 << " (relative)" << std::endl;
    return 1;
  }
  if (!(top < 0.5 * bottom))
  {
    std::cerr << "ERROR: the film did not drain (top " << top << " nm, bottom " << bottom << " nm)" << std::endl;
    return 1;
  }

  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(bubble);
  mapper->SetScalarModeToUsePointFieldData();
  mapper->SelectColorArray("FilmColor");
  mapper->SetColorModeToDirectScalars(); // ParaView's Map Scalars off
  mapper->ScalarVisibilityOn();
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->SetOpacity(0.45);
  actor->GetProperty()->SetSpecular(1.0);
  actor->GetProperty()->SetSpecularPower(100.0);
  actor->GetProperty()->SetInterpolationToPhong();

  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(0.08, 0.09, 0.12);
  renderer->AddActor(actor);
  vtkNew<vtkRenderWindow> window;
  bubbleflow_rendering::ConfigureWindow(window);
  window->AddRenderer(renderer);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(0.0, 0.0, 0.0);
  camera->SetPosition(40.0, -55.0, 18.0);
  camera->SetViewUp(0.0, 0.0, 1.0);
  camera->SetViewAngle(30.0);
  renderer->ResetCameraClippingRange();
  return bubbleflow_rendering::CompareWithBaseline(window, "RenderBubbleFilm",
           bubbleflow_rendering::ImageErrorThreshold, bubbleflow_rendering::NoHistogramGate)
    ? 0
    : 1;
}
