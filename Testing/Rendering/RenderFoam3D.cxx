// Regression image of a 3D foam (issue 18):
//   vtkFoamSeedSource (Dimension 3: the symmetric triple bubble, three unit
//   balls 0.85 from the z axis) -> vtkBubbleFlowFilter (OutputMode Films,
//   frame 60 of 60 x 2 steps) -> the films, and vtkFeatureEdges (non-manifold
//   edges only: the Plateau borders) -> vtkTubeFilter
// drawn as Data/Examples/bubbleflow_foam3d.py does: translucent films tinted
// by the first side's bubble, gold border tubes, a dark background.
// Before the picture it checks the physics the picture shows: three bubbles
// at their volumes (1e-9), equal pressures, and the borders the foam should
// have: every border edge shared by three films, and the two ends of the
// inner border, where four borders meet (JunctionDegree 6).
// Baseline: Data/Baselines/RenderFoam3D.png.
#include "RegressionCompare.h"

#include "vtkBubbleFlowFilter.h"
#include "vtkFoamSeedSource.h"

#include "vtkActor.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkFeatureEdges.h"
#include "vtkFieldData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTubeFilter.h"

#include <cmath>
#include <iostream>

int main()
{
  vtkNew<vtkFoamSeedSource> seed;
  seed->SetDimension(vtkFoamSeedSource::DIMENSION_3D);
  seed->RemoveAllCenters();
  seed->RemoveAllRadii();
  const double a = 0.85;
  for (int k = 0; k < 3; ++k)
  {
    const double angle = 2.0 * 3.14159265358979323846 * k / 3.0;
    seed->AddCenter(a * std::cos(angle), a * std::sin(angle), 0.0);
    seed->AddRadius(1.0);
  }
  seed->SetEdgeLength(0.1);
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(seed->GetOutputPort());
  flow->SetOutputMode(vtkBubbleFlowFilter::FILMS);
  flow->SetStepsPerFrame(2);
  flow->SetNumberOfFrames(60);
  flow->UpdateTimeStep(1e30); // clamped to the last frame
  vtkPolyData* foam = flow->GetOutput();
  vtkDataArray* volume = foam->GetFieldData()->GetArray("Volume");
  vtkDataArray* target = foam->GetFieldData()->GetArray("TargetVolume");
  vtkDataArray* pressure = foam->GetFieldData()->GetArray("Pressure");
  vtkDataArray* junction = foam->GetPointData()->GetArray("JunctionDegree");
  if (!volume || !target || !pressure || !junction || volume->GetNumberOfTuples() != 3 ||
    !foam->GetCellData()->GetArray("Regions"))
  {
    std::cerr << "ERROR: Bubble Flow gave no 3D foam of three bubbles (Volume, TargetVolume, Pressure, "
                 "JunctionDegree, Regions)"
              << std::endl;
    return 1;
  }
  for (vtkIdType b = 0; b < 3; ++b)
  {
    const double v = volume->GetComponent(b, 0), t = target->GetComponent(b, 0);
    const double p = pressure->GetComponent(b, 0), p0 = pressure->GetComponent(0, 0);
    if (!(std::abs(v - t) <= 1e-9 * t) || !(std::abs(p - p0) <= 1e-3 * p0))
    {
      std::cerr << "ERROR: bubble " << b << " has volume " << v << " for " << t << " and pressure " << p
                << " (bubble 0: " << p0 << ")" << std::endl;
      return 1;
    }
  }
  int tips = 0;
  for (vtkIdType i = 0; i < junction->GetNumberOfTuples(); ++i)
  {
    tips += junction->GetComponent(i, 0) == 6.0 ? 1 : 0;
  }
  vtkNew<vtkFeatureEdges> borders;
  borders->SetInputData(foam);
  borders->BoundaryEdgesOff();
  borders->FeatureEdgesOff();
  borders->ManifoldEdgesOff();
  borders->NonManifoldEdgesOn();
  borders->ColoringOff();
  borders->Update();
  std::cout << foam->GetNumberOfPoints() << " points, " << borders->GetOutput()->GetNumberOfLines()
            << " border edges, " << tips << " vertices where four borders meet" << std::endl;
  if (tips != 2 || borders->GetOutput()->GetNumberOfLines() < 50)
  {
    std::cerr << "ERROR: the triple bubble should have its Plateau borders and two four-border vertices"
              << std::endl;
    return 1;
  }

  vtkNew<vtkColorTransferFunction> tint;
  tint->AddRGBPoint(0.0, 0.23, 0.30, 0.75);
  tint->AddRGBPoint(1.0, 0.87, 0.87, 0.87);
  tint->AddRGBPoint(2.0, 0.71, 0.02, 0.15);
  vtkNew<vtkPolyDataMapper> filmMapper;
  filmMapper->SetInputData(foam);
  filmMapper->SetLookupTable(tint);
  filmMapper->SetScalarModeToUseCellFieldData();
  filmMapper->SelectColorArray("Regions");
  filmMapper->SetArrayComponent(0);
  filmMapper->ColorByArrayComponent("Regions", 0);
  filmMapper->SetScalarRange(0.0, 2.0);
  vtkNew<vtkActor> films;
  films->SetMapper(filmMapper);
  films->GetProperty()->SetOpacity(0.35);
  films->GetProperty()->SetSpecular(0.8);
  films->GetProperty()->SetSpecularPower(60.0);

  vtkNew<vtkTubeFilter> tubes;
  tubes->SetInputConnection(borders->GetOutputPort());
  tubes->SetRadius(0.018);
  tubes->SetNumberOfSides(12);
  vtkNew<vtkPolyDataMapper> tubeMapper;
  tubeMapper->SetInputConnection(tubes->GetOutputPort());
  tubeMapper->ScalarVisibilityOff();
  vtkNew<vtkActor> tubeActor;
  tubeActor->SetMapper(tubeMapper);
  tubeActor->GetProperty()->SetColor(1.0, 0.78, 0.15);
  tubeActor->GetProperty()->SetSpecular(0.4);

  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(0.08, 0.09, 0.12);
  renderer->AddActor(films);
  renderer->AddActor(tubeActor);
  vtkNew<vtkRenderWindow> window;
  bubbleflow_rendering::ConfigureWindow(window);
  window->AddRenderer(renderer);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(0.0, 0.0, 0.0);
  camera->SetPosition(4.7, -3.4, 3.8);
  camera->SetViewUp(0.0, 0.0, 1.0);
  camera->SetViewAngle(30.0);
  renderer->ResetCameraClippingRange();
  return bubbleflow_rendering::CompareWithBaseline(window, "RenderFoam3D",
           bubbleflow_rendering::ImageErrorThreshold, bubbleflow_rendering::NoHistogramGate)
    ? 0
    : 1;
}
