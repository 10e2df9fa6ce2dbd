// 3D foams through the pipeline (issue 18): Foam Seed with Dimension 3 makes
// a double bubble of triangle films with Regions; Bubble Flow relaxes it
// with exact volumes in both OutputModes; both round-trip through VTK's XML
// writer (Binary) and the Films output read back continues the run; a 3D
// field drives the outer films; bad foams and bad seeds give errors.
#include "vtkBubbleFlowFilter.h"
#include "vtkFoamSeedSource.h"
#include "vtkImageToDriverField.h"

#include "PipelineTestUtilities.h"
#include "SurfaceMesh.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkXMLPolyDataReader.h"
#include "vtkXMLPolyDataWriter.h"
#include "vtkAppendPolyData.h"
#include "vtkSphereSource.h"
#include "vtkTriangleFilter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

using bubbleflow_test::MessageCatcher;
using bubbleflow_test::WriteAndRead;

namespace
{
constexpr double Pi = 3.14159265358979323846;

std::vector<double> FieldValues(vtkDataObject* d, const char* name)
{
  std::vector<double> v;
  vtkDataArray* a = d->GetFieldData()->GetArray(name);
  for (vtkIdType i = 0; a && i < a->GetNumberOfTuples(); ++i)
  {
    v.push_back(a->GetComponent(i, 0));
  }
  return v;
}

/// A standard double bubble of radii 20 and 15 (world units), EdgeLength 2.5.
void UnequalDoubleBubble(vtkFoamSeedSource* seed)
{
  seed->SetDimension(vtkFoamSeedSource::DIMENSION_3D);
  seed->RemoveAllCenters();
  seed->RemoveAllRadii();
  seed->AddCenter(0.0, 0.0, 0.0);
  seed->AddCenter(24.0, 0.0, 0.0);
  seed->AddRadius(20.0);
  seed->AddRadius(15.0);
  seed->SetEdgeLength(2.5);
}

/// The lens-cut volume of ball 1 (radius r1 at the origin) in the power
/// diagram with ball 2 (r2 at distance d): a ball minus the cap beyond the radical plane.
double CutBallVolume(double r1, double r2, double d)
{
  const double x = (d * d + r1 * r1 - r2 * r2) / (2.0 * d); // radical plane
  const double h = r1 - x;                                  // cap height
  return 4.0 / 3.0 * Pi * r1 * r1 * r1 - Pi * h * h * (3.0 * r1 - h) / 3.0;
}
} // namespace

TEST(FoamFlow3D, FoamSeedMakesADoubleBubbleOfFilms)
{
  vtkNew<vtkFoamSeedSource> seed;
  UnequalDoubleBubble(seed);
  MessageCatcher messages(seed);
  seed->Update();
  ASSERT_TRUE(messages.Errors.empty()) << messages.All();
  vtkPolyData* out = seed->GetOutput();
  vtkDataArray* regions = out->GetCellData()->GetArray("Regions");
  ASSERT_NE(regions, nullptr);
  EXPECT_EQ(regions->GetNumberOfComponents(), 2);
  std::set<std::pair<int, int>> pairs;
  for (vtkIdType c = 0; c < regions->GetNumberOfTuples(); ++c)
  {
    pairs.insert({ int(regions->GetComponent(c, 0)), int(regions->GetComponent(c, 1)) });
  }
  EXPECT_EQ(pairs, (std::set<std::pair<int, int>>{ { 0, -1 }, { 1, -1 }, { 0, 1 } }));
  vtkDataArray* junction = out->GetPointData()->GetArray("JunctionDegree");
  ASSERT_NE(junction, nullptr);
  double range[2];
  junction->GetRange(range);
  EXPECT_EQ(range[0], 1.0);
  EXPECT_EQ(range[1], 3.0); // a border circle, no corner
  const std::vector<double> volume = FieldValues(out, "Volume");
  const std::vector<double> target = FieldValues(out, "TargetVolume");
  ASSERT_EQ(volume.size(), 2u);
  ASSERT_EQ(target.size(), 2u);
  // The seed's own volumes: the power-diagram cells of the two balls,
  // within the meshing's error at EdgeLength 2.5 (1 % of the volumes).
  EXPECT_NEAR(volume[0], CutBallVolume(20, 15, 24), 0.01 * volume[0]);
  EXPECT_NEAR(volume[1], CutBallVolume(15, 20, 24), 0.01 * volume[1]);
  EXPECT_EQ(volume, target);

  seed->SetOutputModeToBubbles();
  seed->Update();
  vtkDataArray* bubbleId = seed->GetOutput()->GetCellData()->GetArray("BubbleId");
  ASSERT_NE(bubbleId, nullptr);
  double ids[2];
  bubbleId->GetRange(ids);
  EXPECT_EQ(ids[0], 0.0);
  EXPECT_EQ(ids[1], 1.0);
}

TEST(FoamFlow3D, BubbleFlowRelaxesWithExactVolumesInBothModes)
{
  vtkNew<vtkFoamSeedSource> seed;
  UnequalDoubleBubble(seed);
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(seed->GetOutputPort());
  flow->SetNumberOfFrames(10);
  MessageCatcher messages(flow);
  for (int mode : { vtkBubbleFlowFilter::FILMS, vtkBubbleFlowFilter::BUBBLES })
  {
    flow->SetOutputMode(mode);
    flow->UpdateTimeStep(1e9); // the last frame
    ASSERT_TRUE(messages.Errors.empty()) << messages.All();
    vtkPolyData* out = flow->GetOutput();
    const std::vector<double> volume = FieldValues(out, "Volume");
    const std::vector<double> target = FieldValues(out, "TargetVolume");
    const std::vector<double> pressure = FieldValues(out, "Pressure");
    ASSERT_EQ(volume.size(), 2u);
    ASSERT_EQ(pressure.size(), 2u);
    for (int b = 0; b < 2; ++b)
    {
      EXPECT_NEAR(volume[b], target[b], 1e-9 * target[b]);
    }
    EXPECT_GT(pressure[1], pressure[0]) << "the smaller bubble has the higher pressure";
    EXPECT_GT(FieldValues(out, "StepCount").at(0), 0.0);
    for (const char* name : { "Velocity", "Curvature", "DrivingForce", "JunctionDegree" })
    {
      EXPECT_NE(out->GetPointData()->GetArray(name), nullptr) << name;
    }
    if (mode == vtkBubbleFlowFilter::FILMS)
    {
      EXPECT_NE(out->GetCellData()->GetArray("Regions"), nullptr);
    }
    else
    {
      // Two closed surfaces, the wall in both.
      bubbleflow::SurfaceMesh mesh;
      for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
      {
        double x[3];
        out->GetPoint(i, x);
        mesh.X.push_back({ x[0], x[1], x[2] });
      }
      vtkDataArray* id = out->GetCellData()->GetArray("BubbleId");
      ASSERT_NE(id, nullptr);
      vtkIdType npts;
      const vtkIdType* pts;
      vtkCellArray* polys = out->GetPolys();
      vtkIdType cell = 0;
      for (polys->InitTraversal(); polys->GetNextCell(npts, pts); ++cell)
      {
        mesh.Triangles.push_back({ std::size_t(pts[0]), std::size_t(pts[1]), std::size_t(pts[2]) });
        mesh.Component.push_back(int(id->GetComponent(cell, 0)));
      }
      const std::vector<double> v = bubbleflow::ComponentVolumes(mesh);
      ASSERT_EQ(v.size(), 2u);
      EXPECT_NEAR(v[0], target[0], 1e-9 * target[0]);
      EXPECT_NEAR(v[1], target[1], 1e-9 * target[1]);
    }
  }
}

TEST(FoamFlow3D, XmlRoundTripAndFilmsReadBackContinue)
{
  vtkNew<vtkFoamSeedSource> seed;
  UnequalDoubleBubble(seed);
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(seed->GetOutputPort());
  flow->SetNumberOfFrames(4);
  flow->SetOutputMode(vtkBubbleFlowFilter::FILMS);
  flow->UpdateTimeStep(1e9);
  vtkPolyData* films = flow->GetOutput();
  auto back = WriteAndRead(films, "FoamFlow3D_films");
  EXPECT_EQ(back->GetNumberOfPoints(), films->GetNumberOfPoints());
  EXPECT_EQ(back->GetNumberOfPolys(), films->GetNumberOfPolys());
  ASSERT_NE(back->GetCellData()->GetArray("Regions"), nullptr);
  EXPECT_EQ(FieldValues(back, "Volume"), FieldValues(films, "Volume"));
  EXPECT_EQ(FieldValues(back, "TargetVolume"), FieldValues(films, "TargetVolume"));

  flow->SetOutputMode(vtkBubbleFlowFilter::BUBBLES);
  flow->UpdateTimeStep(1e9);
  auto bubbles = WriteAndRead(flow->GetOutput(), "FoamFlow3D_bubbles");
  EXPECT_EQ(bubbles->GetNumberOfPolys(), flow->GetOutput()->GetNumberOfPolys());
  ASSERT_NE(bubbles->GetCellData()->GetArray("BubbleId"), nullptr);

  // The Films file as the input of a new run: the same bubbles, their
  // target volumes kept, the run goes on.
  vtkNew<vtkBubbleFlowFilter> again;
  again->SetInputData(back);
  again->SetNumberOfFrames(2);
  again->SetOutputMode(vtkBubbleFlowFilter::FILMS);
  MessageCatcher messages(again);
  again->UpdateTimeStep(1e9);
  ASSERT_TRUE(messages.Errors.empty()) << messages.All();
  const std::vector<double> target = FieldValues(back, "TargetVolume");
  const std::vector<double> volume = FieldValues(again->GetOutput(), "Volume");
  ASSERT_EQ(volume.size(), 2u);
  EXPECT_NEAR(volume[0], target[0], 1e-9 * target[0]);
  EXPECT_NEAR(volume[1], target[1], 1e-9 * target[1]);
}

TEST(FoamFlow3D, BadFoamsAndSeedsAreRefused)
{
  {
    // A foam with a hole: one triangle of the seed removed.
    vtkNew<vtkFoamSeedSource> seed;
    UnequalDoubleBubble(seed);
    seed->Update();
    vtkPolyData* closed = seed->GetOutput();
    vtkNew<vtkPolyData> open;
    open->SetPoints(closed->GetPoints());
    vtkNew<vtkCellArray> polys;
    vtkNew<vtkIntArray> regions;
    regions->SetName("Regions");
    regions->SetNumberOfComponents(2);
    vtkDataArray* all = closed->GetCellData()->GetArray("Regions");
    for (vtkIdType c = 1; c < closed->GetNumberOfCells(); ++c)
    {
      vtkIdType npts;
      const vtkIdType* pts;
      closed->GetCellPoints(c, npts, pts);
      polys->InsertNextCell(npts, pts);
      regions->InsertNextTuple(all->GetTuple(c));
    }
    open->SetPolys(polys);
    open->GetCellData()->AddArray(regions);
    vtkNew<vtkBubbleFlowFilter> flow;
    flow->SetInputData(open);
    MessageCatcher messages(flow);
    flow->Update();
    EXPECT_TRUE(messages.ErrorContains("cannot be a 3D foam")) << messages.All();
    EXPECT_TRUE(messages.ErrorContains("not closed")) << messages.All();
  }
  {
    // Regions of the wrong shape: one component.
    vtkNew<vtkFoamSeedSource> seed;
    UnequalDoubleBubble(seed);
    seed->Update();
    vtkNew<vtkPolyData> one;
    one->DeepCopy(seed->GetOutput());
    vtkNew<vtkIntArray> regions;
    regions->SetName("Regions");
    regions->SetNumberOfTuples(one->GetNumberOfCells());
    regions->Fill(0);
    one->GetCellData()->RemoveArray("Regions");
    one->GetCellData()->AddArray(regions);
    vtkNew<vtkBubbleFlowFilter> flow;
    flow->SetInputData(one);
    MessageCatcher messages(flow);
    flow->Update();
    EXPECT_TRUE(messages.ErrorContains("has 1 components; a 3D foam needs two")) << messages.All();
  }
  {
    vtkNew<vtkFoamSeedSource> seed;
    UnequalDoubleBubble(seed);
    seed->AddRadius(3.0);
    MessageCatcher messages(seed);
    seed->Update();
    EXPECT_TRUE(messages.ErrorContains("radi")) << messages.All();
  }
  {
    vtkNew<vtkFoamSeedSource> seed;
    UnequalDoubleBubble(seed);
    seed->AddTargetArea(1.0);
    MessageCatcher messages(seed);
    seed->Update();
    EXPECT_TRUE(messages.ErrorContains("target volumes")) << messages.All();
  }
}

// Two separate 3D bubbles (no Regions: today's isolated surfaces) grow
// into a target of two overlapping balls: they run as surfaces until they
// touch, then as a foam, their touching films merged into one wall; the
// volumes reach the target's share exactly and nothing crosses.
TEST(FoamFlow3D, SeparateBubblesThatTouchBecomeAFoam)
{
  const int n = 49;
  const double h = 0.1;
  const double c0[3] = { 1.6, 2.4, 2.4 }, c1[3] = { 3.2, 2.4, 2.4 };
  vtkNew<vtkImageData> target;
  target->SetDimensions(n, n, n);
  target->SetSpacing(h, h, h);
  vtkNew<vtkUnsignedCharArray> mask;
  mask->SetName("TargetMask");
  mask->SetNumberOfTuples(static_cast<vtkIdType>(n) * n * n);
  vtkIdType id = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        auto in = [&](const double* c) {
          const double dx = i * h - c[0], dy = j * h - c[1], dz = k * h - c[2];
          return dx * dx + dy * dy + dz * dz < 1.0;
        };
        mask->SetValue(id++, in(c0) || in(c1) ? 1 : 0);
      }
  target->GetPointData()->AddArray(mask);
  target->GetPointData()->SetActiveScalars("TargetMask");
  vtkNew<vtkImageToDriverField> field;
  field->SetInputData(target);

  vtkNew<vtkAppendPolyData> both;
  for (const double* c : { c0, c1 })
  {
    vtkNew<vtkSphereSource> sphere;
    sphere->SetCenter(c[0], c[1], c[2]);
    sphere->SetRadius(0.6);
    sphere->SetThetaResolution(24);
    sphere->SetPhiResolution(16);
    vtkNew<vtkTriangleFilter> triangles;
    triangles->SetInputConnection(sphere->GetOutputPort());
    both->AddInputConnection(triangles->GetOutputPort());
  }
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(0, both->GetOutputPort());
  flow->SetInputConnection(1, field->GetOutputPort());
  flow->SetOutputMode(vtkBubbleFlowFilter::FILMS);
  flow->SetNumberOfFrames(30);
  MessageCatcher messages(flow);
  flow->UpdateTimeStep(0.0);
  ASSERT_TRUE(messages.Errors.empty()) << messages.All();
  EXPECT_EQ(flow->GetOutput()->GetCellData()->GetArray("Regions"), nullptr) << "separate surfaces at first";
  EXPECT_NE(flow->GetOutput()->GetCellData()->GetArray("BubbleId"), nullptr);
  flow->UpdateTimeStep(1e9);
  ASSERT_TRUE(messages.Errors.empty()) << messages.All();
  vtkPolyData* out = flow->GetOutput();
  vtkDataArray* regions = out->GetCellData()->GetArray("Regions");
  ASSERT_NE(regions, nullptr) << "the bubbles touched and became a foam";
  std::set<std::pair<int, int>> pairs;
  for (vtkIdType c = 0; c < regions->GetNumberOfTuples(); ++c)
  {
    pairs.insert({ int(regions->GetComponent(c, 0)), int(regions->GetComponent(c, 1)) });
  }
  EXPECT_EQ(pairs, (std::set<std::pair<int, int>>{ { 0, -1 }, { 1, -1 }, { 0, 1 } }));
  const std::vector<double> volume = FieldValues(out, "Volume");
  const std::vector<double> goal = FieldValues(out, "TargetVolume");
  ASSERT_EQ(volume.size(), 2u);
  for (int b = 0; b < 2; ++b)
  {
    EXPECT_NEAR(volume[b], goal[b], 1e-9 * goal[b]);
  }
  // The two shares add up to the target's volume (the field's TargetVolume).
  field->Update();
  const std::vector<double> whole = FieldValues(field->GetOutput(), "TargetVolume");
  ASSERT_EQ(whole.size(), 1u);
  EXPECT_NEAR(goal[0] + goal[1], whole[0], 1e-9 * whole[0]);
  // The wall sits between the two balls' centres, across the x axis.
  double lo = 1e300, hi = -1e300;
  for (vtkIdType c = 0; c < regions->GetNumberOfTuples(); ++c)
  {
    if (regions->GetComponent(c, 0) >= 0 && regions->GetComponent(c, 1) >= 0)
    {
      double b[6];
      out->GetCellBounds(c, b);
      lo = std::min(lo, b[0]);
      hi = std::max(hi, b[1]);
    }
  }
  EXPECT_GT(lo, c0[0]);
  EXPECT_LT(hi, c1[0]);
  std::printf("two bubbles became a foam: %lld points, wall between x = %.3f and %.3f\n",
    static_cast<long long>(out->GetNumberOfPoints()), lo, hi);
}
