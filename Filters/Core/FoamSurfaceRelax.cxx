/**
 * @file FoamSurfaceRelax.cxx
 * @brief How RemeshFoamSurface (FoamSurfaceRemesh.h) moves vertices to
 * better places: a corner along borders that have zipped together (the
 * start of phase 2), every other vertex by the tangential relaxation (phase
 * 4). The rest of a pass is in FoamSurfaceRemesh.cxx.
 *
 * Why corners zip: a corner vertex feels only the films of its own
 * triangles. Where the films pull a corner far (the tetrahedral cluster of
 * four overlapping balls: each outer corner has to travel from 0.55 to 1.15
 * from the centre), the first vertices of the borders leaving it are pulled
 * together faster than it moves: the film between two of them narrows to
 * one sliver triangle at the corner, the borders run side by side, the
 * corner stops (its slivers pull it nowhere) and the films beyond fold.
 * Borders that run together are one border: merging their first vertices
 * makes that vertex the corner and the old corner a vertex of the remaining
 * border, the foam's cells unchanged, the corner moved along.
 */
#include "FoamSurfaceRemeshInternal.h"

namespace bubbleflow
{
namespace foam_remesh_detail
{

bool FoamRemesher::FindZip(std::size_t c, std::vector<std::size_t>& members)
{
  members.clear();
  std::vector<std::size_t>& ends = this->ZipEnds;
  ends.clear();
  for (std::size_t i = this->VertexBegin(c); i < this->VertexEnd(c); ++i)
  {
    for (std::size_t e : this->C.TriangleEdges[this->C.VertexTriangles[i]])
    {
      const std::array<std::size_t, 2>& ab = this->C.Edges[e];
      if (this->C.BorderEdge[e] && (ab[0] == c || ab[1] == c))
      {
        ends.push_back(ab[0] == c ? ab[1] : ab[0]);
      }
    }
  }
  SortedUnique(ends);
  const std::size_t d = ends.size();
  if (d < 3 || d > MaxZipBorders)
  {
    return false;
  }
  // Join two border ends when a film's only triangle at c spans them, thin.
  std::array<std::size_t, MaxZipBorders> root{};
  for (std::size_t k = 0; k < d; ++k)
  {
    root[k] = k;
  }
  const auto find = [&root](std::size_t k) {
    while (root[k] != k)
    {
      k = root[k];
    }
    return k;
  };
  const auto index = [&ends](std::size_t v) {
    const auto it = std::lower_bound(ends.begin(), ends.end(), v);
    return it != ends.end() && *it == v ? static_cast<std::size_t>(it - ends.begin()) : None;
  };
  for (std::size_t i = this->VertexBegin(c); i < this->VertexEnd(c); ++i)
  {
    const std::size_t t = this->C.VertexTriangles[i];
    std::size_t ofFilm = 0;
    for (std::size_t j = this->VertexBegin(c); j < this->VertexEnd(c); ++j)
    {
      ofFilm += this->C.Film[this->C.VertexTriangles[j]] == this->C.Film[t] ? 1 : 0;
    }
    const Triangle& tri = this->F.Triangles[t];
    const int k = tri[0] == c ? 0 : tri[1] == c ? 1 : 2;
    const std::size_t a = tri[(k + 1) % 3], b = tri[(k + 2) % 3];
    const std::size_t ia = index(a), ib = index(b);
    const Vec3 u = this->F.X[a] - this->F.X[c], w = this->F.X[b] - this->F.X[c];
    if (ofFilm == 1 && ia != None && ib != None && Dot(u, w) > CosZip * Norm(u) * Norm(w))
    {
      root[find(ia)] = find(ib);
    }
  }
  // The ends of all borders but one, joined: c keeps that one and the zipped one.
  for (std::size_t k = 0; k < d; ++k)
  {
    std::size_t size = 0;
    for (std::size_t j = 0; j < d; ++j)
    {
      size += find(j) == find(k) ? 1 : 0;
    }
    if (size + 1 == d)
    {
      for (std::size_t j = 0; j < d; ++j)
      {
        if (find(j) == find(k))
        {
          members.push_back(ends[j]);
        }
      }
      return true;
    }
  }
  return false;
}

bool FoamRemesher::ZipHolds(std::size_t c, const std::vector<std::size_t>& members, Vec3 p)
{
  const auto member = [&members](std::size_t v) {
    return std::find(members.begin(), members.end(), v) != members.end();
  };
  // Ordinary border vertices, close together, untouched by this phase.
  for (std::size_t m : members)
  {
    const Vec3 d = this->F.X[m] - p;
    if (this->Touched[m] || this->C.BorderDegree[m] != 2 || Dot(d, d) > this->Collapse2)
    {
      return false;
    }
  }
  std::vector<std::size_t>& tris = this->ZipTriangles;
  tris.clear();
  for (std::size_t m : members)
  {
    tris.insert(tris.end(), this->C.VertexTriangles.begin() + this->VertexBegin(m),
      this->C.VertexTriangles.begin() + this->VertexEnd(m));
  }
  SortedUnique(tris);
  // Every surviving triangle (those with two merged corners go) as it will
  // be: not turned over, not pushed out of bounds, not a copy of another.
  const std::size_t keep = members[0];
  this->NewTriangles.clear();
  this->EdgeUses.clear();
  for (std::size_t t : tris)
  {
    Triangle tri = this->F.Triangles[t];
    if (int(member(tri[0])) + int(member(tri[1])) + int(member(tri[2])) >= 2)
    {
      continue;
    }
    const Vec3 was[3] = { this->F.X[tri[0]], this->F.X[tri[1]], this->F.X[tri[2]] };
    Vec3 x[3];
    for (int k = 0; k < 3; ++k)
    {
      x[k] = member(tri[k]) ? p : was[k];
      tri[k] = member(tri[k]) ? keep : tri[k];
    }
    const Vec3 before = Cross(was[1] - was[0], was[2] - was[0]);
    const Vec3 after = Cross(x[1] - x[0], x[2] - x[0]);
    if (!(Dot(after, before) > CosMaxTurn * Norm(after) * Norm(before)) || Worsened(was, x))
    {
      return false;
    }
    RegionPair r = this->F.Regions[t];
    if (r[0] > r[1])
    {
      std::swap(r[0], r[1]);
    }
    for (std::size_t y : tri)
    {
      if (y != keep)
      {
        this->EdgeUses.push_back({ y, r });
      }
    }
    std::sort(tri.begin(), tri.end());
    this->NewTriangles.push_back(tri);
  }
  std::sort(this->NewTriangles.begin(), this->NewTriangles.end());
  return std::adjacent_find(this->NewTriangles.begin(), this->NewTriangles.end()) == this->NewTriangles.end() &&
    this->MergedEdgesHold(c);
}

bool FoamRemesher::MergedEdgesHold(std::size_t c)
{
  // Every edge at the merged vertex a film edge (two triangles of one film
  // pair) or a Plateau border (three pairs), the one to c a border: the
  // borders that zipped became one, the corner moved to its far end.
  std::vector<std::pair<std::size_t, RegionPair>>& u = this->EdgeUses;
  std::sort(u.begin(), u.end());
  for (std::size_t i = 0; i < u.size();)
  {
    std::size_t j = i;
    while (j < u.size() && u[j].first == u[i].first)
    {
      ++j;
    }
    const bool border = j - i == 3 && u[i].second != u[i + 1].second && u[i + 1].second != u[i + 2].second;
    const bool film = j - i == 2 && u[i].second == u[i + 1].second;
    if (u[i].first == c ? !border : !(border || film))
    {
      return false;
    }
    i = j;
  }
  return true;
}

void FoamRemesher::ApplyZip(std::size_t c, const std::vector<std::size_t>& members, Vec3 p)
{
  const auto member = [&members](std::size_t v) {
    return std::find(members.begin(), members.end(), v) != members.end();
  };
  const std::size_t keep = members[0];
  const double share = 1.0 / static_cast<double>(members.size());
  Vec3 v{};
  double h = 0.0;
  for (std::size_t m : members)
  {
    v += this->HasV ? this->F.V[m] : Vec3{};
    h += this->H ? (*this->H)[m] : 0.0;
    this->DeadVertex[m] = m == keep ? 0 : 1;
  }
  for (std::size_t t : this->ZipTriangles)
  {
    Triangle& tri = this->F.Triangles[t];
    for (std::size_t w : tri)
    {
      this->Touched[w] = 1;
    }
    if (int(member(tri[0])) + int(member(tri[1])) + int(member(tri[2])) >= 2)
    {
      this->DeadTriangle[t] = 1;
      continue;
    }
    for (std::size_t& w : tri)
    {
      w = member(w) ? keep : w;
    }
  }
  this->F.X[keep] = p;
  if (this->HasV)
  {
    this->F.V[keep] = share * v;
  }
  if (this->H)
  {
    (*this->H)[keep] = share * h;
  }
  this->Touched[c] = 1;
}

void FoamRemesher::ZipPhase(FoamRemeshStats& stats)
{
  if (!this->Current)
  {
    this->Analyse();
  }
  std::size_t zips = 0;
  for (std::size_t c = 0; c < this->F.X.size(); ++c)
  {
    // Plateau corners only: a crease's corner (a polyhedral start) stays.
    if (this->C.BorderDegree[c] < 3 || this->Touched[c] || !this->FindZip(c, this->ZipMembers))
    {
      continue;
    }
    Vec3 p{};
    for (std::size_t m : this->ZipMembers)
    {
      p += this->F.X[m];
    }
    p = (1.0 / static_cast<double>(this->ZipMembers.size())) * p;
    if (!this->ZipHolds(c, this->ZipMembers, p))
    {
      continue;
    }
    if (zips++ == 0)
    {
      this->Backup = this->F;
      this->BackupCarried = this->H ? *this->H : std::vector<double>{};
      this->DeadTriangle.assign(this->F.Triangles.size(), 0);
      this->DeadVertex.assign(this->F.X.size(), 0);
    }
    this->ApplyZip(c, this->ZipMembers, p);
  }
  if (zips == 0)
  {
    return;
  }
  // The zips keep the foam's cells: the same films and, each corner having
  // moved, as many corners. Else (a case the local checks above missed)
  // the pass goes on without them.
  const auto corners = [this] {
    std::size_t n = 0;
    for (std::size_t v = 0; v < this->C.BorderDegree.size(); ++v)
    {
      n += this->C.IsCorner(v) ? 1 : 0;
    }
    return n;
  };
  const int films = this->C.FilmCount;
  const std::size_t before = corners();
  this->Compact();
  this->Analyse();
  if (this->C.FilmCount != films || corners() != before)
  {
    this->F = std::move(this->Backup);
    if (this->H)
    {
      *this->H = std::move(this->BackupCarried);
    }
    this->Analyse();
    return;
  }
  stats.Zips += zips;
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

} // namespace foam_remesh_detail
} // namespace bubbleflow
