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

  /// The same lattice, target volume and array values (a re-delivered copy
  /// of an unchanged field: its data object is new, its content is not).
  bool SameAs(const FieldArrays3D& o) const
  {
    const Grid3D& a = this->Grid;
    const Grid3D& b = o.Grid;
    bool same = a.nx == b.nx && a.ny == b.ny && a.nz == b.nz && this->TargetVolume == o.TargetVolume;
    for (int c = 0; c < 3; ++c)
    {
      same = same && a.origin[c] == b.origin[c] && a.spacing[c] == b.spacing[c];
    }
    return same && this->Field == o.Field && this->GradientX == o.GradientX &&
      this->GradientY == o.GradientY && this->GradientZ == o.GradientZ &&
      this->SignedDistance == o.SignedDistance;
  }
};

} // namespace bubbleflow

#endif
