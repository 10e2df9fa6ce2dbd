/**
 * @file FoamLabels.h
 * @brief A label image (one bubble id per pixel) as a film network (VTK-free).
 *
 * The films are the pixel-edge boundaries between labels and between a
 * label and the outside, with junctions at the pixel corners where three or
 * more labels meet; each film's staircase corners are cut, it is smoothed by
 * two Laplacian passes with its ends fixed, and resampled at about the edge
 * length. TargetArea of bubble k is its pixel count x pixel area, so the
 * targets add up to the labelled area exactly. Used by FoamFillingMask; any
 * segmentation (letters of a word, a user's painted regions) can be turned
 * into a foam the same way.
 */
#ifndef bubbleflow_FoamLabels_h
#define bubbleflow_FoamLabels_h

#include "FoamNetwork.h"
#include "Grid2D.h"

#include <cstddef>
#include <string>
#include <vector>

namespace bubbleflow
{

/// What FoamFromLabels changed in the label image to make it a network.
struct LabelRepair
{
  std::size_t MovedPixels{ 0 }; ///< relabelled to join a bubble's pieces or remove corner contacts
  std::size_t GrownPixels{ 0 }; ///< outside pixels given to a bubble (corner contacts)
};

/**
 * labels[j * nx + i] is -1 (outside) or a bubble id in [0, bubbles). The
 * image is first repaired in place: a bubble in several 4-connected pieces
 * keeps its largest and the others go to the neighbour they share most
 * pixel edges with; where two pixels of one region touch only at a corner
 * (the region would pinch to a point) one of the other two pixels joins them,
 * an outside one first. False with `error` for: a label image of the wrong
 * size, an id out of range, a bubble with no pixel, a bubble enclosing a
 * hole (its boundary would be two loops), repairs that do not settle, an
 * edge length that is not positive, more than MaximumFoamVertices vertices.
 */
bool FoamFromLabels(const Grid2D& grid, std::vector<int>& labels, int bubbles, double edgeLength,
  FoamNetwork& out, std::string& error, LabelRepair* repair = nullptr);

} // namespace bubbleflow

#endif
