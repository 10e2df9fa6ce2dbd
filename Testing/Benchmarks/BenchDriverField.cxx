// Driver field speed: the whole default field (bubbleflow::ComputeDriverField
// with the filter's defaults: band, blur, gradient and the signed distance)
// side by side with bare OpenCV (GaussianBlur + 2x Sobel) at the same sigma,
// on a disk-like mask; also the field without the signed distance, the whole
// field on one thread, the two exact OpenCV distance transforms the signed
// distance used to cost, and a plain VTK chain (vtkImageGaussianSmooth +
// vtkImageGradient).
//
// BM_WholeFieldVsOpenCv runs ours and bare OpenCV alternately in one loop
// (so both see the same machine load) and reports their ratio as a counter,
// with ours split into stages (mask, band + signed distance, blur +
// gradient). Threads: library defaults (OpenCV's pool; GaussianBlur and Sobel
// do not split work across it in OpenCV 4.6 without IPP, ours does).
// Each benchmark runs once untimed first: in this VM the first touch of fresh
// memory costs ~3 ms per MB and would otherwise dominate the large sizes.
// Ours reuses its result (and scratch) across iterations, as bare OpenCV
// reuses its output Mats; VTK allocates new outputs on every Update.
// A table of times and ratios (medians when repetitions are asked for) is
// printed after the usual benchmark output:
//   bin/BenchDriverField --benchmark_min_time=0.2 --benchmark_repetitions=3 \
//     --benchmark_report_aggregates_only=true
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

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace
{
constexpr double kBandWidth = 4.0; // pixels (spacing 1): the filter defaults
constexpr double kSigma = 3.0;
const std::vector<int> kSizes{ 512, 1024, 2048, 4096 };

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

// Ours with the filter's defaults (or without the signed distance).
struct Ours
{
  cv::Mat Mask;
  bubbleflow::Grid2D Grid;
  bubbleflow::DriverFieldParameters Params;
  bubbleflow::DriverFieldResult Result; // reused across iterations, as a filter re-run would
  std::string Error;

  Ours(int n, bool signedDistance)
    : Mask(DiskLikeMask(n))
  {
    this->Grid.nx = n;
    this->Grid.ny = n;
    this->Params.BandWidth = kBandWidth;
    this->Params.BlurSigma = kSigma;
    this->Params.ComputeSignedDistance = signedDistance;
    this->Run(); // warm-up outside the timing (first touch of fresh pages is slow in a VM)
  }
  bool Run()
  {
    return bubbleflow::ComputeDriverField(
      this->Grid, this->Mask.ptr<std::uint8_t>(), this->Params, this->Result, this->Error);
  }
};

// Bare OpenCV: GaussianBlur of the float mask and its two Sobel derivatives.
struct BareOpenCv
{
  cv::Mat Band, Blurred, Gx, Gy;
  int KernelSize;

  explicit BareOpenCv(int n)
    : KernelSize(2 * static_cast<int>(std::ceil(3.0 * kSigma)) + 1)
  {
    DiskLikeMask(n).convertTo(this->Band, CV_32F);
    this->Run(); // warm-up
  }
  void Run()
  {
    cv::GaussianBlur(this->Band, this->Blurred, cv::Size(this->KernelSize, this->KernelSize), kSigma,
      kSigma, cv::BORDER_REPLICATE);
    cv::Sobel(this->Blurred, this->Gx, CV_32F, 1, 0, 3, 0.125, 0.0, cv::BORDER_REPLICATE);
    cv::Sobel(this->Blurred, this->Gy, CV_32F, 0, 1, 3, 0.125, 0.0, cv::BORDER_REPLICATE);
    benchmark::DoNotOptimize(this->Gy.data);
  }
};

// Ours and bare OpenCV alternately; manual time = ours.
void BM_WholeFieldVsOpenCv(benchmark::State& state)
{
  const int n = static_cast<int>(state.range(0));
  Ours ours(n, true);
  BareOpenCv bare(n);
  using Clock = std::chrono::steady_clock;
  double oursTotal = 0.0, bareTotal = 0.0, mask = 0.0, band = 0.0, blur = 0.0;
  for (auto _ : state)
  {
    const auto t0 = Clock::now();
    if (!ours.Run())
    {
      state.SkipWithError(ours.Error.c_str());
      break;
    }
    benchmark::DoNotOptimize(ours.Result.Field.data());
    const auto t1 = Clock::now();
    bare.Run();
    const auto t2 = Clock::now();
    const double oursSeconds = std::chrono::duration<double>(t1 - t0).count();
    oursTotal += oursSeconds;
    bareTotal += std::chrono::duration<double>(t2 - t1).count();
    mask += ours.Result.Seconds.Mask;
    band += ours.Result.Seconds.Band;
    blur += ours.Result.Seconds.Blur;
    state.SetIterationTime(oursSeconds);
  }
  const double iterations = static_cast<double>(state.iterations());
  if (iterations > 0)
  {
    state.counters["opencv_ms"] = 1e3 * bareTotal / iterations;
    state.counters["ratio"] = oursTotal / bareTotal;
    state.counters["mask_ms"] = 1e3 * mask / iterations;
    state.counters["band_sd_ms"] = 1e3 * band / iterations;
    state.counters["blur_grad_ms"] = 1e3 * blur / iterations;
  }
  state.SetItemsProcessed(state.iterations() * n * n);
}

void RunOurs(benchmark::State& state, bool signedDistance, int threads)
{
  const int n = static_cast<int>(state.range(0));
  const int previousThreads = cv::getNumThreads();
  if (threads > 0)
  {
    cv::setNumThreads(threads);
  }
  Ours ours(n, signedDistance);
  for (auto _ : state)
  {
    if (!ours.Run())
    {
      state.SkipWithError(ours.Error.c_str());
      break;
    }
    benchmark::DoNotOptimize(ours.Result.Field.data());
  }
  cv::setNumThreads(previousThreads);
  state.SetItemsProcessed(state.iterations() * n * n);
}

void BM_Ours_WholeField(benchmark::State& state)
{
  RunOurs(state, true, 0);
}

void BM_Ours_WholeField_OneThread(benchmark::State& state)
{
  RunOurs(state, true, 1);
}

void BM_Ours_FieldOnly(benchmark::State& state)
{
  RunOurs(state, false, 0);
}

void BM_OpenCvBlurSobel(benchmark::State& state)
{
  const int n = static_cast<int>(state.range(0));
  BareOpenCv bare(n);
  for (auto _ : state)
  {
    bare.Run();
  }
  state.SetItemsProcessed(state.iterations() * n * n);
}

// The same on one thread: GaussianBlur and Sobel do not use OpenCV's pool
// here (OpenCV 4.6 without IPP), so this matches BM_OpenCvBlurSobel.
void BM_OpenCvBlurSobel_OneThread(benchmark::State& state)
{
  const int n = static_cast<int>(state.range(0));
  const int previousThreads = cv::getNumThreads();
  cv::setNumThreads(1);
  BareOpenCv bare(n);
  for (auto _ : state)
  {
    bare.Run();
  }
  cv::setNumThreads(previousThreads);
  state.SetItemsProcessed(state.iterations() * n * n);
}

// What the signed distance cost before: two exact OpenCV transforms.
void BM_OpenCvTwoExactDistanceTransforms(benchmark::State& state)
{
  const int n = static_cast<int>(state.range(0));
  const cv::Mat inside = DiskLikeMask(n);
  cv::Mat outside, distIn, distOut;
  cv::compare(inside, 0, outside, cv::CMP_EQ);
  auto run = [&] {
    cv::distanceTransform(inside, distIn, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    cv::distanceTransform(outside, distOut, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    benchmark::DoNotOptimize(distOut.data);
  };
  run(); // warm-up
  for (auto _ : state)
  {
    run();
  }
  state.SetItemsProcessed(state.iterations() * n * n);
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

void SizeArgs(benchmark::internal::Benchmark* b)
{
  for (int n : kSizes)
  {
    b->Arg(n);
  }
  b->Unit(benchmark::kMillisecond);
}

void Sizes(benchmark::internal::Benchmark* b)
{
  SizeArgs(b);
  b->UseRealTime();
}

BENCHMARK(BM_WholeFieldVsOpenCv)->Apply(SizeArgs)->UseManualTime();
BENCHMARK(BM_Ours_WholeField)->Apply(Sizes);
BENCHMARK(BM_Ours_WholeField_OneThread)->Apply(Sizes);
BENCHMARK(BM_Ours_FieldOnly)->Apply(Sizes);
BENCHMARK(BM_OpenCvBlurSobel)->Apply(Sizes);
BENCHMARK(BM_OpenCvBlurSobel_OneThread)->Apply(Sizes);
BENCHMARK(BM_OpenCvTwoExactDistanceTransforms)->Apply(Sizes);
BENCHMARK(BM_VtkSmoothGradient)->Apply(Sizes);

// Console output as usual, plus per (benchmark, size): the real time per
// iteration in ms and the counters, from the plain runs or, with
// repetitions, the median aggregate.
class TableReporter : public benchmark::ConsoleReporter
{
public:
  struct Entry
  {
    double Milliseconds{ std::nan("") };
    std::map<std::string, double> Counters;
  };
  std::map<std::string, std::map<int, Entry>> Table;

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
      std::string name = run.run_name.str();
      const auto slash = name.find('/');
      const std::string family = name.substr(0, slash);
      const int size = std::stoi(name.substr(slash + 1));
      Entry& e = this->Table[family][size];
      e.Milliseconds = run.GetAdjustedRealTime() *
        (run.time_unit == benchmark::kMillisecond ? 1.0
            : run.time_unit == benchmark::kMicrosecond ? 1e-3
            : run.time_unit == benchmark::kNanosecond  ? 1e-6
                                                       : 1e3);
      for (const auto& c : run.counters)
      {
        e.Counters[c.first] = c.second.value;
      }
    }
  }

  double Get(const char* family, int n, const char* counter = nullptr) const
  {
    auto f = this->Table.find(family);
    if (f == this->Table.end() || !f->second.count(n))
    {
      return std::nan("");
    }
    const Entry& e = f->second.at(n);
    if (!counter)
    {
      return e.Milliseconds;
    }
    auto c = e.Counters.find(counter);
    return c == e.Counters.end() ? std::nan("") : c->second;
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

  const TableReporter& t = reporter;
  std::printf("\nDriver field, sigma %.1f px, band %.1f px, %d OpenCV threads (times in ms)\n", kSigma,
    kBandWidth, cv::getNumThreads());
  std::printf("Side by side (ours and bare OpenCV alternately in one loop):\n");
  std::printf("| size | whole default field | OpenCV blur + 2 Sobel | ratio | mask | band + SD | "
              "blur + gradient |\n|---|---|---|---|---|---|---|\n");
  for (int n : kSizes)
  {
    const char* f = "BM_WholeFieldVsOpenCv";
    std::printf("| %d² | %.2f | %.2f | %.2fx | %.2f | %.2f | %.2f |\n", n, t.Get(f, n),
      t.Get(f, n, "opencv_ms"), t.Get(f, n, "ratio"), t.Get(f, n, "mask_ms"), t.Get(f, n, "band_sd_ms"),
      t.Get(f, n, "blur_grad_ms"));
  }
  std::printf("Separate runs:\n");
  std::printf("| size | whole field | whole, 1 thread | field only (no SD) | OpenCV blur + 2 Sobel | "
              "same, 1 thread | 2 OpenCV exact EDTs | VTK smooth + gradient | whole / OpenCV | "
              "VTK / whole |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (int n : kSizes)
  {
    const double whole = t.Get("BM_Ours_WholeField", n);
    const double bare = t.Get("BM_OpenCvBlurSobel", n);
    const double vtk = t.Get("BM_VtkSmoothGradient", n);
    std::printf("| %d² | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.1f | %.2fx | %.1fx |\n", n, whole,
      t.Get("BM_Ours_WholeField_OneThread", n), t.Get("BM_Ours_FieldOnly", n), bare,
      t.Get("BM_OpenCvBlurSobel_OneThread", n), t.Get("BM_OpenCvTwoExactDistanceTransforms", n), vtk,
      whole / bare, vtk / whole);
  }
  return 0;
}
