// Connected 3D bubbles taking a 3D target (issue 19): a chain link (a
// stadium-shaped tube, genus 1, 96 x 64 x 32 voxels as Data/Targets3D's)
// filled by FillVolumeWithFoam with 20, 50 and 100 bubbles at SeedScale
// 0.9 and run with the SolverParameters defaults and the Region force of
// its driver field until the union of the bubbles reaches IoU 0.95 with
// the mask and then to t = 25 (the volume ramp over, the films settled).
// Each iteration is one whole run from the same seed. Counters: wall time
// to IoU 0.95 (the union measured every 10 steps, its cost left out), the
// flow's vertex-steps/s, the final IoU and Hausdorff (voxels), vertices,
// and the fill's own time.
// Run: bin/BenchFoamOnTarget3D --benchmark_min_time=0.2
#include "DriverField3D.h"
#include "FoamSurfaceBuild.h"
#include "FoamSurfaceSolver.h"
#include "ShapeMetrics3D.h"
#include "SurfaceRegionDrive.h"
#include "SurfaceVoxels.h"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <string>

using namespace bubbleflow;

namespace
{
using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

/// make-targets-3d's chain_link: the tube of radius 6 about a stadium
/// (half circles of radius 16 about (47.5 +- 18, 31.5), straights of 36) in z = 15.5.
struct ChainLink
{
  Grid3D Grid;
  std::vector<unsigned char> Mask;
  DriverField3DResult Field;
  ChainLink()
  {
    Grid.nx = 96;
    Grid.ny = 64;
    Grid.nz = 32;
    Mask.resize(Grid.Size());
    for (int k = 0; k < Grid.nz; ++k)
      for (int j = 0; j < Grid.ny; ++j)
        for (int i = 0; i < Grid.nx; ++i)
        {
          const double dx = std::max(std::abs(i - 47.5) - 18.0, 0.0);
          const double rho = std::hypot(dx, j - 31.5) - 16.0;
          Mask[(std::size_t(k) * Grid.ny + j) * Grid.nx + i] = rho * rho + (k - 15.5) * (k - 15.5) <= 36.0;
        }
    std::string error;
    ComputeDriverField3D(Grid, Mask.data(), {}, Field, error);
  }
};

const ChainLink& Target()
{
  static const ChainLink link;
  return link;
}

double UnionIoU(const FoamSurface& foam, const ChainLink& t, double* hausdorff)
{
  const SurfaceMesh outer = FoamUnionSurface(foam);
  std::vector<std::uint8_t> inside;
  std::string error;
  RasteriseClosedSurface(outer, t.Grid, inside, error);
  const std::vector<std::uint8_t> mask(t.Mask.begin(), t.Mask.end());
  if (hausdorff)
    *hausdorff = MeasureSurfaceDistances(outer, t.Grid, mask.data()).Hausdorff();
  return VoxelIoU(inside, mask);
}

void BM_FoamTakesChainLink(benchmark::State& state)
{
  const ChainLink& t = Target();
  VolumeFoamOptions o;
  o.NumberOfBubbles = static_cast<int>(state.range(0));
  o.SeedScale = 0.9;
  FoamSurface seed;
  std::vector<double> targets;
  std::string error;
  const auto f0 = Clock::now();
  if (!FillVolumeWithFoam(t.Grid, t.Mask, o, seed, targets, error))
  {
    state.SkipWithError(error.c_str());
    return;
  }
  const double fillSeconds = Seconds(f0, Clock::now());
  const SolverParameters p;
  SurfaceRegionDrive drive;
  drive.SetField(t.Grid, t.Field.SignedDistance.data(), p.RegionWidth, error);
  double toIoU = 0.0, flowSeconds = 0.0, vertexSteps = 0.0, iou = 0.0, hausdorff = 0.0;
  std::size_t vertices = 0;
  for (auto _ : state)
  {
    FoamSurfaceSolver s;
    s.SetParameters(p);
    s.SetDrive(&drive);
    s.SetFoam(seed, targets, error);
    double flow = 0.0, reached = -1.0;
    while (s.Time() < 25.0 - 1e-9)
    {
      const auto a = Clock::now();
      if (s.Step() != FoamSurfaceSolver::Status::Ok)
      {
        state.SkipWithError(s.LastError().c_str());
        return;
      }
      flow += Seconds(a, Clock::now());
      vertexSteps += static_cast<double>(s.Foam().X.size());
      if (reached < 0.0 && s.StepCount() % 10 == 0)
      {
        state.PauseTiming();
        reached = UnionIoU(s.Foam(), t, nullptr) >= 0.95 ? flow : -1.0;
        state.ResumeTiming();
      }
    }
    state.PauseTiming();
    iou = UnionIoU(s.Foam(), t, &hausdorff);
    vertices = s.Foam().X.size();
    state.ResumeTiming();
    toIoU += reached;
    flowSeconds += flow;
  }
  const double runs = static_cast<double>(state.iterations());
  state.counters["bubbles"] = static_cast<double>(targets.size());
  state.counters["vertices"] = static_cast<double>(vertices);
  state.counters["s to IoU 0.95"] = toIoU / runs;
  state.counters["vertex-steps/s"] = flowSeconds > 0.0 ? vertexSteps / flowSeconds : 0.0;
  state.counters["IoU"] = iou;
  state.counters["Hausdorff vox"] = hausdorff;
  state.counters["fill s"] = fillSeconds;
}
} // namespace

BENCHMARK(BM_FoamTakesChainLink)->Arg(20)->Arg(50)->Arg(100)->Iterations(1)->Unit(benchmark::kSecond);

// One core, as BenchFoam3D: OMP_NUM_THREADS set by the caller wins.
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
