// Throughput of the foam solver (FoamSolver.h): honeycomb foams of 100,
// 1000 and 10 000 bubbles (hexagon side 5, EdgeLength 1, the default
// dt = 0.1 and sigma = 0.5, tension and the area system of every bubble, no
// field), steps per second and vertex-steps per second. The cost per step
// should grow linearly with the vertex count. Not a test: run
//   build/bin/BenchFoam --benchmark_min_time=0.2
#include "FoamSolver.h"
#include "../Unit/FoamTestNetworks.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <string>

using namespace bubbleflow;

namespace
{
void BM_FoamStep(benchmark::State& state)
{
  const int bubbles = static_cast<int>(state.range(0));
  const int cols = static_cast<int>(std::lround(std::sqrt(static_cast<double>(bubbles))));
  const int rows = (bubbles + cols - 1) / cols;
  FoamNetwork net = foamtest::Honeycomb(rows, cols, 5.0, 0.1, 1.0);
  SolverParameters p;
  p.DrivingStrength = 0.0;
  p.EdgeLength = 1.0;
  FoamSolver solver;
  solver.SetParameters(p);
  std::string error;
  if (!solver.SetNetwork(net, error))
  {
    state.SkipWithError(error.c_str());
    return;
  }
  for (int k = 0; k < 5; ++k) // first remesh and pressures out of the timing
  {
    solver.Step();
  }
  double vertexSteps = 0.0, cg = 0.0, newton = 0.0;
  for (auto _ : state)
  {
    if (solver.Step() != FoamSolver::Status::Ok)
    {
      state.SkipWithError(solver.LastError().c_str());
      break;
    }
    vertexSteps += static_cast<double>(solver.Network().X.size());
    cg += solver.LastTensionIterations();
    newton += solver.LastAreaIterations();
  }
  const double steps = static_cast<double>(std::max<benchmark::IterationCount>(state.iterations(), 1));
  state.counters["cg/step"] = cg / steps;
  state.counters["newton/step"] = newton / steps;
  state.counters["bubbles"] = static_cast<double>(solver.Network().RegionCount());
  state.counters["vertices"] = static_cast<double>(solver.Network().X.size());
  state.counters["steps/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["vertex-steps/s"] = benchmark::Counter(vertexSteps, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FoamStep)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
} // namespace

BENCHMARK_MAIN();
