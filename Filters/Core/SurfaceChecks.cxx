/**
 * @file SurfaceChecks.cxx
 * @brief CleanSurface, ValidateSurface and SurfaceSelfIntersects
 * (SurfaceMesh.h): raw triangles in, a closed, consistently and positively
 * oriented manifold surface out, or a message saying what is wrong.
 */
#include "SurfaceMesh.h"

#include <algorithm>
#include <numeric>

namespace bubbleflow
{

namespace
{
/// Pair tests above which SurfaceSelfIntersects gives up (a pathological
/// input piling thousands of triangles into one cell would otherwise take
/// quadratic time): the answer is then "no crossing found".
constexpr double MaxPairTests = 5e7;

/// Whether segment p-q passes through triangle (a, b, c) (Moller-Trumbore).
bool SegmentCrossesTriangle(Vec3 p, Vec3 q, Vec3 a, Vec3 b, Vec3 c)
{
  const Vec3 d = q - p, e1 = b - a, e2 = c - a;
  const Vec3 s = Cross(d, e2);
  const double det = Dot(e1, s);
  const double scale = Norm(d) * Norm(e1) * Norm(e2);
  if (!(std::abs(det) > 1e-12 * scale))
  {
    return false; // parallel (coplanar overlaps are not detected)
  }
  const double inv = 1.0 / det;
  const Vec3 r = p - a;
  const double u = Dot(r, s) * inv;
  if (u < 0.0 || u > 1.0)
  {
    return false;
  }
  const Vec3 qv = Cross(r, e1);
  const double v = Dot(d, qv) * inv;
  if (v < 0.0 || u + v > 1.0)
  {
    return false;
  }
  const double t = Dot(e2, qv) * inv;
  return t >= 0.0 && t <= 1.0;
}

bool TrianglesCross(const SurfaceMesh& m, const Triangle& s, const Triangle& t)
{
  for (int k = 0; k < 3; ++k)
  {
    if (SegmentCrossesTriangle(m.X[s[k]], m.X[s[(k + 1) % 3]], m.X[t[0]], m.X[t[1]], m.X[t[2]]) ||
      SegmentCrossesTriangle(m.X[t[k]], m.X[t[(k + 1) % 3]], m.X[s[0]], m.X[s[1]], m.X[s[2]]))
    {
      return true;
    }
  }
  return false;
}

struct EdgeEntry
{
  std::size_t Lo, Hi, Halfedge;
};
} // namespace

namespace
{
/// Triangles bucketed in a uniform grid of cells about a triangle's size:
/// each triangle is listed in every cell its bounding box overlaps.
struct TriangleGrid
{
  struct Range
  {
    std::size_t I0, I1, J0, J1, K0, K1;
  };
  std::size_t Nx{ 0 }, Ny{ 0 }, Nz{ 0 };
  std::vector<Range> Ranges;           ///< cells covered, per triangle
  std::vector<std::size_t> Start, Ids; ///< cell c lists Ids[Start[c] .. Start[c + 1])

  /// False if the surface has no extent (nothing can cross).
  bool Build(const SurfaceMesh& mesh)
  {
    const std::size_t nf = mesh.Triangles.size();
    std::vector<Vec3> lo(nf), hi(nf);
    Vec3 all0 = mesh.X[mesh.Triangles[0][0]], all1 = all0;
    double extent = 0.0;
    for (std::size_t f = 0; f < nf; ++f)
    {
      const Triangle& t = mesh.Triangles[f];
      Vec3 tl = mesh.X[t[0]], th = tl;
      for (std::size_t v : t)
      {
        const Vec3 p = mesh.X[v];
        tl = { std::min(tl.x, p.x), std::min(tl.y, p.y), std::min(tl.z, p.z) };
        th = { std::max(th.x, p.x), std::max(th.y, p.y), std::max(th.z, p.z) };
      }
      lo[f] = tl;
      hi[f] = th;
      all0 = { std::min(all0.x, tl.x), std::min(all0.y, tl.y), std::min(all0.z, tl.z) };
      all1 = { std::max(all1.x, th.x), std::max(all1.y, th.y), std::max(all1.z, th.z) };
      extent += std::max({ th.x - tl.x, th.y - tl.y, th.z - tl.z });
    }
    const Vec3 size = all1 - all0;
    const double diag = std::max({ size.x, size.y, size.z });
    if (!(diag > 0.0) || !std::isfinite(diag))
    {
      return false;
    }
    // Cells about the size of a triangle, at most a few per triangle.
    double cell = std::max(1.5 * extent / static_cast<double>(nf), 1e-9 * diag);
    auto along = [&](double len) { return static_cast<std::size_t>(len / cell) + 1; };
    while (static_cast<double>(along(size.x)) * along(size.y) * along(size.z) > 8.0 * nf + 64)
    {
      cell *= 1.5;
    }
    this->Nx = along(size.x);
    this->Ny = along(size.y);
    this->Nz = along(size.z);
    auto index = [&](double v, double o, std::size_t g) {
      return std::min(static_cast<std::size_t>(std::max(0.0, (v - o) / cell)), g - 1);
    };
    this->Ranges.resize(nf);
    this->Start.assign(this->Nx * this->Ny * this->Nz + 1, 0);
    for (std::size_t f = 0; f < nf; ++f)
    {
      this->Ranges[f] = { index(lo[f].x, all0.x, this->Nx), index(hi[f].x, all0.x, this->Nx),
        index(lo[f].y, all0.y, this->Ny), index(hi[f].y, all0.y, this->Ny), index(lo[f].z, all0.z, this->Nz),
        index(hi[f].z, all0.z, this->Nz) };
      this->ForCells(f, [&](std::size_t c) { ++this->Start[c + 1]; });
    }
    std::partial_sum(this->Start.begin(), this->Start.end(), this->Start.begin());
    this->Ids.resize(this->Start.back());
    std::vector<std::size_t> fill(this->Start.begin(), this->Start.end() - 1);
    for (std::size_t f = 0; f < nf; ++f)
    {
      this->ForCells(f, [&](std::size_t c) { this->Ids[fill[c]++] = f; });
    }
    return true;
  }

  template <class F>
  void ForCells(std::size_t f, F&& visit) const
  {
    const Range& r = this->Ranges[f];
    for (std::size_t k = r.K0; k <= r.K1; ++k)
      for (std::size_t j = r.J0; j <= r.J1; ++j)
        for (std::size_t i = r.I0; i <= r.I1; ++i)
          visit((k * this->Ny + j) * this->Nx + i);
  }

  /// Whether cell (i, j, k) is the first of the overlap of f's and g's
  /// boxes: each pair is then tested in one cell only.
  bool FirstShared(std::size_t f, std::size_t g, std::size_t i, std::size_t j, std::size_t k) const
  {
    const Range &a = this->Ranges[f], &b = this->Ranges[g];
    return std::max(a.I0, b.I0) == i && std::max(a.J0, b.J0) == j && std::max(a.K0, b.K0) == k;
  }
};

bool ShareVertex(const Triangle& a, const Triangle& b)
{
  for (std::size_t x : a)
  {
    if (x == b[0] || x == b[1] || x == b[2])
    {
      return true;
    }
  }
  return false;
}
} // namespace

bool SurfaceSelfIntersects(const SurfaceMesh& mesh, std::size_t* first, std::size_t* second)
{
  TriangleGrid grid;
  if (mesh.Triangles.size() < 2 || !grid.Build(mesh))
  {
    return false;
  }
  double tests = 0.0;
  for (std::size_t k = 0; k < grid.Nz; ++k)
    for (std::size_t j = 0; j < grid.Ny; ++j)
      for (std::size_t i = 0; i < grid.Nx; ++i)
      {
        const std::size_t c = (k * grid.Ny + j) * grid.Nx + i;
        for (std::size_t s = grid.Start[c]; s < grid.Start[c + 1]; ++s)
        {
          for (std::size_t u = s + 1; u < grid.Start[c + 1]; ++u)
          {
            const std::size_t f = grid.Ids[s], g = grid.Ids[u];
            const Triangle &tf = mesh.Triangles[f], &tg = mesh.Triangles[g];
            if (!grid.FirstShared(f, g, i, j, k) || ShareVertex(tf, tg))
            {
              continue;
            }
            if (++tests > MaxPairTests)
            {
              return false;
            }
            if (TrianglesCross(mesh, tf, tg))
            {
              if (first)
                *first = f;
              if (second)
                *second = g;
              return true;
            }
          }
        }
      }
  return false;
}

namespace
{
/// Indices in range, finite points and velocities, one velocity per point.
bool CheckPoints(SurfaceMesh& mesh, std::string& error)
{
  const std::size_t n = mesh.X.size();
  if (!mesh.V.empty() && mesh.V.size() != n)
  {
    error = "the surface has " + std::to_string(mesh.V.size()) + " velocities for " + std::to_string(n) +
      " points: give one per point or none";
    return false;
  }
  mesh.V.resize(n, Vec3{});
  for (std::size_t f = 0; f < mesh.Triangles.size(); ++f)
  {
    for (std::size_t v : mesh.Triangles[f])
    {
      if (v >= n)
      {
        error = "triangle " + std::to_string(f) + " refers to point " + std::to_string(v) + ", but there are only " +
          std::to_string(n) + " points";
        return false;
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    if (!Finite(mesh.X[i]) || !Finite(mesh.V[i]))
    {
      error = "point " + std::to_string(i) +
        " has a NaN or infinite coordinate (or velocity); fix or remove it before simulating";
      return false;
    }
  }
  return true;
}

/// Merges exactly coincident points (into the lowest index), drops the
/// triangles that then repeat a vertex and the points no triangle uses; the
/// kept points keep their relative order, so point data can follow them.
void MergePoints(const SurfaceMesh& mesh, std::vector<Triangle>& tris, std::vector<Vec3>& x, std::vector<Vec3>& v,
  SurfaceCleanReport& rep)
{
  const std::size_t n = mesh.X.size();
  std::vector<std::size_t> order(n), representative(n);
  std::iota(order.begin(), order.end(), std::size_t{ 0 });
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const Vec3 &p = mesh.X[a], &q = mesh.X[b];
    return p.x != q.x ? p.x < q.x : (p.y != q.y ? p.y < q.y : (p.z != q.z ? p.z < q.z : a < b));
  });
  for (std::size_t s = 0; s < n; ++s)
  {
    const std::size_t i = order[s];
    representative[i] = i;
    if (s > 0)
    {
      const Vec3 &p = mesh.X[i], &q = mesh.X[order[s - 1]];
      if (p.x == q.x && p.y == q.y && p.z == q.z)
      {
        representative[i] = representative[order[s - 1]];
        ++rep.MergedVertices;
      }
    }
  }
  tris.clear();
  tris.reserve(mesh.Triangles.size());
  for (const Triangle& t : mesh.Triangles)
  {
    const Triangle r{ representative[t[0]], representative[t[1]], representative[t[2]] };
    if (r[0] == r[1] || r[1] == r[2] || r[2] == r[0])
    {
      ++rep.DroppedTriangles;
      continue;
    }
    tris.push_back(r);
  }
  const std::size_t unused = static_cast<std::size_t>(-1);
  std::vector<std::size_t> newIndex(n, unused);
  for (const Triangle& t : tris)
  {
    for (std::size_t i : t)
    {
      newIndex[i] = 0;
    }
  }
  x.clear();
  v.clear();
  for (std::size_t i = 0; i < n; ++i)
  {
    if (newIndex[i] == 0)
    {
      newIndex[i] = x.size();
      x.push_back(mesh.X[i]);
      v.push_back(mesh.V[i]);
    }
  }
  for (Triangle& t : tris)
  {
    for (std::size_t& i : t)
    {
      i = newIndex[i];
    }
  }
  rep.DroppedVertices = n - rep.MergedVertices - x.size();
}

/// partner[h]: the other halfedge on h's edge; false if an edge has one
/// triangle (a hole) or more than two (non-manifold).
bool PairEdges(const std::vector<Triangle>& tris, std::vector<std::size_t>& partner, std::string& error)
{
  const std::size_t nh = 3 * tris.size();
  std::vector<EdgeEntry> edges(nh);
  for (std::size_t h = 0; h < nh; ++h)
  {
    const std::size_t a = tris[h / 3][h % 3], b = tris[h / 3][(h % 3 + 1) % 3];
    edges[h] = { std::min(a, b), std::max(a, b), h };
  }
  std::sort(edges.begin(), edges.end(), [](const EdgeEntry& p, const EdgeEntry& q) {
    return p.Lo != q.Lo ? p.Lo < q.Lo : (p.Hi != q.Hi ? p.Hi < q.Hi : p.Halfedge < q.Halfedge);
  });
  partner.assign(nh, static_cast<std::size_t>(-1));
  std::size_t open = 0, crowded = 0;
  for (std::size_t s = 0; s < edges.size();)
  {
    std::size_t e = s;
    while (e < edges.size() && edges[e].Lo == edges[s].Lo && edges[e].Hi == edges[s].Hi)
    {
      ++e;
    }
    if (e - s == 1)
    {
      ++open;
    }
    else if (e - s > 2)
    {
      ++crowded;
    }
    else
    {
      partner[edges[s].Halfedge] = edges[s + 1].Halfedge;
      partner[edges[s + 1].Halfedge] = edges[s].Halfedge;
    }
    s = e;
  }
  if (open > 0)
  {
    error = "the surface is open: " + std::to_string(open) +
      " boundary edges (holes); close the holes (e.g. ParaView's Fill Holes) or give a closed surface";
    return false;
  }
  if (crowded > 0)
  {
    error = "the surface is non-manifold: " + std::to_string(crowded) +
      " edges are shared by more than two triangles; give each bubble as its own closed surface";
    return false;
  }
  return true;
}

/// Breadth-first over shared edges: each neighbour is turned (flip) so that
/// the shared edge runs the other way in it; component numbers the pieces.
bool OrientComponents(const std::vector<Triangle>& tris, const std::vector<std::size_t>& partner,
  std::vector<int>& component, std::vector<char>& flip, int& components, std::string& error)
{
  const std::size_t nf = tris.size();
  component.assign(nf, -1);
  flip.assign(nf, 0);
  std::vector<std::size_t> queue;
  components = 0;
  for (std::size_t seed = 0; seed < nf; ++seed)
  {
    if (component[seed] >= 0)
    {
      continue;
    }
    component[seed] = components;
    queue.assign(1, seed);
    for (std::size_t q = 0; q < queue.size(); ++q)
    {
      const std::size_t f = queue[q];
      for (int k = 0; k < 3; ++k)
      {
        const std::size_t h = 3 * f + k, g = partner[h], f2 = g / 3;
        const bool sameRaw = tris[f][k] == tris[f2][g % 3];
        const bool wantFlip = sameRaw != static_cast<bool>(flip[f]);
        if (component[f2] < 0)
        {
          component[f2] = components;
          flip[f2] = wantFlip ? 1 : 0;
          queue.push_back(f2);
        }
        else if (static_cast<bool>(flip[f2]) != wantFlip)
        {
          error = "surface component " + std::to_string(components) +
            " is not orientable (a Moebius band or Klein bottle has no inside); give closed surfaces that "
            "enclose a volume";
          return false;
        }
      }
    }
    ++components;
  }
  return true;
}

/// Refuses a zero-area triangle or a bubble without volume; turns each
/// bubble of negative volume inside out (flip records every turn).
bool CheckAreasAndVolumes(SurfaceMesh& mesh, std::vector<char>& flip, int components, std::string& error)
{
  const std::size_t nf = mesh.Triangles.size();
  std::vector<double> scale(components, 0.0);
  for (std::size_t f = 0; f < nf; ++f)
  {
    const Triangle& t = mesh.Triangles[f];
    const Vec3 e1 = mesh.X[t[1]] - mesh.X[t[0]], e2 = mesh.X[t[2]] - mesh.X[t[0]], e3 = mesh.X[t[2]] - mesh.X[t[1]];
    const double longest = std::max({ Dot(e1, e1), Dot(e2, e2), Dot(e3, e3) });
    double& sc = scale[mesh.Component[f]];
    sc = std::max(sc, std::sqrt(longest));
    if (!(Norm(Cross(e1, e2)) > 1e-12 * longest))
    {
      error = "triangle " + std::to_string(f) +
        " has zero area (its three corners are collinear); remove it and close the gap, or merge its corners";
      return false;
    }
  }
  const std::vector<double> volume = ComponentVolumes(mesh);
  for (int c = 0; c < components; ++c)
  {
    if (!(std::abs(volume[c]) > 1e-9 * std::pow(scale[c], 3.0)))
    {
      error = "bubble " + std::to_string(c) +
        " encloses no volume (e.g. two copies of the same triangles facing each other); give a closed surface "
        "around a volume";
      return false;
    }
  }
  for (std::size_t f = 0; f < nf; ++f)
  {
    if (volume[mesh.Component[f]] < 0.0)
    {
      std::swap(mesh.Triangles[f][1], mesh.Triangles[f][2]);
      flip[f] = !flip[f];
    }
  }
  return true;
}
} // namespace

bool CleanSurface(SurfaceMesh& mesh, std::string& error, SurfaceCleanReport* report)
{
  SurfaceCleanReport rep;
  if (!CheckPoints(mesh, error))
  {
    return false;
  }
  std::vector<Triangle> tris;
  std::vector<Vec3> x, v;
  MergePoints(mesh, tris, x, v, rep);
  if (tris.size() < 4)
  {
    error = "a closed surface needs at least 4 triangles; this one has " + std::to_string(tris.size()) +
      " (after dropping collapsed ones)";
    return false;
  }
  std::vector<std::size_t> partner;
  std::vector<int> component;
  std::vector<char> flip;
  int components = 0;
  if (!PairEdges(tris, partner, error) || !OrientComponents(tris, partner, component, flip, components, error))
  {
    return false;
  }
  for (std::size_t f = 0; f < tris.size(); ++f)
  {
    if (flip[f])
    {
      std::swap(tris[f][1], tris[f][2]);
    }
  }
  mesh.X.swap(x);
  mesh.V.swap(v);
  mesh.Triangles.swap(tris);
  mesh.Component = component;
  if (!CheckAreasAndVolumes(mesh, flip, components, error))
  {
    return false;
  }
  for (char turned : flip)
  {
    rep.ReorientedTriangles += turned ? 1 : 0;
  }
  rep.Components = components;
  HalfedgeTopology topology;
  if (!BuildHalfedgeTopology(mesh, topology, error))
  {
    return false;
  }
  std::size_t f = 0, g = 0;
  if (SurfaceSelfIntersects(mesh, &f, &g))
  {
    error = "the surface intersects itself: triangles " + std::to_string(f) + " and " + std::to_string(g) +
      " cross; separate overlapping bubbles or repair the surface";
    return false;
  }
  if (report)
  {
    *report = rep;
  }
  return true;
}

bool ValidateSurface(const SurfaceMesh& mesh, std::string& error)
{
  SurfaceMesh copy = mesh;
  SurfaceCleanReport rep;
  if (!CleanSurface(copy, error, &rep))
  {
    return false;
  }
  if (rep.MergedVertices || rep.DroppedTriangles || rep.DroppedVertices)
  {
    error = "the surface has duplicate points, collapsed triangles or unused points; CleanSurface repairs it";
    return false;
  }
  if (rep.ReorientedTriangles)
  {
    error = std::to_string(rep.ReorientedTriangles) +
      " triangles face inward or disagree with their neighbours; CleanSurface reorients them";
    return false;
  }
  if (copy.Component != mesh.Component)
  {
    error = "Component does not give each connected surface its own bubble id 0, 1, ... in order; CleanSurface "
            "renumbers it";
    return false;
  }
  return true;
}

} // namespace bubbleflow
