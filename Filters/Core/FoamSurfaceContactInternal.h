/**
 * @file FoamSurfaceContactInternal.h
 * @brief The ray casting of FoamSurfaceVoxels.cxx without its checks, for
 * MergeFoamContacts (FoamSurfaceContact.cxx), which has validated the foam
 * and built the grid itself. Not part of the core's interface; use
 * FoamSurfaceContact.h.
 */
#ifndef bubbleflow_FoamSurfaceContactInternal_h
#define bubbleflow_FoamSurfaceContactInternal_h

#include "DriverField3D.h" // Grid3D
#include "FoamSurface.h"

#include <vector>

namespace bubbleflow
{
namespace foam_contact_detail
{
/// LabelFoamVoxels on a foam that passes ValidateFoam and a grid that
/// passes its checks.
void LabelValidFoam(const FoamSurface& foam, const Grid3D& g, std::vector<int>& labels);
} // namespace foam_contact_detail
} // namespace bubbleflow

#endif
