// Regression image of a 3D bubble:
//   vtkSphereSource (radius 1) -> vtkTransformFilter (an ellipsoid 1.3 x 1 x 0.77)
//   -> vtkTriangleFilter -> vtkBubbleFlowFilter (defaults, TimeStep 0.02,
//   frame 10 of 10 x 10 steps)
// drawn as ParaView's bubble preset of Data/Examples/bubbleflow_3d.py does:
// a translucent, specular surface coloured by mean curvature through a
// thin-film-like colour map, on a dark background.
// Before the picture it checks the physics the picture shows: the volume is
// the ellipsoid's (1e-9 relative) and the shape has rounded up (the spread of
// the vertex radii shrank).
// Baseline: Data/Baselines/RenderBubble3D.png.
#include "RegressionCompare.h"

#include "vtkBubbleFlowFilter.h"

#include "vtkActor.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkLight.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSphereSource.h"
#include "vtkTransform.h"
#include "vtkTransformFilter.h"
#include "vtkTriangleFilter.h"

#include <algorithm>
#include <cmath>
#include <iostream>

namespace
{
/// (max - min) / mean of the vertex distances from the centroid.
double RadiusSpread(vtkPolyData* pd)
{
  double c[3] = { 0, 0, 0 };
  const vtkIdType n = pd->GetNumberOfPoints();
  for (vtkIdType i = 0; i < n; ++i)
  {
    double x[3];
    pd->GetPoint(i, x);
    for (int k = 0; k < 3; ++k)
      c[k] += x[k] / n;
  }
  double lo = 1e300, hi = 0, mean = 0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    double x[3];
    pd->GetPoint(i, x);
    const double r = std::sqrt((x[0] - c[0]) * (x[0] - c[0]) + (x[1] - c[1]) * (x[1] - c[1]) +
      (x[2] - c[2]) * (x[2] - c[2]));
    lo = std::min(lo, r);
    hi = std::max(hi, r);
    mean += r / n;
  }
  return (hi - lo) / mean;
}
} // namespace

int main()
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(1.0);
  sphere->SetThetaResolution(48);
  sphere->SetPhiResolution(32);
  vtkNew<vtkTransform> squash;
  squash->Scale(1.3, 1.0, 0.77);
  vtkNew<vtkTransformFilter> ellipsoid;
  ellipsoid->SetInputConnection(sphere->GetOutputPort());
  ellipsoid->SetTransform(squash);
  vtkNew<vtkTriangleFilter> triangles;
  triangles->SetInputConnection(ellipsoid->GetOutputPort());
  triangles->Update();
  const double spread0 = RadiusSpread(triangles->GetOutput());

  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(triangles->GetOutputPort());
  flow->SetTimeStep(0.02);
  flow->SetStepsPerFrame(10);
  flow->SetNumberOfFrames(10);
  flow->UpdateTimeStep(0.0);
  vtkDataArray* v0 = flow->GetOutput()->GetFieldData()->GetArray("Volume");
  if (!v0 || v0->GetNumberOfTuples() != 1)
  {
    std::cerr << "ERROR: Bubble Flow gave no 3D bubble (no Volume field data)" << std::endl;
    return 1;
  }
  const double volume0 = v0->GetComponent(0, 0);
  flow->UpdateTimeStep(1e30); // clamped to the last frame
  vtkPolyData* bubble = flow->GetOutput();
  vtkDataArray* v1 = bubble->GetFieldData()->GetArray("Volume");
  vtkDataArray* H = bubble->GetPointData()->GetArray("Curvature");
  if (!v1 || !H || bubble->GetNumberOfPolys() < 100)
  {
    std::cerr << "ERROR: the last frame is no triangle surface with Volume and Curvature" << std::endl;
    return 1;
  }
  const double volume1 = v1->GetComponent(0, 0);
  const double spread1 = RadiusSpread(bubble);
  std::cout << "volume " << volume0 << " -> " << volume1 << ", radius spread " << spread0 << " -> "
            << spread1 << ", " << bubble->GetNumberOfPoints() << " points" << std::endl;
  if (!(std::abs(volume1 - volume0) <= 1e-9 * volume0))
  {
    std::cerr << "ERROR: the volume changed by " << (volume1 - volume0) / volume0 << " (relative)" << std::endl;
    return 1;
  }
  if (!(spread1 < 0.9 * spread0))
  {
    std::cerr << "ERROR: the ellipsoid did not round up (radius spread " << spread0 << " -> " << spread1
              << ")" << std::endl;
    return 1;
  }

  // Thin-film colours over the mean curvature range of the last frame.
  double range[2];
  H->GetRange(range);
  vtkNew<vtkColorTransferFunction> film;
  film->AddRGBPoint(range[0], 0.85, 0.55, 0.95);
  film->AddRGBPoint(0.5 * (range[0] + range[1]), 0.35, 0.85, 0.95);
  film->AddRGBPoint(range[1], 0.95, 0.85, 0.35);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(bubble);
  mapper->SetLookupTable(film);
  mapper->SetScalarModeToUsePointFieldData();
  mapper->SelectColorArray("Curvature");
  mapper->SetScalarRange(range);
  mapper->ScalarVisibilityOn();
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->SetOpacity(0.6);
  actor->GetProperty()->SetSpecular(0.8);
  actor->GetProperty()->SetSpecularPower(60.0);
  actor->GetProperty()->SetInterpolationToPhong();

  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(0.08, 0.09, 0.12);
  renderer->AddActor(actor);
  vtkNew<vtkRenderWindow> window;
  bubbleflow_rendering::ConfigureWindow(window);
  window->AddRenderer(renderer);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(0.0, 0.0, 0.0);
  camera->SetPosition(3.0, 2.0, 4.0);
  camera->SetViewUp(0.0, 1.0, 0.0);
  camera->SetViewAngle(30.0);
  renderer->ResetCameraClippingRange();
  return bubbleflow_rendering::CompareWithBaseline(window, "RenderBubble3D",
           bubbleflow_rendering::ImageErrorThreshold, bubbleflow_rendering::NoHistogramGate)
    ? 0
    : 1;
}
