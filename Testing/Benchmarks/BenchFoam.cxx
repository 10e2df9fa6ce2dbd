// Throughput of the foam solver (FoamSolver.h): honeycomb foams of 100,
// 1000 and 10 000 bubbles (hexagon side 5, EdgeLength 1, the default
// dt = 0.1 and sigma = 0.5, tension and the area system of every bubble, no
// field), steps per second and vertex-steps per second. The cost per step
// should grow linearly with the vertex count.
// BM_FoamEquilibrate: time to rest of Equilibrate (the defaults, a free
// foam) from Foam Seed's disks, the cases of TestFoamEquilibrium at about
// 1300 vertices (Surface Evolver: 1279 vertices, 0.13 s for the double
// bubble): the unequal double bubble of radii 40 and 28 px (h = 0.3 px) and
// the 19-bubble cluster (h = 2.1 px, and 1.7 px as in the test); counters:
// vertices, steps to rest, and the worst junction angle error at rest.
// Not a test: run
//   build/bin/BenchFoam --benchmark_min_time=0.2
#include "FoamSeed.h"
#include "FoamSolver.h"
#include "../Unit/FoamTestMeasures.h"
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

/// Foam Seed's starting foam: 0 the double bubble (disks 40 and 28 px, 50
/// px apart), 1 the 19-disk cluster (radius 40 px, spacing 64 px).
bool SeedFoam(int kind, double h, FoamNetwork& net, std::string& error)
{
  if (kind == 0)
  {
    return FoamFromDisks({ { 0.0, 0.0 }, { 50.0, 0.0 } }, { 40.0, 28.0 }, {}, h, net, error);
  }
  std::vector<Vec2> c;
  const double d = 64.0;
  for (int q = -2; q <= 2; ++q)
  {
    for (int r = std::max(-2, -q - 2); r <= std::min(2, -q + 2); ++r)
    {
      c.push_back({ d * (q + 0.5 * r), d * (std::sqrt(3.0) / 2.0) * r });
    }
  }
  return FoamFromDisks(c, std::vector<double>(c.size(), 40.0), {}, h, net, error);
}

void BM_FoamEquilibrate(benchmark::State& state)
{
  const int kind = static_cast<int>(state.range(0));
  const double h = static_cast<double>(state.range(1)) / 10.0;
  FoamNetwork net;
  std::string error;
  if (!SeedFoam(kind, h, net, error))
  {
    state.SkipWithError(error.c_str());
    return;
  }
  FoamSolver solver;
  int steps = 0;
  for (auto _ : state)
  {
    solver = FoamSolver();
    solver.SetParameters(SolverParameters{});
    solver.SetEquilibrate(true);
    if (!solver.SetNetwork(net, error))
    {
      state.SkipWithError(error.c_str());
      break;
    }
    for (steps = 0; steps < 10000 && !solver.AtRest(); ++steps)
    {
      if (solver.Step() != FoamSolver::Status::Ok)
      {
        state.SkipWithError(solver.LastError().c_str());
        break;
      }
    }
  }
  state.SetLabel(kind == 0 ? "double bubble 40/28" : "19-bubble cluster");
  state.counters["vertices"] = static_cast<double>(net.X.size());
  state.counters["vertices at rest"] = static_cast<double>(solver.Network().X.size());
  state.counters["steps"] = steps;
  state.counters["at rest"] = solver.AtRest() ? 1.0 : 0.0;
  state.counters["angle error deg"] = foamtest::WorstPlateauError(solver.Network());
}
// Args: the foam (0 double bubble, 1 cluster), the edge length in 0.1 px.
BENCHMARK(BM_FoamEquilibrate)->Args({ 0, 3 })->Args({ 1, 21 })->Args({ 1, 17 })->Unit(benchmark::kMillisecond);
} // namespace

BENCHMARK_MAIN();
