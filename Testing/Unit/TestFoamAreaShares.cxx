// FoamSolver under a target that changes in time (issue 20 section 2): each
// bubble follows its share of the target's area, ramped from its own area at
// t = 0 and through every jump over AreaRampTime exactly as
// BubbleSolver::AddLoopFollowingTarget ramps one bubble, and the pressure
// solve keeps every area on that moving target (1e-9 relative).
#include "BubbleSolver.h"
#include "FoamSolver.h"
#include "FoamTestNetworks.h"
#include "TargetField.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace
{
using bubbleflow::FoamSolver;
using bubbleflow::Vec2;

/// A target with no field (no drive) whose area jumps from A0 to A1 at JumpAt.
class JumpingArea : public bubbleflow::TargetFieldProvider
{
public:
  double A0 = 0.0, A1 = 0.0, JumpAt = 5.0;
  bool FrameAt(double t, bubbleflow::TargetFrame& frame) const override
  {
    frame = bubbleflow::TargetFrame();
    frame.Area = this->AreaAt(t);
    return true;
  }
  bool NeedsField(double, double, double, double&) const override { return false; }
  double AreaAt(double t) const override { return t < this->JumpAt ? this->A0 : this->A1; }
  void AreaJumps(double t0, double t1, std::vector<std::pair<double, double>>& out) const override
  {
    if (this->JumpAt > t0 && this->JumpAt <= t1)
    {
      out.emplace_back(this->JumpAt, this->A1 - this->A0);
    }
  }
  const bubbleflow::Grid2D* ReferenceGrid() const override { return nullptr; }
};

/// The smoothstep ramp of SolverParameters::AreaRampTime.
double Smooth(double s)
{
  s = std::min(1.0, std::max(0.0, s));
  return s * s * (3.0 - 2.0 * s);
}
} // namespace

TEST(FoamAreaShares, EachBubbleFollowsItsShareRampedThroughAJump)
{
  const bubbleflow::FoamNetwork net = bubbleflow::foamtest::DoubleBubble(1.0, 1.3, 0.6, 0.05);
  bubbleflow::SolverParameters p;
  p.DrivingStrength = 0.0;
  p.AreaRampTime = 2.0;
  p.TimeStep = 0.01;
  FoamSolver foam;
  foam.SetParameters(p);
  std::string error;
  ASSERT_TRUE(foam.SetNetwork(net, error)) << error;
  const double start0 = foam.TargetAreaAt(0, 0.0), start1 = foam.TargetAreaAt(1, 0.0);
  JumpingArea target;
  target.A0 = 1.5 * (start0 + start1);
  target.A1 = 0.8 * target.A0;
  target.JumpAt = 3.0;
  const std::vector<double> shares = { 0.3, 0.7 };
  ASSERT_TRUE(foam.SetAreaShares(shares, error)) << error;
  foam.SetTarget(&target);
  const double starts[2] = { start0, start1 };
  for (int r = 0; r < 2; ++r)
  {
    // from its own area at t = 0, half-way at T / 2, its share at T; the
    // jump at 3 reached along the same ramp
    EXPECT_NEAR(foam.TargetAreaAt(r, 0.0), starts[r], 1e-12 * starts[r]);
    const double half = starts[r] + (shares[r] * target.A0 - starts[r]) * Smooth(0.5);
    EXPECT_NEAR(foam.TargetAreaAt(r, 1.0), half, 1e-12 * half);
    EXPECT_NEAR(foam.TargetAreaAt(r, 2.5), shares[r] * target.A0, 1e-12 * target.A0);
    const double midJump = shares[r] * (target.A0 + (target.A1 - target.A0) * Smooth(0.5));
    EXPECT_NEAR(foam.TargetAreaAt(r, 4.0), midJump, 1e-12 * target.A0);
    EXPECT_NEAR(foam.TargetAreaAt(r, 6.0), shares[r] * target.A1, 1e-12 * target.A0);
  }
  // the flow keeps each area on its moving target
  double worst = 0.0;
  for (int s = 0; s < 600; ++s)
  {
    ASSERT_EQ(foam.Step(), FoamSolver::Status::Ok) << foam.LastError();
    const std::vector<double> areas = bubbleflow::RegionAreas(foam.Network());
    for (int r = 0; r < 2; ++r)
    {
      worst = std::max(worst, std::abs(areas[r] / foam.CurrentTargetArea(r) - 1.0));
    }
  }
  EXPECT_LE(worst, 1e-9);
  // a copy (a snapshot) keeps the shares
  FoamSolver copy = foam;
  EXPECT_EQ(copy.AreaShares(), shares);
  // without the target the network's own TargetArea again
  foam.SetTarget(nullptr);
  EXPECT_DOUBLE_EQ(foam.TargetAreaAt(0, 100.0), net.TargetArea[0]);
}

TEST(FoamAreaShares, BadSharesAreRefusedWithAReason)
{
  FoamSolver foam;
  std::string error;
  ASSERT_TRUE(foam.SetNetwork(bubbleflow::foamtest::DoubleBubble(1.0, 1.0, 0.6, 0.05), error)) << error;
  EXPECT_FALSE(foam.SetAreaShares({ 1.0 }, error));
  EXPECT_NE(error.find("has 2 bubbles but 1 area shares"), std::string::npos) << error;
  for (double bad : { 0.0, -1.0, std::nan(""), HUGE_VAL })
  {
    error.clear();
    EXPECT_FALSE(foam.SetAreaShares({ 0.5, bad }, error)) << bad;
    EXPECT_NE(error.find("bubble 1 has area share"), std::string::npos) << error;
  }
  EXPECT_TRUE(foam.AreaShares().empty()) << "a refused call changes nothing";
  ASSERT_TRUE(foam.SetAreaShares({ 0.5, 0.5 }, error)) << error;
  ASSERT_TRUE(foam.SetNetwork(bubbleflow::foamtest::DoubleBubble(1.0, 1.0, 0.6, 0.05), error)) << error;
  EXPECT_TRUE(foam.AreaShares().empty()) << "SetNetwork clears the shares";
}
