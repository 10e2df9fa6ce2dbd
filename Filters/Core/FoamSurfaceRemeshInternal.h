/**
 * @file FoamSurfaceRemeshInternal.h
 * @brief The remesher's parts shared by its two files: its bounds, the
 * vertex kinds and the FoamRemesher class. FoamSurfaceRemesh.cxx holds the
 * analysis, the splits, the collapses and the flips, and runs a pass;
 * FoamSurfaceRelax.cxx holds how vertices move to better places: a corner
 * along borders that have zipped together, the others by the tangential
 * relaxation. Include only from those two files.
 */
#ifndef bubbleflow_FoamSurfaceRemeshInternal_h
#define bubbleflow_FoamSurfaceRemeshInternal_h

#include "FoamSurfaceRemesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace bubbleflow
{
namespace foam_remesh_detail
{

constexpr std::size_t None = static_cast<std::size_t>(-1);
/// HGF's bounds (SurfaceRemesh.cxx uses the same): split above 1.5 L,
/// collapse below 0.5 L, angles kept within 3..177 degrees.
constexpr double SplitRatio = 1.5;
constexpr double CollapseRatio = 0.5;
constexpr double CosMinAngle = 0.998629534754574; // cos(3 degrees)
/// A film edge folded by more than this (cos 60 degrees), or a feature curve
/// turning by more than it at a vertex, is a feature: no smooth film at a
/// usable resolution comes near it, and a polyhedral start keeps its faces.
constexpr double CosFeature = 0.5;
/// A triangle an operation changes must keep its normal within about 78
/// degrees of where it was (the single-surface remesher's bound).
constexpr double CosMaxTurn = 0.2;
/// Fraction of the way to the relaxation target per pass, as RemeshSurface.
constexpr double RelaxWeight = 0.25;
/// A collapse may not leave more triangles of one film than this at the
/// merged vertex (they would only be needles the next flips undo).
constexpr std::size_t MaxValence = 12;
/// Split rounds per pass: each round splits every long edge whose triangles
/// no earlier split of the round changed; a few rounds finish a halving of
/// L (a triangle with three long edges needs three). The last round, which
/// finds nothing, costs nothing: its connectivity serves the collapses.
constexpr int MaxSplitRounds = 8;
/// A film whose only triangle at a corner spans two of the corner's borders
/// at under 20 degrees (this is its cosine) has let them zip together
/// (FoamRemesher::ZipPhase): no foam at rest comes near it, the least
/// angle between borders at a corner being 109.47 degrees.
constexpr double CosZip = 0.9396926207859084;
/// A corner with more borders than this is left alone by the zips.
constexpr std::size_t MaxZipBorders = 8;

/// What a vertex may do. Free: inside a film (no feature edge, one film),
/// moves in its tangent plane. Curve: on exactly two feature edges of one
/// kind with a smooth turn, moves along them. Fixed: a corner, never moves.
enum class Kind : unsigned char
{
  Free,
  Curve,
  Fixed
};

/// Feature edge kinds (bits, so a vertex can say which it touches).
constexpr unsigned char BorderBit = 1;
constexpr unsigned char CreaseBit = 2;

inline bool Contains(const Triangle& t, std::size_t v)
{
  return t[0] == v || t[1] == v || t[2] == v;
}

/// The largest |cos| of the triangle's angles: above CosMinAngle it has an
/// angle under 3 or over 177 degrees (a needle or a cap). 1 if degenerate.
inline double WorstCosine(Vec3 p0, Vec3 p1, Vec3 p2)
{
  const Vec3 x[3] = { p0, p1, p2 };
  double worst = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    const Vec3 u = x[(k + 1) % 3] - x[k], w = x[(k + 2) % 3] - x[k];
    const double lu = Norm(u), lw = Norm(w);
    if (!(lu > 0.0 && lw > 0.0))
    {
      return 1.0;
    }
    worst = std::max(worst, std::abs(Dot(u, w)) / (lu * lw));
  }
  return worst;
}

/// True if the triangle has an angle under 3 or over 177 degrees (the
/// cheap test, without roots, for what WorstCosine measures).
inline bool OutOfBounds(Vec3 p0, Vec3 p1, Vec3 p2)
{
  const Vec3 x[3] = { p0, p1, p2 };
  for (int k = 0; k < 3; ++k)
  {
    const Vec3 u = x[(k + 1) % 3] - x[k], w = x[(k + 2) % 3] - x[k];
    const double d = Dot(u, w);
    if (!(d * d <= CosMinAngle * CosMinAngle * Dot(u, u) * Dot(w, w)))
    {
      return true;
    }
  }
  return false;
}

/// True if a triangle, reshaped from `before` to `after`, has left HGF's 3..177
/// degrees, or gone further out if it was out already.
inline bool Worsened(const Vec3 (&before)[3], const Vec3 (&after)[3])
{
  return OutOfBounds(after[0], after[1], after[2]) &&
    WorstCosine(after[0], after[1], after[2]) > WorstCosine(before[0], before[1], before[2]);
}

inline void SortedUnique(std::vector<std::size_t>& v)
{
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

class FoamRemesher
{
public:
  FoamRemesher(FoamSurface& foam, double L, std::vector<double>* carried)
    : C(Scratch())
    , F(foam)
    , H(carried && carried->size() == foam.X.size() ? carried : nullptr)
    , HasV(!foam.V.empty())
    , Split2(SplitRatio * SplitRatio * L * L)
    , Collapse2(CollapseRatio * CollapseRatio * L * L)
  {
    if (this->HasV)
    {
      this->F.V.resize(this->F.X.size(), Vec3{});
    }
  }

  /// Takes the caller's current connectivity (swapped in, the scratch
  /// swapped out): the first analysis uses it instead of building one.
  void Adopt(FoamConnectivity& current)
  {
    std::swap(this->C, current);
    this->Adopted = true;
  }
  /// Collapses film edges below `length` instead of CollapseRatio L (the
  /// coarsening after a contact merge, FoamSurfaceCoarsen.h); feature edges
  /// keep CollapseRatio L.
  void SetFilmCollapseLength(double length) { this->FilmCollapse2 = length * length; }
  void SplitPhase(FoamRemeshStats& stats);
  /// The start of phase 2 (FoamSurfaceRelax.cxx): corners whose borders
  /// have zipped move to where the zip ends.
  void ZipPhase(FoamRemeshStats& stats);
  void CollapsePhase(FoamRemeshStats& stats);
  void FlipPhase(FoamRemeshStats& stats);
  /// Phase 4, after the flips: needs only the vertex-triangle incidence
  /// made current (RefreshIncidence), not a whole new connectivity.
  void Relax();

private:
  /// The positions before relaxation and, per triangle, its film-oriented
  /// cross product, twice its area and its centroid times twice its area.
  struct RelaxFrame
  {
    std::vector<Vec3> Old, Cross, Weighted;
    std::vector<double> Area;
  };
  /// Where relaxation moves v (before the weight), from the frame.
  Vec3 RelaxStep(std::size_t v, const RelaxFrame& frame) const;
  void RefreshIncidence();
  /// Connectivity, feature edges and vertex kinds of the current mesh.
  void Analyse();
  double Length2(std::size_t e) const
  {
    const Vec3 d = this->F.X[this->C.Edges[e][1]] - this->F.X[this->C.Edges[e][0]];
    return Dot(d, d);
  }
  Vec3 TriangleCross(const Triangle& t) const
  {
    return Cross(this->F.X[t[1]] - this->F.X[t[0]], this->F.X[t[2]] - this->F.X[t[0]]);
  }
  /// The triangle's normal turned to point from the lower region id to the
  /// higher: the same side for every triangle of a film, whichever way
  /// round its Regions are written.
  Vec3 FilmCross(std::size_t t) const
  {
    const Vec3 n = this->TriangleCross(this->F.Triangles[t]);
    return this->F.Regions[t][0] < this->F.Regions[t][1] ? n : -1.0 * n;
  }
  bool Sliver(std::size_t t) const
  {
    const Triangle& tri = this->F.Triangles[t];
    return OutOfBounds(this->F.X[tri[0]], this->F.X[tri[1]], this->F.X[tri[2]]);
  }
  std::size_t VertexBegin(std::size_t v) const { return this->C.VertexStart[v]; }
  std::size_t VertexEnd(std::size_t v) const { return this->C.VertexStart[v + 1]; }
  /// Every vertex sharing a triangle with v (not v), sorted.
  void Neighbours(std::size_t v, std::vector<std::size_t>& out) const;
  /// The far ends of v's feature edges, sorted.
  void FeatureNeighbours(std::size_t v, std::vector<std::size_t>& out) const;
  std::size_t AddMidpoint(std::size_t a, std::size_t b);

  // Collapse phase.
  void CollapseCandidates(std::vector<std::size_t>& edges) const;
  /// Which end goes (`gone`), which stays (`kept`) and where the survivor sits.
  bool PlanCollapse(std::size_t e, std::size_t& gone, std::size_t& kept, Vec3& p, bool& mean) const;
  bool LinkHolds(std::size_t e, std::size_t gone, std::size_t kept);
  bool GeometryHolds(std::size_t gone, std::size_t kept, Vec3 p, bool moved);
  bool TryCollapse(std::size_t e);
  void Compact();

  // Zip phase (FoamSurfaceRelax.cxx).
  /// The far ends of corner c's borders that have zipped together (all but
  /// one of them), into `members`; false if none.
  bool FindZip(std::size_t c, std::vector<std::size_t>& members);
  /// True if merging `members` at p leaves a valid mesh around them.
  bool ZipHolds(std::size_t c, const std::vector<std::size_t>& members, Vec3 p);
  /// The edges at the merged vertex, from EdgeUses: films or borders.
  bool MergedEdgesHold(std::size_t c);
  void ApplyZip(std::size_t c, const std::vector<std::size_t>& members, Vec3 p);

  // Flip phase.
  bool EdgeExists(std::size_t a, std::size_t b) const;
  bool TryFlip(std::size_t e);

  /// Kept per thread across calls: built afresh every step its arrays cost
  /// page faults on every first touch.
  static FoamConnectivity& Scratch()
  {
    static thread_local FoamConnectivity c;
    return c;
  }

  FoamConnectivity& C;
  FoamSurface& F;
  std::vector<double>* H;
  bool HasV;
  double Split2, Collapse2;
  double FilmCollapse2{ 0.0 }; ///< 0: film edges as feature edges (Collapse2)
  bool Current{ false }; ///< C and the features describe the mesh as it is
  bool Adopted{ false }; ///< C came from the caller and is the mesh's connectivity
  std::vector<unsigned char> Feature; ///< per edge: BorderBit, CreaseBit or 0
  std::vector<Kind> Kinds;            ///< per vertex
  std::vector<Vec3> AnalyseCross;     ///< scratch of Analyse: per triangle FilmCross
  std::vector<double> AnalyseLength;  ///< and its length
  /// Per Curve vertex: the far ends of its two feature edges.
  std::vector<std::array<std::size_t, 2>> CurveEnds;
  /// Per vertex, inside a phase: an operation changed a triangle at it (so
  /// the connectivity there is stale and no later operation of the phase may
  /// use it).
  std::vector<char> Touched;
  std::vector<char> DeadTriangle, DeadVertex;
  /// Scratch of one collapse or flip test.
  std::vector<std::size_t> RingA, RingB, Apexes, Common, FeatureA, FeatureB;
  std::vector<Triangle> NewTriangles;
  std::vector<int> NewFilms;
  /// Scratch of the zips: a corner's border ends, the merged ones, their
  /// triangles, and (vertex, film pair) per edge at the merged vertex.
  std::vector<std::size_t> ZipEnds, ZipMembers, ZipTriangles;
  std::vector<std::pair<std::size_t, RegionPair>> EdgeUses;
  /// The mesh before the pass's first zip, restored if the zips together
  /// changed the number of films or corners.
  FoamSurface Backup;
  std::vector<double> BackupCarried;
};

} // namespace foam_remesh_detail
} // namespace bubbleflow

#endif
