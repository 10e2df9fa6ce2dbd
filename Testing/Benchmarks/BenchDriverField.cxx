// Driver field speed: bubbleflow::ComputeDriverField against a plain VTK
// chain (vtkImageGaussianSmooth + vtkImageGradient) and bare OpenCV
// (GaussianBlur + 2x Sobel), all at the same sigma, on a disk-like mask.
// Threads: library defaults (OpenCV's pool, VTK's threaded imaging).
// Each benchmark runs once untimed first: in this VM the first touch of fresh
// memory costs ~3 ms per MB and would otherwise dominate the large sizes.
// Ours reuses its result (and scratch) across iterations, as bare OpenCV
// reuses its output Mats; VTK allocates new outputs on every Update.
// A table of times and ratios is printed after the usual benchmark output.
#include "DriverField.h"

#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkImageGaussianSmooth.h"
#include "vtkImageGradient.h"
#include "vtkNew.h"
#include "vtkPointData.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace
{
constexpr double kBandWidth = 4.0; // pixels (spacing 1): the filter defaults
constexpr double kSigma = 3.0;

// A disk of radius 3n/8 with a wavy edge (so the outline is not a perfect circle).
cv::Mat DiskLikeMask(int n)
{
  cv::Mat mask(n, n, CV_8U);
  const double c = 0.5 * n;
  for (int j = 0; j < n; ++j)
  {
    auto* row = mask.ptr<std::uint8_t>(j);
    for (int i = 0; i < n; ++i)
    {
      const double a = std::atan2(j - c, i - c);
      const double r = 0.375 * n * (1.0 + 0.05 * std::sin(5.0 * a));
      row[i] = std::hypot(i - c, j - c) <= r ? 1 : 0;
    }
  }
  return mask;
}

void RunOurs(benchmark::State& state, bool signedDistance)
{
  const int n = static_cast<int>(state.range(0));
  const cv::Mat mask = DiskLikeMask(n);
  bubbleflow::Grid2D grid;
  grid.nx = n;
  grid.ny = n;
  bubbleflow::DriverFieldParameters params;
  params.BandWidth = kBandWidth;
  params.BlurSigma = kSigma;
  params.ComputeSignedDistance = signedDistance;
  bubbleflow::DriverFieldResult result; // reused across iterations, as a filter re-run would
  std::string error;
  // Warm-up outside the timing (first touch of fresh pages is slow in a VM).
  bubbleflow::ComputeDriverField(grid, mask.ptr<std::uint8_t>(), params, result, error);
  for (auto _ : state)
  {
    if (!bubbleflow::ComputeDriverField(grid, mask.ptr<std::uint8_t>(), params, result, error))
    {
      state.SkipWithError(error.c_str());
      break;
    }
    benchmark::DoNotOptimize(result.Field.data());
  }
  state.SetItemsProcessed(state.iterations() * n * n);
}

void BM_Ours_FieldOnly(benchmark::State& state)
{
  RunOurs(state, false);
}

void BM_Ours_WithSignedDistance(benchmark::State& state)
{
  RunOurs(state, true);
}

void BM_VtkSmoothGradient(benchmark::State& state)
{
  const int n = static_cast<int>(state.range(0));
  const cv::Mat mask = DiskLikeMask(n);
  vtkNew<vtkImageData> image;
  image->SetDimensions(n, n, 1);
  vtkNew<vtkFloatArray> values;
  values->SetName("Band");
  values->SetNumberOfTuples(static_cast<vtkIdType>(n) * n);
  for (vtkIdType p = 0; p < values->GetNumberOfTuples(); ++p)
  {
    values->SetValue(p, mask.data[p]);
  }
  image->GetPointData()->SetScalars(values);
  vtkNew<vtkImageGaussianSmooth> smooth;
  smooth->SetInputData(image);
  smooth->SetDimensionality(2);
  smooth->SetStandardDeviations(kSigma, kSigma, 0.0);
  smooth->SetRadiusFactors(3.0, 3.0, 0.0); // same support as ours: 3 sigma
  vtkNew<vtkImageGradient> gradient;
  gradient->SetInputConnection(smooth->GetOutputPort());
  gradient->SetDimensionality(2);
  gradient->Update(); // warm-up
  for (auto _ : state)
  {
    smooth->Modified();
    gradient->Update();
    benchmark::DoNotOptimize(gradient->GetOutput()->GetScalarPointer());
  }
  state.SetItemsProcessed(state.iterations() * n * n);
}

void BM_OpenCvBlurSobel(benchmark::State& state)
{
  const int n = static_cast<int>(state.range(0));
  cv::Mat band;
  DiskLikeMask(n).convertTo(band, CV_32F);
  const int ksize = 2 * static_cast<int>(std::ceil(3.0 * kSigma)) + 1;
  cv::Mat blurred, gx, gy;
  for (int warm = 0; warm < 2; ++warm) // warm-up, then the timed loop
  {
    cv::GaussianBlur(band, blurred, cv::Size(ksize, ksize), kSigma, kSigma, cv::BORDER_REPLICATE);
    cv::Sobel(blurred, gx, CV_32F, 1, 0, 3, 0.125, 0.0, cv::BORDER_REPLICATE);
    cv::Sobel(blurred, gy, CV_32F, 0, 1, 3, 0.125, 0.0, cv::BORDER_REPLICATE);
  }
  for (auto _ : state)
  {
    cv::GaussianBlur(band, blurred, cv::Size(ksize, ksize), kSigma, kSigma, cv::BORDER_REPLICATE);
    cv::Sobel(blurred, gx, CV_32F, 1, 0, 3, 0.125, 0.0, cv::BORDER_REPLICATE);
    cv::Sobel(blurred, gy, CV_32F, 0, 1, 3, 0.125, 0.0, cv::BORDER_REPLICATE);
    benchmark::DoNotOptimize(gy.data);
  }
  state.SetItemsProcessed(state.iterations() * n * n);
}

void Sizes(benchmark::internal::Benchmark* b)
{
  for (int n : { 512, 1024, 2048, 4096 })
  {
    b->Arg(n);
  }
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK(BM_Ours_FieldOnly)->Apply(Sizes);
BENCHMARK(BM_Ours_WithSignedDistance)->Apply(Sizes);
BENCHMARK(BM_VtkSmoothGradient)->Apply(Sizes);
BENCHMARK(BM_OpenCvBlurSobel)->Apply(Sizes);

// Console output as usual, plus the mean real time per (benchmark, size).
class TableReporter : public benchmark::ConsoleReporter
{
public:
  std::map<std::string, std::map<int, double>> Milliseconds;

  void ReportRuns(const std::vector<Run>& runs) override
  {
    benchmark::ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs)
    {
      if (run.run_type != Run::RT_Iteration || run.error_occurred || run.iterations == 0)
      {
        continue;
      }
      const std::string name = run.benchmark_name();
      const auto slash = name.find('/');
      const std::string family = name.substr(0, slash);
      const int size = std::stoi(name.substr(slash + 1));
      this->Milliseconds[family][size] =
        1e3 * run.real_accumulated_time / static_cast<double>(run.iterations);
    }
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
  TableReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  auto& t = reporter.Milliseconds;
  std::printf("\nDriver field, sigma %.1f px, band %.1f px, %d OpenCV threads (times in ms)\n", kSigma,
    kBandWidth, cv::getNumThreads());
  std::printf("| size | ours field | ours +SD | VTK smooth+grad | OpenCV blur+2 Sobel | VTK/ours | "
              "ours/OpenCV | VTK/ours+SD | ours+SD/OpenCV |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (int n : { 512, 1024, 2048, 4096 })
  {
    auto get = [&](const char* f) {
      auto it = t.find(f);
      if (it == t.end() || !it->second.count(n))
        return std::nan("");
      return it->second.at(n);
    };
    const double ours = get("BM_Ours_FieldOnly");
    const double oursSd = get("BM_Ours_WithSignedDistance");
    const double vtk = get("BM_VtkSmoothGradient");
    const double cvBare = get("BM_OpenCvBlurSobel");
    std::printf("| %d² | %.2f | %.2f | %.1f | %.2f | %.1f× | %.2f× | %.1f× | %.2f× |\n", n, ours, oursSd,
      vtk, cvBare, vtk / ours, ours / cvBare, vtk / oursSd, oursSd / cvBare);
  }
  return 0;
}
