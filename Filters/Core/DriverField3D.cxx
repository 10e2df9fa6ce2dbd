/**
 * @file DriverField3D.cxx
 * @brief Exact 3D signed distance, band, separable blur and gradient of a
 * voxel mask (conventions in DriverField3D.h).
 */
#include "DriverField3D.h"

#include "DriverField.h" // kMinimumBlurSigmaPixels, kSquarePixelTolerance

#include <opencv2/core.hpp>
#include <opencv2/core/hal/hal.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <new>
#include <sstream>

namespace bubbleflow
{

struct DriverField3DScratch
{
  std::vector<std::uint8_t> Inside, Band;
  std::vector<std::uint32_t> D2; ///< squared voxel-centre distance to the other class
  std::vector<float> Blurred;    ///< the blur's intermediate pass
  /// Per row (k ny + j): the first and one past the last x that can be
  /// nonzero in the current blur pass (First >= Last: the row is zero).
  std::vector<int> First, Last, NextFirst, NextLast;
};

namespace
{

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
/// x values gathered at a time by the y and z passes (one cache line of floats).
constexpr int kBlock = 16;

// Work arrays of one thread: a line's classes and heights, the hull.
struct LineWork
{
  std::vector<std::uint8_t> M;
  std::vector<std::uint32_t> H2, Out;
  std::vector<std::int64_t> Sites, Offsets;
  explicit LineWork(int n)
    : M(n)
    , H2(n)
    , Out(n)
    , Sites(n + 2)
    , Offsets(n + 2)
  {
  }
};

// One separable pass on a line of n voxels of classes m (0/1): out[t] =
// min over sites s of (t - s)^2 + h2[s], where the sites for a voxel of class
// c are the voxels of class c with a finite height (h2: squared distance to
// the other class within the axes already done, kNone if none) and the
// voxels of the other class (height 0). As
// in DriverField.cxx, each run of one class only needs its own voxels and its
// one or two bounding voxels: a site beyond the bound is never nearer than
// the bound itself (height 0, strictly between). With `border` the voxels at
// -1 and n are of the other class (the all-inside volume). kNone where a
// run has no site. Integer hull tests (exact: coordinates < 2^15, offsets
// < 2^32, products < 2^49).
void LineEnvelope(const std::uint8_t* m, const std::uint32_t* h2, int n, bool border, LineWork& w,
  std::uint32_t* out)
{
  std::int64_t* sites = w.Sites.data();
  std::int64_t* c = w.Offsets.data();
  int a = 0;
  while (a < n)
  {
    int b = a;
    while (b + 1 < n && m[b + 1] == m[a])
    {
      ++b;
    }
    int count = 0;
    auto add = [&](std::int64_t u, std::int64_t height) {
      const std::int64_t cu = u * u + height;
      // Drop the top q when the new site u takes over no later than q did.
      while (count >= 2 &&
        (cu - c[count - 1]) * (sites[count - 1] - sites[count - 2]) <=
          (c[count - 1] - c[count - 2]) * (u - sites[count - 1]))
      {
        --count;
      }
      sites[count] = u;
      c[count] = cu;
      ++count;
    };
    if (a > 0 || border)
    {
      add(a - 1, 0);
    }
    if (h2)
    {
      for (int t = a; t <= b; ++t)
      {
        if (h2[t] != kNone)
        {
          add(t, h2[t]);
        }
      }
    }
    if (b + 1 < n || border)
    {
      add(b + 1, 0);
    }
    if (count == 0)
    {
      std::fill(out + a, out + b + 1, kNone);
      a = b + 1;
      continue;
    }
    int t = a;
    for (int k = 0; k < count && t <= b; ++k)
    {
      int end = b + 1;
      if (k + 1 < count)
      {
        // Site k + 1 is strictly nearer for t > (c1 - c0) / (2 (s1 - s0)).
        const std::int64_t num = c[k + 1] - c[k];
        const std::int64_t den = 2 * (sites[k + 1] - sites[k]);
        std::int64_t first = num / den;
        first += (num % den != 0 && num < 0) ? 0 : 1; // floor + 1
        end = static_cast<int>(std::max<std::int64_t>(t, std::min<std::int64_t>(b + 1, first)));
      }
      const std::int64_t s = sites[k];
      const std::int64_t h = c[k] - s * s;
      for (; t < end; ++t)
      {
        out[t] = static_cast<std::uint32_t>((t - s) * (t - s) + h);
      }
    }
    a = b + 1;
  }
}

// Squared distances of every voxel to the nearest voxel centre of the other
// class, into s.D2: x rows by two scans, then y and z lines gathered kBlock
// x at a time through LineEnvelope.
void SquaredDistances(const Grid3D& g, bool border, DriverField3DScratch& s)
{
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const std::size_t slice = static_cast<std::size_t>(nx) * ny;
  const std::uint8_t* inside = s.Inside.data();
  std::uint32_t* d2 = s.D2.data();
  // x rows: the 1D distance to the other class by a forward and a backward
  // scan (the envelope of the first axis has only the run's bounds as sites).
  cv::parallel_for_(cv::Range(0, nz * ny), [&](const cv::Range& r) {
    std::vector<std::uint32_t> left(nx);
    for (int row = r.start; row < r.end; ++row)
    {
      const std::size_t at = static_cast<std::size_t>(row) * nx;
      const std::uint8_t* m = inside + at;
      std::uint32_t* out = d2 + at;
      left[0] = border ? 1 : kNone;
      for (int i = 1; i < nx; ++i)
      {
        left[i] = m[i] != m[i - 1] ? 1 : (left[i - 1] == kNone ? kNone : left[i - 1] + 1);
      }
      std::uint32_t right = border ? 1 : kNone;
      for (int i = nx - 1; i >= 0; --i)
      {
        if (i + 1 < nx)
        {
          right = m[i] != m[i + 1] ? 1 : (right == kNone ? kNone : right + 1);
        }
        const std::uint32_t d = std::min(left[i], right);
        out[i] = d == kNone ? kNone : d * d;
      }
    }
  });
  // Lines along an axis of length n and stride `stride`, kBlock x at a time.
  auto pass = [&](int outer, int n, std::size_t outerStride, std::size_t stride) {
    cv::parallel_for_(cv::Range(0, outer), [&](const cv::Range& r) {
      std::vector<LineWork> w(kBlock, LineWork(n));
      for (int o = r.start; o < r.end; ++o)
      {
        for (int x0 = 0; x0 < nx; x0 += kBlock)
        {
          const int bx = std::min(kBlock, nx - x0);
          for (int t = 0; t < n; ++t)
          {
            const std::size_t at = o * outerStride + t * stride + x0;
            for (int i = 0; i < bx; ++i)
            {
              w[i].M[t] = inside[at + i];
              w[i].H2[t] = d2[at + i];
            }
          }
          for (int i = 0; i < bx; ++i)
          {
            LineEnvelope(w[i].M.data(), w[i].H2.data(), n, border, w[i], w[i].Out.data());
          }
          for (int t = 0; t < n; ++t)
          {
            const std::size_t at = o * outerStride + t * stride + x0;
            for (int i = 0; i < bx; ++i)
            {
              d2[at + i] = w[i].Out[t];
            }
          }
        }
      }
    });
  };
  if (ny > 1 || border)
  {
    pass(nz, ny, slice, static_cast<std::size_t>(nx)); // y lines, one z slice per job
  }
  if (nz > 1 || border)
  {
    pass(ny, nz, static_cast<std::size_t>(nx), slice); // z lines, one y row per job
  }
}

// Band (0/1), the signed distance (optional) and the rows' band x ranges.
void BandAndSignedDistance(const Grid3D& g, double bandRadiusVoxels, DriverField3DScratch& s,
  float* sd)
{
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const double radius = bandRadiusVoxels + 1e-4; // DriverField.cxx's slack
  const std::uint32_t limit = static_cast<std::uint32_t>(
    std::min(std::floor(radius * radius), static_cast<double>(kNone - 1)));
  const float h = static_cast<float>(g.spacing[0]);
  cv::parallel_for_(cv::Range(0, nz * ny), [&](const cv::Range& r) {
    for (int row = r.start; row < r.end; ++row)
    {
      const std::size_t at = static_cast<std::size_t>(row) * nx;
      const std::uint32_t* d = s.D2.data() + at;
      const std::uint8_t* m = s.Inside.data() + at;
      std::uint8_t* b = s.Band.data() + at;
      int first = nx, last = 0;
      for (int i = 0; i < nx; ++i)
      {
        b[i] = d[i] <= limit ? 1 : 0;
        if (b[i])
        {
          first = std::min(first, i);
          last = i + 1;
        }
      }
      s.First[row] = first;
      s.Last[row] = last;
      if (sd)
      {
        // As DriverField.cxx: a vectorised square root (std::sqrt is not, for
        // errno), then (dist - 0.5) (h - 2 h m), the same float as -(dist - 0.5) h inside.
        float* out = sd + at;
        for (int i = 0; i < nx; ++i)
        {
          out[i] = static_cast<float>(d[i]);
        }
        cv::hal::sqrt32f(out, out, nx);
        const float twoH = 2.0f * h;
        for (int i = 0; i < nx; ++i)
        {
          out[i] = (out[i] - 0.5f) * (h - twoH * static_cast<float>(m[i]));
        }
      }
    }
  });
}

// One Gaussian pass along y or z on whole rows: out row = sum_t kernel[t] *
// in row (clamped index), only over rows that can be nonzero; updates the
// rows' ranges.
void BlurRows(const Grid3D& g, const std::vector<float>& kernel, bool alongZ, const float* in,
  float* out, DriverField3DScratch& s)
{
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const int radius = static_cast<int>(kernel.size() / 2);
  const int n = alongZ ? nz : ny;
  cv::parallel_for_(cv::Range(0, nz * ny), [&](const cv::Range& r) {
    for (int row = r.start; row < r.end; ++row)
    {
      const int k = row / ny, j = row % ny;
      const int t0 = alongZ ? k : j;
      int first = nx, last = 0;
      for (int t = -radius; t <= radius; ++t)
      {
        const int u = std::min(std::max(t0 + t, 0), n - 1);
        const int src = alongZ ? u * ny + j : k * ny + u;
        first = std::min(first, s.First[src]);
        last = std::max(last, s.Last[src]);
      }
      float* o = out + static_cast<std::size_t>(row) * nx;
      std::fill(o, o + nx, 0.0f);
      s.NextFirst[row] = first;
      s.NextLast[row] = last;
      for (int t = -radius; t <= radius; ++t)
      {
        const int u = std::min(std::max(t0 + t, 0), n - 1);
        const int src = alongZ ? u * ny + j : k * ny + u;
        if (s.First[src] >= s.Last[src])
        {
          continue;
        }
        const float w = kernel[t + radius];
        const float* in0 = in + static_cast<std::size_t>(src) * nx;
        for (int i = s.First[src]; i < s.Last[src]; ++i)
        {
          o[i] += w * in0[i];
        }
      }
    }
  });
  s.First.swap(s.NextFirst);
  s.Last.swap(s.NextLast);
}

// The band blurred (x rows, then y, then z), normalised to a maximum of 1,
// and its central-difference gradient per world unit.
bool BlurAndGradient(const Grid3D& g, double sigmaVoxels, DriverField3DScratch& s,
  DriverField3DResult& result, std::string& error)
{
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const std::size_t size = g.Size();
  std::vector<float>& field = result.Field;
  field.resize(size);
  s.Blurred.resize(size);
  const bool blur = sigmaVoxels >= kMinimumBlurSigmaPixels;
  // DriverField.cxx's kernel rule (and its slack for sigma / h just above a third).
  const int taps = blur ? 2 * static_cast<int>(std::ceil(3.0 * sigmaVoxels - 1e-9)) + 1 : 1;
  std::vector<float> kernel(1, 1.0f);
  if (blur)
  {
    const cv::Mat k = cv::getGaussianKernel(taps, sigmaVoxels, CV_32F);
    kernel.assign(k.ptr<float>(0), k.ptr<float>(0) + taps);
  }
  const int radius = taps / 2;
  // x pass: band -> Field, each row's range grown by the radius.
  cv::parallel_for_(cv::Range(0, nz * ny), [&](const cv::Range& r) {
    std::vector<float> padded(nx + 2 * radius);
    for (int row = r.start; row < r.end; ++row)
    {
      const std::size_t at = static_cast<std::size_t>(row) * nx;
      float* o = field.data() + at;
      std::fill(o, o + nx, 0.0f);
      if (s.First[row] >= s.Last[row])
      {
        continue;
      }
      const std::uint8_t* b = s.Band.data() + at;
      for (int i = -radius; i < nx + radius; ++i)
      {
        padded[i + radius] = b[std::min(std::max(i, 0), nx - 1)];
      }
      const int first = std::max(0, s.First[row] - radius);
      const int last = std::min(nx, s.Last[row] + radius);
      for (int i = first; i < last; ++i)
      {
        const float* p = padded.data() + i;
        float v = 0.0f;
        for (int t = 0; t < taps; ++t)
        {
          v += kernel[t] * p[t];
        }
        o[i] = v;
      }
      // The replicated border only reaches `radius` voxels in, where a band
      // voxel on the row's end already widened the range.
      s.First[row] = first;
      s.Last[row] = last;
    }
  });
  BlurRows(g, kernel, false, field.data(), s.Blurred.data(), s);
  BlurRows(g, kernel, true, s.Blurred.data(), field.data(), s);

  float maximum = 0.0f;
  for (float v : field)
  {
    maximum = std::max(maximum, v);
  }
  if (!(maximum > 0.0f))
  {
    error = "the 3D driver field is zero everywhere (internal error: empty band)";
    return false;
  }
  result.GradientX.resize(size);
  result.GradientY.resize(size);
  result.GradientZ.resize(size);
  const float scale = static_cast<float>(0.5 / g.spacing[0]);
  const std::size_t slice = static_cast<std::size_t>(nx) * ny;
  cv::parallel_for_(cv::Range(0, nz), [&](const cv::Range& r) {
    for (int k = r.start; k < r.end; ++k)
    {
      for (std::size_t i = k * slice; i < (k + 1) * slice; ++i)
      {
        field[i] /= maximum; // a division: the maximum becomes exactly 1
      }
    }
  });
  cv::parallel_for_(cv::Range(0, nz), [&](const cv::Range& r) {
    for (int k = r.start; k < r.end; ++k)
    {
      const int k0 = std::max(k - 1, 0), k1 = std::min(k + 1, nz - 1);
      for (int j = 0; j < ny; ++j)
      {
        const int j0 = std::max(j - 1, 0), j1 = std::min(j + 1, ny - 1);
        const std::size_t at = k * slice + static_cast<std::size_t>(j) * nx;
        const float* f = field.data() + at;
        const float* fy0 = field.data() + k * slice + static_cast<std::size_t>(j0) * nx;
        const float* fy1 = field.data() + k * slice + static_cast<std::size_t>(j1) * nx;
        const float* fz0 = field.data() + k0 * slice + static_cast<std::size_t>(j) * nx;
        const float* fz1 = field.data() + k1 * slice + static_cast<std::size_t>(j) * nx;
        float* gx = result.GradientX.data() + at;
        float* gy = result.GradientY.data() + at;
        float* gz = result.GradientZ.data() + at;
        for (int i = 0; i < nx; ++i)
        {
          gy[i] = (fy1[i] - fy0[i]) * scale;
          gz[i] = (fz1[i] - fz0[i]) * scale;
        }
        gx[0] = (f[std::min(1, nx - 1)] - f[0]) * scale;
        for (int i = 1; i + 1 < nx; ++i)
        {
          gx[i] = (f[i + 1] - f[i - 1]) * scale;
        }
        if (nx > 1)
        {
          gx[nx - 1] = (f[nx - 1] - f[nx - 2]) * scale;
        }
      }
    }
  });
  return true;
}

bool Fail(std::string& error, const std::ostringstream& os)
{
  error = os.str();
  return false;
}

bool Validate(const Grid3D& g, const std::uint8_t* mask, const DriverField3DParameters& p,
  std::string& error)
{
  std::ostringstream os;
  if (g.nx <= 0 || g.ny <= 0 || g.nz <= 0)
  {
    os << "the target volume is empty (" << g.nx << " x " << g.ny << " x " << g.nz << " voxels)";
    return Fail(error, os);
  }
  if (std::max({ g.nx, g.ny, g.nz }) >= kMaximumSideVoxels)
  {
    os << "the target volume " << g.nx << " x " << g.ny << " x " << g.nz << " has a side of "
       << kMaximumSideVoxels << " voxels or more; resample it (a slab that thin is a 2D image)";
    return Fail(error, os);
  }
  if (g.Size() > p.MaximumVoxels)
  {
    os << "the target volume has " << g.Size() << " voxels (" << g.nx << " x " << g.ny << " x "
       << g.nz << "), over the cap MaximumVoxels = " << p.MaximumVoxels
       << "; resample it to fewer voxels or raise the cap";
    return Fail(error, os);
  }
  if (!mask)
  {
    error = "no target mask values were given";
    return false;
  }
  for (double h : g.spacing)
  {
    if (!(std::isfinite(h) && h > 0.0))
    {
      os << "the volume spacing must be positive and finite (got " << g.spacing[0] << " x "
         << g.spacing[1] << " x " << g.spacing[2] << ")";
      return Fail(error, os);
    }
  }
  const double hmax = std::max({ g.spacing[0], g.spacing[1], g.spacing[2] });
  const double hmin = std::min({ g.spacing[0], g.spacing[1], g.spacing[2] });
  if (hmax - hmin > kSquarePixelTolerance * hmax)
  {
    os << "anisotropic voxels (spacing " << g.spacing[0] << " x " << g.spacing[1] << " x "
       << g.spacing[2] << ") are not supported; resample the target volume to cubic voxels";
    return Fail(error, os);
  }
  for (const double origin : g.origin)
  {
    if (!std::isfinite(origin))
    {
      error = "the volume origin must be finite";
      return false;
    }
  }
  if (!(std::isfinite(p.BandWidth) && p.BandWidth > 0.0))
  {
    os << "BandWidth must be a positive, finite length in world units (got " << p.BandWidth << ")";
    return Fail(error, os);
  }
  if (!(std::isfinite(p.BlurSigma) && p.BlurSigma > 0.0))
  {
    os << "BlurSigma must be a positive, finite length in world units (got " << p.BlurSigma << ")";
    return Fail(error, os);
  }
  const int largest = std::max({ g.nx, g.ny, g.nz });
  if (p.BlurSigma / g.spacing[0] > largest)
  {
    os << "BlurSigma " << p.BlurSigma << " (" << p.BlurSigma / g.spacing[0]
       << " voxels) is larger than the volume (" << largest
       << " voxels): the field would be flat; use a smaller BlurSigma";
    return Fail(error, os);
  }
  return true;
}

bool Compute(const Grid3D& g, const std::uint8_t* mask, const DriverField3DParameters& p,
  DriverField3DResult& result, std::string& error)
{
  if (!Validate(g, mask, p, error))
  {
    return false;
  }
  using Clock = std::chrono::steady_clock;
  auto seconds = [](Clock::time_point from) {
    return std::chrono::duration<double>(Clock::now() - from).count();
  };
  Clock::time_point start = Clock::now();
  if (!result.Scratch)
  {
    result.Scratch = std::make_shared<DriverField3DScratch>();
  }
  DriverField3DScratch& s = *result.Scratch;
  const std::size_t size = g.Size();
  const std::size_t rows = static_cast<std::size_t>(g.ny) * g.nz;
  s.Inside.resize(size);
  std::atomic<std::size_t> insideCount{ 0 };
  cv::parallel_for_(cv::Range(0, g.nz), [&](const cv::Range& r) {
    const std::size_t slice = static_cast<std::size_t>(g.nx) * g.ny;
    std::size_t count = 0;
    for (std::size_t i = r.start * slice; i < r.end * slice; ++i)
    {
      const std::uint8_t v = mask[i] != 0 ? 1 : 0;
      s.Inside[i] = v;
      count += v;
    }
    insideCount += count;
  });
  const std::size_t count = insideCount;
  if (count == 0)
  {
    error = "the target volume has no inside voxels; check Threshold/InvertMask";
    return false;
  }
  const bool allInside = count == size;
  result.Seconds.Mask = seconds(start);
  start = Clock::now();

  s.D2.resize(size);
  s.Band.resize(size);
  s.First.resize(rows);
  s.Last.resize(rows);
  s.NextFirst.resize(rows);
  s.NextLast.resize(rows);
  SquaredDistances(g, allInside, s);
  const double h = g.spacing[0];
  const int largest = std::max({ g.nx, g.ny, g.nz });
  // The 2D band radius from voxel centres: half a voxel to the surface plus
  // the half width, at least one voxel.
  const double bandRadiusVoxels = std::min(std::max(0.5 * p.BandWidth / h, 0.5), 4.0 * largest) + 0.5;
  float* sd = nullptr;
  if (p.ComputeSignedDistance)
  {
    result.SignedDistance.resize(size);
    sd = result.SignedDistance.data();
  }
  else
  {
    result.SignedDistance.clear();
  }
  BandAndSignedDistance(g, bandRadiusVoxels, s, sd);
  result.Seconds.Distance = seconds(start);
  start = Clock::now();

  if (!BlurAndGradient(g, p.BlurSigma / h, s, result, error))
  {
    return false;
  }
  result.Seconds.Blur = seconds(start);
  result.InsideCount = count;
  result.TargetVolume = static_cast<double>(count) * g.VoxelVolume();
  return true;
}

} // namespace

bool ComputeDriverField3D(const Grid3D& grid, const std::uint8_t* mask,
  const DriverField3DParameters& params, DriverField3DResult& result, std::string& error)
{
  try
  {
    return Compute(grid, mask, params, result, error);
  }
  catch (const cv::Exception& e)
  {
    error = std::string("OpenCV failed while computing the 3D driver field: ") + e.what();
  }
  catch (const std::bad_alloc&)
  {
    std::ostringstream os;
    os << "out of memory computing the driver field of a " << grid.nx << " x " << grid.ny << " x "
       << grid.nz << " volume";
    error = os.str();
  }
  catch (const std::exception& e)
  {
    error = std::string("the 3D driver field failed: ") + e.what();
  }
  return false;
}

} // namespace bubbleflow
