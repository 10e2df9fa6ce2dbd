/**
 * @file FoamSurfaceCoarsen.h
 * @brief Bringing a 3D foam that came back finer than its edge length (a
 * contact merge's re-extraction, FoamSurfaceContact.h) back to about that
 * length, its Plateau borders kept as feature curves.
 *
 * VTK-free. Why: MergeFoamContacts extracts the films again on voxels of
 * L / 1.5, so the new mesh has edges of 0.67 L (along the axes) to 0.94 L
 * (the diagonals), every one inside the remesher's band 0.5 L .. 1.5 L:
 * RemeshFoamSurface never coarsens it, and the foam kept 2 to 3 times the
 * vertices it had before the merge for the rest of the run (the snowman
 * 26k -> 70k, the letter S 18k -> 40k, the ellipsoid of 12 bubbles 12k ->
 * 22k). CoarsenFoamSurface runs the remesher's passes (splits, zips,
 * collapses, flips, relaxation: every rule and bound of FoamSurfaceRemesh.h)
 * with the collapse threshold of film edges raised to kCoarsenCollapseRatio L
 * (the borders keep 0.5 L: coarsened too, the border of two merged balls
 * came out 5.2 % out of round, over the 5 % of its test), until a pass
 * removes fewer than 1 % of the vertices.
 */
#ifndef bubbleflow_FoamSurfaceCoarsen_h
#define bubbleflow_FoamSurfaceCoarsen_h

#include "FoamSurfaceRemesh.h"

#include <vector>

namespace bubbleflow
{

/// Film edges shorter than this (times L) are collapsed by CoarsenFoamSurface
/// (the new edges stay below the split bound 1.5 L, so nothing oscillates).
/// Measured on two unit balls merged at L = 0.15 (1656 vertices, mean edge
/// 0.88 L before; 3672 and 0.62 L after the merge): 0.65 left 1854
/// vertices (0.85 L), 0.7 left 1585 (0.91 L), 0.8 left 1185 (1.06 L), 0.6
/// left 2110 (0.80 L). 0.6 it is: at 0.7 the 50-bubble chain link of
/// BenchFoamOnTarget3D stopped at a later merge whose re-extraction crossed
/// films; at 0.6 it takes the link (IoU 1, 25.0k vertices against 31.3k
/// without any coarsening, 5.2 s of flow to IoU 0.95).
constexpr double kCoarsenCollapseRatio = 0.6;
/// Passes CoarsenFoamSurface runs at most.
constexpr int kCoarsenMaxPasses = 8;

/**
 * Remeshing passes toward L with film edges shorter than
 * kCoarsenCollapseRatio L collapsed, until a pass removes fewer than 1 % of the vertices or
 * `maxPasses` have run. Keeps what RemeshFoamSurface keeps (Regions,
 * closedness, films, border curves, corners but zipped ones); volumes
 * change slightly (the caller restores them). `carried` as for
 * RemeshFoamSurface. Nothing happens for L <= 0 or an empty foam. Returns
 * the operations of all passes.
 */
FoamRemeshStats CoarsenFoamSurface(
  FoamSurface& foam, double L, std::vector<double>* carried = nullptr, int maxPasses = kCoarsenMaxPasses);

} // namespace bubbleflow

#endif
