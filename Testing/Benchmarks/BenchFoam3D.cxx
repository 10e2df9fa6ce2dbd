// Speed of the 3D foam flow (FoamSurfaceSolver, issue 18): one step of a
// relaxing standard double bubble (radii 1 and 0.75) and of the symmetric
// triple bubble at three edge lengths, from the Foam Seed start (the balls'
// power diagram) through its relaxation, the steps of the first 5 time
// units timed (remeshing, tension, volumes, contact check). Counters:
// vertices, vertex-steps/s (HGF's official code, measured here: 0.02-0.03
// M), conjugate-gradient iterations per step, and the seed's own time.
// BM_Foam3DPacking: 10, 100 and 1000 bubbles of a ball-packing foam (a
// jittered cubic lattice of unequal overlapping balls, MakeBallFoam), the
// first 30 steps of its relaxation timed again and again; counters also
// give the share of a step per stage (LastStepSeconds). The soap film is on
// (the default, carried without gravity); BM_Foam3DPackingFilm runs 100
// bubbles with it off, carried and draining, for its cost.
// Run: bin/BenchFoam3D --benchmark_min_time=0.2
#include "FoamSurfaceBuild.h"
#include "FoamSurfaceSolver.h"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <memory>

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
/// Deterministic uniform numbers in [0, 1) (splitmix64: the same on every
/// standard library, unlike std::uniform_real_distribution).
struct SplitMix
{
  std::uint64_t State;
  double Next()
  {
    std::uint64_t z = (this->State += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
  }
};

/// `bubbles` balls on the first sites of a face-centred cubic lattice of
/// nearest-neighbour distance 1 (sites (i, j, k) / sqrt 2 with i + j + k
/// even, x fastest in a near-cubic block), each centre moved by up to 0.08
/// along every axis, radii 0.75 .. 0.85: nearest and second neighbours
/// overlap, so the union has no inner holes (a dense foam: no contacts
/// inside), and the jitter keeps the power diagram generic (FCC puts six
/// cells at its octahedral holes; an exact lattice is degenerate, see
/// MakeBallFoam). Never 8 cells near one point.
void Packing(int bubbles, std::uint64_t seed, std::vector<Vec3>& centers, std::vector<double>& radii)
{
  int m = 1;
  while ((m * m * m + 1) / 2 < bubbles)
  {
    ++m;
  }
  SplitMix rng{ seed };
  centers.clear();
  radii.clear();
  const double s = 0.7071067811865476;
  for (int k = 0; k < m; ++k)
  {
    for (int j = 0; j < m; ++j)
    {
      for (int i = 0; i < m; ++i)
      {
        if (static_cast<int>(centers.size()) == bubbles)
        {
          return;
        }
        if ((i + j + k) % 2 != 0)
        {
          continue;
        }
        const double dx = 0.16 * rng.Next() - 0.08, dy = 0.16 * rng.Next() - 0.08, dz = 0.16 * rng.Next() - 0.08;
        centers.push_back({ s * i + dx, s * j + dy, s * k + dz });
        radii.push_back(0.75 + 0.1 * rng.Next());
      }
    }
  }
}

/// The seeded packing foams, built once per (bubbles, edge length).
struct PackingStart
{
  FoamSurfaceSolver Solver;
  double SeedSeconds{ 0.0 };
  BallFoamReport Report;
  std::uint64_t Seed{ 0 };
  std::string Error;
};

const PackingStart& PackingFoam(int bubbles, double L)
{
  static std::map<std::pair<int, double>, std::unique_ptr<PackingStart>> cache;
  auto& slot = cache[{ bubbles, L }];
  if (!slot)
  {
    slot = std::make_unique<PackingStart>();
    // MakeBallFoam still fails on some packings (crossing films after the
    // projection: a seeding bug): the next seeds are tried, deterministically.
    for (std::uint64_t seed = 1; seed <= 8; ++seed)
    {
      std::vector<Vec3> centers;
      std::vector<double> radii;
      Packing(bubbles, seed, centers, radii);
      FoamSurface foam;
      slot->Error.clear();
      slot->Seed = seed;
      const auto t0 = std::chrono::steady_clock::now();
      if (!MakeBallFoam(centers, radii, L, foam, slot->Error, &slot->Report))
      {
        continue;
      }
      slot->SeedSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      SolverParameters p;
      p.EdgeLength = L;
      p.AreaRampTime = 0.0;
      slot->Solver.SetParameters(p);
      if (slot->Solver.SetFoam(foam, {}, slot->Error))
      {
        break;
      }
    }
  }
  return *slot;
}

/// The soap film of a packing run: 0 off, 1 carried (the default: no
/// gravity), 2 draining (Gravity 0 0 -1 on unit-sized bubbles).
FilmParameters PackingFilm(int film)
{
  FilmParameters p;
  p.Enabled = film > 0;
  if (film == 2)
  {
    p.Gravity = { 0.0, 0.0, -1.0 };
  }
  return p;
}

void RunPacking(benchmark::State& state, int film)
{
  const int bubbles = static_cast<int>(state.range(0));
  const double L = static_cast<double>(state.range(1)) / 1000.0;
  const PackingStart& start = PackingFoam(bubbles, L);
  if (!start.Error.empty())
  {
    state.SkipWithError(start.Error.c_str());
    return;
  }
  FoamSurfaceSolver solver = start.Solver;
  solver.SetFilmParameters(PackingFilm(film));
  double vertexSteps = 0.0, steps = 0.0, cg = 0.0, contacts = 0.0;
  FoamSurfaceSolver::StageSeconds sum;
  for (auto _ : state)
  {
    if (solver.StepCount() >= 30)
    {
      state.PauseTiming();
      solver = start.Solver;
      solver.SetFilmParameters(PackingFilm(film));
      state.ResumeTiming();
    }
    if (solver.Step() != FoamSurfaceSolver::Status::Ok)
    {
      state.SkipWithError(solver.LastError().c_str());
      return;
    }
    vertexSteps += static_cast<double>(solver.Foam().X.size());
    steps += 1.0;
    cg += solver.LastSolverIterations();
    contacts += static_cast<double>(solver.LastContacts());
    const FoamSurfaceSolver::StageSeconds& s = solver.LastStepSeconds();
    sum.Remesh += s.Remesh;
    sum.Tension += s.Tension;
    sum.Volumes += s.Volumes;
    sum.Move += s.Move;
    sum.Contact += s.Contact;
    sum.Film += s.Film;
  }
  const double total = sum.Remesh + sum.Tension + sum.Volumes + sum.Move + sum.Contact;
  const double share = total > 0.0 ? 100.0 / total : 0.0;
  state.counters["bubbles"] = bubbles;
  state.counters["vertices"] = static_cast<double>(solver.Foam().X.size());
  state.counters["vertex-steps/s"] = benchmark::Counter(vertexSteps, benchmark::Counter::kIsRate);
  state.counters["cg/step"] = cg / steps;
  state.counters["merges/step"] = contacts / steps;
  state.counters["%remesh"] = share * sum.Remesh;
  state.counters["%tension"] = share * sum.Tension;
  state.counters["%volumes"] = share * sum.Volumes;
  state.counters["%contact"] = share * sum.Contact;
  state.counters["%film"] = share * sum.Film;
  state.counters["seed s"] = start.SeedSeconds;
  state.counters["offgeom"] = static_cast<double>(start.Report.OffGeometryVertices);
  state.counters["seed"] = static_cast<double>(start.Seed);
}

void BM_Foam3DPacking(benchmark::State& state) { RunPacking(state, 1); }

/// The film's cost (issue 22): the same runs with the film off (0),
/// carried (1) and draining (2), the third argument.
void BM_Foam3DPackingFilm(benchmark::State& state) { RunPacking(state, static_cast<int>(state.range(2))); }
} // namespace

// (bubbles, 1 / EdgeLength): L = 0.2, 0.1, 0.05.
BENCHMARK(BM_Foam3DStep)
  ->Args({ 2, 5 })
  ->Args({ 2, 10 })
  ->Args({ 2, 20 })
  ->Args({ 3, 10 })
  ->Unit(benchmark::kMillisecond);

// (bubbles, 1000 EdgeLength).
BENCHMARK(BM_Foam3DPacking)
  ->Args({ 10, 200 })
  ->Args({ 100, 200 })
  ->Args({ 1000, 200 })
  ->Iterations(30) // one whole relaxation from the seed: its merges are amortised as in use
  ->Unit(benchmark::kMillisecond);

// (bubbles, 1000 EdgeLength, film 0 / 1 / 2).
BENCHMARK(BM_Foam3DPackingFilm)
  ->Args({ 100, 200, 0 })
  ->Args({ 100, 200, 1 })
  ->Args({ 100, 200, 2 })
  ->Iterations(30)
  ->Unit(benchmark::kMillisecond);

// One core: the library's OpenMP loops (and Eigen's, compiled with OpenMP)
// spin on a loaded machine; OMP_NUM_THREADS set by the caller wins.
int main(int argc, char** argv)
{
  setenv("OMP_NUM_THREADS", "1", 0);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv))
  {
    return 1;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
