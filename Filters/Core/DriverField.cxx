#include "DriverField.h"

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

/// Rectangles of the sparse blur: computed (Spans) and zero (Gaps).
struct BandCover
{
  std::vector<cv::Rect> Spans, Gaps;
};

struct DriverFieldScratch
{
  BandCover Cover;
  cv::Mat Inside, Band, Dilated, Eroded, Padded, PaddedBand, PaddedDistance;
  cv::Mat Columns; ///< rows to the nearest pixel of the other class, same column (CV_16U or CV_32S)
};

namespace
{

// Band membership is compared with this slack (pixels) so that the distance
// transform path and the morphology path agree on pixels exactly at the radius.
constexpr double kBandTolerancePixels = 1e-4;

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
