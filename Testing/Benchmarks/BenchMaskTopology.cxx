/**
 * @file BenchMaskTopology.cxx
 * @brief Cost of the target-genus check (ComputeMaskTopology) beside the 3D
 * driver field it accompanies in Image To Driver Field, on a ball mask of
 * 64^3 to 256^3 voxels. Run: bin/BenchMaskTopology --benchmark_min_time=0.2
 */
#include "DriverField3D.h"
#include "MaskTopology.h"

#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>
#include <vector>

namespace
{
bubbleflow::Grid3D Cube(int n)
{
  bubbleflow::Grid3D g;
  g.nx = g.ny = g.nz = n;
  return g;
}

std::vector<std::uint8_t> Ball(int n)
{
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(n) * n * n);
  const double c = 0.5 * (n - 1), r = 0.35 * n;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        mask[(static_cast<std::size_t>(k) * n + j) * n + i] =
          (i - c) * (i - c) + (j - c) * (j - c) + (k - c) * (k - c) <= r * r;
  return mask;
}

void BM_MaskTopology(benchmark::State& state)
{
  const int n = static_cast<int>(state.range(0));
  const bubbleflow::Grid3D g = Cube(n);
  const std::vector<std::uint8_t> mask = Ball(n);
  bubbleflow::MaskTopology t;
  std::string error;
  for (auto _ : state)
  {
    if (!bubbleflow::ComputeMaskTopology(g, mask.data(), t, error) || t.Genus != 0)
    {
      state.SkipWithError(error.c_str());
      break;
    }
    benchmark::DoNotOptimize(t.EulerCharacteristic);
  }
  state.counters["voxels/s"] =
    benchmark::Counter(static_cast<double>(g.Size()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_DriverField3D(benchmark::State& state)
{
  const int n = static_cast<int>(state.range(0));
  const bubbleflow::Grid3D g = Cube(n);
  const std::vector<std::uint8_t> mask = Ball(n);
  bubbleflow::DriverField3DParameters p;
  bubbleflow::DriverField3DResult result;
  std::string error;
  for (auto _ : state)
  {
    if (!bubbleflow::ComputeDriverField3D(g, mask.data(), p, result, error))
    {
      state.SkipWithError(error.c_str());
      break;
    }
  }
  state.counters["voxels/s"] =
    benchmark::Counter(static_cast<double>(g.Size()), benchmark::Counter::kIsIterationInvariantRate);
}
} // namespace

BENCHMARK(BM_MaskTopology)->Arg(64)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DriverField3D)->Arg(64)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
