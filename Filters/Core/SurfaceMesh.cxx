/**
 * @file SurfaceMesh.cxx
 * @brief Geometry, the icosphere and the corner table of closed triangle
 * surfaces (SurfaceMesh.h). The input checks are in SurfaceChecks.cxx.
 */
#include "SurfaceMesh.h"

#include <algorithm>
#include <map>
#include <utility>

namespace bubbleflow
{

int ComponentCount(const SurfaceMesh& mesh)
{
  int count = 0;
  for (int c : mesh.Component)
  {
    count = std::max(count, c + 1);
  }
  return mesh.Triangles.empty() ? 0 : std::max(count, 1);
}

namespace
{
inline int ComponentOf(const SurfaceMesh& mesh, std::size_t f)
{
  return f < mesh.Component.size() ? std::max(mesh.Component[f], 0) : 0;
}
} // namespace

std::vector<double> ComponentVolumes(const SurfaceMesh& mesh)
{
  const int nc = ComponentCount(mesh);
  std::vector<double> volume(nc, 0.0);
  // One origin per component: products of coordinates far from the origin
  // would let rounding noise pass for volume.
  std::vector<Vec3> origin(nc);
  std::vector<char> haveOrigin(nc, 0);
  for (std::size_t f = 0; f < mesh.Triangles.size(); ++f)
  {
    const int c = ComponentOf(mesh, f);
    const Triangle& t = mesh.Triangles[f];
    if (!haveOrigin[c])
    {
      origin[c] = mesh.X[t[0]];
      haveOrigin[c] = 1;
    }
    const Vec3 a = mesh.X[t[0]] - origin[c];
    const Vec3 b = mesh.X[t[1]] - origin[c];
    const Vec3 d = mesh.X[t[2]] - origin[c];
    volume[c] += Dot(a, Cross(b, d));
  }
  for (double& v : volume)
  {
    v /= 6.0;
  }
  return volume;
}

double SurfaceArea(const SurfaceMesh& mesh)
{
  double area = 0.0;
  for (const Triangle& t : mesh.Triangles)
  {
    area += 0.5 * Norm(Cross(mesh.X[t[1]] - mesh.X[t[0]], mesh.X[t[2]] - mesh.X[t[0]]));
  }
  return area;
}

std::vector<double> VertexAreas(const SurfaceMesh& mesh)
{
  std::vector<double> m(mesh.X.size(), 0.0);
  for (const Triangle& t : mesh.Triangles)
  {
    const double a = Norm(Cross(mesh.X[t[1]] - mesh.X[t[0]], mesh.X[t[2]] - mesh.X[t[0]])) / 6.0;
    for (std::size_t v : t)
    {
      m[v] += a;
    }
  }
  return m;
}

std::vector<Vec3> VertexNormals(const SurfaceMesh& mesh)
{
  std::vector<Vec3> n(mesh.X.size());
  for (const Triangle& t : mesh.Triangles)
  {
    const Vec3 c = Cross(mesh.X[t[1]] - mesh.X[t[0]], mesh.X[t[2]] - mesh.X[t[0]]);
    for (std::size_t v : t)
    {
      n[v] += c;
    }
  }
  for (Vec3& v : n)
  {
    const double len = Norm(v);
    v = len > 0.0 ? (1.0 / len) * v : Vec3{};
  }
  return n;
}

std::vector<Vec3> MeanCurvatureNormals(const SurfaceMesh& mesh)
{
  // dArea/dx_a of triangle (a, b, c) is (1/2) N x (c - b) with N its unit
  // normal: summed over the triangles, the cotangent formula.
  std::vector<Vec3> g(mesh.X.size());
  for (const Triangle& t : mesh.Triangles)
  {
    const Vec3 c = Cross(mesh.X[t[1]] - mesh.X[t[0]], mesh.X[t[2]] - mesh.X[t[0]]);
    const double len = Norm(c);
    if (!(len > 0.0))
    {
      continue;
    }
    const Vec3 nrm = (0.5 / len) * c;
    for (int k = 0; k < 3; ++k)
    {
      g[t[k]] += Cross(nrm, mesh.X[t[(k + 2) % 3]] - mesh.X[t[(k + 1) % 3]]);
    }
  }
  const std::vector<double> m = VertexAreas(mesh);
  for (std::size_t i = 0; i < g.size(); ++i)
  {
    g[i] = m[i] > 0.0 ? (1.0 / m[i]) * g[i] : Vec3{};
  }
  return g;
}

double MeanEdgeLength(const SurfaceMesh& mesh)
{
  // Each interior edge is seen from both sides: the mean over halfedges is
  // the mean over edges of a closed surface.
  double total = 0.0;
  for (const Triangle& t : mesh.Triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      total += Norm(mesh.X[t[(k + 1) % 3]] - mesh.X[t[k]]);
    }
  }
  return mesh.Triangles.empty() ? 0.0 : total / (3.0 * static_cast<double>(mesh.Triangles.size()));
}

SurfaceMesh MakeIcosphere(Vec3 center, double radius, int frequency, int component)
{
  const int n = std::max(frequency, 1);
  const double p = 0.5 * (1.0 + std::sqrt(5.0));
  const Vec3 ico[12] = { { -1, p, 0 }, { 1, p, 0 }, { -1, -p, 0 }, { 1, -p, 0 }, { 0, -1, p }, { 0, 1, p },
    { 0, -1, -p }, { 0, 1, -p }, { p, 0, -1 }, { p, 0, 1 }, { -p, 0, -1 }, { -p, 0, 1 } };
  const int faces[20][3] = { { 0, 11, 5 }, { 0, 5, 1 }, { 0, 1, 7 }, { 0, 7, 10 }, { 0, 10, 11 }, { 1, 5, 9 },
    { 5, 11, 4 }, { 11, 10, 2 }, { 10, 7, 6 }, { 7, 1, 8 }, { 3, 9, 4 }, { 3, 4, 2 }, { 3, 2, 6 }, { 3, 6, 8 },
    { 3, 8, 9 }, { 4, 9, 5 }, { 2, 4, 11 }, { 6, 2, 10 }, { 8, 6, 7 }, { 9, 8, 1 } };
  SurfaceMesh mesh;
  auto addPoint = [&](Vec3 q) {
    mesh.X.push_back(center + (radius / Norm(q)) * q);
    return mesh.X.size() - 1;
  };
  for (const Vec3& q : ico)
  {
    addPoint(q);
  }
  // The n - 1 points inside each icosahedron edge, stored from its lower
  // corner, shared by the edge's two faces.
  std::map<std::pair<int, int>, std::vector<std::size_t>> edgePoints;
  auto edgePoint = [&](int u, int v, int k) {
    const bool forward = u < v;
    const std::pair<int, int> key = forward ? std::make_pair(u, v) : std::make_pair(v, u);
    std::vector<std::size_t>& ids = edgePoints[key];
    if (ids.empty())
    {
      for (int s = 1; s < n; ++s)
      {
        const double w = static_cast<double>(s) / n;
        ids.push_back(addPoint((1.0 - w) * ico[key.first] + w * ico[key.second]));
      }
    }
    return ids[(forward ? k : n - k) - 1];
  };
  std::vector<std::size_t> grid;
  for (const auto& f : faces)
  {
    const int a = f[0], b = f[1], c = f[2];
    // Grid point (i, j): weights (n - i - j, i, j) / n on (a, b, c).
    grid.assign(static_cast<std::size_t>(n + 1) * (n + 1), 0);
    auto id = [&](int i, int j) -> std::size_t& { return grid[static_cast<std::size_t>(i) * (n + 1) + j]; };
    for (int i = 0; i <= n; ++i)
    {
      for (int j = 0; i + j <= n; ++j)
      {
        std::size_t v;
        if (i == 0 && j == 0)
          v = a;
        else if (i == n)
          v = b;
        else if (j == n)
          v = c;
        else if (j == 0)
          v = edgePoint(a, b, i);
        else if (i == 0)
          v = edgePoint(a, c, j);
        else if (i + j == n)
          v = edgePoint(b, c, j);
        else
        {
          const double wa = static_cast<double>(n - i - j) / n, wb = static_cast<double>(i) / n;
          const double wc = static_cast<double>(j) / n;
          v = addPoint(wa * ico[a] + wb * ico[b] + wc * ico[c]);
        }
        id(i, j) = v;
      }
    }
    for (int i = 0; i < n; ++i)
    {
      for (int j = 0; i + j < n; ++j)
      {
        mesh.Triangles.push_back({ id(i, j), id(i + 1, j), id(i, j + 1) });
        if (i + j < n - 1)
        {
          mesh.Triangles.push_back({ id(i + 1, j), id(i + 1, j + 1), id(i, j + 1) });
        }
      }
    }
  }
  mesh.V.assign(mesh.X.size(), Vec3{});
  mesh.Component.assign(mesh.Triangles.size(), component);
  return mesh;
}

int IcosphereFrequencyForEdgeLength(double radius, double edgeLength)
{
  // 20 n^2 near-equilateral triangles of side L cover 4 pi R^2, and the
  // mean edge of the projected grid is a few percent below that side.
  if (!(radius > 0.0) || !(edgeLength > 0.0) || !std::isfinite(radius / edgeLength))
  {
    return 1;
  }
  const double n = 1.18 * radius / edgeLength;
  return static_cast<int>(std::clamp(std::round(n), 1.0, 1e5));
}

void AppendSurface(SurfaceMesh& mesh, const SurfaceMesh& other)
{
  const std::size_t offset = mesh.X.size();
  const int components = ComponentCount(mesh);
  mesh.V.resize(offset, Vec3{});
  mesh.X.insert(mesh.X.end(), other.X.begin(), other.X.end());
  if (other.V.size() == other.X.size())
  {
    mesh.V.insert(mesh.V.end(), other.V.begin(), other.V.end());
  }
  else
  {
    mesh.V.resize(mesh.X.size(), Vec3{});
  }
  mesh.Component.resize(mesh.Triangles.size(), 0);
  for (std::size_t f = 0; f < other.Triangles.size(); ++f)
  {
    const Triangle& t = other.Triangles[f];
    mesh.Triangles.push_back({ t[0] + offset, t[1] + offset, t[2] + offset });
    mesh.Component.push_back(components + ComponentOf(other, f));
  }
}

namespace
{
/// Sets each vertex's halfedge and checks that its triangles form one fan
/// (else two sheets touch at it). start/bucket: halfedges by origin.
bool CheckFans(const SurfaceMesh& mesh, HalfedgeTopology& topology, const std::vector<std::size_t>& start,
  const std::vector<std::size_t>& bucket, std::string& error)
{
  const std::size_t nv = mesh.X.size();
  for (std::size_t v = 0; v < nv; ++v)
  {
    const std::size_t valence = start[v + 1] - start[v];
    if (valence == 0)
    {
      error = "point " + std::to_string(v) + " is used by no triangle; remove it (CleanSurface does)";
      return false;
    }
    const std::size_t h0 = bucket[start[v]];
    topology.VertexHalfedge[v] = h0;
    // Walk the fan: it must reach every triangle at v (else two sheets touch).
    std::size_t h = h0, steps = 0;
    do
    {
      h = topology.Opposite[PrevHalfedge(h)];
      ++steps;
    } while (h != h0 && steps <= valence);
    if (steps != valence)
    {
      error = "the surface is non-manifold at point " + std::to_string(v) +
        ": its triangles form more than one fan (surfaces touching at a point); separate them";
      return false;
    }
  }
  return true;
}
} // namespace

bool BuildHalfedgeTopology(const SurfaceMesh& mesh, HalfedgeTopology& topology, std::string& error)
{
  const std::size_t nv = mesh.X.size();
  const std::size_t nh = 3 * mesh.Triangles.size();
  const std::size_t none = static_cast<std::size_t>(-1);
  // Halfedges bucketed by origin (counting sort): the opposite of a -> b is
  // found among the few halfedges leaving b.
  std::vector<std::size_t> start(nv + 1, 0), bucket(nh);
  for (std::size_t h = 0; h < nh; ++h)
  {
    const std::size_t a = HalfedgeOrigin(mesh, h);
    if (a >= nv)
    {
      error = "triangle " + std::to_string(h / 3) + " refers to point " + std::to_string(a) + ", but there are only " +
        std::to_string(nv) + " points";
      return false;
    }
    ++start[a + 1];
  }
  for (std::size_t v = 0; v < nv; ++v)
  {
    start[v + 1] += start[v];
  }
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t h = 0; h < nh; ++h)
    {
      bucket[fill[HalfedgeOrigin(mesh, h)]++] = h;
    }
  }
  topology.Opposite.assign(nh, none);
  topology.VertexHalfedge.assign(nv, none);
  std::size_t open = 0, shared = 0;
  for (std::size_t h = 0; h < nh; ++h)
  {
    const std::size_t a = HalfedgeOrigin(mesh, h), b = HalfedgeTarget(mesh, h);
    std::size_t match = none, matches = 0, same = 0;
    for (std::size_t s = start[b]; s < start[b + 1]; ++s)
    {
      if (HalfedgeTarget(mesh, bucket[s]) == a)
      {
        match = bucket[s];
        ++matches;
      }
    }
    for (std::size_t s = start[a]; s < start[a + 1]; ++s)
    {
      same += HalfedgeTarget(mesh, bucket[s]) == b ? 1 : 0;
    }
    if (matches == 0)
    {
      ++open;
    }
    else if (matches > 1 || same > 1)
    {
      ++shared;
    }
    topology.Opposite[h] = match;
  }
  if (open > 0)
  {
    error = "the surface is open or inconsistently oriented: " + std::to_string(open) +
      " halfedges have no opposite (holes, or neighbours facing the other way); close the holes or run "
      "CleanSurface";
    return false;
  }
  if (shared > 0)
  {
    error = "the surface is non-manifold: " + std::to_string(shared) +
      " halfedges are shared by more than two triangles; give separate closed surfaces";
    return false;
  }
  return CheckFans(mesh, topology, start, bucket, error);
}

} // namespace bubbleflow
