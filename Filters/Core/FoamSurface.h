/**
 * @file FoamSurface.h
 * @brief 3D foams: a non-manifold triangle mesh of films that meet along
 * Plateau borders (METHOD.md section 8), its geometry, connectivity and
 * checks. The 3D counterpart of FoamNetwork.
 *
 * VTK-free. A FoamSurface is positions X, velocities V and triangles, each
 * with the two regions it separates: Regions[t] = {a, b} with a bubble id
 * (0 .. BubbleCount - 1) or -1 (the outside) on each side, a != b. The
 * triangle's normal (right-handed: (x1 - x0) x (x2 - x0)) points from
 * Regions[t][0] into Regions[t][1]: a single closed bubble with outward
 * normals has Regions {0, -1} on every triangle. Each triangle appears
 * once; a film shared by two bubbles is one sheet of triangles.
 *
 * Vocabulary: a film is a maximal set of triangles joined across edges
 * that have exactly two triangles with the same Regions pair; a border
 * edge is any other edge (three or more triangles: a Plateau border); a
 * border vertex lies on exactly two border edges; a corner lies on one or
 * on three or more (four borders meet at a tetrahedral vertex). Units:
 * world lengths, surface density 1 (a vertex's mass is its lumped area).
 */
#ifndef bubbleflow_FoamSurface_h
#define bubbleflow_FoamSurface_h

#include "SurfaceMesh.h"

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace bubbleflow
{

/// The two regions on the sides of a triangle: normal from [0] into [1].
using RegionPair = std::array<int, 2>;

struct FoamSurface
{
  std::vector<Vec3> X;               ///< positions
  std::vector<Vec3> V;               ///< velocities (same size as X, or empty: at rest)
  std::vector<Triangle> Triangles;   ///< vertex indices
  std::vector<RegionPair> Regions;   ///< per triangle: normal points from [0] into [1]; -1 outside
  /// Soap-film thickness per vertex, nm (same size as X, or empty: no
  /// film; FoamSurfaceFilm.h). One value per vertex also on a Plateau
  /// border, where three films share it. The remesher and contact merging
  /// carry it as they carry V.
  std::vector<double> H;
};

/// Number of bubbles: 1 + the largest region id (0 for an empty foam).
int FoamBubbleCount(const FoamSurface& foam);

/// Signed volume of each bubble (divergence theorem over its boundary
/// triangles, each counted with the sign that makes its normal point out of
/// the bubble; sums relative to a point of the foam so the result does not
/// depend on the distance to the origin). Compensated sums.
std::vector<double> FoamVolumes(const FoamSurface& foam);

/// Total film area (each triangle once) and the area of each bubble's boundary.
double FoamArea(const FoamSurface& foam);
std::vector<double> FoamBubbleAreas(const FoamSurface& foam);

/// Lumped (barycentric) vertex areas: a third of each incident triangle.
std::vector<double> FoamVertexAreas(const FoamSurface& foam);

/**
 * (dArea/dx_i) / m_i per vertex: the cotangent mean-curvature normal summed
 * over every film at the vertex (inside a film H n, on a border the sum of
 * the films' conormals, zero at 120 degrees in the limit).
 */
std::vector<Vec3> FoamAreaGradient(const FoamSurface& foam);

/**
 * Edges and incidences, rebuilt from the triangles in O(n log n).
 * Edge e runs between Edges[e][0] < Edges[e][1]; its triangles are
 * EdgeTriangles[EdgeStart[e] .. EdgeStart[e + 1]). TriangleEdges[t][k] is
 * the edge from Triangles[t][k] to Triangles[t][(k + 1) % 3]. A vertex's
 * triangles are VertexTriangles[VertexStart[v] .. VertexStart[v + 1]).
 */
struct FoamConnectivity
{
  std::vector<std::array<std::size_t, 2>> Edges;
  std::vector<std::size_t> EdgeStart, EdgeTriangles;
  std::vector<std::array<std::size_t, 3>> TriangleEdges;
  std::vector<std::size_t> VertexStart, VertexTriangles;
  /// Per edge: true on a Plateau border (not exactly two triangles with
  /// the same Regions pair).
  std::vector<char> BorderEdge;
  /// Per triangle: its film (0 .. FilmCount - 1).
  std::vector<int> Film;
  int FilmCount{ 0 };
  /// Per vertex: border edges at it (0 inside a film, 2 on a border, other: a corner).
  std::vector<int> BorderDegree;
  /// Per vertex: the number of distinct films at it (1 inside a film, 3 on
  /// a border, 6 at a tetrahedral vertex).
  std::vector<int> JunctionDegree;

  std::size_t EdgeTriangleCount(std::size_t e) const { return this->EdgeStart[e + 1] - this->EdgeStart[e]; }
  bool IsCorner(std::size_t v) const { return this->BorderDegree[v] != 0 && this->BorderDegree[v] != 2; }
};

void BuildFoamConnectivity(const FoamSurface& foam, FoamConnectivity& c);

/**
 * True only if the solver can trust the foam: indices in range, finite
 * coordinates, V empty or of X's size, H empty or of X's size with finite
 * values >= 0, Regions of the triangles' size with
 * a != b, each >= -1, ids without gaps (every bubble 0 .. n - 1 bounds some
 * triangle), no triangle with a repeated corner or zero area, no unused
 * vertex, every bubble's boundary closed and consistently oriented (at every
 * edge, for every region, the triangles facing out of it walk the edge as
 * often one way as the other), no two triangles crossing each other (films
 * meet only along shared edges: SurfaceSelfIntersects), and every bubble's
 * volume positive (crossings are not looked for with checkCrossings
 * false: contact merging relabels a foam whose films the last step folded
 * through each other, and its voxels settle which bubble is where). False
 * with `error` saying what is wrong (with a triangle or edge index) and
 * what to do.
 */
bool ValidateFoam(const FoamSurface& foam, std::string& error, bool checkCrossings = true);

/**
 * One foam from separate closed surfaces (SurfaceMesh components, outward):
 * Regions {component, -1} on every triangle. The bubbles share nothing
 * until they touch.
 */
FoamSurface FoamFromSurface(const SurfaceMesh& mesh);

/**
 * The Bubbles view of a foam: one closed surface per bubble, its shared
 * films repeated (a wall appears in both bubbles, turned to face out of
 * each), Component = bubble id, outward normals. `sourceTriangle` (if given)
 * receives the foam triangle of each output triangle and `sourceVertex` the
 * foam vertex of each output vertex.
 */
SurfaceMesh FoamBubbles(const FoamSurface& foam, std::vector<std::size_t>* sourceTriangle = nullptr,
  std::vector<std::size_t>* sourceVertex = nullptr);

} // namespace bubbleflow

#endif
