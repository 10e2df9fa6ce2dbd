// BubbleFlow: film networks (FoamNetwork) <-> vtkPolyData, the one home of
// the foam's VTK representation (private).
//
// Films format (read and written): polylines, one per film, whose end points
// are shared point ids at junctions; a closed film repeats its first point id
// at the end (a polygon cell is read as a closed film too). Cell array
// `Regions`, 2 components: the region on the left of the polyline's
// direction, then the one on its right; -1 is the outside, bubbles are
// 0 .. n-1. Point array `JunctionDegree` (written): films meeting at each
// point, 2 inside a film. Field data `TargetArea`: one value per bubble id.
// Point array `Velocity` (3 components) is written when the network has
// velocities and read when present.
//
// Bubbles format (written): today's loops, one closed polyline per bubble
// with its own points (shared walls repeated), cell arrays `BubbleId`, `Area`
// (the loop's signed area) and `TargetArea`, as vtkBubbleFlowConversion's
// PolyDataFromSolver writes them.
#ifndef vtkFoamNetworkConversion_h
#define vtkFoamNetworkConversion_h

#include "BubbleFlowFiltersModule.h"
#include "FoamNetwork.h"

#include <string>
#include <vector>

class vtkPolyData;

namespace bubbleflow
{
/// Name of the 2-component cell array of the regions on each side of a film.
constexpr const char* RegionsArrayName = "Regions";
/// Name of the point array of junction degrees.
constexpr const char* JunctionDegreeArrayName = "JunctionDegree";

/**
 * Reads a Films-format network. Regions may be an int or a floating-point
 * array (whole numbers); without a `TargetArea` field array (one tuple per
 * bubble) the bubble count is the largest region id + 1 and each bubble's
 * target is its initial polygon area. Film end points at the same position
 * (within 1e-9 of the bounds' diagonal) but with different point ids are
 * merged into one junction, so writers that duplicate points per cell are
 * accepted; interior points are kept as they are. Unused points are dropped.
 * False with `error` (what is wrong, what to do) for: no input or points, no
 * Regions array or not 2 components, non-integer or out-of-range region ids
 * (below -1, or not below the TargetArea count), a film with fewer than 2
 * points, a cell that is neither a polyline nor a polygon, a non-finite or
 * negative TargetArea, and whatever ValidateNetwork refuses (films whose
 * ends do not meet, Regions inconsistent with the geometry, crossings, ...).
 */
BUBBLEFLOWFILTERS_EXPORT bool NetworkFromPolyData(vtkPolyData* in, FoamNetwork& net, std::string& error);

/// The Films format (OutputMode "Films"); `out` is replaced.
BUBBLEFLOWFILTERS_EXPORT void FilmsToPolyData(const FoamNetwork& net, vtkPolyData* out);

/// The Bubbles format (OutputMode "Bubbles"); `out` is replaced. A region
/// whose boundary does not close (RegionLoops gives no loop) is left out.
/// With `vertexOfPoint`, it receives for each written point the network
/// vertex it copies (so per-vertex arrays can follow).
BUBBLEFLOWFILTERS_EXPORT void BubblesToPolyData(
  const FoamNetwork& net, vtkPolyData* out, std::vector<std::size_t>* vertexOfPoint = nullptr);
} // namespace bubbleflow

#endif
