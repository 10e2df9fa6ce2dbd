#include "DriverField.h"
#include "DriverFieldPasses.h"

#include <opencv2/core.hpp>
#include <opencv2/core/hal/hal.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <new>
#include <sstream>
#include <type_traits>
#include <vector>

namespace bubbleflow
{
using field_detail::BandFromDistances;
using field_detail::BandFromMorphology;


namespace
{


bool IsPositiveFinite(double v)
{
  return std::isfinite(v) && v > 0.0;
}

std::string Describe(const char* what, double value)
{
  std::ostringstream os;
  os << what << " must be a positive, finite length in world units (got " << value << ")";
  return os.str();
}

// Wraps a float vector of grid size as a cv::Mat header (no copy).
cv::Mat WrapFloat(std::vector<float>& values, const Grid2D& grid)
{
  values.resize(grid.Size());
  return cv::Mat(grid.ny, grid.nx, CV_32F, values.data());
}

// A blur wider than the image gives a flat field: refused.
bool CheckSigmaFitsImage(
  const char* name, double sigma, double sigmaPixels, int largest, std::string& error)
{
  if (!std::isfinite(sigmaPixels) || sigmaPixels > largest)
  {
    std::ostringstream os;
    os << name << " " << sigma << " (" << sigmaPixels << " pixels) is larger than the image ("
       << largest << " pixels): the field would be flat; use a smaller " << name;
    error = os.str();
    return false;
  }
  return true;
}

// ---------------------------------------------------------------------------
// Sparse blur: the band is a thin ring along the outline and the Gaussian
// kernel is cut at its half-width, so the blurred field and its gradient are
// exactly zero farther than half-width + 1 pixels (the reach) from every band
// pixel. The image is cut into strips of kStripRows rows; in each strip the
// columns within the reach of a band pixel of the strip's rows +- reach form
// the spans, where blur and gradient are computed; the rest (the gaps) is
// written with zeros. OpenCV filters a rectangle of a larger image reading
// the real pixels around it (no BORDER_ISOLATED), so a span's values are the
// whole-image call's.

/// Rows per strip of the sparse blur.
constexpr int kStripRows = 32;
/// Spans of one strip closer than this (pixels) are merged (fewer calls).
constexpr int kSpanMergePixels = 32;

void CoverBand(const cv::Mat& band, int reach, BandCover& cover)
{
  const int nx = band.cols;
  const int ny = band.rows;
  const int strips = (ny + kStripRows - 1) / kStripRows;
  std::vector<std::vector<cv::Rect>> spans(strips), gaps(strips);
  cv::parallel_for_(cv::Range(0, strips), [&](const cv::Range& r) {
    std::vector<std::uint64_t> words(nx / 8 + 1);
    std::vector<std::uint8_t> any(nx);
    for (int i = r.start; i < r.end; ++i)
    {
      const int y0 = i * kStripRows;
      const int y1 = std::min(ny, y0 + kStripRows);
      // any[x] = a band pixel in column x within the strip's rows +- reach
      // (OR of the rows, 8 bytes at a time).
      std::fill(words.begin(), words.end(), std::uint64_t(0));
      for (int y = std::max(0, y0 - reach); y < std::min(ny, y1 + reach); ++y)
      {
        const std::uint8_t* row = band.ptr<std::uint8_t>(y);
        for (int w = 0; w < nx / 8; ++w)
        {
          std::uint64_t v;
          std::memcpy(&v, row + 8 * w, sizeof(v));
          words[w] |= v;
        }
        for (int x = nx / 8 * 8; x < nx; ++x)
        {
          words[nx / 8] |= static_cast<std::uint64_t>(row[x]) << (8 * (x % 8));
        }
      }
      std::memcpy(any.data(), words.data(), static_cast<std::size_t>(nx));
      int start = -1, end = -1; // the span being grown
      auto flush = [&](int next) {
        if (start >= 0)
        {
          spans[i].emplace_back(start, y0, end - start, y1 - y0);
        }
        const int gapEnd = next < 0 ? nx : next;
        const int gapStart = start >= 0 ? end : 0;
        if (gapEnd > gapStart)
        {
          gaps[i].emplace_back(gapStart, y0, gapEnd - gapStart, y1 - y0);
        }
      };
      for (int x = 0; x < nx;)
      {
        const void* hit = std::memchr(any.data() + x, 1, static_cast<std::size_t>(nx - x));
        if (!hit)
        {
          break;
        }
        const int s = static_cast<int>(static_cast<const std::uint8_t*>(hit) - any.data());
        const void* miss = std::memchr(any.data() + s, 0, static_cast<std::size_t>(nx - s));
        x = miss ? static_cast<int>(static_cast<const std::uint8_t*>(miss) - any.data()) : nx;
        const int a = std::max(0, s - reach);
        const int b = std::min(nx, x + reach);
        if (start >= 0 && a <= end + kSpanMergePixels)
        {
          end = b;
        }
        else
        {
          flush(a);
          start = a;
          end = b;
        }
      }
      flush(-1);
    }
  });
  cover.Spans.clear();
  cover.Gaps.clear();
  for (int i = 0; i < strips; ++i)
  {
    cover.Spans.insert(cover.Spans.end(), spans[i].begin(), spans[i].end());
    cover.Gaps.insert(cover.Gaps.end(), gaps[i].begin(), gaps[i].end());
  }
}

// Where one blur's field and gradient go: the field plane and either two
// gradient planes (X, Y) or one array of interleaved (x, y, 0) triples (XYZ,
// a VTK vector array's layout). Every value is written.
struct BlurOutput
{
  float* Field{ nullptr };
  float* X{ nullptr };
  float* Y{ nullptr };
  float* XYZ{ nullptr };
};

// One row of the gradient output: two planes, or triples whose z is 0.
struct PlaneGradient
{
  float* X;
  float* Y;
  static PlaneGradient Row(const BlurOutput& out, std::ptrdiff_t offset)
  {
    return PlaneGradient{ out.X + offset, out.Y + offset };
  }
  void Set(int x, float gx, float gy) const
  {
    this->X[x] = gx;
    this->Y[x] = gy;
  }
};
struct TripleGradient
{
  float* XYZ;
  static TripleGradient Row(const BlurOutput& out, std::ptrdiff_t offset)
  {
    return TripleGradient{ out.XYZ + 3 * offset };
  }
  void Set(int x, float gx, float gy) const
  {
    float* o = this->XYZ + 3 * static_cast<std::ptrdiff_t>(x);
    o[0] = gx;
    o[1] = gy;
    o[2] = 0.0f;
  }
};

// Sobel ksize 3 with BORDER_REPLICATE on `rect` of `f`, times `scale`:
// gx = [-1 0 1] x [1 2 1]^T, gy = [1 2 1] x [-1 0 1]^T (8x the derivative).
// The same float expressions whatever the output layout (bit-identical).
template <typename Out>
void SobelRect(const cv::Mat& f, const cv::Rect& rect, double scale, const BlurOutput& out)
{
  const int nx = f.cols;
  const int ny = f.rows;
  const float k = static_cast<float>(scale);
  for (int y = rect.y; y < rect.y + rect.height; ++y)
  {
    const float* r0 = f.ptr<float>(std::max(y - 1, 0));
    const float* r1 = f.ptr<float>(y);
    const float* r2 = f.ptr<float>(std::min(y + 1, ny - 1));
    const Out o = Out::Row(out, static_cast<std::ptrdiff_t>(y) * nx);
    auto at = [&](int x) {
      const int l = std::max(x - 1, 0);
      const int r = std::min(x + 1, nx - 1);
      o.Set(x, ((r0[r] - r0[l]) + 2.0f * (r1[r] - r1[l]) + (r2[r] - r2[l])) * k,
        ((r2[l] + 2.0f * r2[x] + r2[r]) - (r0[l] + 2.0f * r0[x] + r0[r])) * k);
    };
    const int x0 = rect.x;
    const int x1 = rect.x + rect.width;
    const int inner0 = std::max(x0, 1);
    const int inner1 = std::min(x1, nx - 1);
    for (int x = x0; x < std::min(inner0, x1); ++x)
    {
      at(x);
    }
    for (int x = inner0; x < inner1; ++x) // no clamping: vectorised
    {
      o.Set(x, ((r0[x + 1] - r0[x - 1]) + 2.0f * (r1[x + 1] - r1[x - 1]) + (r2[x + 1] - r2[x - 1])) * k,
        ((r2[x - 1] + 2.0f * r2[x] + r2[x + 1]) - (r0[x - 1] + 2.0f * r0[x] + r0[x + 1])) * k);
    }
    for (int x = std::max(inner1, inner0); x < x1; ++x)
    {
      at(x);
    }
  }
}

// The 0/1 band blurred with sigmaPixels, normalised to a maximum of 1, and its
// Sobel gradient per world unit (conventions in DriverField.h), computed on
// the band's cover only.
// `zeroed`: every output value is 0 already (vectors grown from empty), so
// the gaps need no writing.
bool BlurBand(const cv::Mat& band, const Grid2D& grid, double sigmaPixels, BandCover& cover,
  const BlurOutput& output, bool zeroed, std::string& error)
{
  cv::Mat field(grid.ny, grid.nx, CV_32F, output.Field);
  const std::ptrdiff_t nx = grid.nx;
  const bool blur = sigmaPixels >= kMinimumBlurSigmaPixels;
  // The slack keeps the support unchanged when sigma / spacing rounds just
  // above an integer third (scale invariance: (3 * 0.1) / 0.1 is 3.0000000000000004).
  const int kernelSize = blur ? 2 * static_cast<int>(std::ceil(3.0 * sigmaPixels - 1e-9)) + 1 : 1;
  const cv::Mat kernel = blur ? cv::getGaussianKernel(kernelSize, sigmaPixels, CV_32F) : cv::Mat();
  CoverBand(band, kernelSize / 2 + 1, cover);

  // 1. Blur (8-bit band in, float out: no conversion pass) and its maximum;
  //    zeros in the gaps.
  const int spans = static_cast<int>(cover.Spans.size());
  const int jobs = spans + (zeroed ? 0 : static_cast<int>(cover.Gaps.size()));
  std::vector<float> maxima(spans, 0.0f);
  cv::parallel_for_(cv::Range(0, jobs), [&](const cv::Range& r) {
    for (int k = r.start; k < r.end; ++k)
    {
      if (k < spans)
      {
        const cv::Rect& rect = cover.Spans[k];
        cv::Mat out = field(rect);
        if (blur)
        {
          cv::sepFilter2D(band(rect), out, CV_32F, kernel, kernel, cv::Point(-1, -1), 0.0,
            cv::BORDER_REPLICATE);
        }
        else
        {
          band(rect).convertTo(out, CV_32F);
        }
        double m = 0.0;
        cv::minMaxIdx(out, nullptr, &m);
        maxima[k] = static_cast<float>(m); // exact: a float's value
      }
      else
      {
        const cv::Rect& rect = cover.Gaps[k - spans];
        for (int y = rect.y; y < rect.y + rect.height; ++y)
        {
          const std::ptrdiff_t p = y * nx + rect.x;
          std::fill_n(field.ptr<float>(y) + rect.x, rect.width, 0.0f);
          if (output.XYZ)
          {
            std::fill_n(output.XYZ + 3 * p, 3 * rect.width, 0.0f); // z too
          }
          else
          {
            std::fill_n(output.X + p, rect.width, 0.0f);
            std::fill_n(output.Y + p, rect.width, 0.0f);
          }
        }
      }
    }
  }, jobs);
  const float maximum = maxima.empty() ? 0.0f : *std::max_element(maxima.begin(), maxima.end());
  if (!(maximum > 0.0f))
  {
    error = "the driver field is zero everywhere (internal error: empty band)";
    return false;
  }

  // 2. Normalise; 3. gradient (Sobel ksize 3 is 8x the per-pixel derivative;
  // 1/(8h) gives per world unit). Two steps, not one: a span's gradient reads
  // its neighbours' normalised values.
  cv::parallel_for_(cv::Range(0, spans), [&](const cv::Range& r) {
    for (int k = r.start; k < r.end; ++k)
    {
      const cv::Rect& rect = cover.Spans[k];
      for (int y = rect.y; y < rect.y + rect.height; ++y)
      {
        float* v = field.ptr<float>(y) + rect.x;
        for (int x = 0; x < rect.width; ++x)
        {
          v[x] /= maximum; // a division: the maximum becomes exactly 1
        }
      }
    }
  }, spans);
  const double gradientScale = 1.0 / (8.0 * grid.spacing[0]);
  cv::parallel_for_(cv::Range(0, spans), [&](const cv::Range& r) {
    for (int k = r.start; k < r.end; ++k)
    {
      if (output.XYZ)
      {
        SobelRect<TripleGradient>(field, cover.Spans[k], gradientScale, output);
      }
      else
      {
        SobelRect<PlaneGradient>(field, cover.Spans[k], gradientScale, output);
      }
    }
  }, spans);
  return true;
}

// `buffers` null: into result's vectors.
bool Compute(const Grid2D& grid, const std::uint8_t* mask, const DriverFieldParameters& params,
  const DriverFieldBuffers* buffers, DriverFieldResult& result, std::string& error)
{
  if (grid.nx <= 0 || grid.ny <= 0)
  {
    std::ostringstream os;
    os << "the target image is empty (" << grid.nx << " x " << grid.ny << " pixels)";
    error = os.str();
    return false;
  }
  if (!mask)
  {
    error = "no target mask values were given";
    return false;
  }
  if (!IsPositiveFinite(grid.spacing[0]) || !IsPositiveFinite(grid.spacing[1]))
  {
    std::ostringstream os;
    os << "the image spacing must be positive and finite (got " << grid.spacing[0] << " x "
       << grid.spacing[1] << ")";
    error = os.str();
    return false;
  }
  if (std::abs(grid.spacing[0] - grid.spacing[1]) >
    kSquarePixelTolerance * std::max(grid.spacing[0], grid.spacing[1]))
  {
    std::ostringstream os;
    os << "non-square pixels (spacing " << grid.spacing[0] << " x " << grid.spacing[1]
       << ") are not supported; resample the target image to square pixels";
    error = os.str();
    return false;
  }
  if (!IsPositiveFinite(params.BandWidth))
  {
    error = Describe("BandWidth", params.BandWidth);
    return false;
  }
  if (!IsPositiveFinite(params.BlurSigma))
  {
    error = Describe("BlurSigma", params.BlurSigma);
    return false;
  }
  if (!std::isfinite(params.CoarseBlurSigma) || params.CoarseBlurSigma < 0.0)
  {
    std::ostringstream os;
    os << "CoarseBlurSigma must be a finite length >= 0 in world units (0 turns the coarse "
          "field off; got "
       << params.CoarseBlurSigma << ")";
    error = os.str();
    return false;
  }
  const double h = grid.spacing[0];
  const int largest = std::max(grid.nx, grid.ny);
  const double sigmaPixels = params.BlurSigma / h;
  if (!CheckSigmaFitsImage("BlurSigma", params.BlurSigma, sigmaPixels, largest, error))
  {
    return false;
  }
  const bool coarse = params.CoarseBlurSigma > 0.0;
  const double coarseSigmaPixels = params.CoarseBlurSigma / h;
  if (coarse &&
    !CheckSigmaFitsImage("CoarseBlurSigma", params.CoarseBlurSigma, coarseSigmaPixels, largest, error))
  {
    return false;
  }
  if (buffers &&
    (!buffers->Field || !buffers->Gradient ||
      (params.ComputeSignedDistance && !buffers->SignedDistance) ||
      (coarse && (!buffers->FieldCoarse || !buffers->GradientCoarse))))
  {
    error = "an output buffer of the driver field is missing (Field and Gradient always, "
            "SignedDistance with ComputeSignedDistance, FieldCoarse and GradientCoarse with "
            "CoarseBlurSigma > 0)";
    return false;
  }
  const double halfWidthPixels = 0.5 * params.BandWidth / h;
  // Band radius measured from pixel centres: outline offset (0.5) plus half width,
  // at least one pixel so the pixels touching the outline always belong to it.
  const double bandRadiusPixels =
    std::min(std::max(halfWidthPixels, 0.5), 4.0 * largest) + 0.5;

  if (!result.Scratch)
  {
    result.Scratch = std::make_shared<DriverFieldScratch>();
  }
  DriverFieldScratch& scratch = *result.Scratch;

  using Clock = std::chrono::steady_clock;
  auto seconds = [](Clock::time_point from) {
    return std::chrono::duration<double>(Clock::now() - from).count();
  };
  Clock::time_point start = Clock::now();

  // 0/1 inside mask, and the inside count.
  cv::Mat& inside = scratch.Inside;
  inside.create(grid.ny, grid.nx, CV_8U);
  std::atomic<std::size_t> insideCount{ 0 };
  cv::parallel_for_(cv::Range(0, grid.ny), [&](const cv::Range& r) {
    // min(v, 1) is 1 for any nonzero byte (vectorised by OpenCV).
    const cv::Mat src(r.size(), grid.nx, CV_8U,
      const_cast<std::uint8_t*>(mask) + static_cast<std::size_t>(r.start) * grid.nx);
    cv::Mat dst = inside.rowRange(r.start, r.end);
    cv::min(src, cv::Scalar(1), dst);
    insideCount += static_cast<std::size_t>(cv::countNonZero(dst));
  }, std::min(grid.ny, 4 * std::max(1, cv::getNumThreads())));
  const std::size_t count = insideCount;
  if (count == 0)
  {
    error = "the target mask has no inside pixels; check Threshold/InvertMask";
    return false;
  }
  const bool allInside = count == grid.Size();
  result.Seconds.Mask = seconds(start);
  start = Clock::now();

  // Where the outputs go: the caller's buffers, or the result's vectors
  // (vectors grown from empty are zero already: their gaps need no writing).
  BlurOutput fine, wide;
  float* signedDistance = nullptr;
  bool fineZeroed = false, wideZeroed = false;
  if (buffers)
  {
    fine = BlurOutput{ buffers->Field, nullptr, nullptr, buffers->Gradient };
    wide = BlurOutput{ buffers->FieldCoarse, nullptr, nullptr, buffers->GradientCoarse };
    signedDistance = buffers->SignedDistance;
    result.Field.clear();
    result.GradientX.clear();
    result.GradientY.clear();
    result.SignedDistance.clear();
    result.FieldCoarse.clear();
    result.GradientCoarseX.clear();
    result.GradientCoarseY.clear();
  }
  else
  {
    fineZeroed = result.Field.empty() && result.GradientX.empty() && result.GradientY.empty();
    fine = BlurOutput{ WrapFloat(result.Field, grid).ptr<float>(),
      WrapFloat(result.GradientX, grid).ptr<float>(), WrapFloat(result.GradientY, grid).ptr<float>(),
      nullptr };
    if (coarse)
    {
      wideZeroed = result.FieldCoarse.empty() && result.GradientCoarseX.empty() &&
        result.GradientCoarseY.empty();
      wide = BlurOutput{ WrapFloat(result.FieldCoarse, grid).ptr<float>(),
        WrapFloat(result.GradientCoarseX, grid).ptr<float>(),
        WrapFloat(result.GradientCoarseY, grid).ptr<float>(), nullptr };
    }
    else
    {
      result.FieldCoarse.clear();
      result.GradientCoarseX.clear();
      result.GradientCoarseY.clear();
    }
    if (params.ComputeSignedDistance)
    {
      signedDistance = WrapFloat(result.SignedDistance, grid).ptr<float>();
    }
    else
    {
      result.SignedDistance.clear();
    }
  }

  cv::Mat& band = scratch.Band;
  if (params.ComputeSignedDistance)
  {
    BandFromDistances(grid, inside, allInside, bandRadiusPixels, scratch, band, signedDistance);
  }
  else if (bandRadiusPixels <= kMaximumMorphologyRadiusPixels)
  {
    BandFromMorphology(inside, allInside, bandRadiusPixels, scratch, band);
  }
  else
  {
    BandFromDistances(grid, inside, allInside, bandRadiusPixels, scratch, band, nullptr);
  }

  result.Seconds.Band = seconds(start);
  start = Clock::now();

  if (!BlurBand(band, grid, sigmaPixels, scratch.Cover, fine, fineZeroed, error))
  {
    return false;
  }
  if (coarse && !BlurBand(band, grid, coarseSigmaPixels, scratch.Cover, wide, wideZeroed, error))
  {
    return false;
  }

  result.Seconds.Blur = seconds(start);
  result.InsideCount = count;
  result.TargetArea = static_cast<double>(count) * grid.PixelArea();
  return true;
}

} // namespace

namespace
{
bool ComputeCatching(const Grid2D& grid, const std::uint8_t* mask,
  const DriverFieldParameters& params, const DriverFieldBuffers* buffers,
  DriverFieldResult& result, std::string& error)
{
  try
  {
    return Compute(grid, mask, params, buffers, result, error);
  }
  catch (const cv::Exception& e)
  {
    error = std::string("OpenCV failed while computing the driver field: ") + e.what();
  }
  catch (const std::bad_alloc&)
  {
    std::ostringstream os;
    os << "out of memory computing the driver field of a " << grid.nx << " x " << grid.ny
       << " image";
    error = os.str();
  }
  catch (const std::exception& e)
  {
    error = std::string("the driver field failed: ") + e.what();
  }
  return false;
}
} // namespace

bool ComputeDriverField(const Grid2D& grid, const std::uint8_t* mask,
  const DriverFieldParameters& params, DriverFieldResult& result, std::string& error)
{
  return ComputeCatching(grid, mask, params, nullptr, result, error);
}

bool ComputeDriverField(const Grid2D& grid, const std::uint8_t* mask,
  const DriverFieldParameters& params, const DriverFieldBuffers& buffers,
  DriverFieldResult& result, std::string& error)
{
  return ComputeCatching(grid, mask, params, &buffers, result, error);
}

} // namespace bubbleflow
