/**
 * @file FoamSurfaceLabels.cxx
 * @brief ExtractLabelSurface: multi-label surface nets (the voxel faces
 * between different labels as quads, constrained Taubin smoothing, the
 * unfolding that keeps every triangle facing its voxel face, the split of
 * each quad along its shorter diagonal), and the quad and graph pieces
 * MakeBallFoam builds on (FoamSurfaceBuildInternal.h).
 */
#include "FoamSurfaceBuild.h"
#include "FoamSurfaceBuildInternal.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

namespace bubbleflow
{
namespace foam_build_detail
{
namespace
{
/// A smoothed triangle must keep at least this fraction of its voxel face's
/// doubled area projected onto the face's normal (else it is folding).
constexpr double MinimumFacing = 0.01;
/// Halving rounds before a triangle's vertices snap back to their corners.
constexpr int UnfoldHalvings = 30;
/// A grid corner without a vertex.
constexpr std::uint32_t NoVertex = std::numeric_limits<std::uint32_t>::max();

/// The grid, the label count and the options (CheckLabelVolume's first half).
bool CheckLabelGrid(const LabelVolume& labels, const LabelSurfaceOptions& options, std::string& error)
{
  const Grid3D& g = labels.Grid;
  if (g.nx < 1 || g.ny < 1 || g.nz < 1)
  {
    std::ostringstream msg;
    msg << "the label grid has no voxel (" << g.nx << " x " << g.ny << " x " << g.nz
        << "); give at least one voxel along each axis";
    error = msg.str();
    return false;
  }
  if (options.MaximumVoxels < 1)
  {
    error = "MaximumVoxels must be at least 1";
    return false;
  }
  // Checked factor by factor so the product cannot overflow.
  const std::size_t cap = options.MaximumVoxels;
  const std::size_t nx = std::size_t(g.nx), ny = std::size_t(g.ny), nz = std::size_t(g.nz);
  if (nx > cap || ny > cap / nx || nz > cap / (nx * ny))
  {
    std::ostringstream msg;
    msg << "the label grid " << g.nx << " x " << g.ny << " x " << g.nz << " has more than MaximumVoxels = " << cap
        << " voxels; resample the labels to a coarser grid";
    error = msg.str();
    return false;
  }
  if (labels.Labels.size() != g.Size())
  {
    std::ostringstream msg;
    msg << "the label volume has " << labels.Labels.size() << " labels for a " << g.nx << " x " << g.ny << " x "
        << g.nz << " grid (" << g.Size() << " voxels); give one label per voxel, x fastest";
    error = msg.str();
    return false;
  }
  for (int a = 0; a < 3; ++a)
  {
    if (!(std::isfinite(g.spacing[a]) && g.spacing[a] > 0.0))
    {
      std::ostringstream msg;
      msg << "the label grid's spacing along " << "xyz"[a] << " is " << g.spacing[a]
          << "; give a positive finite voxel size";
      error = msg.str();
      return false;
    }
    if (!std::isfinite(g.origin[a]))
    {
      std::ostringstream msg;
      msg << "the label grid's origin along " << "xyz"[a] << " is not finite; give a finite origin";
      error = msg.str();
      return false;
    }
  }
  if (options.SmoothingIterations < 0)
  {
    std::ostringstream msg;
    msg << "SmoothingIterations is " << options.SmoothingIterations << "; give 0 (the voxel faces) or more";
    error = msg.str();
    return false;
  }
  return true;
}

/// The labels themselves: -1 or a bubble id, at least one bubble, ids
/// 0 .. n - 1 without gaps (n returned in bubbleCount).
bool CheckLabelIds(const LabelVolume& labels, int& bubbleCount, std::string& error)
{
  int largest = -1;
  for (std::size_t v = 0; v < labels.Labels.size(); ++v)
  {
    const int l = labels.Labels[v];
    if (l < -1)
    {
      std::ostringstream msg;
      msg << "voxel " << v << " has label " << l << "; labels are -1 (outside) or a bubble id 0 .. n - 1";
      error = msg.str();
      return false;
    }
    largest = std::max(largest, l);
  }
  if (largest < 0)
  {
    error = "the label volume has no bubble voxel (every label is -1); label at least one voxel 0";
    return false;
  }
  // Gaps are refused rather than renumbered: bubble ids are the caller's
  // (target volumes and colours follow them), a silent shift would mislead.
  if (std::size_t(largest) >= labels.Labels.size())
  {
    std::ostringstream msg;
    msg << "label " << largest << " is not below the voxel count " << labels.Labels.size()
        << ", so some bubble id below it has no voxel; bubble ids must be 0 .. n - 1 without gaps: renumber the labels";
    error = msg.str();
    return false;
  }
  std::vector<char> present(std::size_t(largest) + 1, 0);
  for (const int l : labels.Labels)
    if (l >= 0)
      present[std::size_t(l)] = 1;
  for (int id = 0; id <= largest; ++id)
    if (!present[std::size_t(id)])
    {
      std::ostringstream msg;
      msg << "label " << id << " has no voxel but label " << largest
          << " does; bubble ids must be 0 .. n - 1 without gaps: renumber the labels";
      error = msg.str();
      return false;
    }
  bubbleCount = largest + 1;
  return true;
}

bool CheckLabelVolume(const LabelVolume& labels, const LabelSurfaceOptions& options, int& bubbleCount,
  std::string& error)
{
  return CheckLabelGrid(labels, options, error) && CheckLabelIds(labels, bubbleCount, error);
}

/// The labels (-1 beyond the grid) and the numbering of the grid corners:
/// corner (I, J, K) is the centre of the 2 x 2 x 2 block of voxels from
/// (I - 1, J - 1, K - 1) to (I, J, K).
struct CornerGrid
{
  const LabelVolume& Volume;
  long long n[3], cn[3];

  explicit CornerGrid(const LabelVolume& volume)
    : Volume(volume)
    , n{ volume.Grid.nx, volume.Grid.ny, volume.Grid.nz }
    , cn{ n[0] + 1, n[1] + 1, n[2] + 1 }
  {
  }
  int Label(long long i, long long j, long long k) const
  {
    if (i < 0 || j < 0 || k < 0 || i >= n[0] || j >= n[1] || k >= n[2])
      return -1;
    return Volume.Labels[std::size_t((k * n[1] + j) * n[0] + i)];
  }
  std::size_t CornerIndex(long long I, long long J, long long K) const
  {
    return std::size_t((K * cn[1] + J) * cn[0] + I);
  }
};

/// One vertex per grid corner whose eight voxels differ, numbered in corner
/// order, at the corner; returns each corner's vertex (NoVertex elsewhere).
std::vector<std::uint32_t> BuildCornerVertices(const CornerGrid& grid, QuadMesh& m)
{
  const Grid3D& g = grid.Volume.Grid;
  const long long* cn = grid.cn;
  // A corner is a vertex when its eight voxels differ; then some face of the
  // 2 x 2 x 2 block differs and every such face has the corner on it.
  std::vector<std::uint32_t> vertexOf(std::size_t(cn[0] * cn[1] * cn[2]), NoVertex);
  m.X.clear();
  for (long long K = 0; K < cn[2]; ++K)
    for (long long J = 0; J < cn[1]; ++J)
      for (long long I = 0; I < cn[0]; ++I)
      {
        const int first = grid.Label(I - 1, J - 1, K - 1);
        bool differs = false;
        for (int c = 1; c < 8 && !differs; ++c)
          differs = grid.Label(I - 1 + (c & 1), J - 1 + ((c >> 1) & 1), K - 1 + ((c >> 2) & 1)) != first;
        if (!differs)
          continue;
        vertexOf[grid.CornerIndex(I, J, K)] = std::uint32_t(m.X.size());
        m.X.push_back({ g.origin[0] + (double(I) - 0.5) * g.spacing[0], g.origin[1] + (double(J) - 0.5) * g.spacing[1],
          g.origin[2] + (double(K) - 0.5) * g.spacing[2] });
      }
  m.Corner = m.X;
  for (int a = 0; a < 3; ++a)
  {
    m.Half[a] = 0.5 * g.spacing[a];
    m.FaceArea[a] = g.spacing[(a + 1) % 3] * g.spacing[(a + 2) % 3];
  }
  return vertexOf;
}

/// The voxel faces between different labels as quads on the corner
/// vertices, oriented and with their Regions and voxel face normals.
void BuildFaceQuads(const CornerGrid& grid, const std::vector<std::uint32_t>& vertexOf, QuadMesh& m)
{
  const long long* n = grid.n;
  m.Quads.clear();
  m.Regions.clear();
  m.FaceNormal.clear();
  // Faces normal to axis a between voxel q and q + e_a, q_a from -1 (the
  // outside layer) to n_a - 1. With (u, v) = (a + 1, a + 2) mod 3, e_u x e_v
  // = e_a, so the corners in (u, v) order (0,0) (1,0) (1,1) (0,1) face +a.
  for (int a = 0; a < 3; ++a)
  {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    long long lo[3] = { 0, 0, 0 }, hi[3] = { n[0], n[1], n[2] };
    lo[a] = -1;
    hi[a] = n[a];
    Vec3 axis{};
    SetComponent(axis, a, 1.0);
    long long q[3];
    for (q[2] = lo[2]; q[2] < hi[2]; ++q[2])
      for (q[1] = lo[1]; q[1] < hi[1]; ++q[1])
        for (q[0] = lo[0]; q[0] < hi[0]; ++q[0])
        {
          const int lp = grid.Label(q[0], q[1], q[2]);
          long long r[3] = { q[0], q[1], q[2] };
          ++r[a];
          const int lq = grid.Label(r[0], r[1], r[2]);
          if (lp == lq)
            continue;
          Quad quad;
          for (int c = 0; c < 4; ++c)
          {
            long long C[3] = { q[0], q[1], q[2] };
            C[a] += 1;
            C[u] += (c == 1 || c == 2) ? 1 : 0;
            C[v] += (c >= 2) ? 1 : 0;
            quad[std::size_t(c)] = vertexOf[grid.CornerIndex(C[0], C[1], C[2])];
          }
          // Outer films face out of their bubble, walls from the smaller id.
          const int source = lp == -1 ? lq : (lq == -1 ? lp : std::min(lp, lq));
          if (source == lp)
          {
            m.Quads.push_back(quad);
            m.Regions.push_back({ lp, lq });
            m.FaceNormal.push_back(axis);
          }
          else
          {
            m.Quads.push_back({ quad[0], quad[3], quad[2], quad[1] });
            m.Regions.push_back({ lq, lp });
            m.FaceNormal.push_back(-1.0 * axis);
          }
        }
  }
}

/// The voxel faces between different labels as quads, one vertex per grid
/// corner they touch, numbered in corner order.
void BuildQuads(const LabelVolume& labels, QuadMesh& m)
{
  const CornerGrid grid(labels);
  const std::vector<std::uint32_t> vertexOf = BuildCornerVertices(grid, m);
  BuildFaceQuads(grid, vertexOf, m);
}

} // namespace

/// Unique edges of the faces (quads or triangles), which of them are
/// borders (not exactly two faces with one Regions pair: FoamSurface.h's
/// rule; a quad's diagonal never is one), and every vertex's neighbours.
template <std::size_t N>
void BuildFilmGraph(const std::vector<std::array<std::size_t, N>>& faces, const std::vector<RegionPair>& regions,
  std::size_t nv, FilmGraph& graph)
{
  struct HalfEdge
  {
    std::size_t A, B, F;
  };
  std::vector<HalfEdge> halves;
  halves.reserve(N * faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (std::size_t k = 0; k < N; ++k)
    {
      const std::size_t a = faces[f][k], b = faces[f][(k + 1) % N];
      halves.push_back({ std::min(a, b), std::max(a, b), f });
    }
  std::sort(halves.begin(), halves.end(),
    [](const HalfEdge& l, const HalfEdge& r) { return l.A != r.A ? l.A < r.A : (l.B != r.B ? l.B < r.B : l.F < r.F); });

  std::vector<std::array<std::size_t, 2>> edges;
  std::vector<char> border;
  for (std::size_t s = 0; s < halves.size();)
  {
    std::size_t e = s + 1;
    while (e < halves.size() && halves[e].A == halves[s].A && halves[e].B == halves[s].B)
      ++e;
    const bool film = e - s == 2 && regions[halves[s].F] == regions[halves[s + 1].F];
    edges.push_back({ halves[s].A, halves[s].B });
    border.push_back(film ? 0 : 1);
    s = e;
  }

  graph.NeighbourStart.assign(nv + 1, 0);
  graph.BorderDegree.assign(nv, 0);
  graph.BorderNeighbours.assign(nv, { 0, 0 });
  for (const auto& e : edges)
  {
    ++graph.NeighbourStart[e[0] + 1];
    ++graph.NeighbourStart[e[1] + 1];
  }
  for (std::size_t v = 0; v < nv; ++v)
    graph.NeighbourStart[v + 1] += graph.NeighbourStart[v];
  graph.Neighbours.assign(graph.NeighbourStart[nv], 0);
  std::vector<std::size_t> fill(graph.NeighbourStart.begin(), graph.NeighbourStart.end() - 1);
  for (std::size_t i = 0; i < edges.size(); ++i)
  {
    const std::size_t a = edges[i][0], b = edges[i][1];
    graph.Neighbours[fill[a]++] = b;
    graph.Neighbours[fill[b]++] = a;
    if (border[i])
    {
      for (const auto& [v, w] : { std::array<std::size_t, 2>{ a, b }, std::array<std::size_t, 2>{ b, a } })
      {
        if (graph.BorderDegree[v] < 2)
          graph.BorderNeighbours[v][std::size_t(graph.BorderDegree[v])] = w;
        ++graph.BorderDegree[v];
      }
    }
  }
}

template void BuildFilmGraph<3>(const std::vector<std::array<std::size_t, 3>>& faces,
  const std::vector<RegionPair>& regions, std::size_t nv, FilmGraph& graph);
template void BuildFilmGraph<4>(const std::vector<std::array<std::size_t, 4>>& faces,
  const std::vector<RegionPair>& regions, std::size_t nv, FilmGraph& graph);

/// Where the constrained smoothing pulls vertex v: the mean of its
/// neighbours in a film, of its two border neighbours on a border; a corner
/// (or a vertex without neighbours) stays.
bool SmoothingTarget(const std::vector<Vec3>& X, const FilmGraph& graph, std::size_t v, Vec3& target)
{
  const int degree = graph.BorderDegree[v];
  if (degree == 2)
  {
    target = 0.5 * (X[graph.BorderNeighbours[v][0]] + X[graph.BorderNeighbours[v][1]]);
    return true;
  }
  if (degree != 0)
    return false;
  const std::size_t b = graph.NeighbourStart[v], e = graph.NeighbourStart[v + 1];
  if (b == e)
    return false;
  Vec3 sum{};
  for (std::size_t i = b; i < e; ++i)
    sum += X[graph.Neighbours[i]];
  target = (1.0 / double(e - b)) * sum;
  return true;
}

namespace
{
/// voxel of its corner along every axis.
void SmoothingPass(QuadMesh& m, const FilmGraph& graph, double factor, std::vector<Vec3>& next)
{
  next = m.X;
  for (std::size_t v = 0; v < m.X.size(); ++v)
  {
    Vec3 target;
    if (!SmoothingTarget(m.X, graph, v, target))
      continue;
    Vec3 x = m.X[v] + factor * (target - m.X[v]);
    for (int a = 0; a < 3; ++a)
    {
      const double c = Component(m.Corner[v], a);
      SetComponent(x, a, std::clamp(Component(x, a), c - m.Half[a], c + m.Half[a]));
    }
    next[v] = x;
  }
  m.X.swap(next);
}

/// The two triangles of quad q along its shorter diagonal.
std::array<Triangle, 2> SplitQuad(const std::vector<Vec3>& X, const Quad& q)
{
  if (Length2(X[q[0]] - X[q[2]]) <= Length2(X[q[1]] - X[q[3]]))
    return { Triangle{ q[0], q[1], q[2] }, Triangle{ q[0], q[2], q[3] } };
  return { Triangle{ q[0], q[1], q[3] }, Triangle{ q[1], q[2], q[3] } };
}

int FaceAxis(Vec3 faceNormal) { return faceNormal.x != 0.0 ? 0 : (faceNormal.y != 0.0 ? 1 : 2); }

/// Pulls the vertices of folding or flat triangles back toward their grid
/// corners (halfway per round, then all the way) until every triangle faces
/// the way its voxel face does. At the corners every triangle is half a
/// voxel face, so this ends.
void UnfoldToCorners(QuadMesh& m)
{
  std::vector<char> bad(m.X.size(), 0);
  for (int round = 0;; ++round)
  {
    std::fill(bad.begin(), bad.end(), 0);
    bool any = false;
    for (std::size_t q = 0; q < m.Quads.size(); ++q)
    {
      const double minimum = MinimumFacing * m.FaceArea[FaceAxis(m.FaceNormal[q])];
      for (const Triangle& t : SplitQuad(m.X, m.Quads[q]))
        if (!(Dot(TriangleNormal(m.X, t), m.FaceNormal[q]) > minimum))
        {
          for (const std::size_t v : t)
            bad[v] = 1;
          any = true;
        }
    }
    if (!any)
      return;
    for (std::size_t v = 0; v < m.X.size(); ++v)
      if (bad[v])
        m.X[v] = round < UnfoldHalvings ? 0.5 * (m.X[v] + m.Corner[v]) : m.Corner[v];
  }
}

void SmoothQuads(QuadMesh& m, int iterations)
{
  if (iterations <= 0)
    return;
  FilmGraph graph;
  BuildFilmGraph(m.Quads, m.Regions, m.X.size(), graph);
  std::vector<Vec3> next;
  for (int i = 0; i < iterations; ++i)
  {
    SmoothingPass(m, graph, SmoothingLambda, next);
    SmoothingPass(m, graph, SmoothingMu, next);
  }
  UnfoldToCorners(m);
}

} // namespace

void Triangulate(const QuadMesh& m, FoamSurface& out)
{
  out.X = m.X;
  out.V.clear();
  out.Triangles.clear();
  out.Regions.clear();
  out.Triangles.reserve(2 * m.Quads.size());
  out.Regions.reserve(2 * m.Quads.size());
  for (std::size_t q = 0; q < m.Quads.size(); ++q)
    for (const Triangle& t : SplitQuad(m.X, m.Quads[q]))
    {
      out.Triangles.push_back(t);
      out.Regions.push_back(m.Regions[q]);
    }
}

/// The extraction proper, on a checked volume.
void ExtractQuads(const LabelVolume& labels, int smoothingIterations, QuadMesh& m)
{
  BuildQuads(labels, m);
  SmoothQuads(m, smoothingIterations);
}

bool SelfCheck(const FoamSurface& out, const char* who, std::string& error)
{
  std::string why;
  if (ValidateFoam(out, why))
    return true;
  error = std::string(who) + " built a foam that fails ValidateFoam (" + why +
    "); this is a bug in BubbleFlow, please report it with the input";
  return false;
}

} // namespace foam_build_detail

bool ExtractLabelSurface(const LabelVolume& labels, FoamSurface& out, std::string& error,
  const LabelSurfaceOptions& options)
{
  using namespace foam_build_detail;
  int bubbles = 0;
  if (!CheckLabelVolume(labels, options, bubbles, error))
    return false;
  QuadMesh m;
  ExtractQuads(labels, options.SmoothingIterations, m);
  FoamSurface foam;
  Triangulate(m, foam);
  if (!SelfCheck(foam, "ExtractLabelSurface", error))
    return false;
  out = std::move(foam);
  return true;
}

} // namespace bubbleflow
