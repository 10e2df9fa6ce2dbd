// Driver field through the VTK pipeline: vtkImageToDriverField::Update()
// after a new BlurSigma, against the core call it wraps
// (bubbleflow::ComputeDriverField exactly as BenchDriverField's
// BM_WholeFieldVsOpenCv runs it: the filter's defaults, sigma 3 px, band
// 4 px, a reused result), on the same disk-like mask (a "TargetMask"
// unsigned char point array, as the Target Image Reader gives).
//
// BM_FilterVsCore runs the core and the filter alternately in one loop (so
// both see the same machine load; the machine has 2 cores shared with other
// work) and reports their ratio as a counter; manual time = the filter.
// BlurSigma alternates between 3.0 and 2.9 (the same kernel size, 19) so
// every Update re-executes. BM_FilterWithConsumerVsCore does the same with a
// vtkPassThrough downstream that keeps a shallow copy of the previous output
// between runs, as ParaView's vtkPVPostFilter does behind every proxy.
// Threads: library defaults, as BenchDriverField (OpenCV's pool).
// Each side runs once untimed first (first touch of fresh memory is slow in
// this VM). A table of times and ratios (medians with repetitions) follows
// the usual output:
//   bin/BenchDriverFieldFilter --benchmark_min_time=0.5 --benchmark_repetitions=3 \
//     --benchmark_report_aggregates_only=true
#include "DriverField.h"
#include "vtkImageToDriverField.h"

#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPassThrough.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"

#include <opencv2/core.hpp>

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace
{
constexpr double kBandWidth = 4.0; // pixels (spacing 1): the filter defaults
constexpr double kSigma = 3.0;
constexpr double kOtherSigma = 2.9; // same kernel size as kSigma: 2 ceil(3 sigma) + 1 = 19
const std::vector<int> kSizes{ 512, 1024, 2048 };

// A disk of radius 3n/8 with a wavy edge (BenchDriverField's mask).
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

// The core call, as BenchDriverField's Ours.
struct Core
{
  cv::Mat Mask;
  bubbleflow::Grid2D Grid;
  bubbleflow::DriverFieldParameters Params;
  bubbleflow::DriverFieldResult Result;
  std::string Error;

  explicit Core(const cv::Mat& mask)
    : Mask(mask)
  {
    this->Grid.nx = mask.cols;
    this->Grid.ny = mask.rows;
    this->Params.BandWidth = kBandWidth;
    this->Params.BlurSigma = kSigma;
    this->Params.ComputeSignedDistance = true;
    this->Run(); // warm-up
  }
  bool Run()
  {
    const bool ok = bubbleflow::ComputeDriverField(
      this->Grid, this->Mask.ptr<std::uint8_t>(), this->Params, this->Result, this->Error);
    benchmark::DoNotOptimize(this->Result.Field.data());
    return ok;
  }
};

// The same mask as a vtkImageData with a "TargetMask" unsigned char array.
vtkSmartPointer<vtkImageData> MaskImage(const cv::Mat& mask)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(mask.cols, mask.rows, 1);
  vtkNew<vtkUnsignedCharArray> values;
  values->SetName("TargetMask");
  values->SetNumberOfTuples(static_cast<vtkIdType>(mask.cols) * mask.rows);
  std::memcpy(values->GetPointer(0), mask.data, mask.total());
  image->GetPointData()->SetScalars(values);
  return image;
}

// The filter (optionally with a consumer downstream), one Update per Run
// with the other BlurSigma.
struct Filter
{
  vtkNew<vtkImageToDriverField> Field;
  vtkNew<vtkPassThrough> Consumer;
  vtkAlgorithm* Last;
  bool Flip = false;

  Filter(const cv::Mat& mask, bool consumer)
  {
    this->Field->SetInputData(MaskImage(mask));
    this->Field->SetBandWidth(kBandWidth);
    this->Consumer->SetInputConnection(this->Field->GetOutputPort());
    this->Last = consumer ? static_cast<vtkAlgorithm*>(this->Consumer) : this->Field.Get();
    this->Run(); // warm-up: both sigmas once
    this->Run();
  }
  bool Run()
  {
    this->Flip = !this->Flip;
    this->Field->SetBlurSigma(this->Flip ? kOtherSigma : kSigma);
    this->Last->Update();
    vtkDataArray* field = this->Field->GetOutput()->GetPointData()->GetArray("DriverField");
    benchmark::DoNotOptimize(field);
    return field != nullptr;
  }
};

void FilterVsCore(benchmark::State& state, bool consumer)
{
  const int n = static_cast<int>(state.range(0));
  const cv::Mat mask = DiskLikeMask(n);
  Core core(mask);
  Filter filter(mask, consumer);
  using Clock = std::chrono::steady_clock;
  double filterTotal = 0.0, coreTotal = 0.0;
  for (auto _ : state)
  {
    const auto t0 = Clock::now();
    if (!core.Run())
    {
      state.SkipWithError(core.Error.c_str());
      break;
    }
    const auto t1 = Clock::now();
    if (!filter.Run())
    {
      state.SkipWithError("the filter gave no DriverField");
      break;
    }
    const auto t2 = Clock::now();
    const double filterSeconds = std::chrono::duration<double>(t2 - t1).count();
    coreTotal += std::chrono::duration<double>(t1 - t0).count();
    filterTotal += filterSeconds;
    state.SetIterationTime(filterSeconds);
  }
  const double iterations = static_cast<double>(state.iterations());
  if (iterations > 0)
  {
    state.counters["core_ms"] = 1e3 * coreTotal / iterations;
    state.counters["ratio"] = filterTotal / coreTotal;
  }
  state.SetItemsProcessed(state.iterations() * n * n);
}

void BM_FilterVsCore(benchmark::State& state)
{
  FilterVsCore(state, false);
}

void BM_FilterWithConsumerVsCore(benchmark::State& state)
{
  FilterVsCore(state, true);
}

void SizeArgs(benchmark::internal::Benchmark* b)
{
  for (int n : kSizes)
  {
    b->Arg(n);
  }
  b->Unit(benchmark::kMillisecond);
  b->UseManualTime();
}

BENCHMARK(BM_FilterVsCore)->Apply(SizeArgs);
BENCHMARK(BM_FilterWithConsumerVsCore)->Apply(SizeArgs);

// Console output as usual, plus per (benchmark, size) the manual time per
// iteration in ms and the counters (plain runs, or the median aggregate).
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
  std::printf("\nDriver field through vtkImageToDriverField::Update (new BlurSigma each run) vs "
              "the core call, band %.1f px, sigma %.1f/%.1f px, %d OpenCV threads (ms; core and "
              "filter alternately in one loop)\n",
    kBandWidth, kSigma, kOtherSigma, cv::getNumThreads());
  std::printf("| size | core | filter | filter / core | core (with consumer run) | filter + "
              "vtkPassThrough | that / core |\n|---|---|---|---|---|---|---|\n");
  for (int n : kSizes)
  {
    const char* a = "BM_FilterVsCore";
    const char* b = "BM_FilterWithConsumerVsCore";
    std::printf("| %d² | %.2f | %.2f | %.2fx | %.2f | %.2f | %.2fx |\n", n, t.Get(a, n, "core_ms"),
      t.Get(a, n), t.Get(a, n, "ratio"), t.Get(b, n, "core_ms"), t.Get(b, n), t.Get(b, n, "ratio"));
  }
  return 0;
}
