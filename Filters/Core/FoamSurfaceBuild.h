/**
 * @file FoamSurfaceBuild.h
 * @brief Starting 3D foams (VTK-free): a multi-label voxel volume turned into
 * films that keep one shared sheet between two labels, and the union of
 * balls split by their power diagram (issue 18, METHOD.md section 8).
 *
 * Both build a FoamSurface (FoamSurface.h) that passes ValidateFoam: outer
 * films have Regions {bubble, -1} with the normal pointing out of the
 * bubble, walls between two bubbles Regions {smaller id, larger id} with the
 * normal pointing from the smaller id into the larger. World units; the
 * foam is at rest (V empty).
 */
#ifndef bubbleflow_FoamSurfaceBuild_h
#define bubbleflow_FoamSurfaceBuild_h

#include "DriverField3D.h" // Grid3D, kDefaultMaximumVoxels
#include "FoamSurface.h"

#include <cstddef>
#include <string>
#include <vector>

namespace bubbleflow
{

/// Labels per voxel in Grid3D order (x fastest, then y, then z): -1 outside,
/// bubbles 0 .. n - 1. Voxels beyond the grid count as -1.
struct LabelVolume
{
  Grid3D Grid;
  std::vector<int> Labels;
};

struct LabelSurfaceOptions
{
  /// Constrained smoothing passes after extraction (>= 0; 0 keeps the
  /// voxel faces, so every bubble's volume is exactly its voxel count times
  /// the voxel volume).
  int SmoothingIterations{ 10 };
  /// Largest accepted nx * ny * nz, checked before anything is allocated.
  std::size_t MaximumVoxels{ kDefaultMaximumVoxels };
};

/**
 * Multi-label surface nets (dual contouring of labels) keeping one shared
 * film between two labels.
 *
 * A vertex sits at every grid corner (the centre of a 2 x 2 x 2 block of
 * voxels) whose eight voxels do not all carry one label; every pair of
 * face-adjacent voxels with different labels gives the quad between their
 * centres' corners, split into two triangles along its shorter diagonal
 * once the vertices are placed. Before smoothing the films are exactly the
 * voxel faces. Smoothing (Taubin's shrink-free lambda/mu pair per
 * iteration): a film vertex moves toward the mean of its edge neighbours, a
 * border vertex (two border edges) toward the mean of its two border
 * neighbours, corners stay; every vertex stays within half a voxel of its
 * grid corner along each axis, so a film never leaves the voxels whose
 * labels it separates. A triangle that smoothing would fold (facing against
 * its voxel face) or flatten has its vertices pulled back toward the grid
 * corners until it faces the right way. Volumes: without smoothing exactly
 * the voxel counts times the voxel volume; ten iterations change those of
 * a voxel ball of radius 7 cut in two by +0.8 % (plain averaging: -10 %).
 *
 * The labels are taken as given (no repair, unlike MakeBallFoam, which
 * knows the geometry they sample). Non-manifold voxel configurations are
 * kept as they are: two voxels of one
 * label touching at an edge or a corner give sheets that touch there, and a
 * checkerboard edge (four labels around one grid edge, or two diagonal
 * pairs) gives four films at one edge. Every bubble's boundary stays closed
 * and consistently oriented.
 *
 * False with `error` (what is wrong and what to do) for: a grid without
 * voxels, more than options.MaximumVoxels voxels, a label count that does
 * not match the grid, a spacing that is not positive and finite, a
 * non-finite origin, a label below -1, no bubble voxel, label ids with gaps
 * (the missing id is named: renumber the labels 0 .. n - 1), negative
 * SmoothingIterations.
 */
bool ExtractLabelSurface(const LabelVolume& labels, FoamSurface& out, std::string& error,
  const LabelSurfaceOptions& options = {});

/// What MakeBallFoam did on the grid (for tests and diagnostics).
struct BallFoamReport
{
  std::size_t Voxels{ 0 };              ///< grid size
  std::size_t RelabelledVoxels{ 0 };    ///< voxels the topology repair relabelled
  std::size_t UnresolvedBlocks{ 0 };    ///< 2 x 2 x 2 blocks the repair left in violation
  std::size_t OffGeometryVertices{ 0 }; ///< vertices left at their smoothed voxel positions
};

/**
 * The union of balls (centers[k], radii[k]) split by their power diagram:
 * each point of the union belongs to the ball k of smallest
 * |x - c_k|^2 - r_k^2. Bubble k is ball k. Two overlapping balls give two
 * spherical caps and a flat disk wall on their radical plane, three a triple
 * bubble, four in a tetrahedron the tetrahedral cluster; balls that overlap
 * no other are separate closed bubbles {k, -1}.
 *
 * Steps:
 *  - the voxel centres of a grid of spacing edgeLength (<= 0: the smallest
 *    radius / 8), padded by two voxels, are labelled by the power diagram;
 *    where voxels of two balls that do not overlap touch, the shallower one
 *    becomes outside (so those balls stay separate bubbles);
 *  - a topology repair relabels the least certain voxels (those nearest a
 *    boundary) until every 2 x 2 x 2 block is one region, a film, a border
 *    or a tetrahedral corner: sampling leaves checkerboard edges, pinched
 *    sheets and split corners where a border runs obliquely to the grid;
 *  - ExtractLabelSurface's quads and smoothing;
 *  - every vertex is projected onto the exact geometry its Regions name: the
 *    outside counts as a region of power 0, so a vertex between the regions
 *    R = {r_0, r_1, ...} solves p_{r_j}(x) = p_{r_0}(x) for every j (one
 *    equation in a film: a sphere or a radical plane; two on a border: a
 *    circle or a radical axis; three at a corner: a point), by minimal-norm
 *    Gauss-Newton steps;
 *  - quads are split to avoid slivers (three vertices on one border) and
 *    fold-overs, then the slivers left where the voxel border is a staircase
 *    are removed by collapsing a border vertex onto its border neighbour;
 *  - tangential passes (film vertices toward the mean of their neighbours,
 *    border vertices along the border, projected again) even out the
 *    triangles.
 * Where the voxel topology cannot follow the balls (walls or borders
 * shorter than a voxel, e.g. near eight cells of a jittered cubic lattice
 * that almost meet at one point), a corner may have no exact point near it
 * or a projected triangle may fold: those vertices keep their smoothed
 * voxel positions (report->OffGeometryVertices), so the foam stays valid.
 *
 * False with `error` (saying what to change) for: no ball, sizes that do not
 * match, a non-finite centre, a radius that is not positive and finite, an
 * edge length that is not finite, a grid above kDefaultMaximumVoxels voxels
 * (edge length too small for the balls' extent), and a ball k whose power
 * cell inside the union holds no voxel ("ball k is hidden": the other balls
 * cover it, or it is thinner than a voxel).
 */
bool MakeBallFoam(const std::vector<Vec3>& centers, const std::vector<double>& radii, double edgeLength,
  FoamSurface& out, std::string& error, BallFoamReport* report = nullptr);

/// What FillVolumeWithFoam is asked for.
struct VolumeFoamOptions
{
  /// Bubbles filling the target (at least one per 26-connected part, at
  /// most one per inside voxel). A part with holes (genus g) gets at least
  /// 3 g, so no bubble goes around a hole: where the holes need more than
  /// asked, the foam has that many (VolumeFoamReport::Bubbles).
  int NumberOfBubbles{ 12 };
  /// Wanted edge length, world units: the labels are resampled on a grid
  /// of the nearest whole number of voxels (0: one voxel).
  double EdgeLength{ 0.0 };
  /// At most this many Lloyd iterations (fewer once no site moves 1e-3 voxel).
  int LloydIterations{ 50 };
  /// The filled foam shrunk by this factor, in (0, 1], each part of the
  /// mask about its own centroid (a word's letters stay on themselves); the
  /// target volumes stay the full cells' volumes.
  double SeedScale{ 1.0 };
};

/// What FillVolumeWithFoam did (for tests and diagnostics).
struct VolumeFoamReport
{
  std::vector<Vec3> Sites;            ///< final Lloyd sites, world units
  int Iterations{ 0 };                ///< Lloyd iterations run (the most of any part)
  double MaskVolume{ 0.0 };           ///< inside voxels x voxel volume
  double UsedEdgeLength{ 0.0 };       ///< the foam's grid spacing times SeedScale
  std::size_t Parts{ 0 };             ///< 26-connected parts of the mask
  int Bubbles{ 0 };                   ///< bubbles made (more than asked where holes need them)
  std::size_t RelabelledVoxels{ 0 };  ///< voxels the topology repair relabelled
  std::size_t UnresolvedBlocks{ 0 };  ///< 2 x 2 x 2 blocks it left in violation
};

/**
 * A 3D target filled with bubbles: a centroidal Voronoi tessellation of the
 * mask's inside voxels (mask != 0, Grid3D order; Lloyd's iterations from a
 * deterministic Halton choice of voxels, each part of the mask with its
 * own sites in proportion to its volume (at least three around each of its
 * holes), a cell that a concave outline cuts
 * apart merged into the neighbour its pieces touch most), each bubble's
 * target volume its voxels' volume (so they add up to the mask's), then the
 * labels resampled at the edge length, bubbles of different parts kept
 * apart, the block topology repaired as for MakeBallFoam, and the films
 * extracted by ExtractLabelSurface (ten smoothing passes). The foam's
 * outer films follow the voxel surface within a voxel; Bubble Flow's
 * driver field pulls them onto the target.
 *
 * False with `error` (what to change) for: a mask of the wrong size, a
 * volume above kDefaultMaximumVoxels, voxels that are not cubes, a bad
 * spacing or origin, NumberOfBubbles < 1 or above the inside voxels, fewer
 * bubbles than parts, no inside voxel, a negative or non-finite edge length,
 * negative LloydIterations, SeedScale outside (0, 1], a bubble that vanishes
 * at the edge length, and a bubble whose boundary is not a sphere (it would
 * go around a hole of the target: ask for more bubbles).
 */
bool FillVolumeWithFoam(const Grid3D& grid, const std::vector<unsigned char>& mask, const VolumeFoamOptions& options,
  FoamSurface& out, std::vector<double>& targetVolumes, std::string& error, VolumeFoamReport* report = nullptr);

} // namespace bubbleflow

#endif
