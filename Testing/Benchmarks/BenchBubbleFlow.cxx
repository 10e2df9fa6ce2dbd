// Throughput of the bubble solver (vertex-steps per second) and the wall time
// to reach a fixed simulated time as the resolution grows. Not a test: run
//   build/bin/BenchBubbleFlow --benchmark_counters_tabular=true
#include "BubbleSolver.h"
#include "TargetField.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

using namespace bubbleflow;

namespace
{
constexpr double Pi = 3.14159265358979323846;
constexpr int FieldSize = 2048;
constexpr double CircleRadius = 800.0; // pixels, inside the 2048^2 field

/// Analytic signed distance of a disk slightly smaller than the bubble, so
/// every vertex samples the field and feels a force.
struct DiskField
{
  std::vector<float> Rho, Gx, Gy, Phi;
  DriverFieldView View;
  DiskField()
  {
    const std::size_t n = static_cast<std::size_t>(FieldSize) * FieldSize;
    Rho.assign(n, 0.0f);
    Gx.assign(n, 0.0f);
    Gy.assign(n, 0.0f);
    Phi.resize(n);
    const double c = 0.5 * FieldSize;
    for (int j = 0; j < FieldSize; ++j)
    {
      for (int i = 0; i < FieldSize; ++i)
      {
        const double r = std::hypot(i - c, j - c);
        const std::size_t k = static_cast<std::size_t>(j) * FieldSize + i;
        Phi[k] = static_cast<float>(r - 0.97 * CircleRadius);
        const double g = std::exp(-0.5 * std::pow((r - 0.97 * CircleRadius) / 3.0, 2));
        Rho[k] = static_cast<float>(g);
        Gx[k] = static_cast<float>(-g * (r - 0.97 * CircleRadius) / 9.0 * (i - c) / std::max(r, 1.0));
        Gy[k] = static_cast<float>(-g * (r - 0.97 * CircleRadius) / 9.0 * (j - c) / std::max(r, 1.0));
      }
    }
    View.Grid.nx = FieldSize;
    View.Grid.ny = FieldSize;
    View.Field = Rho.data();
    View.GradientX = Gx.data();
    View.GradientY = Gy.data();
    View.SignedDistance = Phi.data();
  }
};

const DiskField& Field()
{
  static const DiskField field;
  return field;
}

BubbleSolver MakeSolver(int n, bool withField)
{
  std::vector<Vec2> x(static_cast<std::size_t>(n));
  const double c = 0.5 * FieldSize;
  for (int i = 0; i < n; ++i)
  {
    const double t = 2.0 * Pi * i / n;
    // a small mode-3 wobble so the flow does real work
    const double r = CircleRadius * (1.0 + 0.01 * std::cos(3.0 * t));
    x[static_cast<std::size_t>(i)] = { c + r * std::cos(t), c + r * std::sin(t) };
  }
  const SolverParameters p; // the filter's defaults
  BubbleSolver solver;
  solver.SetParameters(p);
  if (withField)
  {
    solver.SetField(&Field().View);
  }
  solver.AddLoop(x, 0.0);
  return solver;
}

void BM_Step(benchmark::State& state, bool withField)
{
  const int n = static_cast<int>(state.range(0));
  BubbleSolver solver = MakeSolver(n, withField);
  // Two untimed steps first: the first touch of the scratch memory (page
  // faults, about 3 ms per MB on these machines) is not throughput.
  solver.Step();
  solver.Step();
  for (auto _ : state)
  {
    if (solver.Step() != BubbleSolver::Status::Ok)
    {
      state.SkipWithError(solver.LastError().c_str());
      break;
    }
  }
  state.counters["vertex_steps/s"] = benchmark::Counter(
    static_cast<double>(n) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["N"] = n;
}

/// The disk's distance as owned arrays, for the targets that change in time.
std::shared_ptr<FieldArrays> DiskArrays()
{
  auto f = std::make_shared<FieldArrays>();
  f->Grid = Field().View.Grid;
  f->SignedDistance = Field().Phi;
  f->TargetArea = 0.0;
  return f;
}

/// One step's cost with the target read through a TargetFieldProvider: a
/// still field moved rigidly (Target Motion's path: one pose and one map per
/// vertex), or two keyframes blended Linearly (two samples per vertex and
/// the measured feed-forward velocity).
void BM_StepTarget(benchmark::State& state, bool rigid)
{
  const int n = static_cast<int>(state.range(0));
  BubbleSolver solver = MakeSolver(n, false);
  std::unique_ptr<TargetFieldProvider> target;
  if (rigid)
  {
    RigidMotionTrack track;
    std::string error;
    const double c = 0.5 * FieldSize;
    track.Set({ 0.0, 1000.0 }, { { 0.0, 0.0 }, { 20.0, 10.0 } }, { 0.0, 0.1 }, {}, { c, c },
      MotionInterpolation::Smooth, error);
    target = std::make_unique<RigidMotionTargetField>(DiskArrays(), 0.0, track);
  }
  else
  {
    auto keyframes = std::make_unique<KeyframedTargetField>(TimeGrid::List({ 0.0, 1000.0 }),
      KeyframedTargetField::Interpolation::Linear, std::size_t(1) << 30);
    keyframes->Insert(0, DiskArrays(), 0.0, 1000.0);
    keyframes->Insert(1, DiskArrays(), 0.0, 1000.0);
    target = std::move(keyframes);
  }
  solver.SetTarget(target.get());
  solver.Step();
  solver.Step();
  for (auto _ : state)
  {
    if (solver.Step() != BubbleSolver::Status::Ok)
    {
      state.SkipWithError(solver.LastError().c_str());
      break;
    }
  }
  state.counters["vertex_steps/s"] = benchmark::Counter(
    static_cast<double>(n) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["N"] = n;
}

void BM_StepRigidTarget(benchmark::State& state)
{
  BM_StepTarget(state, true);
}
void BM_StepKeyframedLinear(benchmark::State& state)
{
  BM_StepTarget(state, false);
}

void BM_StepNoField(benchmark::State& state)
{
  BM_Step(state, false);
}
void BM_StepWithField(benchmark::State& state)
{
  BM_Step(state, true);
}

/// Wall time to simulate 2 time units. The semi-implicit tension keeps the
/// default TimeStep stable at every resolution, so the step count is fixed
/// and the time grows as N (an explicit code's dt ~ h makes it N^2).
void BM_TimeToFixedSimulatedTime(benchmark::State& state)
{
  const int n = static_cast<int>(state.range(0));
  for (auto _ : state)
  {
    state.PauseTiming();
    BubbleSolver solver = MakeSolver(n, true);
    state.ResumeTiming();
    while (solver.Time() < 2.0 - 1e-12)
    {
      if (solver.Step() != BubbleSolver::Status::Ok)
      {
        state.SkipWithError(solver.LastError().c_str());
        return;
      }
    }
  }
  state.counters["N"] = n;
}
} // namespace

BENCHMARK(BM_StepNoField)->RangeMultiplier(4)->Range(256, 1 << 20)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StepWithField)->RangeMultiplier(4)->Range(256, 1 << 20)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StepRigidTarget)->RangeMultiplier(4)->Range(256, 1 << 20)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StepKeyframedLinear)->RangeMultiplier(4)->Range(256, 1 << 20)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TimeToFixedSimulatedTime)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond)->Iterations(1);

BENCHMARK_MAIN();
