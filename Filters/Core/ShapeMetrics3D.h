/**
 * @file ShapeMetrics3D.h
 * @brief How well a closed bubble surface matches a 3D target mask (the 3D
 * counterpart of ShapeMetrics.h, METHOD.md section 4; issue 13). One
 * implementation for the unit tests, vtkBubbleShapeMetrics and the 3D
 * quality bench.
 *
 * VTK-free. Distances are in voxels (world distance / spacing). The target's
 * surface follows DriverField3D's convention: it lies half-way between an
 * inside and an outside voxel centre.
 *  - IoU: the bubble's interior rasterised by voxel centres
 *    (RasteriseClosedSurface, exact winding number) against the mask.
 *  - The target's surface is the union of the mask's boundary faces: the
 *    voxel-sized squares half-way between an inside and an outside voxel
 *    centre (MaskBoundaryFaces).
 *  - SurfaceToTarget: max over the bubble's vertices of the exact distance
 *    to those squares. (Not the trilinear signed distance: at a convex
 *    corner of the mask that reads 0.62 voxels where the distance is 0.)
 *  - TargetToSurface: max over the centres of those squares of the exact
 *    distance to the nearest bubble triangle.
 *  - Hausdorff = max of both; MeanDistance = the mean over both sample sets.
 *  - VolumeError = |V_bubble - V_mask| / V_mask, V_bubble the surface's
 *    enclosed volume, V_mask inside voxels times the voxel volume.
 *  - Convex corners: inside voxels with an outside face neighbour whose
 *    window of (2 CornerRadius + 1)^3 voxels (those in the volume) is at
 *    least CornerFraction outside. A flat face gives 0.4 at radius 2, a
 *    90 degree edge 0.64, a cube's vertex 0.78: the default 0.6 keeps convex
 *    edges and vertices of about 100 degrees or sharper. The staircase of a
 *    small ball also reaches 0.6 here and there: measured, a ball of radius
 *    8 voxels or more has no corner voxel, radius 6 has 13, radius 4 has 49.
 *    A corner's point is the voxel's outer corner (the centre moved half a
 *    voxel towards each outside face neighbour), which is the target's
 *    geometric corner for an axis-aligned box. CornerGap is the
 *    largest distance from such a point to the bubble's surface (0 without
 *    corners), CornerVoxels their number.
 */
#ifndef bubbleflow_ShapeMetrics3D_h
#define bubbleflow_ShapeMetrics3D_h

#include "DriverField3D.h"
#include "FoamSurface.h"
#include "SurfaceMesh.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace bubbleflow
{

struct ShapeMetrics3DParameters
{
  int CornerRadius{ 2 };         ///< half-width of the convexity window, voxels (1 .. 8)
  double CornerFraction{ 0.6 };  ///< outside share of the window that makes a corner (0.5 .. 1)
};

struct ShapeMetrics3DResult
{
  double IoU{ 0.0 };
  double SurfaceToTarget{ 0.0 };  ///< voxels
  double TargetToSurface{ 0.0 };  ///< voxels
  double Hausdorff{ 0.0 };        ///< voxels
  double MeanDistance{ 0.0 };     ///< voxels
  double VolumeError{ 0.0 };      ///< relative
  double CornerGap{ 0.0 };        ///< voxels
  std::size_t CornerVoxels{ 0 };
  std::size_t InsideVoxels{ 0 };  ///< of the mask
};

/// |a ∩ b| / |a ∪ b| over nonzero entries (1 when both are empty).
double VoxelIoU(const std::uint8_t* a, const std::uint8_t* b, std::size_t count);
inline double VoxelIoU(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b)
{
  return VoxelIoU(a.data(), b.data(), std::min(a.size(), b.size()));
}

/// Squared distance from p to triangle abc.
double PointTriangleDistance2(Vec3 p, Vec3 a, Vec3 b, Vec3 c);

/**
 * Nearest-triangle distances to a fixed surface: triangles bucketed in a
 * uniform grid over the surface's bounds (about one cell per triangle),
 * searched in growing shells until no closer cell can remain. Exact.
 */
class TriangleLocator
{
public:
  explicit TriangleLocator(const SurfaceMesh& mesh);
  ~TriangleLocator();
  /// Distance from p to the nearest triangle (infinite without triangles).
  double Distance(Vec3 p) const;

private:
  struct Internals;
  std::unique_ptr<Internals> Data;
};

/// Both ways between a surface and a mask (see the file comment), voxels.
struct SurfaceDistances
{
  double MeshToTarget{ 0.0 };  ///< max over the vertices
  double TargetToMesh{ 0.0 };  ///< max over the mask's boundary faces
  double Mean{ 0.0 };          ///< mean over both sample sets
  double Hausdorff() const { return std::max(MeshToTarget, TargetToMesh); }
};

/// The target's surface: one square (two triangles, four points of its
/// own: square s has points 4 s .. 4 s + 3) per pair of face-adjacent voxels
/// of which one is inside, half-way between their centres.
SurfaceMesh MaskBoundaryFaces(const Grid3D& grid, const std::uint8_t* mask);

/// Both ways between a surface and a mask's boundary faces, voxels.
SurfaceDistances MeasureSurfaceDistances(const SurfaceMesh& mesh, const Grid3D& grid, const std::uint8_t* mask);

/// The convex corner points of the mask (world positions), see the file comment.
std::vector<Vec3> ConvexCornerPoints(
  const Grid3D& grid, const std::uint8_t* mask, const ShapeMetrics3DParameters& params = {});

/**
 * All metrics of `surface` against `mask` (Grid3D order, nonzero inside).
 * False with a message for an empty
 * surface or mask (no inside voxel), a grid with a side under 2 voxels,
 * non-cubic voxels, bad parameters, or a surface far outside the grid.
 */
bool ComputeShapeMetrics3D(const Grid3D& grid, const std::uint8_t* mask, const SurfaceMesh& surface,
  ShapeMetrics3DResult& result, std::string& error, const ShapeMetrics3DParameters& params = {});

/// The union of a foam's bubbles as one closed surface, what a foam is
/// judged by against a target: its outer films (one side -1), each facing
/// out, with only their own points (the distances are measured from every
/// point of the mesh).
SurfaceMesh FoamUnionSurface(const FoamSurface& foam);

/// The same union from separate closed surfaces that repeat their shared
/// walls (Bubble Flow's Bubbles output of a foam): exactly coincident
/// points merged, and every pair of triangles on the same three points (a
/// wall seen from both bubbles) dropped. Separate bubbles come out as they
/// are.
SurfaceMesh UnionOfTouchingSurfaces(const SurfaceMesh& surfaces);

} // namespace bubbleflow

#endif
