/**
 * @file DriverFieldView.h
 * @brief The driver field as the solver samples it (VTK-free): a non-owning
 * view of one field's arrays, and FieldArrays, which owns them.
 *
 * Arrays are in Grid2D order (row 0 at the lowest y). The arrays are those of
 * vtkImageToDriverField (see DriverField.h for their definitions).
 */
#ifndef bubbleflow_DriverFieldView_h
#define bubbleflow_DriverFieldView_h

#include "Grid2D.h"

#include <cstddef>
#include <vector>

namespace bubbleflow
{

/// Non-owning view of a driver field (arrays in Grid2D order, may be null).
struct DriverFieldView
{
  Grid2D Grid;
  const float* Field{ nullptr };          ///< blurred band, max 1
  const float* GradientX{ nullptr };      ///< d Field / dx
  const float* GradientY{ nullptr };      ///< d Field / dy
  const float* SignedDistance{ nullptr }; ///< world units, < 0 inside
  /// Optional coarse field (the band under a wider blur, max 1) and its
  /// gradient, blended into Field/Gradient over SolverParameters::BlurAnnealTime.
  const float* FieldCoarse{ nullptr };
  const float* GradientCoarseX{ nullptr };
  const float* GradientCoarseY{ nullptr };

  /// True when the coarse field and both its gradient components are set.
  bool HasCoarse() const
  {
    return this->FieldCoarse && this->GradientCoarseX && this->GradientCoarseY;
  }

  struct Sample
  {
    double Rho{ 0.0 };
    Vec2 Gradient;
    double Phi{ 0.0 };
    Vec2 PhiGradient;
    double RhoCoarse{ 0.0 };
    Vec2 GradientCoarse;
  };
  /// Which parts of a Sample to compute (bit flags).
  enum : unsigned
  {
    WantRho = 1u,
    WantGradient = 2u,
    WantPhi = 4u,
    WantPhiGradient = 8u,
    WantCoarse = 16u, ///< RhoCoarse and GradientCoarse (zero without coarse arrays)
    WantAll = 31u,
  };
  /// Bilinear sample at world point p; false (and no force) outside the grid.
  bool SampleAt(Vec2 p, Sample& s, unsigned want = WantAll) const;
};

/// One driver field owned by value (for a static target, or one keyframe of a
/// target that changes in time). Empty vectors are arrays the field lacks.
struct FieldArrays
{
  Grid2D Grid;
  std::vector<float> Field, GradientX, GradientY, SignedDistance;
  std::vector<float> FieldCoarse, GradientCoarseX, GradientCoarseY;
  /// The target's area, world units squared (0: unknown).
  double TargetArea{ 0.0 };

  /// A view of these arrays (an empty vector gives a null pointer). Valid
  /// while this object lives and its vectors are not resized.
  DriverFieldView View() const;
  /// Memory held by the arrays, bytes.
  std::size_t Bytes() const;
  /// The same lattice, target area and array values (a re-delivered copy of
  /// an unchanged field: its data object is new, its content is not).
  bool SameAs(const FieldArrays& other) const;
};

} // namespace bubbleflow

#endif
