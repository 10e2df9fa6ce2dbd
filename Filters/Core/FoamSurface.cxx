/**
 * @file FoamSurface.cxx
 * @brief Geometry, connectivity and checks of 3D foams (FoamSurface.h).
 */
#include "FoamSurface.h"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <numeric>
#include <sstream>

namespace bubbleflow
{

namespace
{

/// Neumaier's compensated sum: volumes of foams with 1e5 triangles stay
/// exact to the last digits the volume constraint asks for.
struct CompensatedSum
{
  double Sum{ 0.0 };
  double Carry{ 0.0 };
  void Add(double v)
  {
    const double t = this->Sum + v;
    this->Carry += std::abs(this->Sum) >= std::abs(v) ? (this->Sum - t) + v : (v - t) + this->Sum;
    this->Sum = t;
  }
  double Value() const { return this->Sum + this->Carry; }
};

Vec3 TriangleCross(const FoamSurface& f, const Triangle& t)
{
  return Cross(f.X[t[1]] - f.X[t[0]], f.X[t[2]] - f.X[t[0]]);
}

int FindRoot(std::vector<int>& parent, int i)
{
  while (parent[i] != i)
  {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

bool SameFilm(const RegionPair& a, const RegionPair& b)
{
  return (a[0] == b[0] && a[1] == b[1]) || (a[0] == b[1] && a[1] == b[0]);
}

} // namespace

int FoamBubbleCount(const FoamSurface& foam)
{
  int largest = -1;
  for (const RegionPair& r : foam.Regions)
  {
    largest = std::max({ largest, r[0], r[1] });
  }
  return largest + 1;
}

std::vector<double> FoamVolumes(const FoamSurface& foam)
{
  const int n = FoamBubbleCount(foam);
  std::vector<CompensatedSum> sums(n);
  // One reference point per bubble (its first boundary vertex): the terms
  // are then of the bubble's own size, not of its distance to the origin.
  std::vector<Vec3> ref(n);
  std::vector<char> hasRef(n, 0);
  for (std::size_t t = 0; t < foam.Triangles.size(); ++t)
  {
    for (int side = 0; side < 2; ++side)
    {
      const int r = foam.Regions[t][side];
      if (r >= 0 && !hasRef[r])
      {
        ref[r] = foam.X[foam.Triangles[t][0]];
        hasRef[r] = 1;
      }
    }
  }
  for (std::size_t t = 0; t < foam.Triangles.size(); ++t)
  {
    const Triangle& tri = foam.Triangles[t];
    for (int side = 0; side < 2; ++side)
    {
      const int r = foam.Regions[t][side];
      if (r < 0)
      {
        continue;
      }
      const Vec3 a = foam.X[tri[0]] - ref[r];
      const Vec3 b = foam.X[tri[1]] - ref[r];
      const Vec3 c = foam.X[tri[2]] - ref[r];
      const double v = Dot(a, Cross(b, c)) / 6.0;
      sums[r].Add(side == 0 ? v : -v);
    }
  }
  std::vector<double> volumes(n);
  for (int r = 0; r < n; ++r)
  {
    volumes[r] = sums[r].Value();
  }
  return volumes;
}

double FoamArea(const FoamSurface& foam)
{
  CompensatedSum area;
  for (const Triangle& t : foam.Triangles)
  {
    area.Add(0.5 * Norm(TriangleCross(foam, t)));
  }
  return area.Value();
}

std::vector<double> FoamBubbleAreas(const FoamSurface& foam)
{
  std::vector<double> areas(FoamBubbleCount(foam), 0.0);
  for (std::size_t t = 0; t < foam.Triangles.size(); ++t)
  {
    const double a = 0.5 * Norm(TriangleCross(foam, foam.Triangles[t]));
    for (int r : foam.Regions[t])
    {
      if (r >= 0)
      {
        areas[r] += a;
      }
    }
  }
  return areas;
}

std::vector<double> FoamVertexAreas(const FoamSurface& foam)
{
  std::vector<double> m(foam.X.size(), 0.0);
  for (const Triangle& t : foam.Triangles)
  {
    const double a = Norm(TriangleCross(foam, t)) / 6.0;
    for (std::size_t v : t)
    {
      m[v] += a;
    }
  }
  return m;
}

std::vector<Vec3> FoamAreaGradient(const FoamSurface& foam)
{
  std::vector<Vec3> g(foam.X.size());
  for (const Triangle& t : foam.Triangles)
  {
    const Vec3 n = TriangleCross(foam, t);
    const double len = Norm(n);
    if (len == 0.0)
    {
      continue;
    }
    const Vec3 u = (1.0 / len) * n;
    // dA/dx_k = 1/2 u x (x_{k+2} - x_{k+1}): half the opposite edge turned
    // in the triangle's plane, pointing away from it.
    for (int k = 0; k < 3; ++k)
    {
      const Vec3 e = foam.X[t[(k + 2) % 3]] - foam.X[t[(k + 1) % 3]];
      g[t[k]] += 0.5 * Cross(u, e);
    }
  }
  const std::vector<double> m = FoamVertexAreas(foam);
  for (std::size_t v = 0; v < g.size(); ++v)
  {
    g[v] = m[v] > 0.0 ? (1.0 / m[v]) * g[v] : Vec3{};
  }
  return g;
}

void BuildFoamConnectivity(const FoamSurface& foam, FoamConnectivity& c)
{
  const std::size_t nt = foam.Triangles.size();
  const std::size_t nv = foam.X.size();
  // Every triangle side as (low end, high end, corner = 3 t + k), ordered by
  // (low, high, corner): a counting sort by the low end (corners arrive in
  // ascending order), then each vertex's few sides by their high end: the
  // same result as sorting all 3 nt sides, 2.5 times faster (1000-bubble
  // packing), and the foam solver builds it three times a step.
  struct Key
  {
    std::size_t b, corner;
  };
  static thread_local std::vector<Key> keys;
  static thread_local std::vector<std::size_t> start;
  start.assign(nv + 1, 0);
  for (const Triangle& tri : foam.Triangles)
  {
    for (std::size_t k = 0; k < 3; ++k)
    {
      ++start[std::min(tri[k], tri[(k + 1) % 3]) + 1];
    }
  }
  for (std::size_t v = 0; v < nv; ++v)
  {
    start[v + 1] += start[v];
  }
  keys.resize(3 * nt);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t t = 0; t < nt; ++t)
    {
      for (std::size_t k = 0; k < 3; ++k)
      {
        const std::size_t u = foam.Triangles[t][k], w = foam.Triangles[t][(k + 1) % 3];
        keys[fill[std::min(u, w)]++] = { std::max(u, w), 3 * t + k };
      }
    }
  }
  c.Edges.clear();
  c.EdgeStart.clear();
  c.EdgeTriangles.clear();
  c.Edges.reserve(3 * nt / 2 + 1);
  c.EdgeStart.reserve(3 * nt / 2 + 2);
  c.EdgeTriangles.reserve(3 * nt);
  c.TriangleEdges.assign(nt, { 0, 0, 0 });
  for (std::size_t a = 0; a < nv; ++a)
  {
    // Insertion sort by the high end, stable: equal ends keep corner order.
    for (std::size_t i = start[a] + 1; i < start[a + 1]; ++i)
    {
      const Key key = keys[i];
      std::size_t j = i;
      for (; j > start[a] && keys[j - 1].b > key.b; --j)
      {
        keys[j] = keys[j - 1];
      }
      keys[j] = key;
    }
    for (std::size_t i = start[a]; i < start[a + 1]; ++i)
    {
      if (i == start[a] || keys[i].b != keys[i - 1].b)
      {
        c.Edges.push_back({ a, keys[i].b });
        c.EdgeStart.push_back(c.EdgeTriangles.size());
      }
      c.EdgeTriangles.push_back(keys[i].corner / 3);
      c.TriangleEdges[keys[i].corner / 3][keys[i].corner % 3] = c.Edges.size() - 1;
    }
  }
  c.EdgeStart.push_back(c.EdgeTriangles.size());

  const std::size_t ne = c.Edges.size();
  c.BorderEdge.assign(ne, 0);
  static thread_local std::vector<int> parent, filmOfRoot; // kept: no page faults each call
  parent.resize(nt);
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t e = 0; e < ne; ++e)
  {
    const std::size_t first = c.EdgeStart[e];
    const bool film = c.EdgeTriangleCount(e) == 2 &&
      SameFilm(foam.Regions[c.EdgeTriangles[first]], foam.Regions[c.EdgeTriangles[first + 1]]);
    c.BorderEdge[e] = film ? 0 : 1;
    if (film)
    {
      const int ra = FindRoot(parent, static_cast<int>(c.EdgeTriangles[first]));
      const int rb = FindRoot(parent, static_cast<int>(c.EdgeTriangles[first + 1]));
      parent[std::max(ra, rb)] = std::min(ra, rb);
    }
  }
  c.Film.assign(nt, -1);
  c.FilmCount = 0;
  filmOfRoot.assign(nt, -1);
  for (std::size_t t = 0; t < nt; ++t)
  {
    const int root = FindRoot(parent, static_cast<int>(t));
    if (filmOfRoot[root] < 0)
    {
      filmOfRoot[root] = c.FilmCount++;
    }
    c.Film[t] = filmOfRoot[root];
  }

  c.VertexStart.assign(nv + 1, 0);
  for (const Triangle& t : foam.Triangles)
  {
    for (std::size_t v : t)
    {
      ++c.VertexStart[v + 1];
    }
  }
  for (std::size_t v = 0; v < nv; ++v)
  {
    c.VertexStart[v + 1] += c.VertexStart[v];
  }
  c.VertexTriangles.assign(c.VertexStart[nv], 0);
  std::vector<std::size_t> fill(c.VertexStart.begin(), c.VertexStart.end() - 1);
  for (std::size_t t = 0; t < nt; ++t)
  {
    for (std::size_t v : foam.Triangles[t])
    {
      c.VertexTriangles[fill[v]++] = t;
    }
  }

  c.BorderDegree.assign(nv, 0);
  for (std::size_t e = 0; e < ne; ++e)
  {
    if (c.BorderEdge[e])
    {
      ++c.BorderDegree[c.Edges[e][0]];
      ++c.BorderDegree[c.Edges[e][1]];
    }
  }
  c.JunctionDegree.assign(nv, 0);
  std::vector<int> films;
  for (std::size_t v = 0; v < nv; ++v)
  {
    films.clear();
    for (std::size_t i = c.VertexStart[v]; i < c.VertexStart[v + 1]; ++i)
    {
      films.push_back(c.Film[c.VertexTriangles[i]]);
    }
    std::sort(films.begin(), films.end());
    c.JunctionDegree[v] = static_cast<int>(std::unique(films.begin(), films.end()) - films.begin());
  }
}

bool ValidateFoam(const FoamSurface& foam, std::string& error, bool checkCrossings)
{
  std::ostringstream msg;
  const std::size_t nv = foam.X.size();
  const std::size_t nt = foam.Triangles.size();
  if (nt == 0)
  {
    error = "the foam has no triangles: give closed films (a cell array 'Regions' of two components) or seed one "
            "with Foam Seed (Dimension 3)";
    return false;
  }
  if (foam.Regions.size() != nt)
  {
    msg << "the foam has " << nt << " triangles but " << foam.Regions.size()
        << " Regions pairs: give one pair (the bubbles on either side) per triangle";
    error = msg.str();
    return false;
  }
  if (!foam.V.empty() && foam.V.size() != nv)
  {
    msg << "the foam has " << nv << " points but " << foam.V.size() << " velocities: give one per point or none";
    error = msg.str();
    return false;
  }
  if (!foam.H.empty() && foam.H.size() != nv)
  {
    msg << "the foam has " << nv << " points but " << foam.H.size()
        << " film thicknesses: give one per point or none";
    error = msg.str();
    return false;
  }
  for (std::size_t v = 0; v < foam.H.size(); ++v)
  {
    if (!(foam.H[v] >= 0.0) || !std::isfinite(foam.H[v]))
    {
      msg << "the film thickness of point " << v << " is " << foam.H[v]
          << "; thicknesses must be finite numbers of nanometres, 0 or more";
      error = msg.str();
      return false;
    }
  }
  for (std::size_t v = 0; v < nv; ++v)
  {
    if (!Finite(foam.X[v]) || (!foam.V.empty() && !Finite(foam.V[v])))
    {
      msg << "point " << v << " has a NaN or infinite coordinate or velocity: fix the input";
      error = msg.str();
      return false;
    }
  }
  std::vector<char> used(nv, 0);
  double scale2 = 0.0;
  for (std::size_t t = 0; t < nt; ++t)
  {
    const Triangle& tri = foam.Triangles[t];
    for (std::size_t v : tri)
    {
      if (v >= nv)
      {
        msg << "triangle " << t << " uses point " << v << " of " << nv << ": fix the connectivity";
        error = msg.str();
        return false;
      }
      used[v] = 1;
    }
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
    {
      msg << "triangle " << t << " repeats a corner: remove collapsed triangles";
      error = msg.str();
      return false;
    }
    const RegionPair& r = foam.Regions[t];
    if (r[0] < -1 || r[1] < -1 || r[0] == r[1])
    {
      msg << "triangle " << t << " has Regions (" << r[0] << ", " << r[1]
          << "): the two sides must be different bubbles (ids from 0) or -1 for the outside";
      error = msg.str();
      return false;
    }
    for (int k = 0; k < 3; ++k)
    {
      const Vec3 e = foam.X[tri[(k + 1) % 3]] - foam.X[tri[k]];
      scale2 = std::max(scale2, Dot(e, e));
    }
  }
  for (std::size_t t = 0; t < nt; ++t)
  {
    const double a2 = Dot(TriangleCross(foam, foam.Triangles[t]), TriangleCross(foam, foam.Triangles[t]));
    if (!(a2 > 1e-28 * scale2 * scale2))
    {
      msg << "triangle " << t << " has zero area (collinear corners): remesh the input or drop it";
      error = msg.str();
      return false;
    }
  }
  for (std::size_t v = 0; v < nv; ++v)
  {
    if (!used[v])
    {
      msg << "point " << v << " is used by no triangle: remove unused points (Clean)";
      error = msg.str();
      return false;
    }
  }
  const int n = FoamBubbleCount(foam);
  std::vector<char> present(n, 0);
  for (const RegionPair& r : foam.Regions)
  {
    for (int b : r)
    {
      if (b >= 0)
      {
        present[b] = 1;
      }
    }
  }
  for (int b = 0; b < n; ++b)
  {
    if (!present[b])
    {
      msg << "bubble " << b << " bounds no triangle (the largest id is " << n - 1
          << "): number the bubbles 0 .. n - 1 without gaps";
      error = msg.str();
      return false;
    }
  }
  FoamConnectivity c;
  BuildFoamConnectivity(foam, c);
  std::vector<std::pair<int, int>> balance;
  for (std::size_t e = 0; e < c.Edges.size(); ++e)
  {
    balance.clear();
    for (std::size_t i = c.EdgeStart[e]; i < c.EdgeStart[e + 1]; ++i)
    {
      const std::size_t t = c.EdgeTriangles[i];
      const Triangle& tri = foam.Triangles[t];
      int s = 0;
      for (int k = 0; k < 3; ++k)
      {
        if (tri[k] == c.Edges[e][0] && tri[(k + 1) % 3] == c.Edges[e][1])
        {
          s = 1;
        }
        else if (tri[k] == c.Edges[e][1] && tri[(k + 1) % 3] == c.Edges[e][0])
        {
          s = -1;
        }
      }
      // Facing out of Regions[0] the triangle walks the edge s times, out of
      // Regions[1] -s times: a closed oriented boundary balances to zero.
      balance.push_back({ foam.Regions[t][0], s });
      balance.push_back({ foam.Regions[t][1], -s });
    }
    std::sort(balance.begin(), balance.end());
    for (std::size_t i = 0; i < balance.size();)
    {
      int sum = 0;
      std::size_t j = i;
      for (; j < balance.size() && balance[j].first == balance[i].first; ++j)
      {
        sum += balance[j].second;
      }
      if (sum != 0 && balance[i].first >= 0)
      {
        msg << "bubble " << balance[i].first << " is not closed or not consistently oriented at the edge between "
            << "points " << c.Edges[e][0] << " and " << c.Edges[e][1] << " (" << c.EdgeTriangleCount(e)
            << " triangles): every bubble's films must close up, each triangle's Regions naming the bubble its "
               "normal leaves first";
        error = msg.str();
        return false;
      }
      i = j;
    }
  }
  // Films that cross each other (two triangles sharing no corner, one's
  // edge through the other): no bubble can be told from its neighbour there.
  // (The copy only when asked: a merge of the 1000-bubble packing checks a
  // foam of 190k vertices without crossings.)
  SurfaceMesh sheets;
  if (checkCrossings)
  {
    sheets.X = foam.X;
    sheets.Triangles = foam.Triangles;
    sheets.Component.assign(nt, 0);
  }
  std::size_t first = 0, second = 0;
  if (checkCrossings && SurfaceSelfIntersects(sheets, &first, &second))
  {
    msg << "triangles " << first << " and " << second
        << " cross each other: films may meet only along shared edges (Plateau borders); move the bubbles "
           "apart or remesh the input";
    error = msg.str();
    return false;
  }
  const std::vector<double> volumes = FoamVolumes(foam);
  for (int b = 0; b < n; ++b)
  {
    if (!(volumes[b] > 0.0))
    {
      msg << "bubble " << b << " encloses volume " << volumes[b]
          << ": its triangles' Regions are probably swapped (the normal points from Regions[0] into Regions[1])";
      error = msg.str();
      return false;
    }
  }
  return true;
}

FoamSurface FoamFromSurface(const SurfaceMesh& mesh)
{
  FoamSurface foam;
  foam.X = mesh.X;
  foam.V = mesh.V;
  foam.Triangles = mesh.Triangles;
  foam.Regions.resize(mesh.Triangles.size());
  for (std::size_t t = 0; t < mesh.Triangles.size(); ++t)
  {
    foam.Regions[t] = { t < mesh.Component.size() ? mesh.Component[t] : 0, -1 };
  }
  return foam;
}

SurfaceMesh FoamBubbles(
  const FoamSurface& foam, std::vector<std::size_t>* sourceTriangle, std::vector<std::size_t>* sourceVertex)
{
  SurfaceMesh out;
  const int n = FoamBubbleCount(foam);
  std::vector<std::vector<std::size_t>> triangles(n);
  for (std::size_t t = 0; t < foam.Triangles.size(); ++t)
  {
    for (int r : foam.Regions[t])
    {
      if (r >= 0)
      {
        triangles[r].push_back(t);
      }
    }
  }
  if (sourceTriangle)
  {
    sourceTriangle->clear();
  }
  if (sourceVertex)
  {
    sourceVertex->clear();
  }
  std::vector<std::size_t> local(foam.X.size(), SIZE_MAX);
  for (int b = 0; b < n; ++b)
  {
    std::vector<std::size_t> touched;
    for (std::size_t t : triangles[b])
    {
      Triangle tri = foam.Triangles[t];
      if (foam.Regions[t][1] == b)
      {
        std::swap(tri[1], tri[2]); // face out of b
      }
      for (std::size_t& v : tri)
      {
        if (local[v] == SIZE_MAX)
        {
          local[v] = out.X.size();
          touched.push_back(v);
          out.X.push_back(foam.X[v]);
          out.V.push_back(foam.V.empty() ? Vec3{} : foam.V[v]);
          if (sourceVertex)
          {
            sourceVertex->push_back(v);
          }
        }
        v = local[v];
      }
      out.Triangles.push_back(tri);
      out.Component.push_back(b);
      if (sourceTriangle)
      {
        sourceTriangle->push_back(t);
      }
    }
    for (std::size_t v : touched)
    {
      local[v] = SIZE_MAX;
    }
  }
  return out;
}

} // namespace bubbleflow
