/**
 * @file FieldArrays3D.h
 * @brief A 3D driver field as plain arrays (VTK-free): what the Bubble Flow
 * filter reads from a 3D Image To Driver Field output for the surface
 * solver's drive (issue 13). The 3D counterpart of FieldArrays
 * (DriverFieldView.h).
 */
#ifndef bubbleflow_FieldArrays3D_h
#define bubbleflow_FieldArrays3D_h

#include "DriverField3D.h"

#include <cstddef>
#include <vector>

namespace bubbleflow
{

struct FieldArrays3D
{
  Grid3D Grid;
  /// Grid3D order; an array a model does not need may be empty.
  std::vector<float> Field, GradientX, GradientY, GradientZ, SignedDistance;
  /// The target's volume, world units cubed (0: unknown).
  double TargetVolume{ 0.0 };

  /// Memory held by the arrays, bytes.
  std::size_t Bytes() const
  {
    return sizeof(float) *
      (this->Field.size() + this->GradientX.size() + this->GradientY.size() + this->GradientZ.size() +
        this->SignedDistance.size());
  }
};

} // namespace bubbleflow

#endif
