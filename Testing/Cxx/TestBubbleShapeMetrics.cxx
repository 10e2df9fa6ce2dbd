// vtkBubbleShapeMetrics in a pipeline: a circle polydata against a disk image.
#include "vtkBubbleShapeMetrics.h"

#include "PipelineTestUtilities.h"

#include "vtkCellArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSphereSource.h"
#include "vtkTable.h"
#include "vtkUnsignedCharArray.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace
{
const double Pi = std::acos(-1.0);

/// 2D image with a disk mask (1 inside), pixel centres at origin + i * spacing.
vtkSmartPointer<vtkImageData> DiskImage(int n, double spacing, double cx, double cy, double r,
  const char* name = "TargetMask", int nz = 1)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n, n, nz);
  image->SetSpacing(spacing, spacing, 1.0);
  image->SetOrigin(0.0, 0.0, 0.0);
  vtkNew<vtkUnsignedCharArray> mask;
  mask->SetName(name);
  mask->SetNumberOfTuples(static_cast<vtkIdType>(n) * n * nz);
  for (int k = 0; k < nz; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        double x = i * spacing - cx, y = j * spacing - cy;
        mask->SetValue((static_cast<vtkIdType>(k) * n + j) * n + i, x * x + y * y <= r * r ? 1 : 0);
      }
    }
  }
  image->GetPointData()->AddArray(mask);
  return image;
}

/// One closed loop, as a polygon or as a polyline repeating its first point.
vtkSmartPointer<vtkPolyData> Circle(double cx, double cy, double r, bool polyline = false, int n = 720)
{
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> cells;
  cells->InsertNextCell(polyline ? n + 1 : n);
  for (int k = 0; k < n; ++k)
  {
    double a = 2.0 * Pi * k / n;
    cells->InsertCellPoint(pts->InsertNextPoint(cx + r * std::cos(a), cy + r * std::sin(a), 0.0));
  }
  if (polyline)
  {
    cells->InsertCellPoint(0);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(pts);
  if (polyline)
  {
    poly->SetLines(cells);
  }
  else
  {
    poly->SetPolys(cells);
  }
  return poly;
}

double Value(vtkTable* t, const char* column)
{
  vtkAbstractArray* a = t->GetColumnByName(column);
  EXPECT_NE(a, nullptr) << column;
  return a ? a->GetVariantValue(0).ToDouble() : NAN;
}

vtkTable* RunMetrics(vtkBubbleShapeMetrics* f, vtkDataObject* poly, vtkDataObject* image)
{
  f->SetInputDataObject(0, poly);
  f->SetInputDataObject(1, image);
  f->Update();
  return f->GetOutput();
}
} // namespace

TEST(BubbleShapeMetrics, CircleAgainstItsDisk)
{
  auto image = DiskImage(256, 1.0, 128.0, 128.0, 60.0);
  vtkNew<vtkBubbleShapeMetrics> f;
  vtkTable* t = RunMetrics(f, Circle(128.0, 128.0, 60.0), image);
  ASSERT_EQ(t->GetNumberOfRows(), 1);
  EXPECT_GT(Value(t, "IoU"), 0.99);
  EXPECT_LT(Value(t, "HausdorffDistance"), 1.0);
  EXPECT_LT(Value(t, "MeanDistance"), 0.5);
  EXPECT_LT(Value(t, "AreaError"), 0.01);
  EXPECT_EQ(Value(t, "MaxCornerGap"), 0.0);
  EXPECT_EQ(Value(t, "CornerCount"), 0.0);
  EXPECT_NE(vtkIntArray::SafeDownCast(t->GetColumnByName("CornerCount")), nullptr);
  EXPECT_EQ(t->GetColumnByName("SimulationTime"), nullptr);
}

TEST(BubbleShapeMetrics, ShiftedPolylineInWorldUnitsWithTime)
{
  // 0.5 world units per pixel: a 2.5-unit shift is 5 pixels.
  auto image = DiskImage(256, 0.5, 64.0, 64.0, 30.0);
  auto poly = Circle(66.5, 64.0, 30.0, /*polyline=*/true);
  vtkNew<vtkDoubleArray> time;
  time->SetName("SimulationTime");
  time->InsertNextValue(2.75);
  poly->GetFieldData()->AddArray(time);
  vtkNew<vtkBubbleShapeMetrics> f;
  vtkTable* t = RunMetrics(f, poly, image);
  ASSERT_EQ(t->GetNumberOfRows(), 1);
  EXPECT_NEAR(Value(t, "HausdorffDistance"), 5.0, 0.75);
  EXPECT_LT(Value(t, "IoU"), 0.95);
  EXPECT_GT(Value(t, "IoU"), 0.85);
  EXPECT_DOUBLE_EQ(Value(t, "SimulationTime"), 2.75);
}

TEST(BubbleShapeMetrics, MaskArrayIsSelectable)
{
  auto image = DiskImage(128, 1.0, 64.0, 64.0, 40.0, "Shape");
  vtkNew<vtkBubbleShapeMetrics> f;
  f->SetInputArrayToProcess(0, 1, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "Shape");
  vtkTable* t = RunMetrics(f, Circle(64.0, 64.0, 40.0), image);
  EXPECT_GT(Value(t, "IoU"), 0.98);
}

TEST(BubbleShapeMetrics, CornersOfASquareTarget)
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(100, 100, 1);
  vtkNew<vtkFloatArray> mask; // a float mask, > 0.5 inside
  mask->SetName("TargetMask");
  mask->SetNumberOfTuples(100 * 100);
  for (int j = 0; j < 100; ++j)
  {
    for (int i = 0; i < 100; ++i)
    {
      mask->SetValue(j * 100 + i, (i >= 20 && i < 80 && j >= 20 && j < 80) ? 0.9f : 0.2f);
    }
  }
  image->GetPointData()->AddArray(mask);
  vtkNew<vtkBubbleShapeMetrics> f;
  // The inscribed circle misses each corner by 30 (sqrt 2 - 1) px.
  vtkTable* t = RunMetrics(f, Circle(49.5, 49.5, 30.0), image);
  EXPECT_EQ(Value(t, "CornerCount"), 4.0);
  EXPECT_NEAR(Value(t, "MaxCornerGap"), 30.0 * (std::sqrt(2.0) - 1.0), 0.5);
}

TEST(BubbleShapeMetrics, ErrorsAreReportedNotThrown)
{
  vtkNew<vtkBubbleShapeMetrics> f;
  f->GlobalWarningDisplayOff();
  vtkObject::GlobalWarningDisplayOff();

  // Missing mask array.
  auto noMask = DiskImage(64, 1.0, 32.0, 32.0, 10.0, "SomethingElse");
  EXPECT_EQ(RunMetrics(f, Circle(32.0, 32.0, 10.0), noMask)->GetNumberOfRows(), 0);

  // Empty polydata.
  vtkNew<vtkPolyData> empty;
  auto disk = DiskImage(64, 1.0, 32.0, 32.0, 10.0);
  EXPECT_EQ(RunMetrics(f, empty, disk)->GetNumberOfRows(), 0);

  // 3D image.
  auto volume = DiskImage(32, 1.0, 16.0, 16.0, 8.0, "TargetMask", 3);
  EXPECT_EQ(RunMetrics(f, Circle(16.0, 16.0, 8.0), volume)->GetNumberOfRows(), 0);

  // Recovers once the input is good again.
  EXPECT_EQ(RunMetrics(f, Circle(32.0, 32.0, 10.0), disk)->GetNumberOfRows(), 1);
  vtkObject::GlobalWarningDisplayOn();
}

TEST(BubbleShapeMetrics, PrintSelfNamesTheParameters)
{
  vtkNew<vtkBubbleShapeMetrics> f;
  f->SetCornerAngle(60.0);
  std::ostringstream os;
  f->Print(os);
  EXPECT_NE(os.str().find("CornerAngle: 60"), std::string::npos);
}

// 3D: a sphere surface against a voxel ball of the same radius (voxel
// centres within r): the metrics of a near-perfect match, then a shifted one.
TEST(BubbleShapeMetrics, SphereSurfaceAgainstABallMask)
{
  const int n = 40;
  const double c = 19.3, r = 12.0;
  auto ball = vtkSmartPointer<vtkImageData>::New();
  ball->SetDimensions(n, n, n);
  vtkNew<vtkUnsignedCharArray> mask;
  mask->SetName("TargetMask");
  mask->SetNumberOfTuples(static_cast<vtkIdType>(n) * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        const double d2 = (i - c) * (i - c) + (j - c) * (j - c) + (k - c) * (k - c);
        mask->SetValue((static_cast<vtkIdType>(k) * n + j) * n + i, d2 <= r * r ? 1 : 0);
      }
  ball->GetPointData()->AddArray(mask);
  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(c, c, c);
  sphere->SetRadius(r);
  sphere->SetThetaResolution(120);
  sphere->SetPhiResolution(120);
  sphere->Update();
  vtkNew<vtkBubbleShapeMetrics> f;
  bubbleflow_test::MessageCatcher messages(f);
  vtkTable* t = RunMetrics(f, sphere->GetOutput(), ball);
  ASSERT_TRUE(messages.Errors.empty()) << messages.All();
  ASSERT_EQ(t->GetNumberOfRows(), 1);
  std::printf("sphere vs ball: IoU %.4f Hausdorff %.3f mean %.3f volume error %.4f corner gap %.3f (%g)\n",
    Value(t, "IoU"), Value(t, "HausdorffDistance"), Value(t, "MeanDistance"), Value(t, "VolumeError"),
    Value(t, "MaxCornerGap"), Value(t, "CornerCount"));
  EXPECT_GT(Value(t, "IoU"), 0.98);
  EXPECT_LT(Value(t, "HausdorffDistance"), 1.0); // the staircase is within a voxel of the sphere
  EXPECT_LT(Value(t, "MeanDistance"), 0.5);
  EXPECT_LT(Value(t, "VolumeError"), 0.01);
  EXPECT_EQ(Value(t, "CornerCount"), 0.0); // radius 12 voxels: no corner
  EXPECT_EQ(t->GetColumnByName("AreaError"), nullptr);

  // Shifted by 3 voxels along y: Hausdorff about 3.
  sphere->SetCenter(c, c + 3.0, c);
  sphere->Update();
  t = RunMetrics(f, sphere->GetOutput(), ball);
  EXPECT_NEAR(Value(t, "HausdorffDistance"), 3.0, 0.6);
  EXPECT_LT(Value(t, "IoU"), 0.85);

  // A 2D loop with this 3D target, and the sphere with a 2D image: clear errors.
  {
    bubbleflow_test::MessageCatcher wrong(f);
    EXPECT_EQ(RunMetrics(f, Circle(16.0, 16.0, 8.0), ball)->GetNumberOfRows(), 0);
    EXPECT_TRUE(wrong.ErrorContains("not a closed 3D surface")) << wrong.All();
  }
  {
    bubbleflow_test::MessageCatcher wrong(f);
    EXPECT_EQ(RunMetrics(f, sphere->GetOutput(), DiskImage(64, 1.0, 32.0, 32.0, 10.0))->GetNumberOfRows(), 0);
    EXPECT_TRUE(wrong.ErrorContains("target image is 2D")) << wrong.All();
  }
}
