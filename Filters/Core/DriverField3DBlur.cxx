/**
 * @file DriverField3DBlur.cxx
 * @brief The 3D driver field's Gaussian blur along y and z, its normalisation
 * and its gradient (the passes after the distances, DriverField3D.cxx).
 */
#include "DriverField3DPasses.h"

#include <opencv2/core.hpp>

#include <algorithm>

namespace bubbleflow
{
namespace driverfield3d
{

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

namespace
{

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

// One row of Field (a copy of f) and of its central differences (replicated
// border along x; the y and z neighbour rows already clamped).
void GradientRow(const float* f, const float* fy0, const float* fy1, const float* fz0,
  const float* fz1, int nx, float scale, float* field, float* gx, float* gy, float* gz)
{
  std::copy(f, f + nx, field);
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

// Field = the blurred band / its maximum, and the central-difference gradient
// of Field per world unit, in one sweep: each job normalises the slices it
// needs once into a ring of three (the same floats as normalising first). The
// ring holds a band of rows (with one halo row each side) at a time, so it
// stays near kRingVoxels whatever the slice size.
void NormaliseAndGradient(const Setup& c, const float* blurred, float maximum,
  DriverField3DScratch& s, DriverField3DResult& result)
{
  constexpr int kRingVoxels = 1 << 20;
  const int nx = c.nx, ny = c.ny, nz = c.nz;
  const float scale = c.gradientScale;
  const int bandRows = std::max(1, std::min(ny, kRingVoxels / nx));
  const int jobs = std::min(nz, 4 * std::max(1, cv::getNumThreads()));
  cv::parallel_for_(cv::Range(0, nz), [&](const cv::Range& r) {
    Lease lease(s);
    JobWork& w = *lease;
    const std::size_t slot = static_cast<std::size_t>(bandRows + 2) * nx;
    w.Ring.resize(3 * slot);
    for (int j0 = 0; j0 < ny; j0 += bandRows)
    {
      const int j1 = std::min(ny, j0 + bandRows);
      const int lo = std::max(j0 - 1, 0), hi = std::min(j1 + 1, ny);
      int held[3] = { -1, -1, -1 };
      // Rows lo..hi-1 of slice k, normalised; row j at (j - lo) nx.
      auto normalised = [&](int k) {
        float* out = w.Ring.data() + (k % 3) * slot;
        if (held[k % 3] != k)
        {
          for (int j = lo; j < hi; ++j)
          {
            const int row = k * ny + j;
            const float* in = blurred + static_cast<std::size_t>(row) * nx;
            float* o = out + static_cast<std::size_t>(j - lo) * nx;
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
          held[k % 3] = k;
        }
        return static_cast<const float*>(out);
      };
      for (int k = r.start; k < r.end; ++k)
      {
        const float* below = normalised(std::max(k - 1, 0));
        const float* above = normalised(std::min(k + 1, nz - 1));
        const float* here = normalised(k);
        for (int j = j0; j < j1; ++j)
        {
          const std::size_t at = k * c.slice + static_cast<std::size_t>(j) * nx;
          const float* f = here + static_cast<std::size_t>(j - lo) * nx;
          const float* fy0 = here + static_cast<std::size_t>(std::max(j - 1, 0) - lo) * nx;
          const float* fy1 = here + static_cast<std::size_t>(std::min(j + 1, ny - 1) - lo) * nx;
          const float* fz0 = below + static_cast<std::size_t>(j - lo) * nx;
          const float* fz1 = above + static_cast<std::size_t>(j - lo) * nx;
          GradientRow(f, fy0, fy1, fz0, fz1, nx, scale, result.Field.data() + at,
            result.GradientX.data() + at, result.GradientY.data() + at, result.GradientZ.data() + at);
        }
      }
    }
  }, jobs);
}

} // namespace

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

} // namespace driverfield3d
} // namespace bubbleflow
