// 3D driver field speed: bubbleflow::ComputeDriverField3D (exact signed
// distance, band, separable blur, gradient; the 2D filter's defaults: band 4,
// sigma 3 voxels) against the VTK chain the issue names, on the same mask in
// the same run. How VTK is configured (as close to ours as VTK allows):
//  - vtkImageGaussianSmooth on float data (the 0/1 mask as float: VTK's
//    smoothing is dense, its cost does not depend on what it smooths),
//    Dimensionality 3, standard deviation 3 voxels and radius factor 3 on
//    every axis (ours: 2 ceil(3 sigma) + 1 taps, the same support), then
//    vtkImageGradient, Dimensionality 3 (central differences, as ours).
//  - vtkImageEuclideanDistance (Saito, 3D, Initialize on) on the mask: the
//    inside voxels' squared distance to the nearest outside voxel, the inside
//    half of our signed distance. A signed distance needs a second one on the
//    inverted mask (BM_VtkEuclideanDistanceOutside); the headline ratio
//    counts only one (a lower bound for VTK), the table also shows both.
//  - Threads: library defaults (OpenCV's pool for ours, VTK's as built: its
//    imaging filters split over vtkMultiThreader's default thread count, the
//    distance's Saito passes run on one thread), printed below the table.
// Times are wall times (UseRealTime); the CPU column is the process's CPU time
// over all threads (MeasureProcessCPUTime), the fair one on a shared machine.
// Each benchmark runs once untimed first (first touch of fresh memory is slow
// in this VM); ours reuses its result, VTK allocates its outputs each Update.
//   OMP_WAIT_POLICY=passive bin/BenchDriverField3D --benchmark_min_time=0.5
#include "DriverField3D.h"

#include "vtkImageData.h"
#include "vtkImageEuclideanDistance.h"
#include "vtkImageGaussianSmooth.h"
#include "vtkImageGradient.h"
#include "vtkFloatArray.h"
#include "vtkMultiThreader.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSMPTools.h"
#include "vtkThreadedImageAlgorithm.h"
#include "vtkUnsignedCharArray.h"

#include <opencv2/core.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace
{
const std::vector<int> kSizes{ 64, 128, 256 };

// A ball of radius 3n/8 with a wavy surface (not a perfect sphere).
std::vector<std::uint8_t> BallLikeMask(int n)
{
  std::vector<std::uint8_t> m(static_cast<std::size_t>(n) * n * n);
  const double c = 0.5 * n;
  std::size_t at = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        const double x = i - c, y = j - c, z = k - c;
        const double r = std::sqrt(x * x + y * y + z * z);
        const double a = std::atan2(y, x);
        const double limit = 0.375 * n * (1.0 + 0.05 * std::sin(5.0 * a) * std::cos(3.0 * z / n));
        m[at++] = r <= limit ? 1 : 0;
      }
  return m;
}

bubbleflow::Grid3D Cube(int n)
{
  bubbleflow::Grid3D g;
  g.nx = g.ny = g.nz = n;
  return g;
}

void BM_Ours(benchmark::State& state)
{
  const int n = static_cast<int>(state.range(0));
  const auto mask = BallLikeMask(n);
  bubbleflow::DriverField3DResult r;
  std::string error;
  auto run = [&] {
    if (!bubbleflow::ComputeDriverField3D(Cube(n), mask.data(), {}, r, error))
    {
      state.SkipWithError(error.c_str());
    }
  };
  run(); // warm-up
  double distance = 0.0, blur = 0.0;
  for (auto _ : state)
  {
    run();
    distance += r.Seconds.Distance;
    blur += r.Seconds.Blur;
  }
  state.counters["distance_ms"] = 1e3 * distance / state.iterations();
  state.counters["blur_grad_ms"] = 1e3 * blur / state.iterations();
  state.SetItemsProcessed(state.iterations() * n * n * n);
}

void BM_Ours_OneThread(benchmark::State& state)
{
  const int previous = cv::getNumThreads();
  cv::setNumThreads(1);
  BM_Ours(state);
  cv::setNumThreads(previous);
}

vtkNew<vtkImageData> MaskImage(int n, const std::vector<std::uint8_t>& mask)
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(n, n, n);
  vtkNew<vtkUnsignedCharArray> values;
  values->SetName("Mask");
  values->SetNumberOfTuples(static_cast<vtkIdType>(mask.size()));
  std::memcpy(values->GetPointer(0), mask.data(), mask.size());
  image->GetPointData()->SetScalars(values);
  return image;
}

// The 0/1 mask as float values (VTK's smoothing keeps the input's type).
vtkNew<vtkImageData> FloatImage(int n, const std::vector<std::uint8_t>& mask)
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(n, n, n);
  vtkNew<vtkFloatArray> values;
  values->SetName("Band");
  values->SetNumberOfTuples(static_cast<vtkIdType>(mask.size()));
  for (std::size_t i = 0; i < mask.size(); ++i)
  {
    values->SetValue(static_cast<vtkIdType>(i), mask[i] ? 1.0f : 0.0f);
  }
  image->GetPointData()->SetScalars(values);
  return image;
}

void BM_VtkSmoothGradient(benchmark::State& state)
{
  const int n = static_cast<int>(state.range(0));
  // VTK's smoothing is dense: its cost does not depend on what it smooths,
  // so the 0/1 mask stands for the band.
  const auto mask = BallLikeMask(n);
  vtkNew<vtkImageData> image = FloatImage(n, mask);
  vtkNew<vtkImageGaussianSmooth> smooth;
  smooth->SetInputData(image);
  smooth->SetDimensionality(3);
  smooth->SetStandardDeviations(3.0, 3.0, 3.0);
  smooth->SetRadiusFactors(3.0, 3.0, 3.0);
  vtkNew<vtkImageGradient> gradient;
  gradient->SetInputConnection(smooth->GetOutputPort());
  gradient->SetDimensionality(3);
  gradient->Update(); // warm-up
  for (auto _ : state)
  {
    smooth->Modified();
    gradient->Update();
    benchmark::DoNotOptimize(gradient->GetOutput()->GetScalarPointer());
  }
  state.SetItemsProcessed(state.iterations() * n * n * n);
}

// Inside voxels' distance to the outside (`inverted`: the outside voxels' to
// the inside).
void VtkDistance(benchmark::State& state, bool inverted)
{
  const int n = static_cast<int>(state.range(0));
  auto mask = BallLikeMask(n);
  if (inverted)
  {
    for (auto& v : mask)
    {
      v = v ? 0 : 1;
    }
  }
  vtkNew<vtkImageData> image = MaskImage(n, mask);
  vtkNew<vtkImageEuclideanDistance> distance;
  distance->SetInputData(image);
  distance->SetDimensionality(3);
  distance->InitializeOn();
  distance->Update(); // warm-up
  for (auto _ : state)
  {
    distance->Modified();
    distance->Update();
    benchmark::DoNotOptimize(distance->GetOutput()->GetScalarPointer());
  }
  state.SetItemsProcessed(state.iterations() * n * n * n);
}

void BM_VtkEuclideanDistance(benchmark::State& state)
{
  VtkDistance(state, false);
}

void BM_VtkEuclideanDistanceOutside(benchmark::State& state)
{
  VtkDistance(state, true);
}

void Sizes(benchmark::internal::Benchmark* b)
{
  for (int n : kSizes)
  {
    b->Arg(n);
  }
  b->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
}

BENCHMARK(BM_Ours)->Apply(Sizes);
BENCHMARK(BM_Ours_OneThread)->Apply(Sizes);
BENCHMARK(BM_VtkSmoothGradient)->Apply(Sizes);
BENCHMARK(BM_VtkEuclideanDistance)->Apply(Sizes);
BENCHMARK(BM_VtkEuclideanDistanceOutside)->Apply(Sizes);

// Console output as usual, and the real and process CPU time per
// (benchmark, size) in ms.
class TableReporter : public benchmark::ConsoleReporter
{
public:
  std::map<std::string, std::map<int, double>> Milliseconds, CpuMilliseconds;

  void ReportRuns(const std::vector<Run>& runs) override
  {
    benchmark::ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs)
    {
      const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
      if ((run.run_type != Run::RT_Iteration && !median) || run.error_occurred || run.iterations == 0)
      {
        continue;
      }
      const std::string name = run.run_name.str();
      const auto slash = name.find('/');
      const std::string family = name.substr(0, slash);
      const int n = std::stoi(name.substr(slash + 1));
      this->Milliseconds[family][n] = run.GetAdjustedRealTime(); // the unit is ms (Sizes)
      this->CpuMilliseconds[family][n] = run.GetAdjustedCPUTime();
    }
  }

  static double Get(const std::map<std::string, std::map<int, double>>& table, const char* family, int n)
  {
    auto f = table.find(family);
    return f == table.end() || !f->second.count(n) ? std::nan("") : f->second.at(n);
  }
  double Real(const char* family, int n) const { return Get(this->Milliseconds, family, n); }
  double Cpu(const char* family, int n) const { return Get(this->CpuMilliseconds, family, n); }
};

} // namespace

int main(int argc, char** argv)
{
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv))
  {
    return 1;
  }
  TableReporter t;
  benchmark::RunSpecifiedBenchmarks(&t);
  benchmark::Shutdown();
  std::printf("\n3D driver field, sigma 3 voxels, band 4 voxels: wall ms (process CPU ms)\n");
  std::printf("| size | ours (SD + band + blur + gradient) | ours, 1 thread | VTK smooth + gradient | "
              "VTK distance, inside | VTK distance, outside | VTK (smooth + gradient + one distance) / ours | "
              "with both distances | CPU ratio, one distance |\n|---|---|---|---|---|---|---|---|---|\n");
  for (int n : kSizes)
  {
    const double ours = t.Real("BM_Ours", n), oursCpu = t.Cpu("BM_Ours", n);
    const double sg = t.Real("BM_VtkSmoothGradient", n), sgCpu = t.Cpu("BM_VtkSmoothGradient", n);
    const double in = t.Real("BM_VtkEuclideanDistance", n), inCpu = t.Cpu("BM_VtkEuclideanDistance", n);
    const double out = t.Real("BM_VtkEuclideanDistanceOutside", n);
    const double outCpu = t.Cpu("BM_VtkEuclideanDistanceOutside", n);
    std::printf("| %d³ | %.1f (%.1f) | %.1f | %.1f (%.1f) | %.1f (%.1f) | %.1f (%.1f) | %.1fx | %.1fx | %.1fx |\n", n,
      ours, oursCpu, t.Real("BM_Ours_OneThread", n), sg, sgCpu, in, inCpu, out, outCpu, (sg + in) / ours,
      (sg + in + out) / ours, (sgCpu + inCpu) / oursCpu);
  }
  std::printf("Threads: OpenCV %d; VTK multithreader default %d, SMP backend %s (%d threads), "
              "imaging SMP %s\n",
    cv::getNumThreads(), vtkMultiThreader::GetGlobalDefaultNumberOfThreads(), vtkSMPTools::GetBackend(),
    vtkSMPTools::GetEstimatedNumberOfThreads(),
    vtkThreadedImageAlgorithm::GetGlobalDefaultEnableSMP() ? "on" : "off");
  return 0;
}
