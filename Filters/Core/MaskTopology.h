/**
 * @file MaskTopology.h
 * @brief Topology of a 3D voxel mask's boundary surface (VTK-free): Euler
 * characteristic, number of surfaces and genus (issue 13: a sphere-like bubble
 * cannot take a target with handles, so such a target is detected and the
 * user warned).
 *
 * The solid is the union of the closed unit cubes of the inside voxels
 * (voxel (i, j, k) is the cube centred on its lattice point, as the driver
 * field's surface half-way between inside and outside voxel centres).
 * Connectivity follows from that choice, consistently for both classes:
 *  - inside voxels are 26-connected (closed cubes touching at a face, an edge
 *    or a corner belong together; the 3D form of the 8-connected parts of the
 *    2D seed and the 2D OneBubblePerComponent);
 *  - outside voxels are 6-connected (only a shared face joins them), the
 *    complementary adjacency, so no surface is counted twice or lost at an
 *    edge where two inside and two outside voxels meet diagonally;
 *  - the world beyond the volume is outside: a shape cut by a face of the
 *    volume is closed along that face, and an all-inside volume has the
 *    box's surface (as ComputeDriverField3D treats it).
 *
 * Numbers (why they are exact):
 *  - chi(solid) = V - E + F - C of the cubical complex (vertices, edges,
 *    faces, cubes of the union), summed per lattice vertex from its 2x2x2
 *    voxel neighbourhood (each edge shared by 2 vertices, face by 4, cube by
 *    8: an integer table of 256 entries, one pass over the vertices).
 *  - The boundary surface of a (thickened, hence manifold) 3D solid has
 *    chi(surface) = 2 chi(solid).
 *  - Every closed surface in space separates, so regions (solid components
 *    and complement components, the unbounded one included) and surfaces
 *    form a tree: Surfaces = InsideComponents + OutsideComponents - 1.
 *  - Each closed orientable surface has chi = 2 - 2 g, so the total genus is
 *    Genus = (2 Surfaces - chi(surface)) / 2.
 * Examples: a ball chi 2, genus 0; a solid torus chi 0, genus 1; two balls
 * chi 4, 2 surfaces, genus 0; a hollow shell chi 4, 2 surfaces, genus 0.
 *
 * Cost: one pass over the voxels for chi, one to cut the rows into runs of
 * equal voxels, then union-find over the runs (8 bytes per run: a few per
 * row for a solid shape, one per voxel at worst) for the components.
 * Testing/Benchmarks/BenchMaskTopology measures it beside the 3D field.
 */
#ifndef bubbleflow_MaskTopology_h
#define bubbleflow_MaskTopology_h

#include "DriverField3D.h"

#include <cstdint>
#include <string>

namespace bubbleflow
{

struct MaskTopology
{
  /// Euler characteristic of the boundary surface (2 per sphere).
  long long EulerCharacteristic{ 0 };
  /// Connected parts of the solid (26-connected inside voxels).
  long long InsideComponents{ 0 };
  /// Connected parts of the complement (6-connected outside voxels), the
  /// unbounded region beyond the volume included: 1 + the number of cavities.
  long long OutsideComponents{ 0 };
  /// Closed surfaces bounding the solid (InsideComponents + OutsideComponents - 1).
  long long Surfaces{ 0 };
  /// Total genus of the surfaces: the number of handles (tunnels) of the solid.
  long long Genus{ 0 };
};

/**
 * Computes the topology of the boundary surface of `mask` (Grid3D order,
 * nonzero = inside; only grid.nx, ny, nz are used). Returns false with
 * `error` set when the volume is empty, has more than `maximumVoxels`
 * voxels (checked before allocation), has no inside voxel, or the working
 * memory cannot be allocated. Never throws.
 */
bool ComputeMaskTopology(const Grid3D& grid, const std::uint8_t* mask, MaskTopology& topology,
  std::string& error, std::size_t maximumVoxels = kDefaultMaximumVoxels);

} // namespace bubbleflow

#endif
