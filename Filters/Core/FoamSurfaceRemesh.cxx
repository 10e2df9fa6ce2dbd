/**
 * @file FoamSurfaceRemesh.cxx
 * @brief RemeshFoamSurface (FoamSurfaceRemesh.h): splits, collapses, flips
 * and one relaxation on a non-manifold foam, its borders kept as feature
 * curves, each phase on a freshly built FoamConnectivity.
 */
#include "FoamSurfaceRemesh.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <utility>

namespace bubbleflow
{

namespace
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

bool Contains(const Triangle& t, std::size_t v)
{
  return t[0] == v || t[1] == v || t[2] == v;
}

/// The largest |cos| of the triangle's angles: above CosMinAngle it has an
/// angle under 3 or over 177 degrees (a needle or a cap). 1 if degenerate.
double WorstCosine(Vec3 p0, Vec3 p1, Vec3 p2)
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
bool OutOfBounds(Vec3 p0, Vec3 p1, Vec3 p2)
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
bool Worsened(const Vec3 (&before)[3], const Vec3 (&after)[3])
{
  return OutOfBounds(after[0], after[1], after[2]) &&
    WorstCosine(after[0], after[1], after[2]) > WorstCosine(before[0], before[1], before[2]);
}

void SortedUnique(std::vector<std::size_t>& v)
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

  void SplitPhase(FoamRemeshStats& stats);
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
  bool Current{ false }; ///< C and the features describe the mesh as it is
  std::vector<unsigned char> Feature; ///< per edge: BorderBit, CreaseBit or 0
  std::vector<Kind> Kinds;            ///< per vertex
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
};

void FoamRemesher::Analyse()
{
  BuildFoamConnectivity(this->F, this->C);
  const std::size_t ne = this->C.Edges.size(), nv = this->F.X.size();
  this->Feature.assign(ne, 0);
  std::vector<int> degree(nv, 0);
  std::vector<unsigned char> kinds(nv, 0);
  this->CurveEnds.assign(nv, { None, None });
  for (std::size_t e = 0; e < ne; ++e)
  {
    if (this->C.BorderEdge[e])
    {
      this->Feature[e] = BorderBit;
    }
    else
    {
      // A film edge: exactly two triangles of one film.
      const std::size_t first = this->C.EdgeStart[e];
      // A needle's or a cap's normal says nothing about the film's shape:
      // no crease at its edges (else it would protect itself from repair).
      const std::size_t t0 = this->C.EdgeTriangles[first], t1 = this->C.EdgeTriangles[first + 1];
      const Vec3 n0 = this->FilmCross(t0), n1 = this->FilmCross(t1);
      const bool folded = !(Dot(n0, n1) > CosFeature * Norm(n0) * Norm(n1));
      this->Feature[e] = folded && !this->Sliver(t0) && !this->Sliver(t1) ? CreaseBit : 0;
    }
    if (!this->Feature[e])
    {
      continue;
    }
    for (int s = 0; s < 2; ++s)
    {
      const std::size_t v = this->C.Edges[e][s];
      if (degree[v] < 2)
      {
        this->CurveEnds[v][degree[v]] = this->C.Edges[e][1 - s];
      }
      ++degree[v];
      kinds[v] |= this->Feature[e];
    }
  }
  this->Kinds.assign(nv, Kind::Fixed);
  for (std::size_t v = 0; v < nv; ++v)
  {
    if (degree[v] == 0)
    {
      // One film around it; a vertex where films touch only at a point stays.
      this->Kinds[v] = this->C.JunctionDegree[v] == 1 ? Kind::Free : Kind::Fixed;
    }
    else if (degree[v] == 2 && (kinds[v] == BorderBit || kinds[v] == CreaseBit))
    {
      const Vec3 u = this->F.X[v] - this->F.X[this->CurveEnds[v][0]];
      const Vec3 w = this->F.X[this->CurveEnds[v][1]] - this->F.X[v];
      this->Kinds[v] = Dot(u, w) > CosFeature * Norm(u) * Norm(w) ? Kind::Curve : Kind::Fixed;
    }
  }
  this->Touched.assign(nv, 0);
  this->Current = true;
}

void FoamRemesher::Neighbours(std::size_t v, std::vector<std::size_t>& out) const
{
  out.clear();
  for (std::size_t i = this->VertexBegin(v); i < this->VertexEnd(v); ++i)
  {
    for (std::size_t w : this->F.Triangles[this->C.VertexTriangles[i]])
    {
      if (w != v)
      {
        out.push_back(w);
      }
    }
  }
  SortedUnique(out);
}

void FoamRemesher::FeatureNeighbours(std::size_t v, std::vector<std::size_t>& out) const
{
  out.clear();
  for (std::size_t i = this->VertexBegin(v); i < this->VertexEnd(v); ++i)
  {
    for (std::size_t e : this->C.TriangleEdges[this->C.VertexTriangles[i]])
    {
      const std::array<std::size_t, 2>& ends = this->C.Edges[e];
      if (this->Feature[e] && (ends[0] == v || ends[1] == v))
      {
        out.push_back(ends[0] == v ? ends[1] : ends[0]);
      }
    }
  }
  SortedUnique(out);
}

std::size_t FoamRemesher::AddMidpoint(std::size_t a, std::size_t b)
{
  const std::size_t m = this->F.X.size();
  this->F.X.push_back(0.5 * (this->F.X[a] + this->F.X[b]));
  if (this->HasV)
  {
    this->F.V.push_back(0.5 * (this->F.V[a] + this->F.V[b]));
  }
  if (this->H)
  {
    this->H->push_back(0.5 * ((*this->H)[a] + (*this->H)[b]));
  }
  return m;
}

void FoamRemesher::SplitPhase(FoamRemeshStats& stats)
{
  std::vector<std::pair<double, std::size_t>> longEdges;
  std::vector<char> split;
  for (int round = 0; round < MaxSplitRounds; ++round)
  {
    this->Analyse();
    longEdges.clear();
    for (std::size_t e = 0; e < this->C.Edges.size(); ++e)
    {
      const double l2 = this->Length2(e);
      if (l2 > this->Split2)
      {
        longEdges.emplace_back(-l2, e); // longest first: longest-edge bisection
      }
    }
    if (longEdges.empty())
    {
      return;
    }
    std::sort(longEdges.begin(), longEdges.end());
    // A triangle is split at most once per round: its other edges are then
    // seen again, with the new triangles, in the next round.
    split.assign(this->F.Triangles.size(), 0);
    for (const auto& item : longEdges)
    {
      const std::size_t e = item.second;
      const std::size_t begin = this->C.EdgeStart[e], end = this->C.EdgeStart[e + 1];
      bool free = true;
      for (std::size_t i = begin; i < end && free; ++i)
      {
        free = !split[this->C.EdgeTriangles[i]];
      }
      if (!free)
      {
        continue;
      }
      const std::size_t a = this->C.Edges[e][0], b = this->C.Edges[e][1];
      const std::size_t m = this->AddMidpoint(a, b);
      // Every triangle (p, q, r) around the edge, whichever way it walks it,
      // becomes (p, m, r) and (m, q, r): same orientation, same Regions, and
      // the new edge m-r a film edge inside the triangle's film.
      for (std::size_t i = begin; i < end; ++i)
      {
        const std::size_t t = this->C.EdgeTriangles[i];
        const Triangle tri = this->F.Triangles[t];
        int k = 0;
        while (!((tri[k] == a && tri[(k + 1) % 3] == b) || (tri[k] == b && tri[(k + 1) % 3] == a)))
        {
          ++k;
        }
        const std::size_t p = tri[k], q = tri[(k + 1) % 3], r = tri[(k + 2) % 3];
        this->F.Triangles[t] = { p, m, r };
        this->F.Triangles.push_back({ m, q, r });
        this->F.Regions.push_back(this->F.Regions[t]);
        split[t] = 1;
      }
      ++stats.Splits;
    }
    this->Current = false;
  }
}

void FoamRemesher::CollapseCandidates(std::vector<std::size_t>& edges) const
{
  edges.clear();
  for (std::size_t e = 0; e < this->C.Edges.size(); ++e)
  {
    if (this->Length2(e) < this->Collapse2)
    {
      edges.push_back(e);
    }
  }
  for (std::size_t t = 0; t < this->F.Triangles.size(); ++t)
  {
    // The smallest angle faces the shortest edge.
    double l2[3];
    int shortest = 0;
    for (int k = 0; k < 3; ++k)
    {
      l2[k] = this->Length2(this->C.TriangleEdges[t][k]);
      shortest = l2[k] < l2[shortest] ? k : shortest;
    }
    const double s = l2[shortest], p = l2[(shortest + 1) % 3], q = l2[(shortest + 2) % 3];
    if (!(s < this->Collapse2) && (p + q - s) > 2.0 * CosMinAngle * std::sqrt(p * q))
    {
      edges.push_back(this->C.TriangleEdges[t][shortest]);
    }
  }
  // Shortest first, ties by index: the result does not depend on the order
  // the candidates were found in.
  std::vector<std::pair<double, std::size_t>> order;
  order.reserve(edges.size());
  for (std::size_t e : edges)
  {
    order.emplace_back(this->Length2(e), e);
  }
  std::sort(order.begin(), order.end());
  order.erase(std::unique(order.begin(), order.end()), order.end());
  edges.clear();
  for (const auto& item : order)
  {
    edges.push_back(item.second);
  }
}

bool FoamRemesher::PlanCollapse(std::size_t e, std::size_t& gone, std::size_t& kept, Vec3& p, bool& mean) const
{
  const std::size_t u = this->C.Edges[e][0], w = this->C.Edges[e][1];
  const Kind ku = this->Kinds[u], kw = this->Kinds[w];
  // The end that may not move stays where it is; two ends that may move
  // meet halfway; two that may not, never (inside a film that would pinch it
  // between two borders, along a border delete a corner).
  const bool fixedU = this->Feature[e] ? ku == Kind::Fixed : ku != Kind::Free;
  const bool fixedW = this->Feature[e] ? kw == Kind::Fixed : kw != Kind::Free;
  if (fixedU && fixedW)
  {
    return false;
  }
  gone = fixedU ? w : u;
  kept = fixedU ? u : w;
  mean = !fixedU && !fixedW;
  p = mean ? 0.5 * (this->F.X[u] + this->F.X[w]) : this->F.X[kept];
  return true;
}

bool FoamRemesher::LinkHolds(std::size_t e, std::size_t gone, std::size_t kept)
{
  // Generalised link condition: the vertices joined to both ends are exactly
  // the apexes of the edge's triangles (else the collapse glues two parts of
  // the foam together or closes a hole)...
  this->Apexes.clear();
  for (std::size_t i = this->C.EdgeStart[e]; i < this->C.EdgeStart[e + 1]; ++i)
  {
    for (std::size_t v : this->F.Triangles[this->C.EdgeTriangles[i]])
    {
      if (v != gone && v != kept)
      {
        this->Apexes.push_back(v);
      }
    }
  }
  const std::size_t count = this->Apexes.size();
  SortedUnique(this->Apexes);
  if (this->Apexes.size() != count)
  {
    return false; // two triangles on the same three points
  }
  this->Neighbours(gone, this->RingA);
  this->Neighbours(kept, this->RingB);
  this->Common.clear();
  std::set_intersection(this->RingA.begin(), this->RingA.end(), this->RingB.begin(), this->RingB.end(),
    std::back_inserter(this->Common));
  if (this->Common != this->Apexes)
  {
    return false;
  }
  // ...and along the feature curves (a 1-complex) the two ends share no
  // neighbour: else a border loop of three edges would become two.
  std::vector<std::size_t>& fa = this->FeatureA;
  std::vector<std::size_t>& fb = this->FeatureB;
  this->FeatureNeighbours(gone, fa);
  this->FeatureNeighbours(kept, fb);
  std::size_t i = 0, j = 0;
  while (i < fa.size() && j < fb.size())
  {
    if (fa[i] == fb[j])
    {
      return false;
    }
    fa[i] < fb[j] ? ++i : ++j;
  }
  return true;
}

bool FoamRemesher::GeometryHolds(std::size_t gone, std::size_t kept, Vec3 p, bool moved)
{
  // No new edge may need splitting again: those from p to gone's ring, and
  // to kept's ring too if kept moves.
  for (const std::vector<std::size_t>* ring : { &this->RingA, &this->RingB })
  {
    if (ring == &this->RingB && !moved)
    {
      continue;
    }
    for (std::size_t v : *ring)
    {
      const Vec3 d = this->F.X[v] - p;
      if (v != gone && v != kept && Dot(d, d) > this->Split2)
      {
        return false;
      }
    }
  }
  // Every surviving triangle at either end, as it will be: not turned over,
  // not degenerate, not a copy of another, not one too many of its film.
  this->NewTriangles.clear();
  this->NewFilms.clear();
  for (const std::size_t end : { gone, kept })
  {
    for (std::size_t i = this->VertexBegin(end); i < this->VertexEnd(end); ++i)
    {
      const std::size_t t = this->C.VertexTriangles[i];
      Triangle tri = this->F.Triangles[t];
      if (Contains(tri, gone) && Contains(tri, kept))
      {
        continue; // on the edge: it disappears
      }
      const Vec3 was[3] = { this->F.X[tri[0]], this->F.X[tri[1]], this->F.X[tri[2]] };
      Vec3 x[3];
      for (int k = 0; k < 3; ++k)
      {
        const bool merged = tri[k] == gone || tri[k] == kept;
        x[k] = merged ? p : was[k];
        tri[k] = tri[k] == gone ? kept : tri[k];
      }
      const Vec3 before = Cross(was[1] - was[0], was[2] - was[0]);
      const Vec3 after = Cross(x[1] - x[0], x[2] - x[0]);
      if (!(Dot(after, before) > CosMaxTurn * Norm(after) * Norm(before)) || Worsened(was, x))
      {
        return false;
      }
      std::sort(tri.begin(), tri.end());
      this->NewTriangles.push_back(tri);
      this->NewFilms.push_back(this->C.Film[t]);
    }
  }
  std::sort(this->NewTriangles.begin(), this->NewTriangles.end());
  if (std::adjacent_find(this->NewTriangles.begin(), this->NewTriangles.end()) != this->NewTriangles.end())
  {
    return false;
  }
  std::sort(this->NewFilms.begin(), this->NewFilms.end());
  for (std::size_t i = 0; i < this->NewFilms.size();)
  {
    std::size_t j = i;
    while (j < this->NewFilms.size() && this->NewFilms[j] == this->NewFilms[i])
    {
      ++j;
    }
    if (j - i > MaxValence)
    {
      return false;
    }
    i = j;
  }
  return true;
}

bool FoamRemesher::TryCollapse(std::size_t e)
{
  const std::size_t u = this->C.Edges[e][0], w = this->C.Edges[e][1];
  // An operation of this phase changed a triangle at u or w: the
  // connectivity there is stale; the next pass sees the edge again.
  if (this->Touched[u] || this->Touched[w])
  {
    return false;
  }
  std::size_t gone = None, kept = None;
  Vec3 p;
  bool mean = false;
  if (!this->PlanCollapse(e, gone, kept, p, mean) || !this->LinkHolds(e, gone, kept) ||
    !this->GeometryHolds(gone, kept, p, mean))
  {
    return false;
  }
  for (std::size_t i = this->VertexBegin(gone); i < this->VertexEnd(gone); ++i)
  {
    const std::size_t t = this->C.VertexTriangles[i];
    Triangle& tri = this->F.Triangles[t];
    if (Contains(tri, kept))
    {
      this->DeadTriangle[t] = 1;
      continue;
    }
    for (std::size_t& v : tri)
    {
      v = v == gone ? kept : v;
    }
  }
  if (mean)
  {
    if (this->HasV)
    {
      this->F.V[kept] = 0.5 * (this->F.V[gone] + this->F.V[kept]);
    }
    if (this->H)
    {
      (*this->H)[kept] = 0.5 * ((*this->H)[gone] + (*this->H)[kept]);
    }
  }
  this->F.X[kept] = p;
  this->DeadVertex[gone] = 1;
  // Every vertex of a changed triangle: the rings read by a later collapse
  // of this phase must not have moved under it.
  for (const std::size_t end : { gone, kept })
  {
    for (std::size_t i = this->VertexBegin(end); i < this->VertexEnd(end); ++i)
    {
      for (std::size_t v : this->F.Triangles[this->C.VertexTriangles[i]])
      {
        this->Touched[v] = 1;
      }
    }
  }
  this->Touched[gone] = 1;
  return true;
}

void FoamRemesher::Compact()
{
  const std::size_t nv = this->F.X.size(), nt = this->F.Triangles.size();
  std::vector<std::size_t> index(nv, None);
  std::size_t live = 0;
  for (std::size_t v = 0; v < nv; ++v)
  {
    index[v] = this->DeadVertex[v] ? None : live++;
  }
  // Survivors keep their order: each moves down to its new index.
  const auto squeeze = [&](auto& values) {
    for (std::size_t v = 0; v < nv; ++v)
    {
      if (index[v] != None)
      {
        values[index[v]] = values[v];
      }
    }
    values.resize(live);
  };
  squeeze(this->F.X);
  if (this->HasV)
  {
    squeeze(this->F.V);
  }
  if (this->H)
  {
    squeeze(*this->H);
  }
  std::size_t kept = 0;
  for (std::size_t t = 0; t < nt; ++t)
  {
    if (!this->DeadTriangle[t])
    {
      const Triangle& tri = this->F.Triangles[t];
      this->F.Triangles[kept] = { index[tri[0]], index[tri[1]], index[tri[2]] };
      this->F.Regions[kept++] = this->F.Regions[t];
    }
  }
  this->F.Triangles.resize(kept);
  this->F.Regions.resize(kept);
}

void FoamRemesher::CollapsePhase(FoamRemeshStats& stats)
{
  if (!this->Current)
  {
    this->Analyse();
  }
  std::vector<std::size_t> candidates;
  this->CollapseCandidates(candidates);
  this->DeadTriangle.assign(this->F.Triangles.size(), 0);
  this->DeadVertex.assign(this->F.X.size(), 0);
  std::size_t collapses = 0;
  for (std::size_t e : candidates)
  {
    collapses += this->TryCollapse(e) ? 1 : 0;
  }
  if (collapses > 0)
  {
    this->Compact();
    this->Current = false;
  }
  stats.Collapses += collapses;
}

bool FoamRemesher::EdgeExists(std::size_t a, std::size_t b) const
{
  for (std::size_t i = this->VertexBegin(a); i < this->VertexEnd(a); ++i)
  {
    if (Contains(this->F.Triangles[this->C.VertexTriangles[i]], b))
    {
      return true;
    }
  }
  return false;
}

bool FoamRemesher::TryFlip(std::size_t e)
{
  const std::size_t u = this->C.Edges[e][0], w = this->C.Edges[e][1];
  if (this->Feature[e] || this->Touched[u] || this->Touched[w])
  {
    // Borders and creases are never flipped away; at a touched end an
    // earlier flip of the round may have rewritten the edge's triangles.
    return false;
  }
  const std::size_t first = this->C.EdgeStart[e];
  const std::size_t t0 = this->C.EdgeTriangles[first], t1 = this->C.EdgeTriangles[first + 1];
  if (this->F.Regions[t0] != this->F.Regions[t1])
  {
    return false; // one film written both ways round: its triangles face apart
  }
  // t0 = (a, b, c) walks the edge from a to b, t1 = (b, a, d) back.
  const Triangle& s0 = this->F.Triangles[t0];
  const Triangle& s1 = this->F.Triangles[t1];
  int k0 = 0, k1 = 0;
  while (s0[(k0 + 2) % 3] == u || s0[(k0 + 2) % 3] == w)
  {
    ++k0; // until s0[k0 + 2] is the apex
  }
  const std::size_t a = s0[k0], b = s0[(k0 + 1) % 3], c = s0[(k0 + 2) % 3];
  while (s1[k1] != b)
  {
    ++k1;
  }
  if (s1[(k1 + 1) % 3] != a)
  {
    return false; // both walk it the same way: not a consistently oriented pair
  }
  const std::size_t d = s1[(k1 + 2) % 3];
  if (c == d || this->Touched[c] || this->Touched[d])
  {
    return false;
  }
  const Vec3 &xa = this->F.X[a], &xb = this->F.X[b], &xc = this->F.X[c], &xd = this->F.X[d];
  // Delaunay: flip when the angles at c and d facing the edge sum past pi.
  const Vec3 ca = xa - xc, cb = xb - xc, da = xa - xd, db = xb - xd;
  const double dc = Dot(ca, cb), dd = Dot(da, db);
  if (dc >= 0.0 && dd >= 0.0)
  {
    return false; // both angles at most 90 degrees: the common case, no roots
  }
  const double sc = Norm(Cross(ca, cb)), sd = Norm(Cross(da, db));
  if (!(sc > 0.0 && sd > 0.0) || !(dc / sc + dd / sd < -1e-6))
  {
    return false;
  }
  // The new pair (a, d, c), (d, b, c) must agree with both old normals and
  // not fold against itself.
  const Vec3 o0 = Cross(xb - xa, xc - xa), o1 = Cross(xa - xb, xd - xb);
  const Vec3 n0 = Cross(xd - xa, xc - xa), n1 = Cross(xb - xd, xc - xd);
  if (!(Dot(n0, n1) > CosFeature * Norm(n0) * Norm(n1)) || !(Dot(n0, o0) > 0.0) || !(Dot(n0, o1) > 0.0) ||
    !(Dot(n1, o0) > 0.0) || !(Dot(n1, o1) > 0.0))
  {
    return false;
  }
  // A film vertex left with two triangles would be a fold; c and d already
  // joined would make a duplicate edge.
  const auto valence = [this](std::size_t v) { return this->VertexEnd(v) - this->VertexBegin(v); };
  if ((this->Kinds[a] == Kind::Free && valence(a) <= 3) || (this->Kinds[b] == Kind::Free && valence(b) <= 3) ||
    this->EdgeExists(c, d))
  {
    return false;
  }
  this->F.Triangles[t0] = { a, d, c };
  this->F.Triangles[t1] = { d, b, c };
  this->Touched[a] = this->Touched[b] = this->Touched[c] = this->Touched[d] = 1;
  return true;
}

void FoamRemesher::FlipPhase(FoamRemeshStats& stats)
{
  // One sweep: a flip next to one already made waits for the next pass (the
  // solver's next step). A second sweep would cost a connectivity build,
  // most of a steady-state pass (it doubled it); on the test foams one sweep
  // per pass ends at the same edge lengths and angles within a few degrees.
  if (!this->Current)
  {
    this->Analyse();
  }
  std::size_t flips = 0;
  for (std::size_t e = 0; e < this->C.Edges.size(); ++e)
  {
    flips += this->TryFlip(e) ? 1 : 0;
  }
  stats.Flips += flips;
  this->Current = this->Current && flips == 0;
}

void FoamRemesher::RefreshIncidence()
{
  // Counting sort of the corners by vertex: linear, no edge sort. Flips
  // leave every feature edge and so every vertex's kind and curve ends as
  // they were; only which triangles meet at a vertex changed.
  const std::size_t nv = this->F.X.size();
  std::vector<std::size_t>& start = this->C.VertexStart;
  start.assign(nv + 1, 0);
  for (const Triangle& t : this->F.Triangles)
  {
    for (std::size_t v : t)
    {
      ++start[v + 1];
    }
  }
  for (std::size_t v = 0; v < nv; ++v)
  {
    start[v + 1] += start[v];
  }
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  this->C.VertexTriangles.resize(start[nv]);
  for (std::size_t t = 0; t < this->F.Triangles.size(); ++t)
  {
    for (std::size_t v : this->F.Triangles[t])
    {
      this->C.VertexTriangles[fill[v]++] = t;
    }
  }
}

Vec3 FoamRemesher::RelaxStep(std::size_t v, const RelaxFrame& frame) const
{
  const Vec3 x = frame.Old[v];
  if (this->Kinds[v] == Kind::Free)
  {
    // Toward the ring's area-weighted centroid, in the tangent plane: on a
    // flat film the vertex stays in its plane and no volume changes.
    Vec3 centroid{}, normal{};
    double sum = 0.0;
    for (std::size_t i = this->VertexBegin(v); i < this->VertexEnd(v); ++i)
    {
      const std::size_t t = this->C.VertexTriangles[i];
      normal += frame.Cross[t];
      sum += frame.Area[t];
      centroid += frame.Weighted[t];
    }
    const double ln = Norm(normal);
    if (!(sum > 0.0) || !(ln > 0.0))
    {
      return {};
    }
    const Vec3 n = (1.0 / ln) * normal;
    const Vec3 delta = (1.0 / sum) * centroid - x;
    return delta - Dot(delta, n) * n;
  }
  if (this->Kinds[v] == Kind::Curve)
  {
    // Toward the midpoint of its curve neighbours, along the chord between
    // them: on a straight border the vertex stays on its line.
    const Vec3 p = frame.Old[this->CurveEnds[v][0]], q = frame.Old[this->CurveEnds[v][1]];
    const Vec3 chord = q - p;
    const double l2 = Dot(chord, chord);
    return l2 > 0.0 ? (Dot(0.5 * (p + q) - x, chord) / l2) * chord : Vec3{};
  }
  return {}; // a corner
}

void FoamRemesher::Relax()
{
  if (!this->Current)
  {
    this->RefreshIncidence();
  }
  const std::size_t nv = this->F.X.size(), nt = this->F.Triangles.size();
  RelaxFrame frame;
  frame.Old = this->F.X;
  frame.Cross.resize(nt);
  frame.Weighted.resize(nt);
  frame.Area.resize(nt);
  for (std::size_t t = 0; t < nt; ++t)
  {
    const Triangle& tri = this->F.Triangles[t];
    frame.Cross[t] = this->FilmCross(t);
    frame.Area[t] = Norm(frame.Cross[t]);
    frame.Weighted[t] = (frame.Area[t] / 3.0) * (this->F.X[tri[0]] + this->F.X[tri[1]] + this->F.X[tri[2]]);
  }
  std::vector<char> moved(nv, 0);
  for (std::size_t v = 0; v < nv; ++v)
  {
    const Vec3 step = this->RelaxStep(v, frame);
    if (Dot(step, step) > 0.0)
    {
      this->F.X[v] = frame.Old[v] + RelaxWeight * step;
      moved[v] = 1;
    }
  }
  // Neighbours that move together can turn a small triangle over, and a
  // border vertex straightening its curve can flatten the one triangle of a
  // film spanning its two border edges: put the corners of any such
  // triangle back, then look again at the triangles around them, until
  // none is left (at worst every vertex is back).
  std::vector<std::size_t> check, next;
  for (std::size_t t = 0; t < nt; ++t)
  {
    const Triangle& tri = this->F.Triangles[t];
    if (moved[tri[0]] || moved[tri[1]] || moved[tri[2]])
    {
      check.push_back(t);
    }
  }
  while (!check.empty())
  {
    next.clear();
    for (std::size_t t : check)
    {
      const Triangle& tri = this->F.Triangles[t];
      const Vec3 now = this->FilmCross(t);
      const Vec3 was[3] = { frame.Old[tri[0]], frame.Old[tri[1]], frame.Old[tri[2]] };
      const Vec3 is[3] = { this->F.X[tri[0]], this->F.X[tri[1]], this->F.X[tri[2]] };
      if (Dot(now, frame.Cross[t]) > CosMaxTurn * Norm(now) * frame.Area[t] && !Worsened(was, is))
      {
        continue;
      }
      for (std::size_t v : tri)
      {
        if (moved[v])
        {
          this->F.X[v] = frame.Old[v];
          moved[v] = 0;
          next.insert(next.end(), this->C.VertexTriangles.begin() + this->VertexBegin(v),
            this->C.VertexTriangles.begin() + this->VertexEnd(v));
        }
      }
    }
    SortedUnique(next);
    check.swap(next);
  }
  this->Current = false;
}
} // namespace

FoamRemeshStats RemeshFoamSurface(FoamSurface& foam, double L, std::vector<double>* carried, bool relax)
{
  FoamRemeshStats stats;
  if (!(L > 0.0) || !std::isfinite(L) || foam.Triangles.empty() || foam.Regions.size() != foam.Triangles.size())
  {
    return stats;
  }
  FoamRemesher r(foam, L, carried);
  r.SplitPhase(stats);
  r.CollapsePhase(stats);
  r.FlipPhase(stats);
  if (relax)
  {
    r.Relax();
  }
  return stats;
}

} // namespace bubbleflow
