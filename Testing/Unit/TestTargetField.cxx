// "The field at time t" (TargetField.h) and the simulation over frames
// (FlowSimulation.h): time grids, Hold and Linear keyframes, ramped areas,
// a still field moved rigidly, the measured target velocity, the field
// cache, and order independence with fields loaded lazily.
#include "FlowSimulation.h"
#include "TargetField.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

using namespace bubbleflow;

namespace
{
constexpr double Pi = 3.14159265358979323846;

/// The exact signed distance of a disk on an n x n grid (spacing 1) with
/// TargetArea pi r^2.
std::shared_ptr<FieldArrays> DiskField(int n, double cx, double cy, double r)
{
  auto f = std::make_shared<FieldArrays>();
  f->Grid.nx = n;
  f->Grid.ny = n;
  f->SignedDistance.resize(f->Grid.Size());
  for (int j = 0; j < n; ++j)
  {
    for (int i = 0; i < n; ++i)
    {
      f->SignedDistance[static_cast<std::size_t>(j) * n + i] = static_cast<float>(std::hypot(i - cx, j - cy) - r);
    }
  }
  f->TargetArea = Pi * r * r;
  return f;
}

std::vector<Vec2> Circle(double cx, double cy, double r, int n)
{
  std::vector<Vec2> x(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
  {
    x[static_cast<std::size_t>(i)] = { cx + r * std::cos(2 * Pi * i / n), cy + r * std::sin(2 * Pi * i / n) };
  }
  return x;
}
} // namespace

TEST(TargetField, TimeGrids)
{
  const TimeGrid list = TimeGrid::List({ 3.0, 1.0, 2.0, 2.0, std::nan("") });
  ASSERT_EQ(list.Size(), 3u);
  EXPECT_EQ(list.At(0), 1.0);
  EXPECT_EQ(list.Floor(0.5), 0u);
  EXPECT_EQ(list.Floor(2.0 - 1e-12), 1u); // within the tolerance: at 2
  EXPECT_EQ(list.Floor(2.9), 1u);
  EXPECT_EQ(list.Floor(7.0), 2u);
  std::size_t k = 9;
  EXPECT_TRUE(list.Find(3.0, k));
  EXPECT_EQ(k, 2u);
  EXPECT_FALSE(list.Find(2.5, k));

  const TimeGrid regular = TimeGrid::Regular(0.0, 2.5, 1.0); // 0 1 2 2.5
  ASSERT_EQ(regular.Size(), 4u);
  EXPECT_EQ(regular.At(3), 2.5);
  EXPECT_EQ(regular.Floor(2.4), 2u);
  EXPECT_EQ(regular.Floor(2.5), 3u);
  EXPECT_EQ(regular.Floor(-1.0), 0u);
  EXPECT_TRUE(regular.Find(1.0, k));
  EXPECT_EQ(k, 1u);
  EXPECT_EQ(TimeGrid::Regular(0.0, 3.0, 0.1).Size(), 31u); // 30 steps of 0.1, not 29 + end
}

// Two keyframes (disks of radius 10 and 20): Hold takes the latest at or
// before t, Linear blends weights, areas and the distance itself; a
// missing field is asked for.
TEST(TargetField, HoldAndLinearFrames)
{
  for (auto mode : { KeyframedTargetField::Interpolation::Hold, KeyframedTargetField::Interpolation::Linear })
  {
    KeyframedTargetField target(TimeGrid::List({ 0.0, 10.0 }), mode, 1u << 30);
    double need = -1;
    ASSERT_TRUE(target.NeedsField(0, 1, 20, need));
    EXPECT_EQ(need, 0.0);
    target.Insert(0, DiskField(64, 32, 32, 10), 0, 1);
    const bool linear = mode == KeyframedTargetField::Interpolation::Linear;
    EXPECT_EQ(target.NeedsField(0, 1, 20, need), linear); // Linear needs the next one too
    TargetFrame frame;
    EXPECT_EQ(target.FrameAt(5, frame), !linear);
    target.Insert(1, DiskField(64, 32, 32, 20), 0, 1);
    EXPECT_FALSE(target.NeedsField(0, 30, 20, need));
    ASSERT_TRUE(target.FrameAt(2.5, frame));
    DriverFieldView::Sample s;
    ASSERT_TRUE(frame.Sample({ 32 + 15, 32 }, s, DriverFieldView::WantPhi));
    if (linear)
    {
      EXPECT_DOUBLE_EQ(frame.Weight, 0.25);
      EXPECT_DOUBLE_EQ(frame.Rate, 0.1);
      EXPECT_NEAR(s.Phi, 0.75 * 5 + 0.25 * -5, 1e-5);
      EXPECT_NEAR(frame.Area, Pi * (0.75 * 100 + 0.25 * 400), 1e-9);
    }
    else
    {
      EXPECT_EQ(frame.Weight, 0.0);
      EXPECT_NEAR(s.Phi, 5.0, 1e-5);
      EXPECT_NEAR(frame.Area, Pi * 100, 1e-9);
      EXPECT_FALSE(frame.HasVelocity());
    }
    ASSERT_TRUE(target.FrameAt(10.0, frame));
    EXPECT_NEAR(frame.Area, Pi * 400, 1e-9);
  }
}

// RampedArea: with one keyframe it is the solver's start ramp; a held jump
// is reached along its own smoothstep (superposed on the start's).
TEST(TargetField, RampedAreaReachesEveryChangeSmoothly)
{
  KeyframedTargetField one(TimeGrid::List({ 0.0 }), KeyframedTargetField::Interpolation::Hold, 1u << 30);
  one.Insert(0, DiskField(32, 16, 16, 5), 0, 0);
  const double a = Pi * 25, start = 10.0, T = 20.0;
  for (double t : { 0.0, 3.0, 10.0, 19.0, 20.0, 50.0 })
  {
    const double s = std::min(1.0, t / T);
    EXPECT_NEAR(one.RampedArea(t, start, T), start + (a - start) * s * s * (3 - 2 * s), 1e-12 * a) << t;
  }
  KeyframedTargetField two(TimeGrid::List({ 0.0, 30.0 }), KeyframedTargetField::Interpolation::Hold, 1u << 30);
  two.Insert(0, DiskField(32, 16, 16, 5), 0, 0);
  two.Insert(1, DiskField(32, 16, 16, 10), 0, 0);
  const double b = Pi * 100;
  EXPECT_NEAR(two.RampedArea(25.0, start, T), a, 1e-12 * b);
  EXPECT_NEAR(two.RampedArea(30.0, start, T), a, 1e-12 * b); // continuous at the jump
  EXPECT_NEAR(two.RampedArea(40.0, start, T), 0.5 * (a + b), 1e-12 * b);
  EXPECT_NEAR(two.RampedArea(60.0, start, T), b, 1e-12 * b);
  EXPECT_NEAR(two.RampedArea(30.0, start, 0.0), b, 1e-12 * b); // no ramp: at once
}

// A still disk moved by a rigid motion: the frame samples it where it has
// moved to, scaled distances, exact velocity, area times s^2.
TEST(TargetField, RigidFrameMovesTheStillField)
{
  RigidMotionTrack track;
  std::string error;
  ASSERT_TRUE(track.Set({ 0, 10 }, { { 0, 0 }, { 20, -10 } }, { 0, 1.0 }, { 1, 2 }, { 50, 50 },
    MotionInterpolation::Linear, error));
  RigidMotionTargetField target(DiskField(128, 60, 50, 8), 0.0, track);
  TargetFrame frame;
  ASSERT_TRUE(target.FrameAt(5.0, frame));
  const Pose p = track.At(5.0);
  const Vec2 c = track.Apply(p, { 60, 50 }); // where the disk's centre went
  const double r = 8 * p.Scale;
  for (double a = 0; a < 2 * Pi; a += 0.7)
  {
    const Vec2 x = c + Vec2{ (r + 3) * std::cos(a), (r + 3) * std::sin(a) };
    DriverFieldView::Sample s;
    ASSERT_TRUE(frame.Sample(x, s, DriverFieldView::WantPhi | DriverFieldView::WantPhiGradient));
    EXPECT_NEAR(s.Phi, 3.0, 0.02) << a;
    // the gradient of a bilinear interpolant of a distance: within 0.05
    EXPECT_NEAR(s.PhiGradient.x, std::cos(a), 0.05);
    EXPECT_NEAR(s.PhiGradient.y, std::sin(a), 0.05);
    const Vec2 u = frame.Velocity(x);
    const Vec2 v = track.VelocityAt(5.0, x);
    EXPECT_NEAR(u.x, v.x, 1e-12);
    EXPECT_NEAR(u.y, v.y, 1e-12);
  }
  EXPECT_NEAR(frame.Area, Pi * 64 * p.Scale * p.Scale, 1e-9);
  double need = 0;
  EXPECT_FALSE(target.NeedsField(0, 100, 20, need)); // nothing to load, ever
}

// The normal velocity measured from two keyframes of a translating disk
// (Linear): u = -(d phi / dt) grad phi / |grad phi|^2 = (u . n) n.
TEST(TargetField, MeasuredVelocityOfATranslatingField)
{
  KeyframedTargetField target(TimeGrid::List({ 0.0, 2.0 }), KeyframedTargetField::Interpolation::Linear, 1u << 30);
  target.Insert(0, DiskField(96, 40, 48, 15), 0, 2);
  target.Insert(1, DiskField(96, 42, 48, 15), 0, 2); // 1 px per time unit along x
  TargetFrame frame;
  ASSERT_TRUE(target.FrameAt(1.0, frame));
  ASSERT_TRUE(frame.HasVelocity());
  for (double a = 0; a < 2 * Pi; a += 0.5)
  {
    const Vec2 n{ std::cos(a), std::sin(a) };
    const Vec2 x = Vec2{ 41, 48 } + 15.0 * n;
    const Vec2 u = frame.Velocity(x);
    EXPECT_NEAR(u.x, n.x * n.x, 0.05) << a; // bilinear gradients: within 0.05
    EXPECT_NEAR(u.y, n.x * n.y, 0.05) << a;
  }
}

namespace
{
/// A disk moving along x at 1 px per time unit, one keyframe per time unit.
std::shared_ptr<FieldArrays> MovingDisk(double t)
{
  return DiskField(96, 35 + t, 48, 12);
}

/// Runs `sim` to each frame of `order`, loading fields as asked; returns
/// the positions of every frame reached.
std::vector<std::vector<Vec2>> RunFrames(std::size_t budget, const std::vector<int>& order, int* loads)
{
  FlowSimulation sim;
  SolverParameters p;
  sim.Reset(p, 10);
  auto keyframes = std::make_unique<KeyframedTargetField>(
    TimeGrid::Regular(0.0, 20.0, 1.0), KeyframedTargetField::Interpolation::Linear, budget);
  KeyframedTargetField* kf = keyframes.get();
  sim.SetTarget(std::move(keyframes));
  sim.AddLoopFollowingTarget(Circle(35, 48, 8, 60));
  sim.Start(20);
  std::vector<std::vector<Vec2>> frames(21);
  for (int f : order)
  {
    for (;;)
    {
      const FlowSimulation::Result r = sim.AdvanceTo(f);
      if (r.Status != FlowSimulation::Result::State::NeedField)
      {
        EXPECT_EQ(r.Status, FlowSimulation::Result::State::Done) << r.Error;
        break;
      }
      std::size_t index = 0;
      EXPECT_TRUE(kf->Times().Find(r.FieldTime, index));
      kf->Insert(index, MovingDisk(r.FieldTime), r.WindowStart, r.WindowEnd);
      ++*loads;
    }
    frames[static_cast<std::size_t>(f)] = sim.Solver().Loops()[0].X;
  }
  return frames;
}
} // namespace

// Fields dropped by a small cache are loaded again; every frame, in any
// order, is bit-identical to the frame computed in order with every field
// kept. In order, each keyframe is loaded once.
TEST(TargetField, FramesDoNotDependOnOrderOrCache)
{
  int loadsAll = 0, loadsSmall = 0;
  std::vector<int> inOrder;
  for (int f = 0; f <= 20; ++f)
  {
    inOrder.push_back(f);
  }
  const auto reference = RunFrames(std::size_t(1) << 30, inOrder, &loadsAll);
  EXPECT_EQ(loadsAll, 21);
  const std::size_t oneField = MovingDisk(0)->Bytes();
  const auto shuffled = RunFrames(3 * oneField, { 14, 2, 20, 7, 7, 0, 19, 11 }, &loadsSmall);
  for (int f : { 14, 2, 20, 7, 0, 19, 11 })
  {
    ASSERT_EQ(reference[f].size(), shuffled[f].size()) << f;
    for (std::size_t i = 0; i < reference[f].size(); ++i)
    {
      ASSERT_EQ(reference[f][i].x, shuffled[f][i].x) << "frame " << f;
      ASSERT_EQ(reference[f][i].y, shuffled[f][i].y) << "frame " << f;
    }
  }
  EXPECT_GT(loadsSmall, 21); // fields were dropped and loaded again
  // the bubble followed the disk: centred near x = 35 + 20 at t = 20
  EXPECT_NEAR(AreaCentroid(reference[20]).x, 55.0, 0.3);
}

// The solver refuses to step without its target's field (no silent zero drive).
TEST(TargetField, SolverStopsWithoutTheField)
{
  KeyframedTargetField target(TimeGrid::List({ 0.0, 5.0 }), KeyframedTargetField::Interpolation::Hold, 1u << 30);
  BubbleSolver solver;
  solver.SetParameters(SolverParameters());
  solver.SetTarget(&target);
  solver.AddLoopFollowingTarget(Circle(32, 32, 8, 40));
  EXPECT_EQ(solver.Step(), BubbleSolver::Status::MissingField);
  EXPECT_NE(solver.LastError().find("not loaded"), std::string::npos) << solver.LastError();
  target.Insert(0, DiskField(64, 32, 32, 10), 0, 1);
  EXPECT_EQ(solver.Step(), BubbleSolver::Status::Ok);
  EXPECT_NEAR(solver.CurrentTargetArea(0) - SignedArea(Circle(32, 32, 8, 40)), 0.0, 1.0); // ramp starts
}
