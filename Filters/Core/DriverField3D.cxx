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

#include <opencv2/core.hpp>
#include <opencv2/core/hal/hal.hpp>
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

namespace
{

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// Working arrays of one job, leased from the scratch's pool so that repeated
// calls allocate (and first-touch) nothing.
struct JobWork
{
  std::vector<std::uint32_t> Plane, Rows; ///< a plane with its lines contiguous, and back in rows
  std::vector<std::uint8_t> PlaneClass, RowBand;
  std::vector<std::int64_t> Sites, Offsets; ///< the lower envelope's hull
  std::vector<float> Padded;                ///< a band row with its replicated border
  std::vector<const float*> Sources;        ///< the blur's source rows, one per tap
  std::vector<float> Weights;               ///< their weights
  std::vector<float> Ring;                  ///< three normalised slices
};

} // namespace

struct DriverField3DScratch
{
  std::vector<std::uint8_t> Inside;
  std::vector<std::uint32_t> D2; ///< squared voxel-centre distance to the other class (x, y done)
  std::vector<float> Blurred;    ///< the blur's x pass, then its z pass (before normalising)
  /// Per row (k ny + j): the first and one past the last x that can be
  /// nonzero in the current blur pass (First >= Last: the row is zero).
  std::vector<int> First, Last, NextFirst, NextLast;
  std::vector<float> RowMaximum; ///< per row, the largest value of the z pass
  std::mutex PoolMutex;
  std::vector<std::unique_ptr<JobWork>> Pool;
};

namespace
{

// One job's working arrays for the duration of a parallel_for_ body.
class Lease
{
public:
  explicit Lease(DriverField3DScratch& s)
    : Scratch(s)
  {
    std::lock_guard<std::mutex> lock(s.PoolMutex);
    if (s.Pool.empty())
    {
      this->Work = std::make_unique<JobWork>();
    }
    else
    {
      this->Work = std::move(s.Pool.back());
      s.Pool.pop_back();
    }
  }
  ~Lease()
  {
    std::lock_guard<std::mutex> lock(this->Scratch.PoolMutex);
    this->Scratch.Pool.push_back(std::move(this->Work));
  }
  Lease(const Lease&) = delete;
  Lease& operator=(const Lease&) = delete;
  JobWork& operator*() { return *this->Work; }

private:
  DriverField3DScratch& Scratch;
  std::unique_ptr<JobWork> Work;
};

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

// The first axis: the squared 1D distance of each voxel of a row to the
// other class, the nearer bound of its run (the first axis's envelope has
// only the run's bounds as sites). With `border` the voxels at -1 and n are of the
// other class.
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
    if (!left && !right)
    {
      std::fill(out + a, out + b + 1, kNone);
    }
    else
    {
      const int far = n + 2; // farther than any bound
      for (int t = a; t <= b; ++t)
      {
        const std::uint32_t d = static_cast<std::uint32_t>(
          std::min(left ? t - a + 1 : far, right ? b + 1 - t : far));
        out[t] = d * d;
      }
    }
    a = b + 1;
  }
}

// One separable pass on a contiguous line of n voxels of classes m (0/1), in
// place: d2[t] becomes the min over sites s of (t - s)^2 + h2[s], where the
// sites for a voxel of class c are the voxels of class c with a finite height
// (h2: squared distance to the other class within the axes already done,
// kNone if none) and the voxels of the other class (height 0). As in
// DriverField.cxx, each run of one class only needs its own voxels and its
// one or two bounding voxels: a site beyond the bound is never nearer than
// the bound itself (height 0, strictly between). A run's heights are all read
// before its outputs are written, hence in place. With `border` the voxels at
// -1 and n are of the other class (the all-inside volume). kNone where a run
// has no site. Integer hull tests (exact: coordinates < 2^15, offsets < 2^32,
// products < 2^49).
void LineEnvelope(const std::uint8_t* m, std::uint32_t* d2, int n, bool border, JobWork& w)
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
      if (d2[t] != kNone)
      {
        add(t, d2[t]);
      }
    }
    if (b + 1 < n || border)
    {
      add(b + 1, 0);
    }
    if (count == 0)
    {
      std::fill(d2 + a, d2 + b + 1, kNone);
      a = b + 1;
      continue;
    }
    // Walk the hull: its breakpoints increase, so the nearest site only moves
    // forward (on a tie either site gives the same value). One step per voxel
    // without a branch; a second step in the same voxel is rare.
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
      d2[t] = static_cast<std::uint32_t>(best);
    }
    a = b + 1;
  }
}

// out[i] = sum over taps t, in order, of weights[t] sources[t][i], for first
// <= i < last: the order of the plain loop, so the same floats, with 16
// outputs kept in registers across the taps.
void Convolve(const float* const* sources, const float* weights, int taps, int first, int last,
  float* out)
{
  constexpr int kChunk = 16;
  int i = first;
  for (; i + kChunk <= last; i += kChunk)
  {
    float acc[kChunk] = {};
    for (int t = 0; t < taps; ++t)
    {
      const float* in = sources[t] + i;
      const float wt = weights[t];
      for (int c = 0; c < kChunk; ++c)
      {
        acc[c] += wt * in[c];
      }
    }
    std::copy(acc, acc + kChunk, out + i);
  }
  for (; i < last; ++i)
  {
    float v = 0.0f;
    for (int t = 0; t < taps; ++t)
    {
      v += weights[t] * sources[t][i];
    }
    out[i] = v;
  }
}

// The shared constants of the passes.
struct Setup
{
  int nx, ny, nz;
  std::size_t slice;
  bool border;               ///< all inside: the layer beyond the faces is outside
  std::uint32_t bandLimit;   ///< band: squared centre distance <= bandLimit
  float h;                   ///< the spacing
  float gradientScale;       ///< 1 / (2 h), for the central differences
  std::vector<float> kernel; ///< the Gaussian, taps = 2 radius + 1
  int radius;
};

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
    w.Plane.resize(c.slice);
    w.PlaneClass.resize(c.slice);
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
      Transpose(m, nx, ny, nx, w.PlaneClass.data(), ny);
      for (int i = 0; i < nx; ++i)
      {
        const std::size_t at = static_cast<std::size_t>(i) * ny;
        LineEnvelope(w.PlaneClass.data() + at, w.Plane.data() + at, ny, c.border, w);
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
    w.PlaneClass.resize(std::max(w.PlaneClass.size(), plane));
    w.Rows.resize(plane);
    w.RowBand.resize(nx);
    w.Padded.resize(nx + 2 * c.radius);
    w.Sources.resize(c.kernel.size());
    for (int j = r.start; j < r.end; ++j)
    {
      const std::uint32_t* d = s.D2.data() + static_cast<std::size_t>(j) * nx;
      std::size_t stride = c.slice;
      if (zPass)
      {
        Transpose(d, c.slice, nz, nx, w.Plane.data(), nz);
        Transpose(s.Inside.data() + static_cast<std::size_t>(j) * nx, c.slice, nz, nx,
          w.PlaneClass.data(), nz);
        for (int i = 0; i < nx; ++i)
        {
          const std::size_t at = static_cast<std::size_t>(i) * nz;
          LineEnvelope(w.PlaneClass.data() + at, w.Plane.data() + at, nz, c.border, w);
        }
        Transpose(w.Plane.data(), nz, nx, nz, w.Rows.data(), nx);
        d = w.Rows.data();
        stride = nx;
      }
      for (int k = 0; k < nz; ++k)
      {
        FinishRow(c, k * ny + j, d + k * stride, s, w, sd);
      }
    }
  });
}

// One Gaussian pass along y or z on whole rows: each row from the rows
// `radius` around it (clamped), only the nonempty ones and only over the
// union of their ranges (elsewhere every term is +0); updates the ranges.
// Along z, one y row of slices per job (the window of rows stays cached) and
// each row's maximum is kept.
void BlurRows(const Setup& c, bool alongZ, const float* in, float* out, DriverField3DScratch& s)
{
  const int nx = c.nx, ny = c.ny, nz = c.nz;
  const int radius = c.radius;
  const int n = alongZ ? nz : ny;
  cv::parallel_for_(cv::Range(0, alongZ ? ny : nz), [&](const cv::Range& r) {
    Lease lease(s);
    JobWork& w = *lease;
    w.Sources.resize(c.kernel.size());
    w.Weights.resize(c.kernel.size());
    for (int outer = r.start; outer < r.end; ++outer)
    {
      for (int t0 = 0; t0 < n; ++t0)
      {
        const int row = alongZ ? t0 * ny + outer : outer * ny + t0;
        int first = nx, last = 0, taps = 0;
        for (int t = -radius; t <= radius; ++t)
        {
          const int u = std::min(std::max(t0 + t, 0), n - 1);
          const int src = alongZ ? u * ny + outer : outer * ny + u;
          if (s.First[src] < s.Last[src])
          {
            first = std::min(first, s.First[src]);
            last = std::max(last, s.Last[src]);
            w.Sources[taps] = in + static_cast<std::size_t>(src) * nx;
            w.Weights[taps] = c.kernel[t + radius];
            ++taps;
          }
        }
        float* o = out + static_cast<std::size_t>(row) * nx;
        s.NextFirst[row] = first;
        s.NextLast[row] = last;
        if (first >= last)
        {
          std::fill(o, o + nx, 0.0f);
          if (alongZ)
          {
            s.RowMaximum[row] = 0.0f;
          }
          continue;
        }
        std::fill(o, o + first, 0.0f);
        Convolve(w.Sources.data(), w.Weights.data(), taps, first, last, o);
        std::fill(o + last, o + nx, 0.0f);
        if (alongZ)
        {
          s.RowMaximum[row] = *std::max_element(o + first, o + last);
        }
      }
    }
  });
  s.First.swap(s.NextFirst);
  s.Last.swap(s.NextLast);
}

// Field = the blurred band / its maximum, and the central-difference gradient
// of Field per world unit, in one sweep: each job normalises the slices it
// needs once into a ring of three (the same floats as normalising first).
void NormaliseAndGradient(const Setup& c, const float* blurred, float maximum,
  DriverField3DScratch& s, DriverField3DResult& result)
{
  const int nx = c.nx, ny = c.ny, nz = c.nz;
  const float scale = c.gradientScale;
  const int jobs = std::min(nz, 4 * std::max(1, cv::getNumThreads()));
  cv::parallel_for_(cv::Range(0, nz), [&](const cv::Range& r) {
    Lease lease(s);
    JobWork& w = *lease;
    w.Ring.resize(3 * c.slice);
    int held[3] = { -1, -1, -1 };
    auto normalised = [&](int k) {
      const int slot = k % 3;
      float* out = w.Ring.data() + slot * c.slice;
      if (held[slot] != k)
      {
        for (int j = 0; j < ny; ++j)
        {
          const int row = k * ny + j;
          const float* in = blurred + static_cast<std::size_t>(row) * nx;
          float* o = out + static_cast<std::size_t>(j) * nx;
          if (s.First[row] >= s.Last[row])
          {
            std::fill(o, o + nx, 0.0f);
            continue;
          }
          for (int i = 0; i < nx; ++i)
          {
            o[i] = in[i] / maximum; // a division: the maximum becomes exactly 1
          }
        }
        held[slot] = k;
      }
      return static_cast<const float*>(out);
    };
    for (int k = r.start; k < r.end; ++k)
    {
      const float* below = normalised(std::max(k - 1, 0));
      const float* above = normalised(std::min(k + 1, nz - 1));
      const float* here = normalised(k);
      for (int j = 0; j < ny; ++j)
      {
        const int j0 = std::max(j - 1, 0), j1 = std::min(j + 1, ny - 1);
        const std::size_t in = static_cast<std::size_t>(j) * nx;
        const std::size_t at = k * c.slice + in;
        const float* f = here + in;
        const float* fy0 = here + static_cast<std::size_t>(j0) * nx;
        const float* fy1 = here + static_cast<std::size_t>(j1) * nx;
        const float* fz0 = below + in;
        const float* fz1 = above + in;
        std::copy(f, f + nx, result.Field.data() + at);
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
  }, jobs);
}

// The band's y and z blur passes (its x pass is done with the distances),
// the normalisation and the gradient.
bool BlurAndGradient(const Setup& c, DriverField3DScratch& s, DriverField3DResult& result,
  std::string& error)
{
  BlurRows(c, false, s.Blurred.data(), result.Field.data(), s);
  BlurRows(c, true, result.Field.data(), s.Blurred.data(), s);
  const float maximum = *std::max_element(s.RowMaximum.begin(), s.RowMaximum.end());
  if (!(maximum > 0.0f))
  {
    error = "the 3D driver field is zero everywhere (internal error: empty band)";
    return false;
  }
  NormaliseAndGradient(c, s.Blurred.data(), maximum, s, result);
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
