// The cost of a foam on a target that changes (issue 20: "a moving foam step
// within 2x a still foam step at 10^4 vertices"). One foam, Foam Seed On
// Target's (FoamFillingMask, 40 bubbles filling a disk of radius 300 px on a
// 1024^2 grid, EdgeLength 0.75 px as Foam Seed's default: about 10^4
// vertices), stepped by two solvers with the filter's default parameters:
//  - still: the disk's driver field (SetField), each bubble at its TargetArea;
//  - moving: the same field through a TargetFieldProvider, each bubble on
//    its share of the target's area (SetAreaShares, as Bubble Flow does):
//    kind 0 a rigid motion (2 px per time unit along x and 0.02 rad per time
//    unit about the disk's centre, Target Motion's path), kind 1 a Linear
//    morph of the disk into an ellipse of the same area over 100 time units
//    (two fields blended per sample and the measured feed-forward velocity).
// The two solvers step alternately in one loop, each step timed on its own,
// so the ratio is fair on a busy machine. Counters: still_ms, moving_ms and
// ratio = moving / still per step, the vertex count, Newton iterations of the
// area system per step of each.
// Not a test: run
//   build/bin/BenchFoamMoving --benchmark_min_time=2
#include "DriverField.h"
#include "FoamSeed.h"
#include "FoamSolver.h"
#include "TargetField.h"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

using namespace bubbleflow;

namespace
{
constexpr int Size = 1024;
constexpr double Radius = 300.0;
constexpr int Bubbles = 40;
constexpr double EdgeLength = 0.75;

Grid2D MakeGrid()
{
  Grid2D g;
  g.nx = Size;
  g.ny = Size;
  return g;
}

/// An ellipse of semi-axes a, b about the grid's centre as a 0/1 mask.
std::vector<unsigned char> EllipseMask(double a, double b)
{
  std::vector<unsigned char> m(static_cast<std::size_t>(Size) * Size, 0);
  const double c = 0.5 * (Size - 1);
  for (int j = 0; j < Size; ++j)
  {
    for (int i = 0; i < Size; ++i)
    {
      const double u = (i - c) / a, v = (j - c) / b;
      m[static_cast<std::size_t>(j) * Size + i] = u * u + v * v <= 1.0 ? 1 : 0;
    }
  }
  return m;
}

/// The default driver field of a mask as owned arrays; null with `error`.
std::shared_ptr<FieldArrays> FieldOf(const std::vector<unsigned char>& mask, std::string& error)
{
  DriverFieldResult r;
  if (!ComputeDriverField(MakeGrid(), mask.data(), DriverFieldParameters{}, r, error))
  {
    return nullptr;
  }
  auto f = std::make_shared<FieldArrays>();
  f->Grid = MakeGrid();
  f->Field = std::move(r.Field);
  f->GradientX = std::move(r.GradientX);
  f->GradientY = std::move(r.GradientY);
  f->SignedDistance = std::move(r.SignedDistance);
  f->TargetArea = r.TargetArea;
  return f;
}

double StepMs(FoamSolver& solver, bool& ok)
{
  const auto t0 = std::chrono::steady_clock::now();
  ok = solver.Step() == FoamSolver::Status::Ok;
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void BM_FoamStillVsMoving(benchmark::State& state)
{
  const bool rigid = state.range(0) == 0;
  std::string error;
  const std::vector<unsigned char> disk = EllipseMask(Radius, Radius);
  const std::shared_ptr<FieldArrays> diskField = FieldOf(disk, error);
  FoamNetwork net;
  if (!diskField || !FoamFillingMask(MakeGrid(), disk, Bubbles, EdgeLength, 50, net, error))
  {
    state.SkipWithError(error.c_str());
    return;
  }
  const DriverFieldView stillView = diskField->View();
  const SolverParameters p; // the filter's defaults
  FoamSolver still, moving;
  still.SetParameters(p);
  moving.SetParameters(p);
  still.SetField(&stillView);
  std::unique_ptr<TargetFieldProvider> target;
  if (rigid)
  {
    RigidMotionTrack track;
    const double c = 0.5 * (Size - 1);
    if (!track.Set({ 0.0, 100.0 }, { { 0.0, 0.0 }, { 200.0, 0.0 } }, { 0.0, 2.0 }, {}, { c, c },
          MotionInterpolation::Linear, error))
    {
      state.SkipWithError(error.c_str());
      return;
    }
    target = std::make_unique<RigidMotionTargetField>(diskField, 0.0, track);
  }
  else
  {
    // the same area: a b = Radius^2
    const std::shared_ptr<FieldArrays> ellipse = FieldOf(EllipseMask(1.25 * Radius, 0.8 * Radius), error);
    if (!ellipse)
    {
      state.SkipWithError(error.c_str());
      return;
    }
    auto keyframes = std::make_unique<KeyframedTargetField>(TimeGrid::List({ 0.0, 100.0 }),
      KeyframedTargetField::Interpolation::Linear, std::size_t(1) << 30);
    keyframes->Insert(0, diskField, 0.0, 100.0);
    keyframes->Insert(1, ellipse, 0.0, 100.0);
    target = std::move(keyframes);
  }
  std::vector<double> shares(net.TargetArea);
  const double sum = std::accumulate(shares.begin(), shares.end(), 0.0);
  for (double& s : shares)
  {
    s /= sum;
  }
  if (!still.SetNetwork(net, error) || !moving.SetNetwork(net, error) ||
    !moving.SetAreaShares(shares, error))
  {
    state.SkipWithError(error.c_str());
    return;
  }
  moving.SetTarget(target.get());
  bool ok = true;
  for (int k = 0; k < 5 && ok; ++k) // first remesh and scratch memory out of the timing
  {
    bool ok2 = true;
    StepMs(still, ok);
    StepMs(moving, ok2);
    ok = ok && ok2;
  }
  double stillMs = 0.0, movingMs = 0.0, stillNewton = 0.0, movingNewton = 0.0, vertices = 0.0;
  for (auto _ : state)
  {
    bool okStill = true, okMoving = true;
    stillMs += StepMs(still, okStill);
    const double ms = StepMs(moving, okMoving);
    movingMs += ms;
    if (!ok || !okStill || !okMoving)
    {
      state.SkipWithError((!okStill ? still : moving).LastError().c_str());
      break;
    }
    state.SetIterationTime(1e-3 * ms);
    stillNewton += still.LastAreaIterations();
    movingNewton += moving.LastAreaIterations();
    vertices += static_cast<double>(moving.Network().X.size());
  }
  const double steps = std::max(1.0, static_cast<double>(state.iterations()));
  state.SetLabel(rigid ? "rigid motion 2 px/t, 0.02 rad/t" : "Linear morph disk to ellipse");
  state.counters["still_ms"] = stillMs / steps;
  state.counters["moving_ms"] = movingMs / steps;
  state.counters["ratio"] = stillMs > 0.0 ? movingMs / stillMs : 0.0;
  state.counters["vertices"] = vertices / steps;
  state.counters["bubbles"] = static_cast<double>(moving.Network().RegionCount());
  state.counters["newton_still"] = stillNewton / steps;
  state.counters["newton_moving"] = movingNewton / steps;
  state.counters["t_end"] = moving.Time();
}
// Arg: 0 rigid motion, 1 Linear morph. Manual time: the moving step's.
BENCHMARK(BM_FoamStillVsMoving)->Arg(0)->Arg(1)->UseManualTime()->Unit(benchmark::kMillisecond);
} // namespace

BENCHMARK_MAIN();
