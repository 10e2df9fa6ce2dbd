/**
 * @file SeedPlacement3D.h
 * @brief Where the starting spheres go in a 3D target mask (VTK-free), the
 * 3D counterpart of SeedPlacement.h for Bubble Seed with Dimension 3.
 *
 * The mask is split into 26-connected parts (the connectivity of
 * MaskTopology's InsideComponents). Each part gets one sphere at its inside
 * voxel farthest from the target's surface (the exact signed distance of
 * DriverField3D; the first such voxel in memory order on a tie), of radius
 * half that distance, at most the radius of a sphere of the part's volume:
 * well inside, so the volume ramp grows it without touching the surface at
 * first, and never a sphere enclosing background (which the bubble could not
 * shed without a change of topology). Each sphere carries its part's volume.
 */
#ifndef bubbleflow_SeedPlacement3D_h
#define bubbleflow_SeedPlacement3D_h

#include "DriverField3D.h"
#include "SurfaceMesh.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace bubbleflow
{

struct SphereSeed
{
  Vec3 Center;
  double Radius{ 0.0 };
  /// Distance from Center to the target's surface (world units).
  double Depth{ 0.0 };
  /// The part's volume (inside voxels x voxel volume), world units cubed.
  double TargetVolume{ 0.0 };
  std::size_t Voxels{ 0 };
};

struct SphereSeedOptions
{
  /// One sphere per part (true) or one sphere in the largest part carrying
  /// the whole target's volume (false).
  bool OnePerComponent{ true };
  /// Parts with fewer voxels than this fraction of the largest are specks:
  /// skipped (counted in SphereSeeds::Specks), as in 2D.
  double SpeckFraction{ 0.01 };
  /// The seed's radius over the depth at its centre.
  double DepthFraction{ 0.5 };
};

struct SphereSeeds
{
  std::vector<SphereSeed> Seeds; ///< ordered by centre x, then y, then z
  std::size_t Specks{ 0 };
  std::size_t Components{ 0 }; ///< parts found, specks included
};

/**
 * Places the spheres for `mask` (Grid3D order, nonzero inside) with
 * `signedDistance` its DriverField3D signed distance (world units, < 0
 * inside). False with `error` when the mask has no inside voxel or no room
 * (a part thinner than a voxel).
 */
bool PlaceSpheres(const Grid3D& grid, const std::uint8_t* mask, const float* signedDistance,
  const SphereSeedOptions& options, SphereSeeds& out, std::string& error);

} // namespace bubbleflow

#endif
