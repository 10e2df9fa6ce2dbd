/**
 * @file FoamNetwork.h
 * @brief A 2D foam as a network of films (VTK-free): polylines that meet at
 * junctions, each film separating two regions (a bubble, or the outside).
 *
 * Vertices are shared: a junction is a vertex that is the end point of three
 * or more films (or of one film and itself: a closed film, a lone bubble).
 * Walking a film along its Points, region Left lies on its left and Right on
 * its right; -1 is the outside. A lone counter-clockwise bubble is one closed
 * film with Left = its id and Right = -1, so today's loops are networks with
 * no junctions (METHOD.md section 6). Units: world units, like the curve
 * solver.
 */
#ifndef bubbleflow_FoamNetwork_h
#define bubbleflow_FoamNetwork_h

#include "Grid2D.h"

#include <cstddef>
#include <string>
#include <vector>

namespace bubbleflow
{

/// The region id of the outside.
constexpr int OutsideRegion = -1;

struct FoamFilm
{
  /// Vertex ids, in order. A closed film (no junction) repeats its first
  /// id at the end; an open film starts and ends at junction vertices.
  std::vector<std::size_t> Points;
  int Left{ OutsideRegion };  ///< region on the left of the walking direction
  int Right{ OutsideRegion }; ///< region on the right
  bool Closed() const { return Points.size() >= 2 && Points.front() == Points.back(); }
};

struct FoamNetwork
{
  std::vector<Vec2> X; ///< vertex positions
  std::vector<Vec2> V; ///< vertex velocities (same size as X, or empty: at rest)
  std::vector<FoamFilm> Films;
  /// Absolute target area per region (bubble) id 0 .. size-1.
  std::vector<double> TargetArea;

  std::size_t RegionCount() const { return this->TargetArea.size(); }
};

/// Signed area of region r from its boundary films (positive when the films
/// bound it counter-clockwise, as Validate requires).
double RegionArea(const FoamNetwork& net, int r);
/// Areas of all regions 0 .. RegionCount()-1.
std::vector<double> RegionAreas(const FoamNetwork& net);
/// Number of films meeting at each vertex: 2 inside a film, >= 3 at a
/// junction (a closed film's first vertex counts 2).
std::vector<int> JunctionDegrees(const FoamNetwork& net);

/**
 * Checks a network for use by the foam solver; false with a message that
 * says what is wrong and what to do: every film has at least 2 points (3 if
 * closed) with valid, finite vertex ids; film end points are junctions
 * (degree >= 3) or the film is closed; Left != Right; region ids lie in
 * [-1, RegionCount()); every region's boundary closes up and encloses a
 * positive area; no two films cross (a crossing is named). Also rejected:
 * two consecutive points of a film at the same position, a vertex inside a
 * film that another film also uses, V of a size other than X's (or empty),
 * and a TargetArea that is not positive and finite.
 */
bool ValidateNetwork(const FoamNetwork& net, std::string& error);

/// The network of separate bubbles: one closed film per CCW loop, region k
/// for loop k, TargetArea[k] = targetAreas[k] when given and > 0, else the
/// loop's own area.
FoamNetwork NetworkFromLoops(
  const std::vector<std::vector<Vec2>>& loops, const std::vector<double>& targetAreas = {});

/// Each region's boundary as one closed CCW loop of positions (shared walls
/// repeated in both bubbles): the `Bubbles` output mode. Empty for a region
/// whose boundary does not close.
std::vector<std::vector<Vec2>> RegionLoops(const FoamNetwork& net);
/// The same loops as vertex ids (empty for a region whose boundary does not close).
std::vector<std::vector<std::size_t>> RegionLoopIds(const FoamNetwork& net);

} // namespace bubbleflow

#endif
