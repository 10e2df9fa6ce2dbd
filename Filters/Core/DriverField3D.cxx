/**
 * @file DriverField3D.cxx
 * @brief Exact 3D signed distance, band, separable blur and gradient of a
 * voxel mask (conventions in DriverField3D.h).
 *
 * Layout for speed (the results are those of the plain separable passes,
 * float for float): the x and y distance passes run one z slice at a time
 * (the slice stays in the L2 cache, y lines transposed to be contiguous); the
 * z pass gathers one x-z plane at a time with its z lines contiguous and then
 * finishes each row at once (band, signed distance, the band's x blur), so the
 * squared distances are read back only once; the y and z blurs skip rows
 * without band and keep 16 outputs in registers; the normalisation is fused
 * with the gradient. Working arrays live in the result's scratch, so repeated
 * calls allocate nothing.
 */
#include "DriverField3D.h"

#include "DriverField.h" // kMinimumBlurSigmaPixels, kSquarePixelTolerance
#include "DriverField3DPasses.h"

#include <opencv2/core.hpp>
#include <opencv2/core/hal/hal.hpp>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <new>
#include <sstream>

namespace bubbleflow
{

namespace driverfield3d
{
namespace
{

/// Between the passes a voxel's class rides in the top bit of its squared
/// distance (after two axes below 2 (2^15)^2 < 2^31), so the lines carry
/// their classes through the transposes; kCodedNone is "no site yet".
constexpr std::uint32_t kClassBit = 0x80000000u;
constexpr std::uint32_t kCodedNone = 0x7fffffffu;

// dst[c dstStride + r] = src[r srcStride + c] for r < rows, c < cols, in
// tiles that stay in the L1 cache.
template <class T>
void Transpose(const T* src, std::size_t srcStride, int rows, int cols, T* dst, std::size_t dstStride)
{
  constexpr int kTile = 16;
  for (int r0 = 0; r0 < rows; r0 += kTile)
  {
    const int r1 = std::min(rows, r0 + kTile);
    for (int c0 = 0; c0 < cols; c0 += kTile)
    {
      const int c1 = std::min(cols, c0 + kTile);
      for (int r = r0; r < r1; ++r)
      {
        const T* in = src + r * srcStride;
        for (int c = c0; c < c1; ++c)
        {
          dst[c * dstStride + r] = in[c];
        }
      }
    }
  }
}

#if CV_SIMD128
// The 32-bit transpose, 4 x 4 blocks in SIMD registers (bits moved, not
// changed), the edges by the tiles above.
template <>
void Transpose<std::uint32_t>(const std::uint32_t* src, std::size_t srcStride, int rows, int cols,
  std::uint32_t* dst, std::size_t dstStride)
{
  constexpr int kTile = 16;
  const int rows4 = rows & ~3, cols4 = cols & ~3;
  for (int r0 = 0; r0 < rows4; r0 += kTile)
  {
    const int r1 = std::min(rows4, r0 + kTile);
    for (int c0 = 0; c0 < cols4; c0 += kTile)
    {
      const int c1 = std::min(cols4, c0 + kTile);
      for (int r = r0; r < r1; r += 4)
      {
        const std::uint32_t* in = src + r * srcStride;
        for (int c = c0; c < c1; c += 4)
        {
          cv::v_uint32x4 a0 = cv::v_load(in + c), a1 = cv::v_load(in + srcStride + c);
          cv::v_uint32x4 a2 = cv::v_load(in + 2 * srcStride + c), a3 = cv::v_load(in + 3 * srcStride + c);
          cv::v_uint32x4 b0, b1, b2, b3;
          cv::v_transpose4x4(a0, a1, a2, a3, b0, b1, b2, b3);
          std::uint32_t* out = dst + c * dstStride + r;
          cv::v_store(out, b0);
          cv::v_store(out + dstStride, b1);
          cv::v_store(out + 2 * dstStride, b2);
          cv::v_store(out + 3 * dstStride, b3);
        }
      }
    }
  }
  for (int r = 0; r < rows; ++r)
  {
    const std::uint32_t* in = src + r * srcStride;
    for (int c = r < rows4 ? cols4 : 0; c < cols; ++c)
    {
      dst[c * dstStride + r] = in[c];
    }
  }
}
#endif

// The first axis: the squared 1D distance of each voxel of a row to the
// other class, the nearer bound of its run (the first axis's envelope has
// only the run's bounds as sites), with the class bit. With `border` the
// voxels at -1 and n are of the other class.
void RowDistance(const std::uint8_t* m, int n, bool border, std::uint32_t* out)
{
  int a = 0;
  while (a < n)
  {
    int b = a;
    while (b + 1 < n && m[b + 1] == m[a])
    {
      ++b;
    }
    // Distances to the bounds a - 1 and b + 1 where they exist (kNone: no bound).
    const bool left = a > 0 || border, right = b + 1 < n || border;
    const std::uint32_t coded = m[a] ? kClassBit : 0u;
    if (!left && !right)
    {
      std::fill(out + a, out + b + 1, kCodedNone | coded);
    }
    else
    {
      const int far = n + 2; // farther than any bound
      for (int t = a; t <= b; ++t)
      {
        const std::uint32_t d = static_cast<std::uint32_t>(
          std::min(left ? t - a + 1 : far, right ? b + 1 - t : far));
        out[t] = (d * d) | coded;
      }
    }
    a = b + 1;
  }
}

// Writes, for t in [a, b], the lower envelope of the hull's count (>= 1)
// parabolas (sites, offsets c = s^2 + height; both need one spare entry) into
// d2, with the bits `keep`. Its breakpoints increase, so the nearest site only
// moves forward (on a tie either site gives the same value): one step per
// voxel without a branch, a second step in the same voxel is rare.
void WalkHull(std::int64_t* sites, std::int64_t* c, int count, int a, int b, std::uint32_t keep,
  std::uint32_t* d2)
{
  for (int k = 0; k < count; ++k)
  {
    c[k] -= sites[k] * sites[k]; // the site's height
  }
  sites[count] = sites[count - 1];
  c[count] = c[count - 1];
  int k = 0;
  for (int t = a; t <= b; ++t)
  {
    std::int64_t best = (t - sites[k]) * (t - sites[k]) + c[k];
    std::int64_t next = (t - sites[k + 1]) * (t - sites[k + 1]) + c[k + 1];
    const bool step = next <= best && k + 1 < count;
    k += step;
    best = step ? next : best;
    while (k + 1 < count)
    {
      next = (t - sites[k + 1]) * (t - sites[k + 1]) + c[k + 1];
      if (next > best)
      {
        break;
      }
      best = next;
      ++k;
    }
    d2[t] = static_cast<std::uint32_t>(best) | keep;
  }
}

// One separable pass on a contiguous line of n coded voxels (class bit,
// kCodedNone), in place: d2[t] becomes the min over sites s of
// (t - s)^2 + h2[s], where the sites for a voxel of class c are the voxels of
// class c with a finite height (h2: squared distance to the other class within
// the axes already done) and the voxels of the other class (height 0); coded
// again with KeepClass (another pass follows), else plain (kNone: no site). As in
// DriverField.cxx, each run of one class only needs its own voxels and its
// one or two bounding voxels: a site beyond the bound is never nearer than
// the bound itself (height 0, strictly between). A run's heights are all read
// before its outputs are written, hence in place. With `border` the voxels at
// -1 and n are of the other class (the all-inside volume). Integer hull tests (exact: coordinates < 2^15, offsets < 2^32,
// products < 2^49).
template <bool KeepClass>
void LineEnvelope(std::uint32_t* d2, int n, bool border, JobWork& w)
{
  std::int64_t* sites = w.Sites.data();
  std::int64_t* c = w.Offsets.data();
  int a = 0;
  while (a < n)
  {
    const std::uint32_t coded = d2[a] & kClassBit;
    int b = a;
    while (b + 1 < n && (d2[b + 1] & kClassBit) == coded)
    {
      ++b;
    }
    const std::uint32_t keep = KeepClass ? coded : 0u;
    // The hull's top two sites stay in registers (s1, c1 on top of s0, c0).
    int count = 0;
    std::int64_t s0 = 0, c0 = 0, s1 = 0, c1 = 0;
    auto add = [&](std::int64_t u, std::int64_t height) {
      const std::int64_t cu = u * u + height;
      // Drop the top when the new site u takes over no later than it did.
      while (count >= 2 && (cu - c1) * (s1 - s0) <= (c1 - c0) * (u - s1))
      {
        --count;
        s1 = s0;
        c1 = c0;
        if (count >= 2)
        {
          s0 = sites[count - 2];
          c0 = c[count - 2];
        }
      }
      sites[count] = u;
      c[count] = cu;
      ++count;
      s0 = s1;
      c0 = c1;
      s1 = u;
      c1 = cu;
    };
    if (a > 0 || border)
    {
      add(a - 1, 0);
    }
    for (int t = a; t <= b; ++t)
    {
      const std::uint32_t height = d2[t] & kCodedNone;
      if (height != kCodedNone)
      {
        add(t, height);
      }
    }
    if (b + 1 < n || border)
    {
      add(b + 1, 0);
    }
    if (count == 0)
    {
      std::fill(d2 + a, d2 + b + 1, KeepClass ? kCodedNone | keep : kNone);
      a = b + 1;
      continue;
    }
    WalkHull(sites, c, count, a, b, keep, d2);
    a = b + 1;
  }
}

// Distance stage 1, one z slice at a time: x rows, then y lines transposed
// to be contiguous (a slice stays in the L2 cache), into s.D2.
void SliceDistances(const Setup& c, DriverField3DScratch& s)
{
  const int nx = c.nx, ny = c.ny;
  const int longest = std::max({ c.nx, c.ny, c.nz });
  cv::parallel_for_(cv::Range(0, c.nz), [&](const cv::Range& r) {
    Lease lease(s);
    JobWork& w = *lease;
    w.Sites.resize(longest + 3);
    w.Offsets.resize(longest + 3);
    w.Plane.resize(std::max(w.Plane.size(), c.slice));
    for (int k = r.start; k < r.end; ++k)
    {
      std::uint32_t* d = s.D2.data() + k * c.slice;
      const std::uint8_t* m = s.Inside.data() + k * c.slice;
      for (int j = 0; j < ny; ++j)
      {
        RowDistance(m + static_cast<std::size_t>(j) * nx, nx, c.border, d + static_cast<std::size_t>(j) * nx);
      }
      if (ny == 1 && !c.border)
      {
        continue; // one site per line: the pass changes nothing
      }
      Transpose(d, nx, ny, nx, w.Plane.data(), ny);
      for (int i = 0; i < nx; ++i)
      {
        LineEnvelope<true>(w.Plane.data() + static_cast<std::size_t>(i) * ny, ny, c.border, w);
      }
      Transpose(w.Plane.data(), ny, nx, ny, d, nx);
    }
  });
}

// One row's final squared distances: its band (and the band's x range), its
// signed distance (optional) and the band's x blur into s.Blurred.
void FinishRow(const Setup& c, int row, const std::uint32_t* d, DriverField3DScratch& s, JobWork& w,
  float* sdOut)
{
  const int nx = c.nx;
  const std::size_t at = static_cast<std::size_t>(row) * nx;
  std::uint8_t* band = w.RowBand.data();
  int first = nx, last = 0;
  for (int i = 0; i < nx; ++i)
  {
    band[i] = d[i] <= c.bandLimit ? 1 : 0;
  }
  for (int i = 0; i < nx; ++i)
  {
    if (band[i])
    {
      first = i;
      break;
    }
  }
  for (int i = nx; i > first; --i)
  {
    if (band[i - 1])
    {
      last = i;
      break;
    }
  }
  if (sdOut)
  {
    // As DriverField.cxx: a vectorised square root (std::sqrt is not, for
    // errno), then (dist - 0.5) (h - 2 h m), the same float as -(dist - 0.5) h inside.
    float* out = sdOut + at;
    const std::uint8_t* m = s.Inside.data() + at;
    for (int i = 0; i < nx; ++i)
    {
      out[i] = static_cast<float>(d[i]);
    }
    cv::hal::sqrt32f(out, out, nx);
    const float twoH = 2.0f * c.h;
    for (int i = 0; i < nx; ++i)
    {
      out[i] = (out[i] - 0.5f) * (c.h - twoH * static_cast<float>(m[i]));
    }
  }
  float* o = s.Blurred.data() + at;
  if (first >= last)
  {
    std::fill(o, o + nx, 0.0f);
    s.First[row] = nx;
    s.Last[row] = 0;
    return;
  }
  const int radius = c.radius;
  float* padded = w.Padded.data();
  for (int i = -radius; i < nx + radius; ++i)
  {
    padded[i + radius] = band[std::min(std::max(i, 0), nx - 1)];
  }
  // The replicated border only reaches `radius` voxels in, where a band
  // voxel on the row's end already widened the range.
  const int from = std::max(0, first - radius);
  const int to = std::min(nx, last + radius);
  const int taps = static_cast<int>(c.kernel.size());
  for (int t = 0; t < taps; ++t)
  {
    w.Sources[t] = padded + t;
  }
  std::fill(o, o + from, 0.0f);
  Convolve(w.Sources.data(), c.kernel.data(), taps, from, to, o);
  std::fill(o + to, o + nx, 0.0f);
  s.First[row] = from;
  s.Last[row] = to;
}

// Distance stage 2, one y row of slices at a time: the x-z plane gathered
// with its z lines contiguous, the z pass, then each row finished.
void PlaneDistances(const Setup& c, DriverField3DScratch& s, float* sd)
{
  const int nx = c.nx, ny = c.ny, nz = c.nz;
  const int longest = std::max({ c.nx, c.ny, c.nz });
  const bool zPass = nz > 1 || c.border;
  cv::parallel_for_(cv::Range(0, ny), [&](const cv::Range& r) {
    Lease lease(s);
    JobWork& w = *lease;
    w.Sites.resize(longest + 3);
    w.Offsets.resize(longest + 3);
    const std::size_t plane = static_cast<std::size_t>(nx) * nz;
    w.Plane.resize(std::max(w.Plane.size(), plane));
    w.Rows.resize(plane);
    w.RowBand.resize(nx);
    w.Padded.resize(nx + 2 * c.radius);
    w.Sources.resize(c.kernel.size());
    for (int j = r.start; j < r.end; ++j)
    {
      const std::uint32_t* coded = s.D2.data() + static_cast<std::size_t>(j) * nx;
      if (zPass)
      {
        Transpose(coded, c.slice, nz, nx, w.Plane.data(), nz);
        for (int i = 0; i < nx; ++i)
        {
          LineEnvelope<false>(w.Plane.data() + static_cast<std::size_t>(i) * nz, nz, c.border, w);
        }
        Transpose(w.Plane.data(), nz, nx, nz, w.Rows.data(), nx);
      }
      else
      {
        // One site per z line: the slice's values, without the class bits.
        for (int i = 0; i < nx; ++i)
        {
          const std::uint32_t v = coded[i] & kCodedNone;
          w.Rows[i] = v == kCodedNone ? kNone : v;
        }
      }
      const std::uint32_t* d = w.Rows.data();
      const std::size_t stride = nx;
      for (int k = 0; k < nz; ++k)
      {
        FinishRow(c, k * ny + j, d + k * stride, s, w, sd);
      }
    }
  });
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

// The passes' constants: the band limit and the Gaussian of DriverField.cxx.
Setup MakeSetup(const Grid3D& g, const DriverField3DParameters& p, bool border)
{
  Setup c;
  c.nx = g.nx;
  c.ny = g.ny;
  c.nz = g.nz;
  c.slice = static_cast<std::size_t>(g.nx) * g.ny;
  c.border = border;
  const double h = g.spacing[0];
  c.h = static_cast<float>(h);
  c.gradientScale = static_cast<float>(0.5 / h);
  const int largest = std::max({ g.nx, g.ny, g.nz });
  // The 2D band radius from voxel centres: half a voxel to the surface plus
  // the half width, at least one voxel; DriverField.cxx's slack.
  const double bandRadiusVoxels = std::min(std::max(0.5 * p.BandWidth / h, 0.5), 4.0 * largest) + 0.5;
  const double radius = bandRadiusVoxels + 1e-4;
  c.bandLimit = static_cast<std::uint32_t>(
    std::min(std::floor(radius * radius), static_cast<double>(kNone - 1)));
  const double sigmaVoxels = p.BlurSigma / h;
  const bool blur = sigmaVoxels >= kMinimumBlurSigmaPixels;
  // DriverField.cxx's kernel rule (and its slack for sigma / h just above a third).
  const int taps = blur ? 2 * static_cast<int>(std::ceil(3.0 * sigmaVoxels - 1e-9)) + 1 : 1;
  c.kernel.assign(1, 1.0f);
  if (blur)
  {
    const cv::Mat k = cv::getGaussianKernel(taps, sigmaVoxels, CV_32F);
    c.kernel.assign(k.ptr<float>(0), k.ptr<float>(0) + taps);
  }
  c.radius = taps / 2;
  return c;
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
  result.Seconds.Mask = seconds(start);
  start = Clock::now();

  const Setup c = MakeSetup(g, p, count == size);
  s.D2.resize(size);
  s.Blurred.resize(size);
  s.First.resize(rows);
  s.Last.resize(rows);
  s.NextFirst.resize(rows);
  s.NextLast.resize(rows);
  s.RowMaximum.resize(rows);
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
  SliceDistances(c, s);
  PlaneDistances(c, s, sd);
  // Distance includes the band's x blur (done with each row's distances).
  result.Seconds.Distance = seconds(start);
  start = Clock::now();

  result.Field.resize(size);
  result.GradientX.resize(size);
  result.GradientY.resize(size);
  result.GradientZ.resize(size);
  if (!BlurAndGradient(c, s, result, error))
  {
    return false;
  }
  result.Seconds.Blur = seconds(start);
  result.InsideCount = count;
  result.TargetVolume = static_cast<double>(count) * g.VoxelVolume();
  return true;
}

} // namespace
} // namespace driverfield3d

bool ComputeDriverField3D(const Grid3D& grid, const std::uint8_t* mask,
  const DriverField3DParameters& params, DriverField3DResult& result, std::string& error)
{
  try
  {
    return driverfield3d::Compute(grid, mask, params, result, error);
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
