/**
 * @file DriverFieldDistance.cxx
 * @brief The 2D driver field's exact signed distance and band
 * (DriverFieldPasses.h): one distance transform for both signs, and the
 * morphology path for small band radii.
 */
#include "DriverFieldPasses.h"

#include <opencv2/core/hal/hal.hpp>
#include <opencv2/imgproc.hpp>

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
namespace field_detail
{
// Band membership is compared with this slack (pixels) so that the distance
// transform path and the morphology path agree on pixels exactly at the radius.
constexpr double kBandTolerancePixels = 1e-4;

namespace
{
// ---------------------------------------------------------------------------
// Exact signed Euclidean distance transform, both signs in one pass pair.
//
// For every pixel the squared distance D2 from its centre to the nearest
// pixel centre of the other class (inside vs outside), in integers: exact,
// the same numbers as the two cv::distanceTransform(DIST_MASK_PRECISE) calls
// (one per class) this replaces, at a fraction of their cost (BenchDriverField
// times both).
//  1. Columns: G(x, y) = rows from (x, y) to the nearest pixel of the other
//     class in column x (NoPixel if the column has none). One array serves
//     both signs: from a pixel of class c, the vertical distance in column x'
//     to the other class is G(x', y) if (x', y) has class c, else 0.
//  2. Rows: D2(x, y) = min over x' of (x - x')^2 + g(x')^2, the lower envelope
//     of parabolas (Felzenszwalb & Huttenlocher), kept as a convex hull with
//     integer cross-multiplied tests (no division while building it; one
//     per surviving site to find where it hands over). Split the row into runs
//     of one class [a, b]: for x in the run, a site x' beyond the run is never
//     nearer than the run's bounding pixel a - 1 or b + 1 (other class, g = 0,
//     strictly between), so each run is its own small envelope over its
//     pixels (height G) and its one or two bounding pixels (height 0). Every
//     pixel is a site once and a query once; rows are independent (threads).
// The band test and the signed distance are written in the same row loop.

/// Largest image side for 64-bit hull tests (products < 2^62); larger sides
/// use 128-bit products and an integer division (slower, as exact).
constexpr int kMaximumNarrowSidePixels = 1 << 20;
__extension__ typedef __int128 WideInt; // GCC and Clang on 64-bit targets

template <typename T>
constexpr T NoPixel()
{
  return std::numeric_limits<T>::max();
}

// Phase 1 for columns [x0, x1): forward then backward scan of the 0/1 mask.
// T holds every finite G (< ny) and NoPixel<T>() (>= ny).
template <typename T>
void ColumnDistances(const cv::Mat& inside, cv::Mat& g, int x0, int x1)
{
  const int ny = inside.rows;
  constexpr T none = NoPixel<T>();
  {
    T* gr = g.ptr<T>(0);
    for (int x = x0; x < x1; ++x)
    {
      gr[x] = none;
    }
  }
  for (int y = 1; y < ny; ++y)
  {
    const std::uint8_t* m = inside.ptr<std::uint8_t>(y);
    const std::uint8_t* mp = inside.ptr<std::uint8_t>(y - 1);
    const T* gp = g.ptr<T>(y - 1);
    T* gr = g.ptr<T>(y);
    for (int x = x0; x < x1; ++x)
    {
      const T up = gp[x] == none ? none : static_cast<T>(gp[x] + 1);
      gr[x] = m[x] != mp[x] ? T(1) : up;
    }
  }
  for (int y = ny - 2; y >= 0; --y)
  {
    const std::uint8_t* m = inside.ptr<std::uint8_t>(y);
    const std::uint8_t* mn = inside.ptr<std::uint8_t>(y + 1);
    const T* gn = g.ptr<T>(y + 1);
    T* gr = g.ptr<T>(y);
    for (int x = x0; x < x1; ++x)
    {
      const T below = gn[x] == none ? none : static_cast<T>(gn[x] + 1);
      gr[x] = std::min(gr[x], m[x] != mn[x] ? T(1) : below);
    }
  }
}

/// Pixels written at a time by the row pass's fill (it may write up to
/// kFillChunk - 1 entries past the row: RowWork::D2 has that slack).
constexpr int kFillChunk = 8;

// Work arrays of one thread's rows.
struct RowWork
{
  std::vector<std::int64_t> Sites, Offsets; ///< hull sites s and s^2 + h^2
  std::vector<float> D2;                    ///< squared distances of the row (+ slack)
  explicit RowWork(int nx)
    : Sites(nx + 2)
    , Offsets(nx + 2)
    , D2(nx + kFillChunk)
  {
  }
};

// Phase 2 for one row of a 0/1 mask: the squared distance of every pixel to
// the nearest pixel centre of the other class, in w.D2 (float: exact below
// 2^24, correctly rounded above).
template <typename T, typename Product>
void RowDistances(const std::uint8_t* m, const T* g, int nx, RowWork& w)
{
  std::int64_t* sites = w.Sites.data();
  std::int64_t* c = w.Offsets.data();
  float* d2 = w.D2.data();
  int a = 0;
  while (a < nx)
  {
    // The run [a, b] of m[a]'s class (the mask is 0/1).
    const void* other = std::memchr(m + a, m[a] ^ 1, static_cast<std::size_t>(nx - a));
    const int b = other ? static_cast<int>(static_cast<const std::uint8_t*>(other) - m) - 1 : nx - 1;
    // Lower envelope of (x - s)^2 + h^2 = x^2 - 2 s x + c, c = s^2 + h^2, as a
    // stack of sites in increasing s (top two in registers). Site j after i
    // is nearer for x > X(i, j) = (c_j - c_i) / (2 (s_j - s_i)); the top q is
    // dropped for a new site u when X(q, u) <= X(p, q) (p below q): q is then
    // never strictly the nearest. Integer products, exact (Product is 64-bit
    // up to kMaximumNarrowSidePixels, 128-bit beyond).
    int n = 0;
    std::int64_t sq = 0, cq = 0, sp = 0, cp = 0;
    auto add = [&](std::int64_t u, std::int64_t h2) {
      const std::int64_t cu = u * u + h2;
      while (n >= 2 &&
        static_cast<Product>(cu - cq) * (sq - sp) <= static_cast<Product>(cq - cp) * (u - sq))
      {
        --n;
        sq = sp;
        cq = cp;
        if (n >= 2)
        {
          sp = sites[n - 2];
          cp = c[n - 2];
        }
      }
      sites[n] = u;
      c[n] = cu;
      ++n;
      sp = sq;
      cp = cq;
      sq = u;
      cq = cu;
    };
    if (a > 0)
    {
      add(a - 1, 0);
    }
    constexpr T none = NoPixel<T>();
    for (int x = a; x <= b; ++x)
    {
      if (g[x] != none)
      {
        add(x, static_cast<std::int64_t>(g[x]) * g[x]);
      }
    }
    if (b + 1 < nx)
    {
      add(b + 1, 0);
    }
    // Site k is the nearest on [x, floor(X(k, k + 1)) + 1): fill it in chunks
    // (no data-dependent branch per pixel; a chunk may run past the segment,
    // the next segment or the slack takes the excess).
    int x = a;
    for (int k = 0; k < n; ++k)
    {
      int end = b + 1;
      if (k + 1 < n)
      {
        const std::int64_t num = c[k + 1] - c[k];
        const std::int64_t den = 2 * (sites[k + 1] - sites[k]);
        std::int64_t first;
        if (std::is_same<Product, std::int64_t>::value)
        {
          // Double quotient, floored by truncation and a fix for negatives
          // (no libm call). Exact: within the run's range (|X| <= 2^20) a
          // non-integer X is >= 1 / den >= 2^-21 from an integer, and the
          // rounding error is below 2^-32; |X| < 2^42 elsewhere. (The wide
          // path's integers are exact for any side below 2^26.)
          const double q = static_cast<double>(num) / static_cast<double>(den);
          first = static_cast<std::int64_t>(q);
          first += q < static_cast<double>(first) ? 0 : 1;
        }
        else
        {
          first = num / den; // den > 0; floor for negative num
          first += (num % den != 0 && num < 0) ? 0 : 1;
        }
        end = first < x ? x : (first > b + 1 ? b + 1 : static_cast<int>(first));
      }
      const double s = static_cast<double>(sites[k]);
      const double h2 = static_cast<double>(c[k] - sites[k] * sites[k]);
      for (int x0 = x; x0 < end; x0 += kFillChunk)
      {
        for (int i = 0; i < kFillChunk; ++i)
        {
          const double dx = (x0 + i) - s;
          d2[x0 + i] = static_cast<float>(dx * dx + h2); // exact in double
        }
      }
      x = std::max(x, end);
    }
    a = b + 1;
  }
}

// The band's squared pixel-centre distance limit: the same integer test as
// the disk of BandFromMorphology, so both paths give the same band.
std::int64_t BandLimitSquared(double bandRadiusPixels)
{
  const double radius = bandRadiusPixels + kBandTolerancePixels;
  return static_cast<std::int64_t>(std::floor(radius * radius));
}

// Band (0/1) and, if `sd` is given (CV_32F, the mask's size), the signed
// distance times h, of a 0/1 mask with pixels of both classes.
template <typename T, typename Product>
void SignedDistanceAndBand(const cv::Mat& inside, double bandRadiusPixels, float h,
  DriverFieldScratch& s, cv::Mat& band, cv::Mat* sd)
{
  const int nx = inside.cols;
  const int ny = inside.rows;
  s.Columns.create(ny, nx, cv::DataType<T>::type);
  band.create(ny, nx, CV_8U);
  const int threads = std::max(1, cv::getNumThreads());
  // Phase 1 in strips of whole columns, phase 2 in blocks of rows (a few
  // per thread, for a thread slowed by other work on the machine).
  const int strips = std::max(1, std::min(4 * threads, nx / 64));
  cv::parallel_for_(
    cv::Range(0, strips),
    [&](const cv::Range& r) {
      for (int k = r.start; k < r.end; ++k)
      {
        const int x0 = static_cast<int>(static_cast<std::int64_t>(nx) * k / strips);
        const int x1 = static_cast<int>(static_cast<std::int64_t>(nx) * (k + 1) / strips);
        ColumnDistances<T>(inside, s.Columns, x0, x1);
      }
    },
    strips);
  // The band test on the float squared distance is exact while the limit is
  // below 2^24 (a band radius under 4096 pixels); beyond, a distance can only
  // round onto the limit from within one part in 2^24 of it.
  const float bandLimit2 = static_cast<float>(BandLimitSquared(bandRadiusPixels));
  const float twoH = 2.0f * h;
  cv::parallel_for_(
    cv::Range(0, ny),
    [&](const cv::Range& r) {
      RowWork work(nx);
      const float* d2 = work.D2.data();
      const float limit = bandLimit2; // locals: the byte stores cannot alias them (vectorised)
      const float hLocal = h, twoHLocal = twoH;
      const int width = nx;
      for (int y = r.start; y < r.end; ++y)
      {
        const std::uint8_t* m = inside.ptr<std::uint8_t>(y);
        RowDistances<T, Product>(m, s.Columns.ptr<T>(y), nx, work);
        std::uint8_t* b = band.ptr<std::uint8_t>(y);
        for (int x = 0; x < width; ++x)
        {
          b[x] = d2[x] <= limit ? 1 : 0;
        }
        if (sd)
        {
          // Pixel-centre distance less the half pixel to the outline, < 0
          // inside: (dist - 0.5) (h - 2 h m) is (dist - 0.5) h outside and
          // the same float as (0.5 - dist) h inside (m is 0/1).
          float* out = sd->ptr<float>(y);
          cv::hal::sqrt32f(d2, out, nx); // vectorised (std::sqrt is not, for errno)
          for (int x = 0; x < width; ++x)
          {
            out[x] = (out[x] - 0.5f) * (hLocal - twoHLocal * static_cast<float>(m[x]));
          }
        }
      }
    },
    std::min(ny, 8 * threads));
}

// Picks the column type (16-bit while it holds every row distance) and the
// hull's product width.
void SignedDistanceAndBandAnySize(const cv::Mat& inside, double bandRadiusPixels, float h,
  DriverFieldScratch& s, cv::Mat& band, cv::Mat* sd)
{
  const bool narrow = std::max(inside.cols, inside.rows) <= kMaximumNarrowSidePixels;
  const bool shortColumns = inside.rows < NoPixel<std::uint16_t>();
  if (narrow && shortColumns)
  {
    SignedDistanceAndBand<std::uint16_t, std::int64_t>(inside, bandRadiusPixels, h, s, band, sd);
  }
  else if (narrow)
  {
    SignedDistanceAndBand<std::int32_t, std::int64_t>(inside, bandRadiusPixels, h, s, band, sd);
  }
  else if (shortColumns)
  {
    SignedDistanceAndBand<std::uint16_t, WideInt>(inside, bandRadiusPixels, h, s, band, sd);
  }
  else
  {
    SignedDistanceAndBand<std::int32_t, WideInt>(inside, bandRadiusPixels, h, s, band, sd);
  }
}

} // namespace

// Band and signed distance (conventions in DriverField.h).
void BandFromDistances(const Grid2D& grid, const cv::Mat& inside, bool allInside,
  double bandRadiusPixels, DriverFieldScratch& s, cv::Mat& band, float* signedDistance)
{
  const float h = static_cast<float>(grid.spacing[0]);
  if (!allInside)
  {
    cv::Mat sd;
    if (signedDistance)
    {
      sd = cv::Mat(grid.ny, grid.nx, CV_32F, signedDistance);
    }
    SignedDistanceAndBandAnySize(inside, bandRadiusPixels, h, s, band, signedDistance ? &sd : nullptr);
    return;
  }
  // No outside pixel: the ring just beyond the image counts as outside.
  cv::copyMakeBorder(inside, s.Padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  s.PaddedDistance.create(s.Padded.size(), CV_32F);
  SignedDistanceAndBandAnySize(
    s.Padded, bandRadiusPixels, h, s, s.PaddedBand, signedDistance ? &s.PaddedDistance : nullptr);
  const cv::Rect roi(1, 1, grid.nx, grid.ny);
  s.PaddedBand(roi).copyTo(band);
  if (signedDistance)
  {
    cv::Mat sd(grid.ny, grid.nx, CV_32F, signedDistance);
    s.PaddedDistance(roi).copyTo(sd);
  }
}

// Same band as BandFromDistances, from dilate/erode with the disk of the band
// radius: an outside pixel is in the band iff an inside pixel centre lies
// within the radius (dilation), an inside pixel iff an outside one does
// (erosion). Cost grows with the disk area, so only used for small radii.
void BandFromMorphology(const cv::Mat& inside, bool allInside, double bandRadiusPixels,
  DriverFieldScratch& s, cv::Mat& band)
{
  const double radius = bandRadiusPixels + kBandTolerancePixels;
  const int k = static_cast<int>(std::floor(radius));
  cv::Mat disk(2 * k + 1, 2 * k + 1, CV_8U, cv::Scalar(0));
  for (int y = -k; y <= k; ++y)
  {
    for (int x = -k; x <= k; ++x)
    {
      if (x * x + y * y <= radius * radius)
      {
        disk.at<std::uint8_t>(y + k, x + k) = 1;
      }
    }
  }
  cv::Mat& dilated = s.Dilated;
  cv::Mat& eroded = s.Eroded;
  // Default border values make out-of-image pixels neutral (they do not exist),
  // except for an all-inside mask whose surrounding ring counts as outside.
  cv::dilate(inside, dilated, disk, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT,
    cv::morphologyDefaultBorderValue());
  cv::erode(inside, eroded, disk, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT,
    allInside ? cv::Scalar(0) : cv::morphologyDefaultBorderValue());
  cv::subtract(dilated, eroded, band);
}

} // namespace field_detail
} // namespace bubbleflow
