/**
 * @file DriverField3DPasses.h
 * @brief Internal to DriverField3D.cxx and DriverField3DBlur.cxx: the working
 * arrays and constants the 3D driver field's passes share (not an API).
 */
#ifndef bubbleflow_DriverField3DPasses_h
#define bubbleflow_DriverField3DPasses_h

#include "DriverField3D.h"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace bubbleflow
{
namespace driverfield3d
{

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// Working arrays of one job, leased from the scratch's pool so that repeated
// calls allocate (and first-touch) nothing.
struct JobWork
{
  std::vector<std::uint32_t> Plane, Rows; ///< a plane with its lines contiguous, and back in rows
  std::vector<std::uint8_t> RowBand;
  std::vector<std::int64_t> Sites, Offsets; ///< the lower envelope's hull
  std::vector<float> Padded;                ///< a band row with its replicated border
  std::vector<const float*> Sources;        ///< the blur's source rows, one per tap
  std::vector<float> Weights;               ///< their weights
  std::vector<float> Ring;                  ///< three normalised slices
};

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

} // namespace driverfield3d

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
  std::vector<std::unique_ptr<driverfield3d::JobWork>> Pool;
};

namespace driverfield3d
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

/// out[i] = sum over taps t, in order, of weights[t] sources[t][i] for
/// first <= i < last (DriverField3DBlur.cxx).
void Convolve(const float* const* sources, const float* weights, int taps, int first, int last,
  float* out);

/// The band's y and z blur passes (s.Blurred holds its x pass), the
/// normalisation and the gradient into `result` (DriverField3DBlur.cxx).
bool BlurAndGradient(const Setup& c, DriverField3DScratch& s, DriverField3DResult& result,
  std::string& error);

} // namespace driverfield3d
} // namespace bubbleflow

#endif
