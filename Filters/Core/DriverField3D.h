/**
 * @file DriverField3D.h
 * @brief The target-shape driver field of a 3D voxel mask (VTK-free): the 3D
 * counterpart of DriverField.h for the surface solver (issue 13, METHOD.md
 * sections 3 and 7).
 *
 * From a binary voxel mask this computes:
 *  - SignedDistance: the exact Euclidean signed distance to the target's
 *    surface in world units, negative inside, with the 2D code's convention:
 *    the surface lies half-way between an inside and an outside voxel centre;
 *    for an outside voxel d = (distance to the nearest inside voxel centre)
 *    - 0.5, for an inside voxel d = -((distance to the nearest outside voxel
 *    centre) - 0.5), in voxels, times the spacing. Squared voxel-centre
 *    distances are exact integers (three separable lower-envelope passes,
 *    Felzenszwalb & Huttenlocher, along x, y and z, both classes at once as in
 *    DriverField.cxx), the square root correctly rounded to float.
 *  - Field: the surface band (voxels with |d| <= max(BandWidth / 2, h / 2),
 *    the 2D rule: the same integer test on squared centre distances) blurred
 *    by a separable Gaussian (sigma = BlurSigma / h voxels, kernel
 *    2 ceil(3 sigma) + 1 taps, replicated border) and normalised to a
 *    maximum of 1; a sigma under kMinimumBlurSigmaPixels is no blur.
 *  - GradientX/Y/Z: d Field / dx, dy, dz per world unit by central
 *    differences with a replicated border (the difference part of the 2D
 *    Sobel; the Gaussian already smooths, so no cross smoothing).
 *  - InsideCount and TargetVolume (= InsideCount x voxel volume).
 * Layout: voxel (i, j, k) at index (k ny + j) nx + i, world position
 * origin + (i, j, k) spacing (Grid3D).
 *
 * Decisions:
 *  - Only cubic voxels: anisotropic spacing (relative difference above
 *    kSquarePixelTolerance) is refused with a message telling the user to
 *    resample (vtkImageResample / ParaView's Resample To Image). The 2D code
 *    refuses non-square pixels for the same reason: exact integer distances
 *    need one spacing, and the bubble's remesher and forces are isotropic.
 *  - Voxels outside the volume do not exist for the distances, except when
 *    the mask has no outside voxel: then the layer just beyond the volume's
 *    faces counts as outside (as the 2D ring), so an all-inside volume still
 *    has a surface along its faces. No inside voxel at all is an error.
 *  - A voxel cap (MaximumVoxels, default kDefaultMaximumVoxels = 2^26, the
 *    2D reader's pixel cap; about 30 bytes per voxel are allocated, ~2 GB at
 *    the cap) is checked before anything is allocated.
 *  - Threads: OpenCV's pool (cv::parallel_for_), as configured by the caller.
 *  - A blur sigma larger than the volume's largest side is refused (flat
 *    field), and so is a side of kMaximumSideVoxels or more (the exact
 *    squared distances are kept in 32 bits; such a slab is a 2D image).
 */
#ifndef bubbleflow_DriverField3D_h
#define bubbleflow_DriverField3D_h

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace bubbleflow
{

/// Default voxel cap of ComputeDriverField3D (2^26 voxels, the 2D pixel cap).
constexpr std::size_t kDefaultMaximumVoxels = std::size_t(1) << 26;

/// Largest side + 1 of a volume (32-bit squared distances stay exact below it).
constexpr int kMaximumSideVoxels = 1 << 15;

/// A 3D image lattice: voxel (i, j, k) at index (k * ny + j) * nx + i, world
/// position origin + (i, j, k) * spacing.
struct Grid3D
{
  int nx{ 0 };
  int ny{ 0 };
  int nz{ 0 };
  double origin[3]{ 0.0, 0.0, 0.0 };
  double spacing[3]{ 1.0, 1.0, 1.0 };

  std::size_t Size() const
  {
    return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz);
  }
  double VoxelVolume() const { return spacing[0] * spacing[1] * spacing[2]; }
};

struct DriverField3DParameters
{
  /// Full width of the band along the surface, world units (> 0).
  double BandWidth{ 4.0 };
  /// Standard deviation of the Gaussian blur of the band, world units (> 0).
  double BlurSigma{ 3.0 };
  /// Fill SignedDistance (the band needs the distances either way; skipping
  /// only saves the square roots and the float output).
  bool ComputeSignedDistance{ true };
  /// Largest accepted nx * ny * nz, checked before allocation (>= 1).
  std::size_t MaximumVoxels{ kDefaultMaximumVoxels };
};

/// Internal working arrays (defined in DriverField3D.cxx).
struct DriverField3DScratch;

struct DriverField3DResult
{
  std::vector<float> Field;          ///< blurred band, max 1
  std::vector<float> GradientX;      ///< d Field / dx per world unit
  std::vector<float> GradientY;      ///< d Field / dy per world unit
  std::vector<float> GradientZ;      ///< d Field / dz per world unit
  std::vector<float> SignedDistance; ///< world units, < 0 inside (empty if not computed)
  std::size_t InsideCount{ 0 };      ///< mask voxels inside
  double TargetVolume{ 0.0 };        ///< InsideCount * voxel volume
  /// Wall seconds of the last call's stages: the 0/1 mask, the distance
  /// transform with band and signed distance, the blur with gradient.
  struct StageSeconds
  {
    double Mask{ 0.0 }, Distance{ 0.0 }, Blur{ 0.0 };
  } Seconds;
  /// Working arrays kept for the next call with this result (repeated calls
  /// at one size then allocate nothing); reset() it to free the memory.
  std::shared_ptr<DriverField3DScratch> Scratch;
};

/**
 * Computes the 3D driver field of `mask` (Grid3D order, nonzero = inside).
 * Returns false with `error` set to a message a user can act on when the
 * input cannot give a field (empty or over-cap volume, no inside voxel,
 * anisotropic or bad spacing, bad parameters, out of memory). Never throws.
 * `result` vectors are reused when they already have the right size.
 */
bool ComputeDriverField3D(const Grid3D& grid, const std::uint8_t* mask,
  const DriverField3DParameters& params, DriverField3DResult& result, std::string& error);

} // namespace bubbleflow

#endif
