/**
 * @file ShapeMetrics.h
 * @brief How well a bubble curve matches a target mask (METHOD.md section 4).
 *
 * VTK-free. Distances are reported in pixels (world distance divided by the
 * grid spacing along x), so numbers compare across pixel sizes.
 */
#ifndef bubbleflow_ShapeMetrics_h
#define bubbleflow_ShapeMetrics_h

#include "Grid2D.h"

#include <cstdint>
#include <vector>

namespace bubbleflow
{

struct ShapeMetricsResult
{
  double IoU{ 0.0 };              ///< |bubble interior ∩ mask| / |∪|, pixel-centre rasterisation
  double Hausdorff{ 0.0 };        ///< symmetric Hausdorff curve <-> target outline, pixels
  double MeanDistance{ 0.0 };     ///< symmetric mean (Chamfer) distance, pixels
  double AreaError{ 0.0 };        ///< |A_curve - A_mask| / A_mask
  double MaxCornerGap{ 0.0 };     ///< largest convex-corner-to-curve distance, pixels
  int CornerCount{ 0 };           ///< convex corners found on the target outline
};

/// Inside test by pixel centres (even-odd over all loops).
std::vector<std::uint8_t> RasterizeLoops(const Grid2D& grid, const std::vector<std::vector<Vec2>>& loops);

/// Target outline as a dense closed polyline of world points (sub-pixel, on
/// the pixel-edge boundary between inside and outside pixels), one per region.
std::vector<std::vector<Vec2>> MaskOutlines(const Grid2D& grid, const std::uint8_t* mask);

/// Convex corners of the target: outline points where the boundary turns by
/// more than `minTurnDegrees` within a short arc (world points).
std::vector<Vec2> ConvexCorners(const Grid2D& grid, const std::uint8_t* mask, double minTurnDegrees = 45.0);

/// All metrics of `loops` against `mask` (nonzero = inside).
ShapeMetricsResult ComputeShapeMetrics(const Grid2D& grid, const std::uint8_t* mask,
  const std::vector<std::vector<Vec2>>& loops);

} // namespace bubbleflow

#endif
