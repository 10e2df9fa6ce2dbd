/**
 * @file FoamSurfaceContact.h
 * @brief 3D foams: which bubbles are about to touch, and the merging of two
 * films that press together into one shared wall (issue 18's contact,
 * METHOD.md sections 6 and 8: the 3D counterpart of FoamContact.cxx).
 *
 * VTK-free. Three pieces, meant to be used in this order by a step:
 *  - FindFoamContacts: the pairs of bubbles whose outer films (one side the
 *    outside) come within a gap of each other away from the borders they
 *    already share;
 *  - MergeFoamContacts: the whole foam relabelled on a grid, the thin
 *    outside gaps between different bubbles closed, and the films extracted
 *    again (ExtractLabelSurface), so the two outer films become one wall
 *    with a new Plateau border around it;
 *  - LabelFoamVoxels, which MergeFoamContacts uses and tests use as a
 *    point-in-bubble oracle: the region of every voxel centre of a grid.
 * Units: world lengths. Bubble ids are never renumbered.
 */
#ifndef bubbleflow_FoamSurfaceContact_h
#define bubbleflow_FoamSurfaceContact_h

#include "DriverField3D.h" // Grid3D, kDefaultMaximumVoxels
#include "FoamSurface.h"

#include <cstddef>
#include <string>
#include <vector>

namespace bubbleflow
{

/// Topological distance (edges) from a shared border within which
/// FindFoamContacts ignores a vertex.
constexpr int kContactBorderRings = 1;
/// Two bubbles whose outer films come this close (times the edge length),
/// facing, away from any border they share, are in contact: the foam
/// solver merges them, and separate surfaces that close become a foam.
constexpr double kContactGap = 0.5;
/// Films count as in contact only where they face each other: their
/// outward normals' cosine below this (more than 120 degrees apart).
constexpr double kContactFacingCosine = -0.5;
/// MergeFoamContacts' voxel: this many voxels per edge length.
constexpr double kMergeVoxelsPerEdge = 1.5;
/// MergeFoamContacts' outside layer around the foam, voxels.
constexpr int kMergePaddingVoxels = 2;

/**
 * The region of every voxel centre (origin + (i, j, k) spacing) of `grid`,
 * Grid3D order (x fastest): a bubble id, or -1 outside.
 *
 * One ray along +x per (y, z) row; each triangle the ray crosses moves it
 * from one of its Regions into the other (into Regions[1] where the
 * normal's x is positive). The crossings are counted per region rather than
 * chained, so two crossings at one Plateau border whose computed x come out
 * in the wrong order still leave the right region behind them. The (y, z)
 * coordinates are snapped to an integer lattice of 2^40 steps across the
 * foam and the grid and the inside tests are exact on it, with the ray
 * moved symbolically by (epsilon, epsilon^2): a ray through an edge or a
 * vertex crosses exactly one of the triangles there, the same one for every
 * triangle asking. A voxel centre exactly on a triangle counts as past it.
 *
 * False with `error` for a grid without voxels or with more than
 * `maximumVoxels`, a spacing that is not positive and finite, a non-finite
 * origin, and a foam that ValidateFoam refuses (the count per region needs
 * closed, consistently oriented bubbles).
 */
bool LabelFoamVoxels(const FoamSurface& foam, const Grid3D& grid, std::vector<int>& labels, std::string& error,
  std::size_t maximumVoxels = kDefaultMaximumVoxels);

/// Two bubbles whose outer films come close: A < B.
struct FoamContact
{
  int A{ -1 };
  int B{ -1 };
  /// The smallest vertex-to-triangle distance found between the two.
  double Distance{ 0.0 };
  /// Vertices (of either bubble) within the gap of the other's outer film.
  std::size_t Vertices{ 0 };
};

/**
 * Pairs of bubbles whose outer films (Regions {bubble, -1}) come within
 * `gap` of each other, sorted by (A, B). A vertex of bubble P's outer film
 * is measured against the outer triangles of every other bubble Q (both
 * ways round), found through a uniform grid of the outer vertices.
 *
 * Near a border that P and Q already share their outer films legitimately
 * meet (at 120 degrees at rest, at the border itself at distance 0): a
 * vertex within kContactBorderRings edges of a border vertex that touches
 * both P and Q is not measured against Q, and a vertex counts only where
 * the two films face each other (outward normals more than 120 degrees
 * apart, kContactFacingCosine): at a border at rest they are 60 degrees
 * apart, so a foam's own borders and corners never read as contacts, while
 * two films pressed together just beyond a fresh wall (nearly tangent) do,
 * and the wall grows as they press on. `c` must be the foam's
 * connectivity (BuildFoamConnectivity). No contact for gap <= 0 or NaN.
 */
std::vector<FoamContact> FindFoamContacts(const FoamSurface& foam, const FoamConnectivity& c, double gap);

/// What MergeFoamContacts did.
struct FoamMergeStats
{
  Grid3D Grid;                   ///< the grid the foam was relabelled on
  std::size_t ClosedVoxels{ 0 }; ///< outside voxels of a thin gap given to a bubble
  std::size_t PocketVoxels{ 0 }; ///< outside voxels cut off from the outside, given to a bubble
};

/**
 * Merges the outer films that press together into shared walls.
 *
 * The foam is relabelled (LabelFoamVoxels) on a grid of spacing
 * h = edgeLength / kMergeVoxelsPerEdge covering it with kMergePaddingVoxels
 * of outside around. An outside voxel whose nearest bubble voxels along one
 * axis, one on each side, belong to two different bubbles and are at most
 * floor(gap / h) + 2 voxels apart (a gap thinner than `gap` plus a voxel)
 * goes to the nearer of the two (the smaller id on a tie; the axis with the
 * thinnest gap first, then x, y, z); the decisions read the labels before
 * any of them, so they do not depend on the visiting order. Outside voxels
 * this cuts off from the grid's boundary (trapped outside) go to a
 * neighbouring bubble. The films are then extracted again
 * (ExtractLabelSurface's extraction, smoothing on, the result checked by
 * ValidateFoam without its test for crossing films): the two outer films
 * become one wall {smaller id, larger id} with a Plateau border around it.
 *
 * Bubble ids are unchanged. Velocities (if the foam has them): a new vertex
 * takes, for each bubble around it, the velocity of the nearest old vertex
 * of that bubble (a uniform grid lookup), averaged over those bubbles (a
 * wall vertex gets the mean of the two films that met); the film
 * thickness H (if not empty) alike (the solver then rescales it so that the
 * liquid is conserved: FoamSurfaceFilm.h). The whole foam is
 * re-voxelised, so every bubble's volume changes by the voxelisation
 * (0.1 to 0.9 % for unit spheres at h = 0.067, a closed layer going wholly
 * to the smaller id; the solver's volume correction restores it), the films
 * lose detail finer than a voxel and come back with edges of about h (three
 * times the vertices of a mesh at edgeLength, for the remesher to coarsen):
 * call it only when FindFoamContacts reports a contact.
 *
 * False (foam unchanged) with `error` for an edge length that is not
 * positive and finite, a gap that is negative or not finite, a foam that
 * ValidateFoam refuses, a grid above kDefaultMaximumVoxels (the edge length
 * is too small for the foam's extent), a re-extraction that fails, and a
 * bubble that the grid loses (thinner than a voxel).
 */
bool MergeFoamContacts(FoamSurface& foam, double edgeLength, double gap, std::string& error,
  FoamMergeStats* stats = nullptr);

} // namespace bubbleflow

#endif
