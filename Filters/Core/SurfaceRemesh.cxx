/**
 * @file SurfaceRemesh.cxx
 * @brief RemeshSurface (SurfaceSolver.h): local split, collapse, flip and
 * tangential relaxation on the corner table, keeping triangles near the
 * target edge length L and away from HGF's 3 / 177 degree angle bounds.
 */
#include "SurfaceSolver.h"

#include <algorithm>

namespace bubbleflow
{

namespace
{
constexpr std::size_t None = static_cast<std::size_t>(-1);
/// HGF's bounds: split above 1.5 L, collapse below 0.5 L, angles in 3..177 deg.
constexpr double SplitRatio = 1.5;
constexpr double CollapseRatio = 0.5;
constexpr double CosMinAngle = 0.998629534754574; // cos(3 degrees)
/// Fraction of the way to the tangential ring centroid per step: gentle, since
/// it runs every step and each move changes the shape at second order.
constexpr double RelaxWeight = 0.25;
/// A vertex of higher valence is not grown by a collapse (it would only
/// make worse triangles that the next flips must undo).
constexpr std::size_t MaxValence = 12;

/// A pass's working arrays, kept per thread across calls: allocated afresh
/// every step they cost page faults on every first touch.
struct RemeshScratch
{
  std::vector<std::size_t> VertexParent, FaceParent, Touched, Ring;
  std::vector<char> DeadFace, DeadVertex;
  std::vector<unsigned char> Flags;
  std::vector<unsigned> Stamp;
  unsigned StampValue{ 0 };
};

RemeshScratch& Scratch()
{
  static thread_local RemeshScratch scratch;
  return scratch;
}

class Remesher
{
public:
  Remesher(SurfaceMesh& mesh, HalfedgeTopology& topology, double L, std::vector<double>* thickness)
    : M(mesh)
    , T(topology)
    , Split2(SplitRatio * SplitRatio * L * L)
    , Collapse2(CollapseRatio * CollapseRatio * L * L)
    , FirstNewVertex(mesh.X.size())
    , FirstNewFace(mesh.Triangles.size())
    , S(Scratch())
    , VertexParent(S.VertexParent)
    , FaceParent(S.FaceParent)
    , Touched(S.Touched)
    , DeadFace(S.DeadFace)
    , DeadVertex(S.DeadVertex)
    , Flags(S.Flags)
    , Stamp(S.Stamp)
    , StampValue(S.StampValue)
    , Ring(S.Ring)
    , H(thickness && thickness->size() == mesh.X.size() ? thickness : nullptr)
  {
    this->VertexParent.clear();
    this->FaceParent.clear();
    this->Touched.clear();
    this->M.V.resize(this->M.X.size(), Vec3{});
  }

  /// One parallel pass over the triangles marks what may need work (long
  /// edges, obtuse corners, short edges or needles), so the serial passes
  /// only look at the few marked triangles (every candidate is checked
  /// again there: earlier operations of the pass may have changed it).
  void Classify(int threads)
  {
    const std::size_t nf = this->M.Triangles.size();
    this->Flags.resize(nf);
    // Raw pointers and values: a store through unsigned char may alias
    // anything, so through `this` every load would be repeated per face.
    const Vec3* x = this->M.X.data();
    const Triangle* tri = this->M.Triangles.data();
    unsigned char* flags = this->Flags.data();
    const double split2 = this->Split2, collapse2 = this->Collapse2;
    const long long count = static_cast<long long>(nf);
#pragma omp parallel for num_threads(threads) schedule(static)
    for (long long jf = 0; jf < count; ++jf)
    {
      const std::size_t f = static_cast<std::size_t>(jf);
      flags[f] = FaceFlags(x, tri[f], split2, collapse2);
    }
  }

  void ClassifyFace(std::size_t f)
  {
    this->Flags[f] = FaceFlags(this->M.X.data(), this->M.Triangles[f], this->Split2, this->Collapse2);
  }

  static unsigned char FaceFlags(const Vec3* x, const Triangle& t, double split2, double collapse2)
  {
    // References, not copies: GCC moves copied Vec3s through the stack with
    // overlapping loads that stall store forwarding (see ComputeGeometry).
    const Vec3 &p0 = x[t[0]], &p1 = x[t[1]], &p2 = x[t[2]];
    const Vec3 e[3] = { p1 - p0, p2 - p1, p0 - p2 };
    const double l2[3] = { Dot(e[0], e[0]), Dot(e[1], e[1]), Dot(e[2], e[2]) };
    unsigned char bits = 0;
    double shortest = l2[0], longest = l2[0];
    for (int k = 0; k < 3; ++k)
    {
      bits |= l2[k] > split2 ? (1u << k) : 0u;
      // The corner facing edge k sees it between e[k+2] and -e[k+1].
      bits |= -Dot(e[(k + 2) % 3], e[(k + 1) % 3]) < 0.0 ? (8u << k) : 0u;
      shortest = std::min(shortest, l2[k]);
      longest = std::max(longest, l2[k]);
    }
    // An angle under 3 degrees needs its opposite edge below sin(3 deg)
    // of the longer side.
    bits |= (shortest < collapse2 || shortest < 0.0028 * longest) ? 64u : 0u;
    return bits;
  }

  void SplitPass(RemeshStats& stats)
  {
    const std::size_t nf = this->Flags.size();
    for (std::size_t f = 0; f < nf; ++f)
    {
      if (!(this->Flags[f] & 7u))
      {
        continue;
      }
      for (int k = 0; k < 3; ++k)
      {
        const std::size_t h = 3 * f + k;
        if ((this->Flags[f] & (1u << k)) && h < this->Opp(h) && this->Length2(h) > this->Split2)
        {
          this->Split(h);
          ++stats.Splits;
        }
      }
    }
  }

  /// Compacts and renumbers the mesh when anything changed, the marks
  /// following their faces (those of touched faces computed afresh).
  void CollapsePass(RemeshStats& stats)
  {
    const std::size_t nf = this->M.Triangles.size();
    this->DeadFace.assign(nf, 0);
    this->DeadVertex.assign(this->M.X.size(), 0);
    this->Stamp.resize(this->M.X.size(), 0);
    std::size_t collapses = 0;
    for (std::size_t f = 0; f < this->Flags.size(); ++f)
    {
      if (!(this->Flags[f] & 64u) || this->DeadFace[f])
      {
        continue;
      }
      // The face's shortest edge: collapsed if short, or if the face has a
      // needle angle (below 3 degrees, opposite its shortest edge).
      std::size_t best = 3 * f;
      double l2[3];
      for (int k = 0; k < 3; ++k)
      {
        l2[k] = this->Length2(3 * f + k);
        if (l2[k] < l2[best - 3 * f])
        {
          best = 3 * f + k;
        }
      }
      const double shortest = l2[best - 3 * f];
      bool needle = false;
      if (!(shortest < this->Collapse2))
      {
        // Angle opposite the shortest edge, from the two others.
        const double p = l2[(best - 3 * f + 1) % 3], q = l2[(best - 3 * f + 2) % 3];
        const double cosine = (p + q - shortest) / (2.0 * std::sqrt(p * q));
        needle = cosine > CosMinAngle;
      }
      if ((shortest < this->Collapse2 || needle) && this->TryCollapse(best))
      {
        ++collapses;
      }
    }
    stats.Collapses += collapses;
    if (collapses > 0 || stats.Splits > 0)
    {
      this->Compact();
    }
  }

  void FlipPass(RemeshStats& stats)
  {
    const std::size_t nf = std::min(this->Flags.size(), this->M.Triangles.size());
    for (std::size_t f = 0; f < nf; ++f)
    {
      if (!(this->Flags[f] & 56u))
      {
        continue;
      }
      for (int k = 0; k < 3; ++k)
      {
        if ((this->Flags[f] & (8u << k)) && this->TryFlip(3 * f + k))
        {
          ++stats.Flips;
        }
      }
    }
  }

  void Relax(int threads);

private:
  std::size_t Opp(std::size_t h) const { return this->T.Opposite[h]; }
  std::size_t Org(std::size_t h) const { return HalfedgeOrigin(this->M, h); }
  std::size_t Dst(std::size_t h) const { return HalfedgeTarget(this->M, h); }
  void Link(std::size_t a, std::size_t b)
  {
    this->T.Opposite[a] = b;
    this->T.Opposite[b] = a;
  }
  double Length2(std::size_t h) const
  {
    const Vec3 e = this->M.X[this->Dst(h)] - this->M.X[this->Org(h)];
    return Dot(e, e);
  }
  std::size_t Valence(std::size_t v) const
  {
    const std::size_t h0 = this->T.VertexHalfedge[v];
    std::size_t h = h0, count = 0;
    do
    {
      ++count;
      h = this->Opp(PrevHalfedge(h));
    } while (h != h0);
    return count;
  }
  Vec3 FaceCross(const Triangle& t) const
  {
    return Cross(this->M.X[t[1]] - this->M.X[t[0]], this->M.X[t[2]] - this->M.X[t[0]]);
  }

  void Split(std::size_t h);
  /// Link condition, valences and geometry of collapsing h into its
  /// midpoint; Ring then holds the outgoing halfedges of both ends (the
  /// first valenceA of them around h's origin).
  bool CollapseAllowed(std::size_t h, std::size_t& valenceA);
  bool TryCollapse(std::size_t h);
  bool TryFlip(std::size_t h);
  /// Order of the elements: each old one followed by what was split off it
  /// (directly or not); order[i] is the old index of new element i, index
  /// the inverse (None for the dead).
  static void ParentOrder(std::size_t count, std::size_t firstNew, const std::vector<std::size_t>& parent,
    const std::vector<char>& dead, std::vector<std::size_t>& order, std::vector<std::size_t>& index);
  void Compact();

  SurfaceMesh& M;
  HalfedgeTopology& T;
  double Split2, Collapse2;
  /// Elements from these indices on were made by splits in this pass; their
  /// parents (the split edge's origin, the split faces) are recorded so that
  /// Compact can put them next to those in memory.
  std::size_t FirstNewVertex, FirstNewFace;
  RemeshScratch& S;
  std::vector<std::size_t>&VertexParent, &FaceParent;
  /// Faces made or reshaped by splits and collapses since Classify (old
  /// numbering; the dead ones among them are skipped): the only ones whose
  /// marks can have changed.
  std::vector<std::size_t>& Touched;
  std::vector<char>&DeadFace, &DeadVertex;
  std::vector<unsigned char>& Flags;
  std::vector<unsigned>& Stamp;
  unsigned& StampValue;
  std::vector<std::size_t>& Ring;
  /// The film's thickness per vertex (FilmThickness.h), carried as the
  /// velocities are; nullptr: no film.
  std::vector<double>* H;
};

void Remesher::Split(std::size_t h)
{
  // Faces f0 = (a, b, c) and f1 = (b, a, d) become four around the midpoint m.
  const std::size_t g = this->Opp(h);
  const std::size_t f0 = h / 3, f1 = g / 3;
  const std::size_t a = this->Org(h), b = this->Dst(h);
  const std::size_t c = this->Org(PrevHalfedge(h)), d = this->Org(PrevHalfedge(g));
  const std::size_t oBC = this->Opp(NextHalfedge(h)), oCA = this->Opp(PrevHalfedge(h));
  const std::size_t oAD = this->Opp(NextHalfedge(g)), oDB = this->Opp(PrevHalfedge(g));
  const std::size_t m = this->M.X.size();
  this->VertexParent.push_back(a);
  this->FaceParent.push_back(f0);
  this->FaceParent.push_back(f1);
  this->M.X.push_back(0.5 * (this->M.X[a] + this->M.X[b]));
  this->M.V.push_back(0.5 * (this->M.V[a] + this->M.V[b]));
  if (this->H)
  {
    this->H->push_back(0.5 * ((*this->H)[a] + (*this->H)[b]));
  }
  this->T.VertexHalfedge.push_back(None);
  const std::size_t f2 = this->M.Triangles.size(), f3 = f2 + 1;
  this->M.Triangles.resize(f2 + 2);
  this->M.Component.push_back(this->M.Component[f0]);
  this->M.Component.push_back(this->M.Component[f1]);
  this->T.Opposite.resize(3 * (f2 + 2), None);
  this->Touched.insert(this->Touched.end(), { f0, f1, f2, f3 });
  this->M.Triangles[f0] = { a, m, c };
  this->M.Triangles[f2] = { m, b, c };
  this->M.Triangles[f1] = { b, m, d };
  this->M.Triangles[f3] = { m, a, d };
  this->Link(3 * f0, 3 * f3);
  this->Link(3 * f0 + 1, 3 * f2 + 2);
  this->Link(3 * f0 + 2, oCA);
  this->Link(3 * f2, 3 * f1);
  this->Link(3 * f2 + 1, oBC);
  this->Link(3 * f1 + 1, 3 * f3 + 2);
  this->Link(3 * f1 + 2, oDB);
  this->Link(3 * f3 + 1, oAD);
  std::vector<std::size_t>& vh = this->T.VertexHalfedge;
  vh[a] = 3 * f0;
  vh[b] = 3 * f2 + 1;
  vh[c] = 3 * f0 + 2;
  vh[d] = 3 * f1 + 2;
  vh[m] = 3 * f0 + 1;
}

bool Remesher::CollapseAllowed(std::size_t h, std::size_t& valenceA)
{
  const std::size_t g = this->Opp(h);
  const std::size_t f0 = h / 3, f1 = g / 3;
  if (this->DeadFace[f0] || this->DeadFace[f1])
  {
    return false;
  }
  const std::size_t a = this->Org(h), b = this->Dst(h);
  const std::size_t c = this->Org(PrevHalfedge(h)), d = this->Org(PrevHalfedge(g));
  if (c == d || this->Valence(c) <= 3 || this->Valence(d) <= 3)
  {
    return false; // a tetrahedron, or c / d would be left with two triangles
  }
  // Link condition: a and b share exactly the neighbours c and d.
  if (++this->StampValue == 0)
  {
    std::fill(this->Stamp.begin(), this->Stamp.end(), 0u);
    this->StampValue = 1;
  }
  this->Ring.clear();
  const std::size_t ha = this->T.VertexHalfedge[a];
  std::size_t e = ha;
  do
  {
    this->Stamp[this->Dst(e)] = this->StampValue;
    this->Ring.push_back(e);
    e = this->Opp(PrevHalfedge(e));
  } while (e != ha);
  valenceA = this->Ring.size();
  const std::size_t hb = this->T.VertexHalfedge[b];
  std::size_t common = 0;
  e = hb;
  do
  {
    common += this->Stamp[this->Dst(e)] == this->StampValue ? 1 : 0;
    this->Ring.push_back(e);
    e = this->Opp(PrevHalfedge(e));
  } while (e != hb);
  const std::size_t valenceB = this->Ring.size() - valenceA;
  if (common != 2 || valenceA + valenceB - 4 > MaxValence)
  {
    return false;
  }
  // The merged vertex at the midpoint: no ring triangle may turn over or
  // collapse, and no new edge may need splitting again.
  const Vec3 p = 0.5 * (this->M.X[a] + this->M.X[b]);
  for (std::size_t s = 0; s < this->Ring.size(); ++s)
  {
    const std::size_t f = this->Ring[s] / 3;
    if (f == f0 || f == f1)
    {
      continue;
    }
    Triangle t = this->M.Triangles[f];
    const Vec3 before = this->FaceCross(t);
    const std::size_t k = this->Ring[s] % 3; // corner of a (or b) in f
    const Vec3 saved = this->M.X[t[k]];
    const Vec3 far = this->M.X[this->Dst(this->Ring[s])];
    const Vec3 edge = far - p;
    if (Dot(edge, edge) > this->Split2)
    {
      return false;
    }
    this->M.X[t[k]] = p;
    const Vec3 after = this->FaceCross(t);
    this->M.X[t[k]] = saved;
    if (!(Dot(after, before) > 0.2 * Norm(after) * Norm(before)))
    {
      return false;
    }
  }
  return true;
}

bool Remesher::TryCollapse(std::size_t h)
{
  std::size_t valenceA = 0;
  if (!this->CollapseAllowed(h, valenceA))
  {
    return false;
  }
  const std::size_t g = this->Opp(h);
  const std::size_t f0 = h / 3, f1 = g / 3;
  const std::size_t a = this->Org(h), b = this->Dst(h);
  const std::size_t c = this->Org(PrevHalfedge(h)), d = this->Org(PrevHalfedge(g));
  const Vec3 p = 0.5 * (this->M.X[a] + this->M.X[b]);
  // Faces around a now use b; the two faces of the edge disappear and their
  // outer neighbours are linked across.
  for (std::size_t s = 0; s < valenceA; ++s)
  {
    const std::size_t r = this->Ring[s];
    this->M.Triangles[r / 3][r % 3] = b;
  }
  const std::size_t x1 = this->Opp(NextHalfedge(h)), y1 = this->Opp(PrevHalfedge(h));
  const std::size_t x2 = this->Opp(NextHalfedge(g)), y2 = this->Opp(PrevHalfedge(g));
  this->Link(x1, y1);
  this->Link(x2, y2);
  std::vector<std::size_t>& vh = this->T.VertexHalfedge;
  vh[b] = y1;
  vh[c] = x1;
  vh[d] = x2;
  vh[a] = None;
  this->M.V[b] = 0.5 * (this->M.V[a] + this->M.V[b]);
  if (this->H)
  {
    (*this->H)[b] = 0.5 * ((*this->H)[a] + (*this->H)[b]);
  }
  this->M.X[b] = p;
  this->DeadFace[f0] = this->DeadFace[f1] = 1;
  this->DeadVertex[a] = 1;
  for (std::size_t r : this->Ring)
  {
    this->Touched.push_back(r / 3);
  }
  return true;
}

bool Remesher::TryFlip(std::size_t h)
{
  const std::size_t g = this->Opp(h);
  const std::size_t f0 = h / 3, f1 = g / 3;
  const std::size_t a = this->Org(h), b = this->Dst(h);
  const std::size_t c = this->Org(PrevHalfedge(h)), d = this->Org(PrevHalfedge(g));
  const Vec3 &xa = this->M.X[a], &xb = this->M.X[b], &xc = this->M.X[c], &xd = this->M.X[d];
  // Delaunay: flip when the angles at c and d facing the edge sum past pi.
  const Vec3 ca = xa - xc, cb = xb - xc, da = xa - xd, db = xb - xd;
  const double dc = Dot(ca, cb), dd = Dot(da, db);
  if (dc >= 0.0 && dd >= 0.0)
  {
    return false; // both angles at most 90 degrees: the common case, no roots
  }
  const Vec3 nc = Cross(ca, cb), nd = Cross(db, da);
  const double sc = Norm(nc), sd = Norm(nd);
  if (!(sc > 0.0 && sd > 0.0))
  {
    return false;
  }
  const double cotSum = dc / sc + dd / sd;
  if (!(cotSum < -1e-6) || c == d)
  {
    return false;
  }
  // Not across a crease, and the new pair must not fold.
  const Vec3 n0 = Cross(xd - xa, xc - xa), n1 = Cross(xb - xd, xc - xd);
  if (!(Dot(nc, nd) > 0.0) || !(Dot(n0, n1) > 0.5 * Norm(n0) * Norm(n1)) || !(Dot(n0, nc + nd) > 0.0) ||
    !(Dot(n1, nc + nd) > 0.0))
  {
    return false;
  }
  if (this->Valence(a) <= 3 || this->Valence(b) <= 3)
  {
    return false;
  }
  const std::size_t hc = this->T.VertexHalfedge[c];
  std::size_t e = hc;
  do
  {
    if (this->Dst(e) == d)
    {
      return false; // c and d are already joined elsewhere
    }
    e = this->Opp(PrevHalfedge(e));
  } while (e != hc);
  const std::size_t oBC = this->Opp(NextHalfedge(h)), oCA = this->Opp(PrevHalfedge(h));
  const std::size_t oAD = this->Opp(NextHalfedge(g)), oDB = this->Opp(PrevHalfedge(g));
  this->M.Triangles[f0] = { a, d, c };
  this->M.Triangles[f1] = { d, b, c };
  this->Link(3 * f0, oAD);
  this->Link(3 * f0 + 1, 3 * f1 + 2);
  this->Link(3 * f0 + 2, oCA);
  this->Link(3 * f1, oDB);
  this->Link(3 * f1 + 1, oBC);
  std::vector<std::size_t>& vh = this->T.VertexHalfedge;
  vh[a] = 3 * f0;
  vh[d] = 3 * f0 + 1;
  vh[c] = 3 * f0 + 2;
  vh[b] = 3 * f1 + 1;
  return true;
}

void Remesher::ParentOrder(std::size_t count, std::size_t firstNew, const std::vector<std::size_t>& parent,
  const std::vector<char>& dead, std::vector<std::size_t>& order, std::vector<std::size_t>& index)
{
  // Each new element goes after the old element it descends from (through
  // splits of split-off elements too), in creation order: only the few new
  // ones are sorted, the old ones are merged in one sweep.
  static thread_local std::vector<std::pair<std::size_t, std::size_t>> fresh;
  fresh.clear();
  for (std::size_t e = firstNew; e < count; ++e)
  {
    const std::size_t p = parent[e - firstNew];
    fresh.emplace_back(p < firstNew ? p : fresh[p - firstNew].first, e);
  }
  std::sort(fresh.begin(), fresh.end());
  order.clear();
  index.resize(count);
  std::size_t next = 0;
  auto place = [&](std::size_t e) {
    index[e] = dead[e] ? None : order.size();
    if (!dead[e])
    {
      order.push_back(e);
    }
  };
  for (std::size_t root = 0; root < firstNew; ++root)
  {
    place(root);
    for (; next < fresh.size() && fresh[next].first == root; ++next)
    {
      place(fresh[next].second);
    }
  }
}

void Remesher::Compact()
{
  // Drops the collapsed elements and renumbers the rest so that what the
  // splits appended sits beside its parent: with new vertices and faces left
  // at the end, every ring that touches them jumps across the arrays, and the
  // per-vertex passes of later steps slowed down by more than half after a
  // few dozen deforming steps (cache misses, not arithmetic).
  const std::size_t nf = this->M.Triangles.size(), nv = this->M.X.size();
  static thread_local std::vector<std::size_t> faceOrder, faceIndex, vertexOrder, vertexIndex, opp2, vh2;
  static thread_local std::vector<Vec3> x2, v2;
  static thread_local std::vector<Triangle> tri2;
  static thread_local std::vector<int> comp2;
  ParentOrder(nf, this->FirstNewFace, this->FaceParent, this->DeadFace, faceOrder, faceIndex);
  ParentOrder(nv, this->FirstNewVertex, this->VertexParent, this->DeadVertex, vertexOrder, vertexIndex);
  const std::size_t liveFaces = faceOrder.size(), liveVertices = vertexOrder.size();
  const std::vector<std::size_t>& opp = this->T.Opposite;
  x2.resize(liveVertices);
  v2.resize(liveVertices);
  vh2.resize(liveVertices);
  for (std::size_t i = 0; i < liveVertices; ++i)
  {
    const std::size_t v = vertexOrder[i];
    const std::size_t h = this->T.VertexHalfedge[v];
    x2[i] = this->M.X[v];
    v2[i] = this->M.V[v];
    vh2[i] = 3 * faceIndex[h / 3] + h % 3;
  }
  tri2.resize(liveFaces);
  comp2.resize(liveFaces);
  opp2.resize(3 * liveFaces);
  for (std::size_t i = 0; i < liveFaces; ++i)
  {
    const std::size_t f = faceOrder[i];
    const Triangle& t = this->M.Triangles[f];
    for (int k = 0; k < 3; ++k)
    {
      tri2[i][k] = vertexIndex[t[k]];
      const std::size_t o = opp[3 * f + k];
      opp2[3 * i + k] = 3 * faceIndex[o / 3] + o % 3;
    }
    comp2[i] = this->M.Component[f];
  }
  if (this->H)
  {
    static thread_local std::vector<double> h2;
    h2.resize(liveVertices);
    for (std::size_t i = 0; i < liveVertices; ++i)
    {
      h2[i] = (*this->H)[vertexOrder[i]];
    }
    this->H->swap(h2);
  }
  // Swapped, not copied: the old storage is the next call's scratch.
  this->M.X.swap(x2);
  this->M.V.swap(v2);
  this->M.Triangles.swap(tri2);
  this->M.Component.swap(comp2);
  this->T.Opposite.swap(opp2);
  this->T.VertexHalfedge.swap(vh2);
  // The marks follow their faces; the touched ones are computed afresh
  // (every other face kept its corners and their positions).
  static thread_local std::vector<unsigned char> flags2;
  flags2.assign(liveFaces, 0);
  for (std::size_t i = 0; i < liveFaces; ++i)
  {
    const std::size_t f = faceOrder[i];
    flags2[i] = f < this->Flags.size() ? this->Flags[f] : 0;
  }
  this->Flags.swap(flags2);
  for (std::size_t f : this->Touched)
  {
    if (faceIndex[f] != None)
    {
      this->ClassifyFace(faceIndex[f]);
    }
  }
}

void Remesher::Relax(int threads)
{
  const std::size_t nv = this->M.X.size(), nf = this->M.Triangles.size();
  // Per triangle once: its area-weighted normal, area and centroid times
  // area. Buffers kept per thread across calls: fresh pages every step cost
  // about a millisecond at 10^5 vertices in page faults.
  // (Raw pointers into them: inside the parallel loops a thread_local name
  // would mean each worker's own, empty, buffer.)
  static thread_local std::vector<Vec3> crossBuffer, weightedBuffer, movedBuffer;
  static thread_local std::vector<double> areaBuffer;
  crossBuffer.resize(nf);
  weightedBuffer.resize(nf);
  areaBuffer.resize(nf);
  movedBuffer.resize(nv);
  Vec3* cross = crossBuffer.data();
  Vec3* weighted = weightedBuffer.data();
  Vec3* moved = movedBuffer.data();
  double* area2 = areaBuffer.data();
  const long long faces = static_cast<long long>(nf);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (long long jf = 0; jf < faces; ++jf)
  {
    const std::size_t f = static_cast<std::size_t>(jf);
    const Triangle& t = this->M.Triangles[f];
    cross[f] = this->FaceCross(t);
    area2[f] = Norm(cross[f]);
    weighted[f] = (area2[f] / 3.0) * (this->M.X[t[0]] + this->M.X[t[1]] + this->M.X[t[2]]);
  }
  const long long n = static_cast<long long>(nv);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (long long iv = 0; iv < n; ++iv)
  {
    const std::size_t v = static_cast<std::size_t>(iv);
    // Area-weighted centroid of the ring's triangles and the vertex normal.
    Vec3 centroid{}, normal{};
    double area = 0.0;
    const std::size_t h0 = this->T.VertexHalfedge[v];
    std::size_t h = h0;
    do
    {
      const std::size_t f = h / 3;
      normal += cross[f];
      area += area2[f];
      centroid += weighted[f];
      h = this->Opp(PrevHalfedge(h));
    } while (h != h0);
    const Vec3 x = this->M.X[v];
    const double ln = Norm(normal);
    if (!(area > 0.0) || !(ln > 0.0))
    {
      moved[v] = x;
      continue;
    }
    const Vec3 n = (1.0 / ln) * normal;
    const Vec3 delta = (1.0 / area) * centroid - x;
    moved[v] = x + RelaxWeight * (delta - Dot(delta, n) * n);
  }
  this->M.X.swap(movedBuffer);
}
} // namespace

RemeshStats RemeshSurface(
  SurfaceMesh& mesh, HalfedgeTopology& topology, double L, int threads, std::vector<double>* thickness)
{
  RemeshStats stats;
  if (!(L > 0.0) || mesh.Triangles.empty())
  {
    return stats;
  }
  const int t = threads > 0 ? threads : 1;
  Remesher r(mesh, topology, L, thickness);
  r.Classify(t);
  r.SplitPass(stats);
  r.CollapsePass(stats);
  r.FlipPass(stats);
  r.Relax(t);
  return stats;
}

} // namespace bubbleflow
