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
 *    centre), used by the distance and region force models.
 * All lengths are world units (pixel spacing included).
 */
#ifndef bubbleflow_DriverField_h
#define bubbleflow_DriverField_h

#include "Grid2D.h"

#include <cstdint>
#include <string>
#include <vector>

namespace bubbleflow
{

struct DriverFieldParameters
{
  /// Full width of the band along the outline, world units (> 0).
  double BandWidth{ 4.0 };
  /// Standard deviation of the Gaussian blur of the band, world units (> 0).
  double BlurSigma{ 3.0 };
};

struct DriverFieldResult
{
  std::vector<float> Field;          ///< blurred band, max 1
  std::vector<float> GradientX;      ///< d Field / dx per world unit
  std::vector<float> GradientY;      ///< d Field / dy per world unit
  std::vector<float> SignedDistance; ///< world units, < 0 inside
  std::size_t InsideCount{ 0 };      ///< mask pixels inside
  double TargetArea{ 0.0 };          ///< InsideCount * pixel area
};

/**
 * Computes the driver field of `mask` (Grid2D order, nonzero = inside).
 * Returns false and sets `error` to a message a user can act on when the
 * input cannot give a field (empty grid, no inside pixel, bad parameters).
 */
bool ComputeDriverField(const Grid2D& grid, const std::uint8_t* mask,
  const DriverFieldParameters& params, DriverFieldResult& result, std::string& error);

} // namespace bubbleflow

#endif
