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
///
/// The turn at an outline point is the angle between the chords to the
/// points CornerChordPixels before and after it along the outline, so a
/// smooth boundary of curvature radius rho turns by about
/// CornerChordPixels / rho there (45 degrees needs rho < 5.1 px) while a sharp
/// corner turns by its full exterior angle. One corner is reported per peak
/// (non-maximum suppression over twice the chord), placed where the straight
/// sides on either side intersect when they are straight enough.
std::vector<Vec2> ConvexCorners(const Grid2D& grid, const std::uint8_t* mask, double minTurnDegrees = 45.0);

/// Concave corners of the target (turning away from the inside), same rules.
std::vector<Vec2> ConcaveCorners(const Grid2D& grid, const std::uint8_t* mask, double minTurnDegrees = 45.0);

/// Arc length, in pixels, of the chords that measure the turn at an outline point.
constexpr double CornerChordPixels = 4.0;

/// The boundary of the union of bubbles that share walls: every edge that
/// another loop walks the other way (a wall between two bubbles, with the
/// same points) is dropped and the rest chained into closed loops. Loops
/// without shared walls are returned as they are. The shape metrics measure
/// distances from this boundary, so a foam is judged by its outer films.
std::vector<std::vector<Vec2>> UnionBoundary(const std::vector<std::vector<Vec2>>& loops);

/// |sum of signed polygon areas| of `loops` (world units squared): counter-
/// clockwise outer loops with clockwise holes give the enclosed area.
double LoopsArea(const std::vector<std::vector<Vec2>>& loops);

/// Shortest distance from `p` to the closed polylines `loops` (world units);
/// NaN when there is no segment.
double DistanceToLoops(Vec2 p, const std::vector<std::vector<Vec2>>& loops);

/// All metrics of `loops` against `mask` (nonzero = inside). Corners are the
/// ConvexCorners of the mask with `minTurnDegrees`.
///
/// Degenerate input does not throw: an empty mask gives IoU 0 and NaN for
/// the distances and AreaError; no loop (or loops of fewer than 3 points)
/// gives IoU 0, AreaError 1 and NaN distances and corner gap.
ShapeMetricsResult ComputeShapeMetrics(const Grid2D& grid, const std::uint8_t* mask,
  const std::vector<std::vector<Vec2>>& loops, double minTurnDegrees = 45.0);

} // namespace bubbleflow

#endif
