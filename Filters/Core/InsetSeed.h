/**
 * @file InsetSeed.h
 * @brief Seed loops shaped like the target: its outline pulled inward
 * (VTK-free).
 *
 * A circle at the deepest inside point cannot become a comb, a spiral band or
 * a hand: the area ramp inflates it faster than the driving force can pull it
 * into thin parts far from the circle, and the loop wrinkles. A seed that
 * already has the target's topology only has to move a pixel or two. The
 * inset outline is the level set {d = depth} of the inside distance d to the
 * outline, traced by marching squares on the distance transform at pixel
 * centres, so it is a smooth sub-pixel curve strictly inside the mask (no
 * background is enclosed, which the flow could never expel). Where the shape
 * is thinner than 2 depth the level set splits; the depth is then halved
 * (down to a quarter pixel) until the inset is one loop again. A hole in
 * the shape (a ring, the counter of an "O") cannot be left out by one simple
 * loop: the seed is the outer loop and encloses it (InsetSeed::Holes says
 * so); the flow cannot open it later.
 *
 * Masks of several 8-connected components (a word of letters) give one seed
 * per component, each with its own component's area.
 */
#ifndef bubbleflow_InsetSeed_h
#define bubbleflow_InsetSeed_h

#include "Grid2D.h"

#include <cstdint>
#include <string>
#include <vector>

namespace bubbleflow
{

/// Default depth of the inset seed below the outline, in pixels.
constexpr double DefaultInsetDepthPixels = 2.0;
/// The depth is halved down to this (pixels) to keep the inset one loop.
constexpr double MinimumInsetDepthPixels = 0.25;
/// Components smaller than this fraction of the largest are specks, not bubbles.
constexpr double MinimumComponentFraction = 0.01;

/// Closed loops (world coordinates, no repeated end point) of the level set
/// at `depth` (world units, >= 0) inside the mask's outline, the inside on
/// their left: outer boundaries counter-clockwise, boundaries of holes
/// clockwise (negative signed area). The image border counts as outside.
/// Empty when nothing is that deep.
std::vector<std::vector<Vec2>> InsetOutlines(const Grid2D& grid, const std::uint8_t* mask, double depth);

/// `loop` resampled to `count` (>= 3) points evenly spaced along its length.
std::vector<Vec2> ResampleLoop(const std::vector<Vec2>& loop, std::size_t count);

struct InsetSeed
{
  std::vector<Vec2> Loop; ///< counter-clockwise, world units
  double Depth{ 0.0 };    ///< the depth used, world units
  bool Split{ false };    ///< true: even the minimum depth split, the largest part kept
  std::size_t Holes{ 0 }; ///< holes of the mask at Depth: the loop encloses them
};

/// The inset seed of a mask with one component: the loop at `depth` (world
/// units), shallower where that splits. false with a message when the mask
/// has no inside pixel.
bool PlaceInsetSeed(const Grid2D& grid, const std::uint8_t* mask, double depth, InsetSeed& seed, std::string& error);

/// One 8-connected component: its own small grid (its bounding box plus one
/// pixel of outside all round) and mask.
struct MaskComponent
{
  Grid2D Grid;
  std::vector<std::uint8_t> Mask;
  std::size_t PixelCount{ 0 };
  double Area{ 0.0 }; ///< PixelCount * pixel area
};

/// The mask's 8-connected components from left to right (by the leftmost
/// column of each, then its lowest row: the letters of a word in reading
/// order), without specks below MinimumComponentFraction of the largest;
/// `dropped` counts those. Empty for an empty mask.
std::vector<MaskComponent> SplitComponents(const Grid2D& grid, const std::uint8_t* mask, std::size_t* dropped = nullptr);

} // namespace bubbleflow

#endif
