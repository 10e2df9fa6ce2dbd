// Speed of the 3D foam flow (FoamSurfaceSolver, issue 18): one step of a
// relaxing standard double bubble (radii 1 and 0.75) and of the symmetric
// triple bubble at three edge lengths, from the Foam Seed start (the balls'
// power diagram) through its relaxation, the steps of the first 5 time
// units timed (remeshing, tension, volumes, contact check). Counters:
// vertices, vertex-steps/s (HGF's official code, measured here: 0.02-0.03
// M), conjugate-gradient iterations per step, and the seed's own time.
// Run: bin/BenchFoam3D --benchmark_min_time=0.2
#include "FoamSurfaceBuild.h"
#include "FoamSurfaceSolver.h"

#include <benchmark/benchmark.h>

#include <chrono>

using namespace bubbleflow;

namespace
{
std::vector<Vec3> Centers(int bubbles)
{
  if (bubbles == 2)
  {
    return { { -0.6, 0, 0 }, { 0.6, 0, 0 } };
  }
  const double a = 0.6;
  return { { a, 0, 0 }, { -0.5 * a, 0.8660254037844386 * a, 0 }, { -0.5 * a, -0.8660254037844386 * a, 0 } };
}

void BM_Foam3DStep(benchmark::State& state)
{
  const int bubbles = static_cast<int>(state.range(0));
  const double L = 1.0 / static_cast<double>(state.range(1));
  const std::vector<Vec3> centers = Centers(bubbles);
  const std::vector<double> radii = bubbles == 2 ? std::vector<double>{ 1.0, 0.75 } : std::vector<double>(3, 1.0);
  FoamSurface foam;
  std::string error;
  const auto t0 = std::chrono::steady_clock::now();
  if (!MakeBallFoam(centers, radii, L, foam, error))
  {
    state.SkipWithError(error.c_str());
    return;
  }
  const double seedSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  SolverParameters p;
  p.EdgeLength = L;
  p.AreaRampTime = 0.0;
  FoamSurfaceSolver start;
  start.SetParameters(p);
  if (!start.SetFoam(foam, {}, error))
  {
    state.SkipWithError(error.c_str());
    return;
  }
  FoamSurfaceSolver solver = start;
  double vertexSteps = 0.0, cg = 0.0, steps = 0.0;
  for (auto _ : state)
  {
    if (solver.StepCount() >= 50)
    {
      state.PauseTiming();
      solver = start;
      state.ResumeTiming();
    }
    if (solver.Step() != FoamSurfaceSolver::Status::Ok)
    {
      state.SkipWithError(solver.LastError().c_str());
      return;
    }
    vertexSteps += static_cast<double>(solver.Foam().X.size());
    cg += solver.LastSolverIterations();
    steps += 1.0;
  }
  state.counters["bubbles"] = bubbles;
  state.counters["vertices"] = static_cast<double>(solver.Foam().X.size());
  state.counters["cg/step"] = cg / steps;
  state.counters["seed s"] = seedSeconds;
  state.counters["vertex-steps/s"] = benchmark::Counter(vertexSteps, benchmark::Counter::kIsRate);
}
} // namespace

// (bubbles, 1 / EdgeLength): L = 0.2, 0.1, 0.05.
BENCHMARK(BM_Foam3DStep)
  ->Args({ 2, 5 })
  ->Args({ 2, 10 })
  ->Args({ 2, 20 })
  ->Args({ 3, 10 })
  ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
