/**
 * @file FoamSurfaceRemesh.h
 * @brief Remeshing a 3D foam (FoamSurface.h) toward a target edge length
 * with its Plateau borders kept as feature curves: the foam counterpart of
 * RemeshSurface (SurfaceSolver.h), with HGF's bounds (METHOD.md sections 7
 * and 8).
 *
 * VTK-free. One pass is four phases, the connectivity rebuilt
 * (BuildFoamConnectivity) between them where the one before changed the
 * mesh (after the flips only which triangles meet at each vertex), so a
 * pass with little to do costs about one build:
 *   1. splits: every edge longer than 1.5 L at its midpoint, splitting every
 *      triangle around it (a border edge gives a border vertex; Regions are
 *      inherited), longest first, in rounds until none is left;
 *   2. collapses: first the corner zips (below); then edges shorter than
 *      0.5 L, and the shortest edge of a triangle with an angle under 3
 *      degrees. Inside a film to the midpoint; a film vertex onto a border
 *      vertex or corner (that one stays); a border edge to its midpoint, or
 *      onto its end that is a corner; never an edge between two corners,
 *      nor a film edge between two border vertices (it would pinch the
 *      film). Each collapse needs the link condition (the vertices next to
 *      both ends are exactly the apexes of the edge's triangles; along the
 *      borders the two ends share no border neighbour), no surviving
 *      triangle turned over (its normal kept within 78 degrees) or pushed
 *      out of 3..177 degrees (further out, if it was already), no new edge
 *      above 1.5 L, no duplicate triangle, at most 12 triangles of one film
 *      at the merged vertex. A vertex takes part in one collapse per pass;
 *   3. flips: Delaunay flips (opposite angles summing past pi; they also
 *      remove angles above 177 degrees where the neighbour allows) of film
 *      edges with exactly two triangles of the same Regions, walked in
 *      opposite directions, when the new edge does not exist yet and the
 *      new pair agrees with the old normals; one round (a flip next to
 *      another waits for the next pass);
 *   4. one tangential relaxation: a film vertex a quarter of the way toward
 *      its ring's area-weighted centroid, projected onto its tangent plane;
 *      a border vertex a quarter of the way toward the midpoint of its two
 *      border neighbours, along the chord between them; corners stay.
 *      Moves that would turn a triangle over or push it out of 3..177
 *      degrees are undone.
 *
 * Features: besides the Plateau borders, a film edge folded by more than
 * 60 degrees (a crease: a polyhedral start, never a relaxed film) is kept
 * as a border is, and so is a border or crease vertex where its curve turns
 * by more than 60 degrees (it acts as a corner). Smooth films at any
 * usable resolution have neither, so there the rules above are exactly
 * HGF's; on a polyhedral foam (cubes) they keep every face flat, so a pass
 * keeps every volume and area to rounding.
 *
 * Corner zips: where the film between two borders leaving a corner is one
 * triangle there, thinner than 20 degrees at the corner, the two borders
 * have zipped together; when all the corner's borders but one have zipped
 * so, their first vertices merge at their mean (the zipped border's
 * triangles between them go) and become the corner, the old corner a
 * vertex of the remaining border. The corner moves one edge along its
 * borders, the foam's cells stay as they were (the same films, corners and
 * borders between them; checked, else the zips of the pass are undone).
 * Without it a corner that the films pull far stops while its borders run
 * on side by side (FoamSurfaceRelax.cxx says why); no foam near rest zips
 * (the least angle between borders at a corner is then 109.47 degrees).
 *
 * What is kept: every triangle's Regions (new triangles inherit theirs),
 * ValidateFoam's closedness and orientation, the number of films, the
 * border curves' topology and every corner's position, bit for bit, but for
 * a corner that zipped (it moves to the merged vertex). The enclosed
 * volumes of curved films change slightly (the solver's volume correction
 * restores them). Velocities (V, if not empty) and `carried` (one scalar
 * per vertex, same size as X, else ignored; without it the film thickness
 * H, if not empty; with it H is cleared) are carried alike: a split
 * vertex takes its edge's mean, a midpoint collapse the mean of the two, a
 * collapse onto a vertex that vertex's value, a zip the mean of the merged
 * vertices; flips and relaxation keep them. Vertices and triangles are
 * renumbered (survivors in their order, new ones appended).
 */
#ifndef bubbleflow_FoamSurfaceRemesh_h
#define bubbleflow_FoamSurfaceRemesh_h

#include "FoamSurface.h"

#include <cstddef>
#include <vector>

namespace bubbleflow
{

/// What one remeshing pass did (RemeshFoamSurface).
struct FoamRemeshStats
{
  std::size_t Splits{ 0 };
  std::size_t Collapses{ 0 };
  std::size_t Flips{ 0 };
  /// Corners moved along borders that had zipped together.
  std::size_t Zips{ 0 };
};

/**
 * One remeshing pass toward edge length L on a foam (non-manifold) that keeps
 * Plateau borders as feature curves (see the file comment). The foam must
 * pass ValidateFoam; nothing happens for L <= 0 or an empty foam. `relax`
 * false skips phase 4 (splits, collapses and flips only: a linear field
 * carried through them stays exactly linear).
 */
FoamRemeshStats RemeshFoamSurface(
  FoamSurface& foam, double L, std::vector<double>* carried = nullptr, bool relax = true);

/**
 * The same pass for a caller that has the foam's connectivity already
 * (`connectivity` = BuildFoamConnectivity of `foam` as it is, as the foam
 * solver keeps it between steps): the pass starts from it instead of
 * building it again, which saves one of its three or four builds. Same
 * result; `connectivity` is left as scratch (build it again after).
 */
FoamRemeshStats RemeshFoamSurface(FoamSurface& foam, double L, FoamConnectivity& connectivity,
  std::vector<double>* carried = nullptr, bool relax = true);

} // namespace bubbleflow

#endif
