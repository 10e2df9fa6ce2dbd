/**
 * @file SeedPlacement.h
 * @brief Where a starting bubble goes for a target mask (VTK-free).
 *
 * The seed is a circle with the target's area (radius sqrt(A / pi)) centred
 * at the mask's centroid when that lies inside the shape, otherwise at the
 * inside point farthest from the outline (a crescent or a "C" has its
 * centroid outside).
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
  double Radius{ 0.0 };
  bool CentroidInside{ false }; ///< false: Center is the farthest inside point
};

/// false with a message when the mask has no inside pixel.
bool PlaceSeed(const Grid2D& grid, const std::uint8_t* mask, SeedPlacement& seed, std::string& error);

} // namespace bubbleflow

#endif
