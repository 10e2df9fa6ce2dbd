/**
 * @file SeedPlacement.h
 * @brief Where a starting bubble goes for a target mask (VTK-free).
 *
 * The seed is centred at the mask's centroid when that lies inside the shape,
 * otherwise at the inside point farthest from the outline (a crescent or a
 * "C" has its centroid outside). Its radius comes from the target's area,
 * sqrt(A / pi), limited to the room the shape leaves around the centre, so
 * the seed lies inside the shape: a circle of the full area would cover
 * background (the counters of an "S", the space between a star's tips), and
 * background enclosed by the starting curve can never leave it without a
 * change of topology. The flow then grows the bubble to the target area with
 * its smooth area ramp.
 */
#ifndef bubbleflow_SeedPlacement_h
#define bubbleflow_SeedPlacement_h

#include "Grid2D.h"

#include <cstdint>
#include <string>

namespace bubbleflow
{

struct SeedPlacement
{
  Vec2 Center;
  double Radius{ 0.0 };          ///< min(AreaRadius, InscribedRadius)
  double AreaRadius{ 0.0 };      ///< sqrt(target area / pi)
  double InscribedRadius{ 0.0 }; ///< distance from Center to the outline
  bool CentroidInside{ false }; ///< false: Center is the farthest inside point
};

/// false with a message when the mask has no inside pixel.
bool PlaceSeed(const Grid2D& grid, const std::uint8_t* mask, SeedPlacement& seed, std::string& error);

} // namespace bubbleflow

#endif
