// Foams through Bubble Flow (vtkBubbleFlowFilter): a film network from Foam
// Seed relaxes to Plateau's 120 degrees with exact areas; both OutputModes
// round-trip through VTK's XML writers and the Films output is read back as
// a network; separate bubbles driven into each other merge into a shared
// wall and never overlap; bad networks give errors.
#include "vtkBubbleFlowFilter.h"
#include "vtkFoamSeedSource.h"
#include "vtkImageToDriverField.h"

#include "FoamNetwork.h"
#include "PipelineTestUtilities.h"
#include "vtkFoamNetworkConversion.h"

#include "vtkAppendPolyData.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkRegularPolygonSource.h"
#include "vtkXMLPolyDataReader.h"
#include "vtkXMLPolyDataWriter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <string>

namespace
{
using bubbleflow_test::MessageCatcher;
using bubbleflow_test::WriteAndRead;
constexpr double Pi = 3.14159265358979323846;

/// Unit tangent at p0 of the circle through p0, p1, p2 (pointing toward
/// p1): exact on a circular arc, so neither the edge length nor the arc's
/// turning between the points biases the junction angle.
void ArcTangent(bubbleflow::Vec2 p0, bubbleflow::Vec2 p1, bubbleflow::Vec2 p2, double& tx, double& ty)
{
  const double ax = p1.x - p0.x, ay = p1.y - p0.y, bx = p2.x - p0.x, by = p2.y - p0.y;
  const double d = 2.0 * (ax * by - ay * bx);
  if (std::abs(d) < 1e-12 * (ax * ax + ay * ay + bx * bx + by * by))
  {
    tx = ax; // collinear: the straight film's direction
    ty = ay;
  }
  else
  {
    // Circle centre c relative to p0; the tangent is perpendicular to c.
    const double a2 = ax * ax + ay * ay, b2 = bx * bx + by * by;
    const double cx = (by * a2 - ay * b2) / d, cy = (ax * b2 - bx * a2) / d;
    tx = -cy;
    ty = cx;
    if (tx * ax + ty * ay < 0.0)
    {
      tx = -tx;
      ty = -ty;
    }
  }
  const double n = std::hypot(tx, ty);
  tx /= n;
  ty /= n;
}

/// The worst deviation from 120 degrees over the junctions of a network,
/// from each film's arc through the junction and its 3rd and 6th vertices.
double WorstJunctionAngleError(const bubbleflow::FoamNetwork& net)
{
  const std::vector<int> degree = bubbleflow::JunctionDegrees(net);
  double worst = 0.0;
  for (std::size_t v = 0; v < net.X.size(); ++v)
  {
    if (degree[v] != 3)
    {
      continue;
    }
    std::vector<double> angles;
    for (const bubbleflow::FoamFilm& f : net.Films)
    {
      const std::size_t n = f.Points.size();
      if (n < 8 || f.Closed() || (f.Points.front() != v && f.Points.back() != v))
      {
        continue;
      }
      const bool front = f.Points.front() == v;
      const std::size_t i3 = front ? f.Points[3] : f.Points[n - 4];
      const std::size_t i6 = front ? f.Points[6] : f.Points[n - 7];
      double tx, ty;
      ArcTangent(net.X[v], net.X[i3], net.X[i6], tx, ty);
      angles.push_back(std::atan2(ty, tx));
    }
    if (angles.size() != 3)
    {
      return 180.0;
    }
    for (std::size_t a = 0; a < 3; ++a)
    {
      for (std::size_t b = a + 1; b < 3; ++b)
      {
        double d = std::abs(angles[a] - angles[b]);
        d = std::min(d, 2.0 * Pi - d);
        worst = std::max(worst, std::abs(d * 180.0 / Pi - 120.0));
      }
    }
  }
  return worst;
}

vtkSmartPointer<vtkPolyData> Disk(double cx, double cy, double r)
{
  vtkNew<vtkRegularPolygonSource> disk;
  disk->SetCenter(cx, cy, 0.0);
  disk->SetRadius(r);
  disk->SetNumberOfSides(static_cast<int>(2.0 * Pi * r / 0.75));
  disk->GeneratePolylineOff();
  disk->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(disk->GetOutput());
  return out;
}
} // namespace

// An unequal double bubble from Foam Seed relaxes through Bubble Flow:
// junctions at 120 degrees, the areas exact, junction degree 3, and the
// Films output read back as the same network.
TEST(FoamFlow, DoubleBubbleRelaxesAndRoundTrips)
{
  // Small bubbles and strong tension relax within the run: the slowest
  // shape mode of a bubble of radius R has omega^2 ~ 3 sigma / R^2.
  vtkNew<vtkFoamSeedSource> seed;
  seed->RemoveAllCenters();
  seed->AddCenter(50.0, 50.0);
  seed->AddCenter(64.0, 50.0);
  seed->RemoveAllRadii();
  seed->AddRadius(10.0);
  seed->AddRadius(7.5);
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(seed->GetOutputPort());
  flow->SetOutputMode(vtkBubbleFlowFilter::FILMS);
  flow->SetSurfaceTension(5.0);
  flow->SetAttenuation(1.0);
  flow->SetNumberOfFrames(60);
  MessageCatcher messages(flow);
  flow->UpdateTimeStep(0.0);
  ASSERT_TRUE(messages.Errors.empty()) << messages.All();
  bubbleflow::FoamNetwork start;
  std::string error;
  ASSERT_TRUE(bubbleflow::NetworkFromPolyData(flow->GetOutput(), start, error)) << error;
  const std::vector<double> a0 = bubbleflow::RegionAreas(start);
  ASSERT_EQ(a0.size(), 2u);

  flow->UpdateTimeStep(1e30);
  vtkPolyData* films = flow->GetOutput();
  ASSERT_NE(films->GetCellData()->GetArray("Regions"), nullptr);
  ASSERT_NE(films->GetPointData()->GetArray("JunctionDegree"), nullptr);
  ASSERT_NE(films->GetPointData()->GetArray("Curvature"), nullptr);
  ASSERT_NE(films->GetFieldData()->GetArray("SimulationTime"), nullptr);
  vtkSmartPointer<vtkPolyData> back = WriteAndRead(films, "foam_flow_films");
  bubbleflow::FoamNetwork net;
  ASSERT_TRUE(bubbleflow::NetworkFromPolyData(back, net, error)) << error;
  EXPECT_EQ(net.Films.size(), 3u);
  EXPECT_EQ(bubbleflow::JunctionDegrees(net).size(), net.X.size());
  const std::vector<double> a1 = bubbleflow::RegionAreas(net);
  for (std::size_t k = 0; k < 2; ++k)
  {
    EXPECT_NEAR(a1[k], a0[k], 1e-9 * a0[k]) << "bubble " << k;
  }
  const double angleError = WorstJunctionAngleError(net);
  std::cout << "worst junction angle error " << angleError << " degrees" << std::endl;
  EXPECT_LT(angleError, 1.0);

  // The Bubbles output of the same frame: one closed loop per bubble.
  flow->SetOutputMode(vtkBubbleFlowFilter::BUBBLES);
  flow->UpdateTimeStep(1e30);
  vtkSmartPointer<vtkPolyData> bubbles = WriteAndRead(flow->GetOutput(), "foam_flow_bubbles");
  ASSERT_EQ(bubbles->GetNumberOfLines(), 2);
  vtkDataArray* area = bubbles->GetCellData()->GetArray("Area");
  vtkDataArray* target = bubbles->GetCellData()->GetArray("TargetArea");
  ASSERT_NE(area, nullptr);
  ASSERT_NE(target, nullptr);
  ASSERT_NE(bubbles->GetCellData()->GetArray("BubbleId"), nullptr);
  for (vtkIdType k = 0; k < 2; ++k)
  {
    EXPECT_NEAR(area->GetComponent(k, 0), target->GetComponent(k, 0), 1e-9 * target->GetComponent(k, 0));
  }

  // The Films output feeds Bubble Flow again as a network.
  vtkNew<vtkBubbleFlowFilter> again;
  again->SetInputData(back);
  again->SetNumberOfFrames(2);
  MessageCatcher againMessages(again);
  again->UpdateTimeStep(1e30);
  EXPECT_TRUE(againMessages.Errors.empty()) << againMessages.All();
  EXPECT_EQ(again->GetOutput()->GetNumberOfLines(), 2);
}

// Two separate bubbles on one target that covers both and the gap between:
// each grows to its share of the target's area, they press together and
// merge into one wall (two triple junctions), and never overlap: the union
// of the two bubbles has the sum of their areas.
TEST(FoamFlow, BubblesDrivenTogetherShareAWall)
{
  auto target = bubbleflow_test::TargetImage(160, [](double i, double j) {
    return std::hypot(i - 58.0, j - 80.0) < 34.0 || std::hypot(i - 102.0, j - 80.0) < 34.0;
  });
  vtkNew<vtkImageToDriverField> field;
  field->SetInputData(target);
  vtkNew<vtkAppendPolyData> seeds;
  seeds->AddInputData(Disk(52.0, 80.0, 16.0));
  seeds->AddInputData(Disk(108.0, 80.0, 16.0));
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(0, seeds->GetOutputPort());
  flow->SetInputConnection(1, field->GetOutputPort());
  flow->SetOutputMode(vtkBubbleFlowFilter::FILMS);
  flow->SetNumberOfFrames(60);
  MessageCatcher messages(flow);
  flow->UpdateTimeStep(1e30);
  ASSERT_TRUE(messages.Errors.empty()) << messages.All();
  bubbleflow::FoamNetwork net;
  std::string error;
  ASSERT_TRUE(bubbleflow::NetworkFromPolyData(flow->GetOutput(), net, error)) << error;
  int walls = 0;
  for (const bubbleflow::FoamFilm& f : net.Films)
  {
    walls += (f.Left >= 0 && f.Right >= 0) ? 1 : 0;
  }
  EXPECT_EQ(walls, 1) << "the bubbles should share one wall";
  int junctions = 0;
  for (int d : bubbleflow::JunctionDegrees(net))
  {
    junctions += d == 3 ? 1 : 0;
  }
  EXPECT_EQ(junctions, 2);
  // No overlap: ValidateNetwork (which NetworkFromPolyData ran) refuses
  // crossing films; and the areas add up to the target's.
  const std::vector<double> areas = bubbleflow::RegionAreas(net);
  ASSERT_EQ(areas.size(), 2u);
  const double total = target->GetFieldData()->GetArray("TargetArea")->GetComponent(0, 0);
  EXPECT_NEAR(areas[0] + areas[1], total, 1e-9 * total);
  EXPECT_NEAR(areas[0], areas[1], 1e-6 * total);
}

// Networks that cannot be foams are refused by Bubble Flow with the reason.
TEST(FoamFlow, BadNetworksAreRefused)
{
  vtkNew<vtkFoamSeedSource> seed;
  seed->Update();
  struct Case
  {
    const char* What;
    std::function<void(vtkPolyData*)> Break;
    const char* Says;
  };
  const Case cases[] = {
    { "a Regions array of one component",
      [](vtkPolyData* pd) {
        vtkNew<vtkIntArray> r;
        r->SetName("Regions");
        r->SetNumberOfTuples(pd->GetNumberOfCells());
        r->Fill(0);
        pd->GetCellData()->RemoveArray("Regions");
        pd->GetCellData()->AddArray(r);
      },
      "Regions" },
    { "a region id beyond the bubbles",
      [](vtkPolyData* pd) {
        vtkDataArray* r = pd->GetCellData()->GetArray("Regions");
        r->SetComponent(0, 0, 7.0);
      },
      "region" },
    { "a wall's regions swapped (boundaries that do not close)",
      [](vtkPolyData* pd) {
        vtkDataArray* r = pd->GetCellData()->GetArray("Regions");
        for (vtkIdType c = 0; c < r->GetNumberOfTuples(); ++c)
        {
          if (r->GetComponent(c, 0) >= 0 && r->GetComponent(c, 1) >= 0)
          {
            const double a = r->GetComponent(c, 0);
            r->SetComponent(c, 0, r->GetComponent(c, 1));
            r->SetComponent(c, 1, a);
          }
        }
      },
      "" },
    { "a NaN point",
      [](vtkPolyData* pd) { pd->GetPoints()->SetPoint(3, std::nan(""), 0.0, 0.0); },
      "" },
  };
  for (const Case& c : cases)
  {
    vtkNew<vtkPolyData> bad;
    bad->DeepCopy(seed->GetOutput());
    c.Break(bad);
    vtkNew<vtkBubbleFlowFilter> flow;
    flow->SetInputData(bad);
    MessageCatcher messages(flow);
    flow->UpdateTimeStep(0.0);
    EXPECT_FALSE(messages.Errors.empty()) << c.What;
    EXPECT_TRUE(messages.ErrorContains(c.Says)) << c.What << ": " << messages.All();
    EXPECT_EQ(flow->GetOutput()->GetNumberOfPoints(), 0) << c.What;
  }
}
