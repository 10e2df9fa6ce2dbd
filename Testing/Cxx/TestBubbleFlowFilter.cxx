// vtkBubbleFlowFilter and vtkBubbleSeedSource in real pipelines: time
// handling, caching, outputs, driven convergence and bad input.
#include "vtkBubbleFlowFilter.h"
#include "vtkBubbleSeedSource.h"
#include "vtkImageToDriverField.h"

#include "PipelineTestUtilities.h"

#include "vtkCallbackCommand.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdList.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTrivialProducer.h"
#include "vtkUnsignedCharArray.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace
{
constexpr double Pi = 3.14159265358979323846;
using bubbleflow_test::DiskMask;
using bubbleflow_test::MessageCatcher;



vtkSmartPointer<vtkPolyData> Loop(const std::vector<std::array<double, 2>>& pts, bool asLine, bool close)
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  for (const auto& p : pts)
  {
    points->InsertNextPoint(p[0], p[1], 0.0);
  }
  vtkNew<vtkCellArray> cells;
  const vtkIdType n = static_cast<vtkIdType>(pts.size());
  cells->InsertNextCell(n + (close ? 1 : 0));
  for (vtkIdType i = 0; i < n; ++i)
  {
    cells->InsertCellPoint(i);
  }
  if (close)
  {
    cells->InsertCellPoint(0);
  }
  pd->SetPoints(points);
  if (asLine)
  {
    pd->SetLines(cells);
  }
  else
  {
    pd->SetPolys(cells);
  }
  return pd;
}

std::vector<std::array<double, 2>> Circle(double cx, double cy, double r, int n, bool clockwise = false)
{
  std::vector<std::array<double, 2>> pts(n);
  for (int i = 0; i < n; ++i)
  {
    const double t = (clockwise ? -1.0 : 1.0) * 2.0 * Pi * i / n;
    pts[i] = { cx + r * std::cos(t), cy + r * std::sin(t) };
  }
  return pts;
}

vtkPolyData* UpdateAt(vtkBubbleFlowFilter* flow, double t)
{
  flow->UpdateTimeStep(t);
  return flow->GetOutput();
}

std::vector<double> Flatten(vtkPolyData* pd)
{
  std::vector<double> v;
  for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i)
  {
    double x[3];
    pd->GetPoint(i, x);
    v.push_back(x[0]);
    v.push_back(x[1]);
    double* u = pd->GetPointData()->GetArray("Velocity")->GetTuple3(i);
    v.push_back(u[0]);
    v.push_back(u[1]);
  }
  return v;
}

double LoopArea(vtkPolyData* pd, vtkIdType cell)
{
  vtkNew<vtkIdList> ids;
  pd->GetCellPoints(cell, ids);
  double a = 0.0;
  const vtkIdType n = ids->GetNumberOfIds() - 1; // closed: last repeats first
  for (vtkIdType i = 0; i < n; ++i)
  {
    double p[3], q[3];
    pd->GetPoint(ids->GetId(i), p);
    pd->GetPoint(ids->GetId(i + 1), q);
    a += p[0] * q[1] - p[1] * q[0];
  }
  return 0.5 * a;
}
} // namespace

TEST(BubbleFlowFilter, SeedIsCounterClockwiseCircle)
{
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetCenter(10, 20, 5);
  seed->SetRadius(7);
  seed->SetResolution(100);
  seed->Update();
  vtkPolyData* pd = seed->GetOutput();
  ASSERT_EQ(pd->GetNumberOfPolys(), 1);
  ASSERT_EQ(pd->GetNumberOfPoints(), 100);
  // regular 100-gon area, within 1e-9 relative
  const double expected = 0.5 * 100 * 49 * std::sin(2 * Pi / 100);
  vtkNew<vtkIdList> ids;
  pd->GetCellPoints(0, ids);
  double a = 0;
  for (vtkIdType i = 0; i < 100; ++i)
  {
    double p[3], q[3];
    pd->GetPoint(ids->GetId(i), p);
    pd->GetPoint(ids->GetId((i + 1) % 100), q);
    a += 0.5 * (p[0] * q[1] - p[1] * q[0]);
    EXPECT_EQ(p[2], 0.0);
  }
  EXPECT_NEAR(a / expected, 1.0, 1e-9);
}

TEST(BubbleFlowFilter, AdvertisesTimeStepsAndStampsFrames)
{
  vtkNew<vtkBubbleSeedSource> seed;
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(seed->GetOutputPort());
  flow->SetTimeStep(0.05);
  flow->SetStepsPerFrame(4);
  flow->SetNumberOfFrames(10);
  flow->UpdateInformation();
  vtkInformation* info = flow->GetOutputInformation(0);
  ASSERT_TRUE(info->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()));
  ASSERT_EQ(info->Length(vtkStreamingDemandDrivenPipeline::TIME_STEPS()), 11);
  const double* times = info->Get(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
  for (int k = 0; k <= 10; ++k)
  {
    EXPECT_DOUBLE_EQ(times[k], k * 4 * 0.05);
  }
  const double* range = info->Get(vtkStreamingDemandDrivenPipeline::TIME_RANGE());
  EXPECT_DOUBLE_EQ(range[1], 2.0);

  // between frames: the last frame at or before t; outside: clamped
  vtkPolyData* out = UpdateAt(flow, 0.5);
  EXPECT_NEAR(out->GetInformation()->Get(vtkDataObject::DATA_TIME_STEP()), 0.4, 1e-12);
  EXPECT_EQ(vtkDataArray::SafeDownCast(out->GetFieldData()->GetArray("StepCount"))->GetComponent(0, 0), 8);
  out = UpdateAt(flow, 99.0);
  EXPECT_NEAR(out->GetInformation()->Get(vtkDataObject::DATA_TIME_STEP()), 2.0, 1e-12);
  out = UpdateAt(flow, -3.0);
  EXPECT_NEAR(out->GetInformation()->Get(vtkDataObject::DATA_TIME_STEP()), 0.0, 1e-12);
  out = UpdateAt(flow, 0.2);
  EXPECT_NEAR(out->GetFieldData()->GetArray("SimulationTime")->GetComponent(0, 0), 0.2, 1e-12);
}

TEST(BubbleFlowFilter, FramesAreIdenticalWhateverTheRequestOrder)
{
  auto build = [](vtkBubbleFlowFilter* flow, vtkAlgorithm* seed, vtkAlgorithm* field) {
    flow->SetInputConnection(0, seed->GetOutputPort());
    flow->SetInputConnection(1, field->GetOutputPort());
    flow->SetNumberOfFrames(9);
    flow->SetStepsPerFrame(5);
  };
  vtkNew<vtkTrivialProducer> mask;
  mask->SetOutput(DiskMask(96, 48, 50, 25));
  vtkNew<vtkImageToDriverField> field;
  field->SetInputConnection(mask->GetOutputPort());
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetCenter(40, 44, 0);
  seed->SetRadius(15);
  seed->SetResolution(120);

  vtkNew<vtkBubbleFlowFilter> ordered;
  build(ordered, seed, field);
  std::vector<std::vector<double>> reference(10);
  for (int k = 0; k <= 9; ++k)
  {
    reference[k] = Flatten(UpdateAt(ordered, k * 5 * ordered->GetTimeStep()));
  }
  vtkNew<vtkBubbleFlowFilter> shuffled;
  build(shuffled, seed, field);
  for (int k : { 5, 2, 9, 9, 0 })
  {
    const std::vector<double> got = Flatten(UpdateAt(shuffled, k * 5 * shuffled->GetTimeStep()));
    ASSERT_EQ(got.size(), reference[k].size()) << "frame " << k;
    for (std::size_t i = 0; i < got.size(); ++i)
    {
      ASSERT_EQ(got[i], reference[k][i]) << "frame " << k << " value " << i; // bit-identical
    }
  }
  EXPECT_NE(reference[0], reference[9]); // the bubble did move
}

TEST(BubbleFlowFilter, ParameterChangeResetsTheCache)
{
  std::vector<std::array<double, 2>> pts;
  for (int i = 0; i < 80; ++i)
  {
    const double t = 2 * Pi * i / 80;
    pts.push_back({ 30 * std::cos(t), 15 * std::sin(t) });
  }
  vtkNew<vtkTrivialProducer> prod;
  prod->SetOutput(Loop(pts, false, false));
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(prod->GetOutputPort());
  flow->SetNumberOfFrames(5);
  const std::vector<double> a = Flatten(UpdateAt(flow, 5.0));
  flow->SetSurfaceTension(5.0);
  const std::vector<double> b = Flatten(UpdateAt(flow, 5.0));
  EXPECT_NE(a, b);
  flow->SetSurfaceTension(0.5);
  const std::vector<double> c = Flatten(UpdateAt(flow, 5.0));
  EXPECT_EQ(a, c);
}

TEST(BubbleFlowFilter, OutputIsClosedPolylinesWithArrays)
{
  vtkNew<vtkTrivialProducer> prod;
  // clockwise polygon: reoriented, not rejected
  prod->SetOutput(Loop(Circle(0, 0, 10, 50, true), false, false));
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(prod->GetOutputPort());
  flow->SetNumberOfFrames(3);
  // the input points are float: take the reference area from frame 0
  const double a0 = LoopArea(UpdateAt(flow, 0.0), 0);
  vtkPolyData* out = UpdateAt(flow, 1e9);
  ASSERT_EQ(out->GetNumberOfLines(), 1);
  vtkNew<vtkIdList> ids;
  out->GetCellPoints(0, ids);
  EXPECT_EQ(ids->GetId(0), ids->GetId(ids->GetNumberOfIds() - 1));
  EXPECT_GT(LoopArea(out, 0), 0.0);
  for (const char* name : { "Velocity", "Curvature", "DrivingForce" })
  {
    ASSERT_NE(out->GetPointData()->GetArray(name), nullptr) << name;
  }
  EXPECT_EQ(out->GetPointData()->GetArray("Velocity")->GetNumberOfComponents(), 3);
  EXPECT_EQ(out->GetPointData()->GetArray("DrivingForce")->GetNumberOfComponents(), 3);
  for (const char* name : { "BubbleId", "Area", "TargetArea" })
  {
    ASSERT_NE(out->GetCellData()->GetArray(name), nullptr) << name;
  }
  // Input area kept without a field; the Area array matches the geometry.
  EXPECT_NEAR(a0 / (0.5 * 50 * 100 * std::sin(2 * Pi / 50)), 1.0, 1e-6);
  EXPECT_NEAR(out->GetCellData()->GetArray("Area")->GetComponent(0, 0) / a0, 1.0, 1e-9);
  EXPECT_NEAR(LoopArea(out, 0) / a0, 1.0, 1e-9);
  // curvature of a circle of radius 10 is 0.1 within 1 %
  EXPECT_NEAR(out->GetPointData()->GetArray("Curvature")->GetComponent(7, 0), 0.1, 1e-3);
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    ASSERT_EQ(out->GetPoint(i)[2], 0.0);
  }
}

TEST(BubbleFlowFilter, TwoBubblesKeepTheirOwnAreas)
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> polys;
  const double radii[2] = { 5.0, 9.0 };
  const double cx[2] = { 0.0, 40.0 };
  for (int b = 0; b < 2; ++b)
  {
    polys->InsertNextCell(60);
    for (int i = 0; i < 60; ++i)
    {
      const double t = 2 * Pi * i / 60;
      const double r = radii[b] * (1.0 + 0.1 * std::cos(3 * t));
      polys->InsertCellPoint(points->InsertNextPoint(cx[b] + r * std::cos(t), r * std::sin(t), 0));
    }
  }
  pd->SetPoints(points);
  pd->SetPolys(polys);
  vtkNew<vtkTrivialProducer> prod;
  prod->SetOutput(pd);
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(prod->GetOutputPort());
  vtkPolyData* first = UpdateAt(flow, 0.0);
  const double a0 = LoopArea(first, 0), a1 = LoopArea(first, 1);
  vtkPolyData* out = UpdateAt(flow, 1e9);
  ASSERT_EQ(out->GetNumberOfLines(), 2);
  EXPECT_NEAR(LoopArea(out, 0) / a0, 1.0, 1e-9);
  EXPECT_NEAR(LoopArea(out, 1) / a1, 1.0, 1e-9);
  EXPECT_EQ(out->GetCellData()->GetArray("BubbleId")->GetComponent(1, 0), 1);
}

TEST(BubbleFlowFilter, DiskTargetCentresAndSettles)
{
  // Target: disk of radius 40 px at (128, 120); start: radius 25 at (105, 140).
  // Ends centred within 1 px with radius 40 +- 1 px; no jitter: the centroid
  // moves less than 0.01 px per time unit over the last 10 frames.
  vtkNew<vtkTrivialProducer> mask;
  mask->SetOutput(DiskMask(256, 128, 120, 40));
  vtkNew<vtkImageToDriverField> field;
  field->SetInputConnection(mask->GetOutputPort());
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetCenter(105, 140, 0);
  seed->SetRadius(25);
  vtkNew<vtkBubbleFlowFilter> flow; // all defaults
  flow->SetInputConnection(0, seed->GetOutputPort());
  flow->SetInputConnection(1, field->GetOutputPort());
  const int frames = flow->GetNumberOfFrames();
  const double frameDt = flow->GetTimeStep() * flow->GetStepsPerFrame();
  std::vector<std::array<double, 2>> centroids;
  for (int k = frames - 10; k <= frames; ++k)
  {
    vtkPolyData* out = UpdateAt(flow, k * frameDt);
    double cxs = 0, cys = 0;
    const vtkIdType n = out->GetNumberOfPoints();
    // area centroid
    double a = 0;
    for (vtkIdType i = 0; i < n; ++i)
    {
      double p[3], q[3];
      out->GetPoint(i, p);
      out->GetPoint((i + 1) % n, q);
      const double c = p[0] * q[1] - p[1] * q[0];
      a += c;
      cxs += (p[0] + q[0]) * c;
      cys += (p[1] + q[1]) * c;
    }
    centroids.push_back({ cxs / (3 * a), cys / (3 * a) });
    if (k == frames)
    {
      EXPECT_NEAR(centroids.back()[0], 128.0, 1.0);
      EXPECT_NEAR(centroids.back()[1], 120.0, 1.0);
      for (vtkIdType i = 0; i < n; ++i)
      {
        double p[3];
        out->GetPoint(i, p);
        EXPECT_NEAR(std::hypot(p[0] - 128.0, p[1] - 120.0), 40.0, 1.0);
      }
    }
  }
  double rms = 0;
  for (std::size_t i = 1; i < centroids.size(); ++i)
  {
    const double v = std::hypot(centroids[i][0] - centroids[i - 1][0], centroids[i][1] - centroids[i - 1][1]) / frameDt;
    rms += v * v;
  }
  rms = std::sqrt(rms / (centroids.size() - 1));
  EXPECT_LT(rms, 0.01);
}

TEST(BubbleFlowFilter, BadInputGivesClearErrors)
{
  struct Case
  {
    const char* what;
    vtkSmartPointer<vtkPolyData> data;
    const char* expect;
  };
  const double nan = std::nan("");
  std::vector<Case> cases = {
    { "two points", Loop({ { 0, 0 }, { 1, 0 } }, false, false), "fewer than 3" },
    { "NaN point", Loop({ { 0, 0 }, { 1, 0 }, { nan, 1 } }, false, false), "NaN" },
    { "zero area", Loop({ { 0, 0 }, { 1, 0 }, { 2, 0 } }, false, false), "no area" },
    { "duplicates only", Loop({ { 1, 1 }, { 1, 1 }, { 1, 1 }, { 1, 1 } }, false, false), "fewer than 3" },
  };
  for (auto& c : cases)
  {
    vtkNew<vtkTrivialProducer> prod;
    prod->SetOutput(c.data);
    vtkNew<vtkBubbleFlowFilter> flow;
    MessageCatcher catcher(flow);
    flow->SetInputConnection(prod->GetOutputPort());
    flow->Update();
    EXPECT_TRUE(catcher.ErrorContains(c.expect)) << c.what;
    EXPECT_EQ(flow->GetOutput()->GetNumberOfPoints(), 0) << c.what;
  }

  // An open polyline is closed with a warning and simulated.
  {
    vtkNew<vtkTrivialProducer> prod;
    prod->SetOutput(Loop(Circle(0, 0, 5, 30), true, false));
    vtkNew<vtkBubbleFlowFilter> flow;
    MessageCatcher catcher(flow);
    flow->SetInputConnection(prod->GetOutputPort());
    flow->Update();
    EXPECT_TRUE(catcher.Errors.empty());
    ASSERT_FALSE(catcher.Warnings.empty());
    EXPECT_NE(catcher.Warnings[0].find("open"), std::string::npos);
    EXPECT_EQ(flow->GetOutput()->GetNumberOfLines(), 1);
  }

  // Bad parameters: TimeStep <= 0, NaN tension.
  for (int which = 0; which < 3; ++which)
  {
    vtkNew<vtkBubbleSeedSource> seed;
    vtkNew<vtkBubbleFlowFilter> flow;
    MessageCatcher catcher(flow);
    flow->SetInputConnection(seed->GetOutputPort());
    if (which == 0)
    {
      flow->SetTimeStep(0.0);
    }
    else if (which == 1)
    {
      flow->SetTimeStep(-1.0);
    }
    else
    {
      flow->SetSurfaceTension(nan);
    }
    flow->Update();
    EXPECT_FALSE(catcher.Errors.empty()) << which;
    EXPECT_EQ(flow->GetOutput()->GetNumberOfPoints(), 0);
  }

  // A driver field without its arrays.
  {
    vtkNew<vtkTrivialProducer> img;
    img->SetOutput(DiskMask(32, 16, 16, 8));
    vtkNew<vtkBubbleSeedSource> seed;
    seed->SetCenter(16, 16, 0);
    seed->SetRadius(5);
    vtkNew<vtkBubbleFlowFilter> flow;
    MessageCatcher catcher(flow);
    flow->SetInputConnection(0, seed->GetOutputPort());
    flow->SetInputConnection(1, img->GetOutputPort());
    flow->Update();
    EXPECT_TRUE(catcher.ErrorContains("SignedDistance"));
  }
}

TEST(BubbleFlowFilter, LoopOutsideTheFieldFeelsNoDrive)
{
  vtkNew<vtkTrivialProducer> mask;
  mask->SetOutput(DiskMask(64, 32, 32, 15));
  vtkNew<vtkImageToDriverField> field;
  field->SetInputConnection(mask->GetOutputPort());
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetCenter(500, 500, 0);
  seed->SetRadius(10);
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(0, seed->GetOutputPort());
  flow->SetInputConnection(1, field->GetOutputPort());
  flow->SetNumberOfFrames(4);
  vtkPolyData* out = UpdateAt(flow, 1e9);
  ASSERT_GT(out->GetNumberOfPoints(), 0);
  vtkDataArray* drive = out->GetPointData()->GetArray("DrivingForce");
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    ASSERT_EQ(drive->GetComponent(i, 0), 0.0);
    ASSERT_EQ(drive->GetComponent(i, 1), 0.0);
  }
}

TEST(BubbleFlowFilter, BlurAnnealUsesTheCoarseArraysOrWarnsOnce)
{
  vtkNew<vtkBubbleFlowFilter> defaults;
  EXPECT_DOUBLE_EQ(defaults->GetBlurAnnealTime(), 0.0);
  std::ostringstream os;
  defaults->Print(os);
  EXPECT_NE(os.str().find("BlurAnnealTime: 0"), std::string::npos);

  vtkNew<vtkTrivialProducer> mask;
  mask->SetOutput(DiskMask(128, 64, 64, 30));
  vtkNew<vtkImageToDriverField> field;
  field->SetInputConnection(mask->GetOutputPort());
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetCenter(60, 66, 0);
  seed->SetRadius(20);
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(0, seed->GetOutputPort());
  flow->SetInputConnection(1, field->GetOutputPort());
  flow->SetForceModel(vtkBubbleFlowFilter::GRADIENT);
  flow->SetDrivingStrength(10.0);
  flow->SetNumberOfFrames(4);
  const double frameDt = flow->GetTimeStep() * flow->GetStepsPerFrame();
  MessageCatcher messages(flow);
  const std::vector<double> fineOnly = Flatten(UpdateAt(flow, 2 * frameDt));

  // No coarse arrays: one warning per reset, and the fine field's result.
  flow->SetBlurAnnealTime(5.0);
  std::vector<double> fallback = Flatten(UpdateAt(flow, frameDt));
  fallback = Flatten(UpdateAt(flow, 2 * frameDt));
  EXPECT_TRUE(messages.Errors.empty());
  ASSERT_EQ(messages.Warnings.size(), 1u);
  EXPECT_NE(messages.Warnings[0].find("CoarseBlurSigma"), std::string::npos) << messages.Warnings[0];
  EXPECT_EQ(fallback, fineOnly);

  // With them: no warning, and the early frames follow the coarse field.
  field->SetCoarseBlurSigma(9.0);
  const std::vector<double> annealed = Flatten(UpdateAt(flow, 2 * frameDt));
  EXPECT_TRUE(messages.Errors.empty());
  EXPECT_EQ(messages.Warnings.size(), 1u);
  EXPECT_NE(annealed, fineOnly);
}
