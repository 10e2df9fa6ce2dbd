/**
 * @file SurfaceVoxels.h
 * @brief A closed triangle mesh as a 3D target: the checks a target mesh
 * must pass, the voxel grid around it, and its interior as a voxel mask by
 * an exact inside test (issue 13, METHOD.md section 7).
 *
 * VTK-free. The inside test is the winding number of the surface around
 * each voxel centre, counted along the ray from the centre towards +x.
 * It is exact and robust:
 *  - vertices are snapped once to a fixed-point lattice of 2^-16 voxel (a
 *    shared vertex snaps to one point, so the mesh stays closed), and every
 *    predicate is then evaluated in 128-bit integers, without rounding;
 *  - a ray through an edge or a vertex of the surface (voxel centres on a
 *    row of mesh vertices, faces lying on voxel-centre planes) is decided by
 *    a symbolic perturbation of the centre to (x - e, y + e', z + e'^2),
 *    e >> e' > 0 infinitesimal: every ray then crosses each triangle
 *    cleanly or not at all, the two triangles of an edge agree on which one
 *    it crosses, and a centre lying exactly on the surface is inside when
 *    the surface is entered just past it (half-open along x).
 * A voxel is inside where the winding number is positive (nonzero rule with
 * the surface oriented outward), so nested or overlapping closed parts fill
 * their union and an inward-facing inner shell leaves a cavity.
 */
#ifndef bubbleflow_SurfaceVoxels_h
#define bubbleflow_SurfaceVoxels_h

#include "DriverField3D.h" // Grid3D, kDefaultMaximumVoxels
#include "SurfaceMesh.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace bubbleflow
{

/// Farthest a vertex may lie from the grid, in voxels (keeps the exact
/// fixed-point predicates within 128 bits).
constexpr double kMaximumVertexOffsetVoxels = double(1 << 20);

/// What CheckClosedMesh found.
struct ClosedMeshReport
{
  std::size_t Triangles{ 0 };          ///< triangles with three distinct corners (the others are ignored)
  std::size_t Edges{ 0 };              ///< distinct edges of those triangles
  std::size_t BoundaryEdges{ 0 };      ///< edges of one triangle only (holes)
  std::size_t NonManifoldEdges{ 0 };   ///< edges of three or more triangles
  std::size_t MisorientedEdges{ 0 };   ///< edges walked the same way by both triangles
  std::size_t UsedVertices{ 0 };       ///< vertices used by a counted triangle
  int Components{ 0 };                 ///< edge-connected parts
  double Volume{ 0.0 };                ///< signed enclosed volume (> 0: outward)
  /// Genus of the closed surface: sum over components of (2 - chi_c) / 2,
  /// chi = V - E + F (0 for spheres, 1 for a torus). Valid when the mesh passed.
  int Genus{ 0 };
};

/**
 * Whether `mesh` bounds a volume the inside test can trust. Refused (false,
 * `error` says what is wrong and what to do): no triangle, an index out of
 * range, a NaN or infinite coordinate, boundary edges (an open mesh: the
 * count is given), an edge shared by more than two triangles (non-manifold),
 * an edge walked the same way by its two triangles (a flipped triangle), a
 * zero enclosed volume. Triangles with a repeated corner (collapsed by
 * merging) are ignored. Not checked: self-intersections and two sheets
 * touching at a vertex (the winding number is defined for both).
 */
bool CheckClosedMesh(const SurfaceMesh& mesh, std::string& error, ClosedMeshReport* report = nullptr);

/**
 * Merges exactly coincident points (an STL repeats every point per
 * triangle), drops triangles that then repeat a corner and points used by
 * no triangle. Velocities and components are dropped (a target has none).
 * Returns the number of points merged away.
 */
std::size_t MergeCoincidentPoints(SurfaceMesh& mesh);

/// How the voxel grid around a mesh is chosen.
struct SurfaceGridParameters
{
  /// Voxel size, world units; 0 = from Dimensions.
  double Spacing{ 0.0 };
  /// Voxels along the largest side of the output, padding included (used
  /// when Spacing is 0; at least 2 Padding + 3).
  int Dimensions{ 96 };
  /// Voxels added on every side of the mesh's bounds (>= 0).
  int Padding{ 4 };
  /// Largest accepted nx * ny * nz, checked before anything is allocated.
  std::size_t MaximumVoxels{ kDefaultMaximumVoxels };
};

/**
 * The cubic-voxel grid around the bounds [lo, hi] of `mesh`: with voxel
 * size h each side has ceil((hi - lo) / h) + 1 + 2 Padding voxels, centred
 * on the bounds. h is Spacing, or with Spacing 0 and Dimensions N the size
 * at which the largest side of the bounds spans N - 1 - 2 Padding voxels
 * exactly (h = side / (N - 1 - 2 Padding), so that side has N). False with
 * a message for an empty or flat mesh, bad parameters, a side of
 * kMaximumSideVoxels or more, or more voxels than MaximumVoxels.
 */
bool ChooseSurfaceGrid(
  const SurfaceMesh& mesh, const SurfaceGridParameters& params, Grid3D& grid, std::string& error);

/**
 * The voxels of `grid` whose centre is inside `mesh` (1 inside, 0 outside,
 * Grid3D order), by the exact winding-number test above. The mesh should
 * have passed CheckClosedMesh (an open mesh gives streaks along x); a mesh
 * oriented inward as a whole (negative volume) is counted as if reversed.
 * False with a message for a non-cubic or bad grid, a vertex farther than
 * kMaximumVertexOffsetVoxels from it, or a NaN coordinate. `insideCount`
 * receives the number of inside voxels.
 */
bool RasteriseClosedSurface(const SurfaceMesh& mesh, const Grid3D& grid, std::vector<std::uint8_t>& inside,
  std::string& error, std::size_t* insideCount = nullptr);

/// Everything in one call, as Surface To Target Volume does it: merge
/// coincident points, check, choose the grid, rasterise. False with a
/// message (also when no voxel centre falls inside the mesh).
bool SurfaceToVoxelMask(const SurfaceMesh& mesh, const SurfaceGridParameters& params, Grid3D& grid,
  std::vector<std::uint8_t>& mask, std::string& error, ClosedMeshReport* report = nullptr);

} // namespace bubbleflow

#endif
