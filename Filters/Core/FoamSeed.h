/**
 * @file FoamSeed.h
 * @brief Starting foams (VTK-free): the power diagram of a union of disks, or
 * a centroidal Voronoi tessellation filling a target mask.
 *
 * Both build a FoamNetwork (FoamNetwork.h): shared junction vertices, every
 * film with the bubble on its left when it is walked counter-clockwise
 * around that bubble, TargetArea[k] the bubble's area unless given. World
 * units throughout; edgeLength is the wanted distance between neighbouring
 * vertices along a film (films are sampled at about that spacing, never
 * coarser).
 */
#ifndef bubbleflow_FoamSeed_h
#define bubbleflow_FoamSeed_h

#include "FoamNetwork.h"
#include "Grid2D.h"

#include <cstddef>
#include <string>
#include <vector>

namespace bubbleflow
{

/// Largest number of disks FoamFromDisks accepts.
constexpr std::size_t MaximumFoamDisks = 100000;
/// Largest number of vertices either builder makes (about 160 MB of network).
constexpr std::size_t MaximumFoamVertices = 10000000;

/**
 * The union of the disks (centers[k], radii[k]) split into bubbles by their
 * power diagram: a point of the union belongs to the disk k of smallest
 * |x - c_k|^2 - r_k^2. Bubble k comes from disk k, so bubble ids are disk
 * indices. The cell of disk k is the disk cut by the radical axes of the disks
 * it overlaps, a convex region bounded by arcs of its circle (films with the
 * outside, Right = -1) and straight walls (films shared with the neighbour,
 * Left = the lower id). Junctions are the circle-circle intersection points
 * and the power-diagram vertices, computed once per pair or triple so every
 * cell meeting there shares the vertex. Two overlapping disks make a double
 * bubble, three a triple bubble, a lattice a cluster; a disk overlapping no
 * other is one closed film. Arcs are sampled with vertices on the circle, so
 * each bubble's polygon area is its exact cell area minus the circular
 * segments cut off by its arc chords: (h/r)^2 / 6 of the arcs' sectors for
 * an edge length h on radius r (2.3e-4 at h = 1.5 px, r = 40 px).
 *
 * targetAreas: empty, or one per disk; a value > 0 becomes TargetArea[k], 0
 * means the bubble's polygon area (RegionArea of the result).
 *
 * False with `error` (saying what to change) for: sizes that do not match, a
 * radius that is not a positive finite number, a non-finite centre or target
 * area, a negative target area, two identical centres, more than
 * MaximumFoamDisks disks, an edge length that is not positive, an estimated
 * vertex count above MaximumFoamVertices, and a disk that gives no bubble
 * because the power cells of the others cover it (a disk inside a bigger
 * one): such a disk is refused, not dropped, so bubble k stays disk k.
 */
bool FoamFromDisks(const std::vector<Vec2>& centers, const std::vector<double>& radii,
  const std::vector<double>& targetAreas, double edgeLength, FoamNetwork& out,
  std::string& error);

/// Bubbles FoamFillingMask gives at least to a part of the mask per hole of
/// it: one bubble cannot keep a hole open (its cell would enclose it), and
/// with three the Voronoi cells around a hole meet across it (a ring, a
/// figure eight, the counters of B, a, g are cut into arcs).
constexpr int BubblesPerHole = 3;

/// What FoamFillingMask measured, for tests and diagnostics.
struct FoamFillReport
{
  std::vector<Vec2> Sites;     ///< final Lloyd sites, world units
  std::vector<Vec2> Centroids; ///< centroid of each bubble's pixels (final cell)
  int Iterations{ 0 };         ///< Lloyd iterations run
  double LastShift{ 0.0 };     ///< largest site move of the last iteration, world units
  double MaskArea{ 0.0 };      ///< inside pixels x pixel area
  std::size_t RepairedPixels{ 0 }; ///< pixels relabelled so every bubble is one 4-connected piece
  int Bubbles{ 0 };            ///< bubbles made: numberOfBubbles, or more where holes need them
};

/**
 * numberOfBubbles bubbles filling the mask's inside pixels (mask[j * nx + i]
 * != 0, Grid2D order): a centroidal Voronoi tessellation of the inside pixel
 * centres (Lloyd's iterations: assign every pixel to its nearest site, move
 * each site to its pixels' centroid; at most `iterations`, fewer once no site
 * moves more than 1e-3 pixel), started from a deterministic quasi-random
 * choice of inside pixels. Every 8-connected part of the mask gets its own
 * sites: at least one, at least BubblesPerHole per hole of the part, the
 * rest of numberOfBubbles in proportion to the parts' areas; when the holes
 * need more than numberOfBubbles the fill makes as many as they need (the
 * network then has more bubbles than asked: a ring asked for 1 gets 3). A Voronoi cell cut by a concave outline can fall
 * apart: every piece but the largest goes to the neighbour it touches most.
 * The network is made from the label image by FoamFromLabels (FoamLabels.h):
 * the films are the pixel-edge boundaries between labels (and between a
 * label and the outside), junctions where three or more meet, each film
 * smoothed (its staircase corners cut, then two Laplacian passes with its
 * ends fixed) and resampled at about edgeLength. TargetArea of a bubble is
 * its pixel count x pixel area, so the bubbles' targets add up to the mask's
 * area (plus any pixel added where two inside pixels touched only at a
 * corner: those corners are filled so no region pinches to a point).
 *
 * False with `error` for: a grid or mask of the wrong size, an empty mask,
 * numberOfBubbles < 1, below the number of separate parts or above the
 * number of inside pixels, iterations < 0, an edge length that is not
 * positive, and a bubble that would still enclose a hole of the mask (a
 * hole much smaller than the bubbles: use more bubbles, or fill the hole).
 */
bool FoamFillingMask(const Grid2D& grid, const std::vector<unsigned char>& mask,
  int numberOfBubbles, double edgeLength, int iterations, FoamNetwork& out, std::string& error,
  FoamFillReport* report = nullptr);

} // namespace bubbleflow

#endif
