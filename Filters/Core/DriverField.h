/**
 * @file DriverField.h
 * @brief The target-shape driver field (VTK-free, computed with OpenCV).
 *
 * From a binary target mask this computes the fields the bubble flow samples:
 *  - the outline band: pixels within BandWidth/2 of the target outline, the
 *    band Gaussian-blurred with BlurSigma and normalised to a maximum of 1
 *    (Fattal & Lischinski's rho~*, see METHOD.md section 3);
 *  - its gradient per world unit;
 *  - the signed distance to the outline in world units (negative inside,
 *    positive outside, zero half-way between an inside and an outside pixel
 *    centre), used by the distance and region force models; exact at every
 *    pixel, not only near the outline: the SignedDistance model, the morphs
 *    between keyframes (blended phi) and the feed-forward of a changing
 *    target (phi's time derivative) read it far from the outline too.
 * All lengths are world units (pixel spacing included).
 *
 * Definitions (pixel units, h = spacing):
 *  - The outline lies half-way between the centres of an inside and an
 *    outside pixel. For an outside pixel, d = (distance to the nearest inside
 *    pixel centre) - 0.5; for an inside pixel, d = -((distance to the nearest
 *    outside pixel centre) - 0.5). SignedDistance = d * h. Distances are exact
 *    Euclidean: the squared distance to the nearest pixel centre of the other
 *    class is an exact integer, its square root correctly rounded to float
 *    (error against the exact distance: 0 for squared distances below 2^24,
 *    one part in 2^24 beyond), so SignedDistance is bit-identical to two
 *    cv::distanceTransform(DIST_L2, DIST_MASK_PRECISE) calls (one per class;
 *    the tests check it on random masks, the shipped targets and disks, and
 *    against brute force). Computed by one separable transform for both
 *    signs (column distances to the other class, then one lower envelope of
 *    parabolas per run of one class in each row): 7x (1024^2) to 11x (2048^2)
 *    faster than the two OpenCV calls on one thread, and threaded with
 *    OpenCV's pool; sides up to 2^20 use 64-bit arithmetic, larger ones
 *    128-bit. (OpenCV's own exact transform gives wrong values on rows of
 *    about 2^20 pixels; this one does not.)
 *  - Pixels outside the image do not exist for the distances (a shape cut by
 *    the image border has no outline along the border), except when the mask
 *    has no outside pixel at all: then the ring just beyond the image border
 *    counts as outside, so an all-inside image still has an outline.
 *  - Band: |d| <= max(BandWidth / 2, h / 2), so the band always holds the
 *    pixels touching the outline even for a BandWidth under one pixel. A band
 *    wider than the image is allowed: the band then covers the image, the
 *    field is 1 everywhere and the gradient 0 (valid, but it drives nothing).
 *  - Blur: Gaussian with sigma = BlurSigma / h pixels, kernel size
 *    2 * ceil(3 sigma) + 1, BORDER_REPLICATE (the world beyond the image looks
 *    like its edge, matching a sampler that clamps to the border). A sigma
 *    under kMinimumBlurSigmaPixels is no blur. A sigma larger than the image's
 *    larger dimension is refused (the field would be flat).
 *  - Gradient: Sobel ksize 3 with BORDER_REPLICATE. The 3x3 Sobel kernel
 *    ([1 2 1] smoothing times [-1 0 1] difference) returns 8 times the
 *    derivative per pixel, so it is scaled by 1 / (8 h) to give d/dx and d/dy
 *    per world unit. Row j increases with y (Grid2D order), so GradientY is
 *    d/dy with y up; no flip anywhere.
 *  - Only square pixels are supported: distances in pixel units need one
 *    spacing. Non-square spacing is refused with an error telling the user to
 *    resample.
 *  - With ComputeSignedDistance false the band comes from an exact
 *    morphological test (dilate/erode with the disk of the band radius) when
 *    the band radius is small (kMaximumMorphologyRadiusPixels), which skips
 *    the distance transform (the most expensive part). Field and gradients
 *    are identical either way (the same integer test: squared pixel-centre
 *    distance <= radius^2); SignedDistance is then left empty.
 *  - The blur and gradient are computed only where they can be nonzero:
 *    within the kernel's half-width + 1 pixel of a band pixel (strips of
 *    rows, spans of columns); elsewhere they are exactly 0, as the
 *    whole-image filter gives there. Field values are bit-identical to
 *    cv::sepFilter2D of the whole band; the gradient is the same Sobel
 *    computed by a plain 3x3 loop (equal to cv::Sobel within float rounding).
 *  - Coarse field (optional, CoarseBlurSigma > 0): the same band blurred with
 *    CoarseBlurSigma instead of BlurSigma, with the same kernel size rule,
 *    border, normalisation (maximum 1) and gradient scaling, in FieldCoarse,
 *    GradientCoarseX and GradientCoarseY. It is the wide field of a
 *    coarse-to-fine anneal (METHOD.md section 3): capture range from the wide
 *    blur, corners from the fine one. With CoarseBlurSigma 0 those vectors
 *    are left empty and every other output is unchanged.
 *  - OpenCV's own thread pool is used as configured by the caller.
 */
#ifndef bubbleflow_DriverField_h
#define bubbleflow_DriverField_h

#include "Grid2D.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace bubbleflow
{

/// Blur sigmas below this many pixels are treated as no blur.
constexpr double kMinimumBlurSigmaPixels = 0.05;
/// Band radii (pixels) up to this use dilate/erode instead of distance transforms.
constexpr double kMaximumMorphologyRadiusPixels = 5.0;
/// Relative tolerance below which two spacings count as square pixels.
constexpr double kSquarePixelTolerance = 1e-6;

struct DriverFieldParameters
{
  /// Full width of the band along the outline, world units (> 0).
  double BandWidth{ 4.0 };
  /// Standard deviation of the Gaussian blur of the band, world units (> 0).
  double BlurSigma{ 3.0 };
  /// Standard deviation of the optional coarse blur of the band, world units
  /// (>= 0, at most the image's larger side); 0 computes no coarse field.
  double CoarseBlurSigma{ 0.0 };
  /// Fill DriverFieldResult::SignedDistance (costs one exact distance
  /// transform, about twice the rest of the field).
  bool ComputeSignedDistance{ true };
};

/// Internal working images (defined in DriverField.cxx).
struct DriverFieldScratch;

struct DriverFieldResult
{
  std::vector<float> Field;          ///< blurred band, max 1
  std::vector<float> GradientX;      ///< d Field / dx per world unit
  std::vector<float> GradientY;      ///< d Field / dy per world unit
  std::vector<float> SignedDistance; ///< world units, < 0 inside (empty if not computed)
  std::vector<float> FieldCoarse;     ///< band blurred with CoarseBlurSigma, max 1 (empty if off)
  std::vector<float> GradientCoarseX; ///< d FieldCoarse / dx per world unit (empty if off)
  std::vector<float> GradientCoarseY; ///< d FieldCoarse / dy per world unit (empty if off)
  std::size_t InsideCount{ 0 };      ///< mask pixels inside
  double TargetArea{ 0.0 };          ///< InsideCount * pixel area
  /// Wall seconds of the last call's stages (for benchmarks): the 0/1 mask
  /// and its count, the band (and signed distance), the blur and gradient
  /// (fine and coarse together).
  struct StageSeconds
  {
    double Mask{ 0.0 }, Band{ 0.0 }, Blur{ 0.0 };
  } Seconds;
  /// Working images kept for the next call with this result (repeated calls
  /// at one size then allocate nothing); reset() it to free the memory.
  std::shared_ptr<DriverFieldScratch> Scratch;
};

/**
 * Caller-owned outputs of ComputeDriverField, e.g. the arrays of a VTK
 * output: the field is written straight into them (no copy afterwards).
 * Every value of each buffer is written, so a buffer reused from an earlier
 * call needs no clearing. Grid2D order; Field, SignedDistance and
 * FieldCoarse hold grid.Size() floats; Gradient and GradientCoarse hold
 * grid.Size() interleaved (d/dx, d/dy, 0) triples (3 * grid.Size() floats,
 * the layout of a 3-component VTK vector array), the same values as
 * DriverFieldResult's GradientX/GradientY planes. None may overlap another
 * or the mask.
 */
struct DriverFieldBuffers
{
  float* Field{ nullptr };          ///< required
  float* Gradient{ nullptr };       ///< required
  float* SignedDistance{ nullptr }; ///< required with ComputeSignedDistance, else unused
  float* FieldCoarse{ nullptr };    ///< required with CoarseBlurSigma > 0, else unused
  float* GradientCoarse{ nullptr }; ///< required with CoarseBlurSigma > 0, else unused
};

/**
 * Computes the driver field of `mask` (Grid2D order, nonzero = inside: any
 * nonzero byte, not only 1).
 * Returns false and sets `error` to a message a user can act on when the
 * input cannot give a field (empty grid, no inside pixel, bad parameters).
 * Never throws (OpenCV and allocation failures are returned as errors).
 * `result` vectors are reused when they already have the right size.
 */
bool ComputeDriverField(const Grid2D& grid, const std::uint8_t* mask,
  const DriverFieldParameters& params, DriverFieldResult& result, std::string& error);

/**
 * The same field, bit for bit, written into `buffers` instead of the
 * result's vectors (which are left empty). `result` still receives the
 * inside count, the target area and the stage seconds, and keeps its
 * Scratch: repeated calls at one size with the same buffers and result
 * allocate no image-sized memory. A missing required buffer is an error.
 */
bool ComputeDriverField(const Grid2D& grid, const std::uint8_t* mask,
  const DriverFieldParameters& params, const DriverFieldBuffers& buffers,
  DriverFieldResult& result, std::string& error);

} // namespace bubbleflow

#endif
