/**
 * @file MovedImage.h
 * @brief A target image moved by a pose (VTK-free): what vtkTargetMotion
 * computes at each time.
 *
 * The moved image keeps the still image's lattice (Grid2D): the value at a
 * lattice point x is the still image's at RigidMotionTrack::Invert(p, x),
 * interpolated bilinearly. The mask is resampled as a coverage and
 * thresholded at 0.5 (the rule of vtkImageToDriverField, so the outline of
 * the moved mask lies half-way between inside and outside pixel centres, as
 * the still one does); the still image has no target beyond its border.
 * Other values are clamped to the border (the background continues).
 */
#ifndef bubbleflow_MovedImage_h
#define bubbleflow_MovedImage_h

#include "Grid2D.h"
#include "RigidMotion.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace bubbleflow
{

/// Area centroid of the inside pixels (nonzero) in world units; false when
/// the mask has none.
bool MaskCentroid(const Grid2D& grid, const std::uint8_t* mask, Vec2& centroid);

/// The mask moved by pose `p` of `track` (1 inside, 0 outside).
void MoveMask(const RigidMotionTrack& track, const Pose& p, const Grid2D& grid,
  const std::uint8_t* mask, std::vector<std::uint8_t>& out);

/// Values moved by pose `p`, bilinear, clamped to the border.
void MoveValues(const RigidMotionTrack& track, const Pose& p, const Grid2D& grid,
  const std::vector<double>& values, std::vector<double>& out);

/// How many inside pixels of the still mask land beyond the lattice (more
/// than half a pixel outside) at pose `p`: the part of the target clipped.
std::size_t CountClippedPixels(
  const RigidMotionTrack& track, const Pose& p, const Grid2D& grid, const std::uint8_t* mask);

} // namespace bubbleflow

#endif
