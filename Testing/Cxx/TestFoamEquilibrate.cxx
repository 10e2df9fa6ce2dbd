// Equilibrate through the user's path: Foam Seed with two disks (radii 40
// and 28 px) -> Bubble Flow without a DriverField. With Equilibrate on, the
// last frame meets Plateau's 120 degrees within 0.01 deg at both junctions
// with the areas exact, and the foam is at rest (the last frames are one
// state); with the defaults (the physical flow, Attenuation 4) the same
// foam is still far off at the same frame. Equilibrate on a single loop
// warns and runs the flow.
#include "vtkBubbleFlowFilter.h"
#include "vtkFoamSeedSource.h"

#include "../Unit/FoamTestMeasures.h"
#include "FoamNetwork.h"
#include "PipelineTestUtilities.h"
#include "vtkFoamNetworkConversion.h"

#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkRegularPolygonSource.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

namespace
{
using bubbleflow_test::MessageCatcher;

/// The Films output of `flow` at time t as a network.
bubbleflow::FoamNetwork NetworkAt(vtkBubbleFlowFilter* flow, double t)
{
  flow->UpdateTimeStep(t);
  bubbleflow::FoamNetwork net;
  std::string error;
  EXPECT_TRUE(bubbleflow::NetworkFromPolyData(flow->GetOutput(), net, error)) << error;
  return net;
}
} // namespace

TEST(FoamEquilibrate, UnequalDoubleBubbleFromFoamSeedComesToRestAt120Degrees)
{
  vtkNew<vtkFoamSeedSource> seed;
  seed->RemoveAllCenters();
  seed->AddCenter(100.0, 128.0);
  seed->AddCenter(150.0, 128.0);
  seed->RemoveAllRadii();
  seed->AddRadius(40.0);
  seed->AddRadius(28.0);
  seed->SetEdgeLength(0.3);

  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(seed->GetOutputPort());
  flow->SetOutputMode(vtkBubbleFlowFilter::FILMS);
  flow->EquilibrateOn();
  MessageCatcher messages(flow);
  const bubbleflow::FoamNetwork start = NetworkAt(flow, 0.0);
  ASSERT_TRUE(messages.Errors.empty()) << messages.All();
  ASSERT_EQ(start.RegionCount(), 2u);
  const double before = bubbleflow::foamtest::WorstPlateauError(start);
  const std::vector<double> a0 = bubbleflow::RegionAreas(start);

  // The last frame (60 frames of 10 steps with the defaults).
  const bubbleflow::FoamNetwork last = NetworkAt(flow, 1e30);
  EXPECT_TRUE(messages.Errors.empty()) << messages.All();
  EXPECT_TRUE(messages.Warnings.empty()) << messages.Warnings.front();
  int junctions = 0;
  const double after = bubbleflow::foamtest::WorstPlateauError(last, &junctions);
  const std::vector<double> a1 = bubbleflow::RegionAreas(last);
  std::cout << "Equilibrate through Bubble Flow: " << start.X.size() << " vertices, angle error " << before
            << " deg at frame 0, " << after << " deg at the last frame" << std::endl;
  EXPECT_EQ(junctions, 2);
  EXPECT_GT(before, 30.0);
  EXPECT_LT(after, 0.01);
  for (std::size_t k = 0; k < 2; ++k)
  {
    EXPECT_NEAR(a1[k], a0[k], 1e-9 * a0[k]) << "bubble " << k;
  }
  // At rest: frame 59 and frame 60 are the same state.
  const double frame = flow->GetStepsPerFrame() * flow->GetTimeStep();
  const bubbleflow::FoamNetwork previous = NetworkAt(flow, (flow->GetNumberOfFrames() - 1) * frame);
  ASSERT_EQ(previous.X.size(), last.X.size());
  double moved = 0.0;
  for (std::size_t i = 0; i < last.X.size(); ++i)
  {
    moved = std::max(moved, Norm(last.X[i] - previous.X[i]));
  }
  EXPECT_EQ(moved, 0.0);

  // The physical flow with the defaults is still far from Plateau's law
  // at the same frame (issue 21).
  flow->EquilibrateOff();
  const double physical = bubbleflow::foamtest::WorstPlateauError(NetworkAt(flow, 1e30));
  std::cout << "the defaults without Equilibrate: " << physical << " deg at the last frame" << std::endl;
  EXPECT_GT(physical, 10.0 * after);
}

TEST(FoamEquilibrate, ASingleLoopWarnsAndFlows)
{
  vtkNew<vtkRegularPolygonSource> disk;
  disk->SetCenter(50.0, 50.0, 0.0);
  disk->SetRadius(20.0);
  disk->SetNumberOfSides(160);
  disk->GeneratePolylineOff();
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(disk->GetOutputPort());
  flow->EquilibrateOn();
  flow->SetNumberOfFrames(2);
  MessageCatcher messages(flow);
  flow->UpdateTimeStep(1e30);
  EXPECT_TRUE(messages.Errors.empty()) << messages.All();
  ASSERT_EQ(messages.Warnings.size(), 1u);
  EXPECT_NE(messages.Warnings[0].find("Equilibrate"), std::string::npos) << messages.Warnings[0];
  EXPECT_EQ(flow->GetOutput()->GetNumberOfLines(), 1);
}
