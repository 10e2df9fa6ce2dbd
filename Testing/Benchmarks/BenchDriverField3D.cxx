// 3D driver field speed: bubbleflow::ComputeDriverField3D (exact signed
// distance, band, separable blur, gradient; the 2D filter's defaults: band 4,
// sigma 3 voxels) against the VTK chain the issue names, on the same mask in
// the same run: vtkImageGaussianSmooth (sigma 3, radius factor 3: the same
// support) + vtkImageGradient (3D) on the band, and vtkImageEuclideanDistance
// (Saito, 3D) on the mask. VTK's distance is unsigned and to one class only:
// a signed distance needs two of them, so the VTK time counted against ours
// (a lower bound) includes one. Threads: library defaults (OpenCV's pool for
// ours, VTK's SMP backend for its imaging filters).
// Each benchmark runs once untimed first (first touch of fresh memory is slow
// in this VM); ours reuses its result, VTK allocates its outputs each Update.
//   bin/BenchDriverField3D --benchmark_min_time=0.5
#include "DriverField3D.h"

#include "vtkImageData.h"
#include "vtkImageEuclideanDistance.h"
#include "vtkImageGaussianSmooth.h"
#include "vtkImageGradient.h"
#include "vtkNew.h"
#include "vtkPointData.h"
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

void BM_VtkSmoothGradient(benchmark::State& state)
{
  const int n = static_cast<int>(state.range(0));
  // VTK's smoothing is dense: its cost does not depend on what it smooths,
  // so the 0/1 mask stands for the band.
  const auto mask = BallLikeMask(n);
  vtkNew<vtkImageData> image = MaskImage(n, mask);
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

void BM_VtkEuclideanDistance(benchmark::State& state)
{
  const int n = static_cast<int>(state.range(0));
  const auto mask = BallLikeMask(n);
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

void Sizes(benchmark::internal::Benchmark* b)
{
  for (int n : kSizes)
  {
    b->Arg(n);
  }
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK(BM_Ours)->Apply(Sizes);
BENCHMARK(BM_Ours_OneThread)->Apply(Sizes);
BENCHMARK(BM_VtkSmoothGradient)->Apply(Sizes);
BENCHMARK(BM_VtkEuclideanDistance)->Apply(Sizes);

// Console output as usual, and the real time per (benchmark, size) in ms.
class TableReporter : public benchmark::ConsoleReporter
{
public:
  std::map<std::string, std::map<int, double>> Milliseconds;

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
      this->Milliseconds[name.substr(0, slash)][std::stoi(name.substr(slash + 1))] =
        run.GetAdjustedRealTime(); // the unit is ms (Sizes)
    }
  }

  double Get(const char* family, int n) const
  {
    auto f = this->Milliseconds.find(family);
    return f == this->Milliseconds.end() || !f->second.count(n) ? std::nan("") : f->second.at(n);
  }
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
  std::printf("\n3D driver field, sigma 3 voxels, band 4 voxels, %d OpenCV threads (ms)\n",
    cv::getNumThreads());
  std::printf("| size | ours (SD + band + blur + gradient) | ours, 1 thread | VTK smooth + gradient | "
              "VTK Euclidean distance (one, unsigned) | VTK sum / ours |\n|---|---|---|---|---|---|\n");
  for (int n : kSizes)
  {
    const double ours = t.Get("BM_Ours", n);
    const double vtk = t.Get("BM_VtkSmoothGradient", n) + t.Get("BM_VtkEuclideanDistance", n);
    std::printf("| %d³ | %.1f | %.1f | %.1f | %.1f | %.1fx |\n", n, ours, t.Get("BM_Ours_OneThread", n),
      t.Get("BM_VtkSmoothGradient", n), t.Get("BM_VtkEuclideanDistance", n), vtk / ours);
  }
  return 0;
}
