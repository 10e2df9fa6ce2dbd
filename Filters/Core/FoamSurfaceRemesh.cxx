/**
 * @file FoamSurfaceRemesh.cxx
 * @brief RemeshFoamSurface (FoamSurfaceRemesh.h): the analysis, splits,
 * collapses and flips of a pass on a non-manifold foam, its borders kept as
 * feature curves, each phase on a freshly built FoamConnectivity; the corner
 * zips and the relaxation are in FoamSurfaceRelax.cxx.
 */
#include "FoamSurfaceRemeshInternal.h"

#include <iterator>

namespace bubbleflow
{

namespace foam_remesh_detail
{

void FoamRemesher::Analyse()
{
  if (!this->Adopted)
  {
    BuildFoamConnectivity(this->F, this->C);
  }
  this->Adopted = false;
  const std::size_t ne = this->C.Edges.size(), nv = this->F.X.size();
  this->Feature.assign(ne, 0);
  // Each triangle's film normal and its length once, not once per edge.
  std::vector<Vec3>& cross = this->AnalyseCross;
  std::vector<double>& length = this->AnalyseLength;
  cross.resize(this->F.Triangles.size());
  length.resize(this->F.Triangles.size());
  for (std::size_t t = 0; t < this->F.Triangles.size(); ++t)
  {
    cross[t] = this->FilmCross(t);
    length[t] = Norm(cross[t]);
  }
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
      const bool folded = !(Dot(cross[t0], cross[t1]) > CosFeature * length[t0] * length[t1]);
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
    if (this->Length2(e) < (this->Feature[e] ? this->Collapse2 : std::max(this->Collapse2, this->FilmCollapse2)))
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

} // namespace foam_remesh_detail

namespace
{
FoamRemeshStats RemeshPass(
  FoamSurface& foam, double L, FoamConnectivity* current, std::vector<double>* carried, bool relax)
{
  FoamRemeshStats stats;
  if (!(L > 0.0) || !std::isfinite(L) || foam.Triangles.empty() || foam.Regions.size() != foam.Triangles.size())
  {
    return stats;
  }
  // The film thickness (FoamSurface::H) is the carried scalar unless the
  // caller gives its own (then H, which would no longer match, is dropped).
  if (!carried && !foam.H.empty())
  {
    carried = &foam.H;
  }
  else if (carried && carried != &foam.H)
  {
    foam.H.clear();
  }
  foam_remesh_detail::FoamRemesher r(foam, L, carried);
  if (current)
  {
    r.Adopt(*current);
  }
  r.SplitPhase(stats);
  r.ZipPhase(stats);
  r.CollapsePhase(stats);
  r.FlipPhase(stats);
  if (relax)
  {
    r.Relax();
  }
  return stats;
}
} // namespace

FoamRemeshStats RemeshFoamSurface(FoamSurface& foam, double L, std::vector<double>* carried, bool relax)
{
  return RemeshPass(foam, L, nullptr, carried, relax);
}

FoamRemeshStats RemeshFoamSurface(
  FoamSurface& foam, double L, FoamConnectivity& connectivity, std::vector<double>* carried, bool relax)
{
  return RemeshPass(foam, L, &connectivity, carried, relax);
}

} // namespace bubbleflow
