/**
 * @file FoamSurfaceFromSurfaces.h
 * @brief When separate 3D bubbles become a foam (VTK-free): they run as
 * SurfaceSolver surfaces, bit for bit, until two of them touch; then
 * FoamSurfaceSolver::ContinueSurfaces takes them over and merges the
 * touching films into a shared wall (issue 18).
 */
#ifndef bubbleflow_FoamSurfaceFromSurfaces_h
#define bubbleflow_FoamSurfaceFromSurfaces_h

#include "SurfaceMesh.h"

namespace bubbleflow
{

/**
 * True when two of the mesh's closed surfaces (components) come within
 * `gap` of each other with their films facing (FindFoamContacts on the
 * surfaces as a foam). Bounding boxes are compared first, so separate
 * bubbles cost one pass over the points.
 */
bool SurfacesTouch(const SurfaceMesh& mesh, double gap);

} // namespace bubbleflow

#endif
