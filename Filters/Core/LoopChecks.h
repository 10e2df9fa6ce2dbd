/**
 * @file LoopChecks.h
 * @brief Geometric validity checks on a closed loop (VTK-free).
 *
 * A bubble must be a simple closed curve: a loop whose edges cross (a
 * figure-eight) has lobes of opposite orientation, so its signed area is the
 * difference of the lobes and the flow treats one lobe as a hole. The check
 * runs in expected O(N) time: edges are entered into a uniform grid whose
 * cell size is the mean edge length (each edge visits only the cells it
 * passes through, about length / cell + 2 of them), and only edges sharing a
 * cell are tested against each other. The (cell, edge) pairs are sorted
 * (O(N log N)), so the memory is O(N) whatever the loop's extent. A tangle
 * where many edges pass through one cell without crossing (a dense zig-zag)
 * degrades towards O(N^2) in that cell.
 */
#ifndef bubbleflow_LoopChecks_h
#define bubbleflow_LoopChecks_h

#include "Grid2D.h"

#include <cstddef>
#include <vector>

namespace bubbleflow
{

/// Where a loop crosses itself: edge k joins x[k] and x[(k + 1) % n].
struct LoopIntersection
{
  std::size_t EdgeA{ 0 };
  std::size_t EdgeB{ 0 }; ///< EdgeA < EdgeB
  Vec2 Point;             ///< a point common to both edges
};

/**
 * True if the closed loop x (edge k from x[k] to x[(k + 1) % n]) is not
 * simple: two non-adjacent edges touch or cross, or two adjacent edges
 * overlap beyond their shared vertex (the loop doubles back on itself).
 * Repeated consecutive points and a repeated closing point should be removed
 * first (CleanLoop does): a loop that still has repeated points is
 * degenerate and may be reported as touching itself. Loops with fewer than 3 points,
 * or any non-finite coordinate, return false (CleanLoop rejects them with
 * its own message). Orientation tests use plain double arithmetic: crossings
 * closer than about 1e-12 of the loop size may go either way.
 * If `where` is given and the loop intersects itself, it receives the first
 * pair found.
 */
bool LoopSelfIntersects(const std::vector<Vec2>& x, LoopIntersection* where = nullptr);

/**
 * The same answer as LoopSelfIntersects (without the crossing pair), tuned
 * to run after every solver step: edge bounding boxes hashed into a uniform
 * grid of about twice the mean edge length, bucketed by a counting sort (O(N),
 * no comparison sort), buffers reused per thread. Pairs sharing a bucket are
 * tested with the same exact predicates.
 */
bool LoopCrossesItselfFast(const std::vector<Vec2>& x);

/// One simple piece of a loop cut at its self-crossings (SplitAtSelfCrossings).
struct LoopPiece
{
  std::vector<Vec2> X;
  std::vector<Vec2> V; ///< per-vertex values carried along with X (velocities)
  double Area{ 0.0 };  ///< signed area: > 0 counter-clockwise, < 0 an inverted lobe
};

/**
 * Front-tracking pinch-off: cuts the closed loop x at a crossing pair of
 * edges (LoopSelfIntersects) and reconnects it there, so a figure-eight
 * becomes two loops that share the crossing point, and repeats on each piece
 * until every piece is simple (or `maxCuts` cuts were made; the remaining
 * pieces are returned as they are). `v` holds one value per vertex (may be
 * empty); the crossing point gets the mean of the values interpolated along
 * its two edges. Consecutive repeated points are dropped; pieces with fewer
 * than 3 points are dropped. Each cut strictly shortens both pieces, so the
 * loop of n vertices yields at most n pieces. A loop that does not cross
 * itself comes back as one piece, unchanged.
 */
std::vector<LoopPiece> SplitAtSelfCrossings(
  const std::vector<Vec2>& x, const std::vector<Vec2>& v, std::size_t maxCuts = 100000);

} // namespace bubbleflow

#endif
