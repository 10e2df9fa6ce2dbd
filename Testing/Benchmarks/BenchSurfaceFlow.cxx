// Throughput of the 3D bubble solver (vertex-steps per second, remeshing
// every step) at 10^4, 10^5 and 10^6 vertices on 1 and 2 threads, the
// conjugate gradient against Eigen's SimplicialLDLT for the tension solve,
// and the wall time to simulate a fixed time as the vertex count grows; and
// the controlled flow (issue 13): a seed sphere growing into a cube target
// under the Region drive of its 3D driver field, the defaults, to t = 20.
// Not a test: run
//   build/bin/BenchSurfaceFlow --benchmark_counters_tabular=true
// Rates are per wall-clock second (UseRealTime), so 1 and 2 threads compare;
// on a machine shared with other work the CPU column is the one-thread cost.
#include "DriverField3D.h"
#include "SeedPlacement3D.h"
#include "SurfaceRegionDrive.h"
#include "SurfaceSolver.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

using namespace bubbleflow;

namespace
{
/// An icosphere of the given frequency (10 f^2 + 2 vertices) with edges of
/// about unit length, squashed by 10 % along z so that it moves (an l = 2
/// oscillation, critically damped by the default Attenuation), at rest.
SurfaceMesh Bubble(int frequency)
{
  const double R = frequency / 1.18;
  SurfaceMesh m = MakeIcosphere({}, R, frequency);
  for (Vec3& p : m.X)
  {
    p = { 1.05 * p.x, 1.05 * p.y, p.z / (1.05 * 1.05) };
  }
  return m;
}

/// The project's defaults (sigma 0.5, Attenuation 4, dt 0.1, remeshing on,
/// edge length = the input's mean), tension only; the film (issue 22) off,
/// on without gravity (carried through the remeshing only), or on and
/// draining under a gravity of 0.05 (a 1 um film slides 0.05 edges per
/// step at 10^5 vertices).
SurfaceSolver MakeSolver(int frequency, int threads, TensionSolve method, int film = 0)
{
  SurfaceSolver s;
  SolverParameters p;
  p.DrivingStrength = 0.0;
  s.SetParameters(p);
  FilmParameters f;
  f.Enabled = film > 0;
  f.Gravity = { 0.0, 0.0, film > 1 ? -0.05 : 0.0 };
  s.SetFilmParameters(f);
  s.SetThreadCount(threads);
  s.SetTensionSolve(method);
  std::string error;
  if (!s.SetSurface(Bubble(frequency), {}, error))
  {
    std::fprintf(stderr, "BenchSurfaceFlow: %s\n", error.c_str());
    std::abort();
  }
  // Past the first steps, which settle the squashed start.
  for (int k = 0; k < 3; ++k)
  {
    s.Step();
  }
  return s;
}

/// Args: icosphere frequency, threads, tension solve (0 CG, 1 LDLT), and
/// optionally the film (0 off, 1 carried, 2 carried and drained).
void BM_SurfaceStep(benchmark::State& state)
{
  const int frequency = static_cast<int>(state.range(0));
  SurfaceSolver s = MakeSolver(frequency, static_cast<int>(state.range(1)), static_cast<TensionSolve>(state.range(2)),
    state.range(3));
  double vertices = 0.0, iterations = 0.0, ops = 0.0;
  for (auto _ : state)
  {
    if (s.Step() != SurfaceSolver::Status::Ok)
    {
      state.SkipWithError(s.LastError().c_str());
      break;
    }
    vertices += static_cast<double>(s.Surface().X.size());
    iterations += s.LastSolverIterations();
    ops += static_cast<double>(s.LastRemesh().Splits + s.LastRemesh().Collapses + s.LastRemesh().Flips);
  }
  const double steps = static_cast<double>(state.iterations());
  state.counters["vertices"] = vertices / steps;
  state.counters["vertex_steps_per_s"] = benchmark::Counter(vertices, benchmark::Counter::kIsRate);
  state.counters["cg_iterations"] = iterations / steps;
  state.counters["remesh_ops"] = ops / steps;
}

/// A normal forcing in the l = 2 shape, a(x, t) = A cos(2 pi t / T) P2(z / r) n,
/// that keeps the bubble stretching between a cigar and a disk, so that the
/// remesher splits, collapses and flips every step (a bubble at rest needs
/// almost no remeshing).
class Wobble : public SurfaceDrive
{
public:
  explicit Wobble(double amplitude)
    : Amplitude(amplitude)
  {
  }
  void Acceleration(const Vec3* x, const Vec3* n, std::size_t count, double t, Vec3* out) const override
  {
    const double c = this->Amplitude * std::cos(2.0 * 3.14159265358979 * t / 8.0);
    for (std::size_t i = 0; i < count; ++i)
    {
      const double r2 = Dot(x[i], x[i]);
      const double u2 = r2 > 0.0 ? x[i].z * x[i].z / r2 : 0.0;
      out[i] = (c * 0.5 * (3.0 * u2 - 1.0)) * n[i];
    }
  }

private:
  double Amplitude;
};

/// Args: icosphere frequency, threads. The bubble driven by Wobble.
void BM_SurfaceStepDeforming(benchmark::State& state)
{
  const int frequency = static_cast<int>(state.range(0));
  const double R = frequency / 1.18;
  SurfaceSolver s;
  SolverParameters p;
  p.DrivingStrength = 1.0;
  p.Attenuation = 1.0;
  p.NormalForceOnly = true;
  s.SetParameters(p);
  s.SetThreadCount(static_cast<int>(state.range(1)));
  const Wobble wobble(1.0 * R);
  s.SetDrive(&wobble);
  std::string error;
  if (!s.SetSurface(MakeIcosphere({}, R, frequency), {}, error))
  {
    state.SkipWithError(error.c_str());
    return;
  }
  double vertices = 0.0, ops = 0.0;
  for (auto _ : state)
  {
    if (s.Step() != SurfaceSolver::Status::Ok)
    {
      state.SkipWithError(s.LastError().c_str());
      break;
    }
    vertices += static_cast<double>(s.Surface().X.size());
    ops += static_cast<double>(s.LastRemesh().Splits + s.LastRemesh().Collapses + s.LastRemesh().Flips);
  }
  const double steps = static_cast<double>(state.iterations());
  state.counters["vertices"] = vertices / steps;
  state.counters["vertex_steps_per_s"] = benchmark::Counter(vertices, benchmark::Counter::kIsRate);
  state.counters["remesh_ops"] = ops / steps;
}
// A fixed number of steps: the forcing grows the deformation without bound
// (past step ~50 the bubble wrinkles into millions of vertices), so the
// benchmark times the first 30 steps, 4 000-5 000 remesh operations each.
/// Args: cube side in voxels, threads. One iteration is a whole controlled
/// run from Bubble Seed's sphere (deepest voxel, half its depth, one-voxel
/// edges) to t = 20 with the defaults, the field computed beforehand (its
/// own benchmark is BenchDriverField3D).
void BM_SurfaceControlledCube(benchmark::State& state)
{
  const int side = static_cast<int>(state.range(0));
  const int n = side + 16;
  Grid3D grid;
  grid.nx = grid.ny = grid.nz = n;
  std::vector<std::uint8_t> mask(grid.Size(), 0);
  for (int k = 8; k < 8 + side; ++k)
    for (int j = 8; j < 8 + side; ++j)
      for (int i = 8; i < 8 + side; ++i)
        mask[(static_cast<std::size_t>(k) * n + j) * n + i] = 1;
  DriverField3DResult field;
  SphereSeeds seeds;
  std::string error;
  if (!ComputeDriverField3D(grid, mask.data(), {}, field, error) ||
    !PlaceSpheres(grid, mask.data(), field.SignedDistance.data(), {}, seeds, error))
  {
    state.SkipWithError(error.c_str());
    return;
  }
  const SphereSeed& seed = seeds.Seeds.front();
  const SolverParameters p; // the defaults
  SurfaceRegionDrive drive;
  SurfaceFieldArrays arrays;
  arrays.SignedDistance = field.SignedDistance.data();
  if (!drive.SetFields(grid, arrays, p, error))
  {
    state.SkipWithError(error.c_str());
    return;
  }
  double vertices = 0.0, last = 0.0;
  for (auto _ : state)
  {
    SurfaceSolver s;
    s.SetParameters(p);
    s.SetThreadCount(static_cast<int>(state.range(1)));
    s.SetDrive(&drive);
    if (!s.SetSurface(MakeIcosphere(seed.Center, seed.Radius, IcosphereFrequencyForEdgeLength(seed.Radius, 1.0)),
          { seed.TargetVolume }, error))
    {
      state.SkipWithError(error.c_str());
      return;
    }
    while (s.Time() < 20.0 - 1e-9)
    {
      if (s.Step() != SurfaceSolver::Status::Ok)
      {
        state.SkipWithError(s.LastError().c_str());
        return;
      }
      vertices += static_cast<double>(s.Surface().X.size());
    }
    last = static_cast<double>(s.Surface().X.size());
  }
  state.counters["final_vertices"] = last;
  state.counters["vertex_steps_per_s"] = benchmark::Counter(vertices, benchmark::Counter::kIsRate);
}

BENCHMARK(BM_SurfaceStepDeforming)
  ->Args({ 100, 1 })
  ->Args({ 100, 2 })
  ->Unit(benchmark::kMillisecond)
  ->Iterations(30)
  ->UseRealTime();

// 10^4 and 10^5 vertices, 1 and 2 threads, CG; Cholesky at 10^4 and 10^5 on
// one thread (it is serial); 10^6 as a few steps.
BENCHMARK(BM_SurfaceStep)
  ->Args({ 32, 1, 0, 0 })
  ->Args({ 32, 2, 0, 0 })
  ->Args({ 32, 1, 1, 0 })
  ->Args({ 100, 1, 0, 0 })
  ->Args({ 100, 2, 0, 0 })
  ->Args({ 100, 1, 1, 0 })
  ->Unit(benchmark::kMillisecond)
  ->MinTime(1.0)
  ->UseRealTime();
// The film's cost at 10^5 vertices (issue 22: under 10 % of a step to be on
// by default): off, carried, carried and drained; 1 and 2 threads.
BENCHMARK(BM_SurfaceStep)
  ->Name("BM_SurfaceStepFilm")
  ->ArgNames({ "frequency", "threads", "solve", "film" })
  ->Args({ 100, 1, 0, 0 })
  ->Args({ 100, 1, 0, 1 })
  ->Args({ 100, 1, 0, 2 })
  ->Args({ 100, 2, 0, 0 })
  ->Args({ 100, 2, 0, 1 })
  ->Args({ 100, 2, 0, 2 })
  ->Unit(benchmark::kMillisecond)
  ->MinTime(1.0)
  ->UseRealTime();
BENCHMARK(BM_SurfaceStep)
  ->Args({ 316, 1, 0, 0 })
  ->Args({ 316, 2, 0, 0 })
  ->Unit(benchmark::kMillisecond)
  ->Iterations(5)
  ->UseRealTime();

/// Wall time to simulate 2 time units (20 steps of the default dt = 0.1)
/// of a bubble of fixed radius 30 as the resolution grows: the time step
/// does not shrink with the edge length (semi-implicit tension), so the
/// cost grows as N times the CG iterations (which grow slowly: the system's
/// condition number rises as (dt / h)^2). Args: frequency, threads (one:
/// the goal is stated per core, and the fit needs one thread count).
void BM_SurfaceFixedTime(benchmark::State& state)
{
  const int frequency = static_cast<int>(state.range(0));
  const double R = 30.0;
  SolverParameters p;
  p.DrivingStrength = 0.0;
  SurfaceMesh m = MakeIcosphere({}, R, frequency);
  for (Vec3& x : m.X)
  {
    x = { 1.05 * x.x, 1.05 * x.y, x.z / (1.05 * 1.05) };
  }
  double iterations = 0.0, steps = 0.0;
  for (auto _ : state)
  {
    state.PauseTiming();
    SurfaceSolver s;
    s.SetParameters(p);
    s.SetThreadCount(static_cast<int>(state.range(1)));
    std::string error;
    if (!s.SetSurface(m, {}, error))
    {
      state.SkipWithError(error.c_str());
      break;
    }
    state.ResumeTiming();
    while (s.Time() < 2.0 - 1e-9)
    {
      s.Step();
      iterations += s.LastSolverIterations();
      steps += 1.0;
    }
  }
  state.SetComplexityN(static_cast<benchmark::IterationCount>(m.X.size()));
  state.counters["vertices"] = static_cast<double>(m.X.size());
  state.counters["cg_iterations"] = iterations / steps;
}
BENCHMARK(BM_SurfaceFixedTime)
  ->Args({ 16, 1 })
  ->Args({ 32, 1 })
  ->Args({ 64, 1 })
  ->Args({ 128, 1 })
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime()
  ->Complexity(benchmark::oN);
} // namespace

BENCHMARK(BM_SurfaceControlledCube)
  ->ArgNames({ "side", "threads" })
  ->Args({ 32, 2 })
  ->Args({ 64, 1 })
  ->Args({ 64, 2 })
  ->Args({ 112, 2 })
  ->Iterations(1)
  ->Unit(benchmark::kSecond)
  ->UseRealTime();

BENCHMARK_MAIN();
