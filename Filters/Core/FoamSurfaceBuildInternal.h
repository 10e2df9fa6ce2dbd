/**
 * @file FoamSurfaceBuildInternal.h
 * @brief The 3D foam builders' private pieces, shared by FoamSurfaceLabels.cxx
 * (ExtractLabelSurface: quads, film graph, constrained smoothing,
 * triangulation), FoamSurfaceBalls.cxx (MakeBallFoam: projection onto the
 * balls and the triangle clean-up) and FoamSurfaceBallLabels.cxx (the balls'
 * power diagram on a grid and its topology repair). Not part of the core's
 * interface; use FoamSurfaceBuild.h.
 *
 * Both builders work on quads until the vertices are placed: a quad is the
 * face between two voxel centres' corners, so its edges are grid edges and
 * every Plateau border runs along quad edges; the diagonal that splits a
 * quad into two triangles is chosen last, when the positions are known.
 */
#ifndef bubbleflow_FoamSurfaceBuildInternal_h
#define bubbleflow_FoamSurfaceBuildInternal_h

#include "FoamSurfaceBuild.h"

#include <array>
#include <limits>
#include <cstddef>
#include <string>
#include <vector>

namespace bubbleflow
{
namespace foam_build_detail
{
/// Taubin's pair (lambda > 0 shrinks toward the neighbours' mean, mu < 0
/// undoes the shrinkage of the smooth part): plain averaging would shrink
/// a voxel sphere by about a voxel in ten passes and a lone voxel to a point.
/// The ball foam's tangential passes use lambda alone.
inline constexpr double SmoothingLambda = 0.5;
inline constexpr double SmoothingMu = -0.53;

using Quad = std::array<std::size_t, 4>;

/// The films before triangulation.
struct QuadMesh
{
  std::vector<Vec3> X;               ///< positions
  std::vector<Vec3> Corner;          ///< each vertex's grid corner (its smoothing box's centre)
  std::vector<Quad> Quads;           ///< vertex indices, normal from Regions[q][0] into [1]
  std::vector<RegionPair> Regions;   ///< per quad
  std::vector<Vec3> FaceNormal;      ///< per quad: unit axis its voxel face faces
  double Half[3]{ 0.5, 0.5, 0.5 };   ///< half the spacing per axis
  double FaceArea[3]{ 1.0, 1.0, 1.0 }; ///< area of a voxel face normal to each axis
};

/// Edge neighbours of every vertex, and the borders.
struct FilmGraph
{
  std::vector<std::size_t> NeighbourStart, Neighbours;
  std::vector<int> BorderDegree;                          ///< border edges at the vertex
  std::vector<std::array<std::size_t, 2>> BorderNeighbours; ///< the first two border edges' other ends
};

inline double Component(Vec3 v, int axis) { return axis == 0 ? v.x : (axis == 1 ? v.y : v.z); }
inline void SetComponent(Vec3& v, int axis, double value) { (axis == 0 ? v.x : (axis == 1 ? v.y : v.z)) = value; }
inline double Length2(Vec3 v) { return Dot(v, v); }

/// Twice the area times the unit normal of triangle t.
inline Vec3 TriangleNormal(const std::vector<Vec3>& X, const Triangle& t)
{
  return Cross(X[t[1]] - X[t[0]], X[t[2]] - X[t[0]]);
}

/// Unique edges of the faces (quads or triangles), which of them are
/// borders (not exactly two faces with one Regions pair: FoamSurface.h's
/// rule; a quad's diagonal never is one), and every vertex's neighbours.
/// Defined in FoamSurfaceLabels.cxx for N = 3 and N = 4.
template <std::size_t N>
void BuildFilmGraph(const std::vector<std::array<std::size_t, N>>& faces, const std::vector<RegionPair>& regions,
  std::size_t nv, FilmGraph& graph);

/// Where the constrained smoothing pulls vertex v: the mean of its
/// neighbours in a film, of its two border neighbours on a border; a corner
/// (or a vertex without neighbours) stays.
bool SmoothingTarget(const std::vector<Vec3>& X, const FilmGraph& graph, std::size_t v, Vec3& target);

/// The extraction proper, on a checked volume: the quads of the voxel faces
/// between different labels, smoothed `smoothingIterations` times.
void ExtractQuads(const LabelVolume& labels, int smoothingIterations, QuadMesh& m);

/// Every quad split along its shorter diagonal.
void Triangulate(const QuadMesh& m, FoamSurface& out);

/// ValidateFoam on a builder's own output; a failure is a bug, said so.
bool SelfCheck(const FoamSurface& out, const char* who, std::string& error);

// ---------------------------------------------------------------------------
// Labels sampled from a geometry: separation and topology repair
// (FoamSurfaceLabelRepair.cxx)

/// What the repair needs of the regions a label grid samples (-1 is the
/// outside, always a region).
class RegionGeometry
{
public:
  virtual ~RegionGeometry() = default;
  /// Distance from x, sampled in region `from`, to the boundary with region
  /// `to` (how far a voxel centre there would have to move to change sides;
  /// infinite where there is no such boundary).
  virtual double Crossing(int from, int to, Vec3 x) const = 0;
  /// Whether regions a and b (both >= 0) may share a film.
  virtual bool MayTouch(int a, int b) const = 0;
  /// How deep x lies inside region k (>= 0), comparable between regions.
  virtual double Depth(int k, Vec3 x) const = 0;
};

/// Where voxels of two regions that may not touch meet (across a face, an
/// edge or a corner), the shallower voxel becomes outside. One pass settles
/// every pair: each touching pair is seen while both are still labelled,
/// and this never adds a label.
void SeparateRegions(const RegionGeometry& geometry, const Grid3D& g, std::vector<int>& labels);

/**
 * Relabels voxels until every 2 x 2 x 2 block is one region, a film, a
 * border or a tetrahedral corner (sampling leaves checkerboard edges,
 * pinched sheets and split corners where a border runs obliquely to the
 * grid): cheapest change first, each crossing at most maximumCost (world
 * units), no label vanishing, no region put next to one it may not touch.
 * `regions` is the number of labels >= 0. Returns the blocks still in
 * violation; `changed` counts the voxels relabelled.
 */
std::size_t RepairLabelTopology(const RegionGeometry& geometry, const Grid3D& g, std::vector<int>& labels,
  std::size_t regions, double maximumCost, std::size_t& changed);

// ---------------------------------------------------------------------------
// Balls

struct Balls : RegionGeometry
{
  Balls(const std::vector<Vec3>& c, const std::vector<double>& r)
    : C(c)
    , R(r)
  {
  }

  const std::vector<Vec3>& C;
  const std::vector<double>& R;

  /// Power of x with respect to region k; the outside (-1) has power 0, so
  /// every film {a, b} is p_a = p_b and its normal is along grad(p_a - p_b).
  double Power(int k, Vec3 x) const
  {
    if (k < 0)
      return 0.0;
    const std::size_t i = std::size_t(k);
    return Length2(x - C[i]) - R[i] * R[i];
  }
  Vec3 PowerGradient(int k, Vec3 x) const { return k < 0 ? Vec3{} : 2.0 * (x - C[std::size_t(k)]); }
  bool Overlap(std::size_t a, std::size_t b) const { return Norm(C[a] - C[b]) < R[a] + R[b]; }

  double Crossing(int from, int to, Vec3 x) const override
  {
    const double gradient = Norm(this->PowerGradient(to, x) - this->PowerGradient(from, x));
    return gradient > 0.0 ? (this->Power(to, x) - this->Power(from, x)) / gradient
                          : std::numeric_limits<double>::infinity();
  }
  bool MayTouch(int a, int b) const override { return this->Overlap(std::size_t(a), std::size_t(b)); }
  double Depth(int k, Vec3 x) const override { return -this->Power(k, x) / this->R[std::size_t(k)]; }
};

/// What LabelBallGrid did (for BallFoamReport).
struct BallGridCounts
{
  std::size_t Relabelled{ 0 }; ///< voxels the topology repair relabelled
  std::size_t Unresolved{ 0 }; ///< blocks it left in violation
};

/**
 * The voxel stage of MakeBallFoam (FoamSurfaceBallLabels.cxx): the grid of
 * spacing h around the balls, its voxel centres labelled by the power
 * diagram, disjoint balls kept apart and the topology repaired. False with
 * `error` for a grid above kDefaultMaximumVoxels and for a hidden ball.
 */
bool LabelBallGrid(const Balls& balls, double h, LabelVolume& volume, BallGridCounts& counts, std::string& error);

} // namespace foam_build_detail
} // namespace bubbleflow

#endif
