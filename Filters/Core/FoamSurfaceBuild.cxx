/**
 * @file FoamSurfaceBuild.cxx
 * @brief ExtractLabelSurface (multi-label surface nets) and MakeBallFoam (the
 * power diagram of balls, labelled on a grid, its voxel topology repaired,
 * extracted, then projected onto its spheres and radical planes).
 *
 * Both work on quads until the vertices are placed: a quad is the face
 * between two voxel centres' corners, so its edges are grid edges and every
 * Plateau border runs along quad edges; the diagonal that splits a quad into
 * two triangles is chosen last, when the positions are known. The ball foam
 * then works on triangles (sliver collapses, tangential passes).
 */
#include "FoamSurfaceBuild.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

namespace bubbleflow
{
namespace
{
/// Taubin's pair (lambda > 0 shrinks toward the neighbours' mean, mu < 0
/// undoes the shrinkage of the smooth part): plain averaging would shrink
/// a voxel sphere by about a voxel in ten passes and a lone voxel to a point.
constexpr double SmoothingLambda = 0.5;
constexpr double SmoothingMu = -0.53;
/// A smoothed triangle must keep at least this fraction of its voxel face's
/// doubled area projected onto the face's normal (else it is folding).
constexpr double MinimumFacing = 0.01;
/// Halving rounds before a triangle's vertices snap back to their corners.
constexpr int UnfoldHalvings = 30;
/// Tangential smoothing passes after the projection onto the balls.
constexpr int TangentialPasses = 8;
/// Projection: Gauss-Newton iterations, the largest step and the largest
/// total move (in voxels) before the vertex is left where smoothing put it.
constexpr int ProjectionIterations = 40;
constexpr double ProjectionMaximumStepVoxels = 2.0;
constexpr double ProjectionMaximumMoveVoxels = 3.0;
/// A projected triangle must face within acos(0.1) = 84 degrees of the exact
/// film normal at its centroid and keep this much of a voxel face's area.
constexpr double MinimumProjectedCosine = 0.1;
constexpr double MinimumProjectedArea = 1e-6;
/// The topology repair moves a voxel's label across a boundary at most
/// this far from the voxel's centre (in voxels).
constexpr double MaximumRelabelVoxels = 1.5;
/// Padding around the balls, voxels (the outside must surround the union).
constexpr int BallPaddingVoxels = 2;
constexpr std::uint32_t NoVertex = std::numeric_limits<std::uint32_t>::max();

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

double Component(Vec3 v, int axis) { return axis == 0 ? v.x : (axis == 1 ? v.y : v.z); }
void SetComponent(Vec3& v, int axis, double value) { (axis == 0 ? v.x : (axis == 1 ? v.y : v.z)) = value; }
double Length2(Vec3 v) { return Dot(v, v); }

bool CheckLabelVolume(const LabelVolume& labels, const LabelSurfaceOptions& options, int& bubbleCount,
  std::string& error)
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

/// The voxel faces between different labels as quads, one vertex per grid
/// corner they touch, numbered in corner order.
void BuildQuads(const LabelVolume& labels, QuadMesh& m)
{
  const Grid3D& g = labels.Grid;
  const long long n[3] = { g.nx, g.ny, g.nz };
  const long long cn[3] = { n[0] + 1, n[1] + 1, n[2] + 1 };
  auto label = [&](long long i, long long j, long long k) {
    if (i < 0 || j < 0 || k < 0 || i >= n[0] || j >= n[1] || k >= n[2])
      return -1;
    return labels.Labels[std::size_t((k * n[1] + j) * n[0] + i)];
  };
  auto cornerIndex = [&](long long I, long long J, long long K) { return std::size_t((K * cn[1] + J) * cn[0] + I); };

  // A corner is a vertex when its eight voxels differ; then some face of the
  // 2 x 2 x 2 block differs and every such face has the corner on it.
  std::vector<std::uint32_t> vertexOf(std::size_t(cn[0] * cn[1] * cn[2]), NoVertex);
  m.X.clear();
  for (long long K = 0; K < cn[2]; ++K)
    for (long long J = 0; J < cn[1]; ++J)
      for (long long I = 0; I < cn[0]; ++I)
      {
        const int first = label(I - 1, J - 1, K - 1);
        bool differs = false;
        for (int c = 1; c < 8 && !differs; ++c)
          differs = label(I - 1 + (c & 1), J - 1 + ((c >> 1) & 1), K - 1 + ((c >> 2) & 1)) != first;
        if (!differs)
          continue;
        vertexOf[cornerIndex(I, J, K)] = std::uint32_t(m.X.size());
        m.X.push_back({ g.origin[0] + (double(I) - 0.5) * g.spacing[0], g.origin[1] + (double(J) - 0.5) * g.spacing[1],
          g.origin[2] + (double(K) - 0.5) * g.spacing[2] });
      }
  m.Corner = m.X;
  for (int a = 0; a < 3; ++a)
  {
    m.Half[a] = 0.5 * g.spacing[a];
    m.FaceArea[a] = g.spacing[(a + 1) % 3] * g.spacing[(a + 2) % 3];
  }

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
          const int lp = label(q[0], q[1], q[2]);
          long long r[3] = { q[0], q[1], q[2] };
          ++r[a];
          const int lq = label(r[0], r[1], r[2]);
          if (lp == lq)
            continue;
          Quad quad;
          for (int c = 0; c < 4; ++c)
          {
            long long C[3] = { q[0], q[1], q[2] };
            C[a] += 1;
            C[u] += (c == 1 || c == 2) ? 1 : 0;
            C[v] += (c >= 2) ? 1 : 0;
            quad[std::size_t(c)] = vertexOf[cornerIndex(C[0], C[1], C[2])];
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

/// One Jacobi pass x += factor (target - x), each vertex kept within half a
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

Vec3 TriangleNormal(const std::vector<Vec3>& X, const Triangle& t)
{
  return Cross(X[t[1]] - X[t[0]], X[t[2]] - X[t[0]]);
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

// ---------------------------------------------------------------------------
// Balls

struct Balls
{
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
};

/// The regions a vertex separates, sorted (-1 first): at most the eight
/// labels of its 2 x 2 x 2 block.
struct RegionSet
{
  std::array<int, 8> Id{};
  int Count{ 0 };
  void Add(int r)
  {
    for (int i = 0; i < Count; ++i)
      if (Id[std::size_t(i)] == r)
        return;
    if (Count < 8)
      Id[std::size_t(Count++)] = r;
  }
};

/// Solves the symmetric n x n system A y = b (n <= 3) by Gaussian
/// elimination with partial pivoting, A lightly regularised so that
/// dependent constraints (three radical planes through one axis) still give
/// the minimal-norm step. False when A is zero.
bool SolveSmall(std::array<std::array<double, 3>, 3> A, std::array<double, 3> b, int n, std::array<double, 3>& y)
{
  double trace = 0.0;
  for (int i = 0; i < n; ++i)
    trace += A[std::size_t(i)][std::size_t(i)];
  if (!(trace > 0.0))
    return false;
  for (int i = 0; i < n; ++i)
    A[std::size_t(i)][std::size_t(i)] += 1e-12 * trace / n;
  for (int c = 0; c < n; ++c)
  {
    int p = c;
    for (int r = c + 1; r < n; ++r)
      if (std::abs(A[std::size_t(r)][std::size_t(c)]) > std::abs(A[std::size_t(p)][std::size_t(c)]))
        p = r;
    std::swap(A[std::size_t(c)], A[std::size_t(p)]);
    std::swap(b[std::size_t(c)], b[std::size_t(p)]);
    const double pivot = A[std::size_t(c)][std::size_t(c)];
    if (pivot == 0.0)
      return false;
    for (int r = c + 1; r < n; ++r)
    {
      const double f = A[std::size_t(r)][std::size_t(c)] / pivot;
      for (int k = c; k < n; ++k)
        A[std::size_t(r)][std::size_t(k)] -= f * A[std::size_t(c)][std::size_t(k)];
      b[std::size_t(r)] -= f * b[std::size_t(c)];
    }
  }
  for (int r = n - 1; r >= 0; --r)
  {
    double s = b[std::size_t(r)];
    for (int k = r + 1; k < n; ++k)
      s -= A[std::size_t(r)][std::size_t(k)] * y[std::size_t(k)];
    y[std::size_t(r)] = s / A[std::size_t(r)][std::size_t(r)];
  }
  return true;
}

/**
 * Moves x onto p_{R_j}(x) = p_{R_0}(x) for every j by Gauss-Newton steps:
 * of minimal norm while there are at most three equations (a film, a
 * border, a corner), least squares beyond (more than four regions at one
 * point). False, x unchanged, if it does not settle within a few voxels.
 */
bool Project(const Balls& balls, const RegionSet& regions, double voxel, Vec3& x)
{
  const int k = regions.Count - 1;
  if (k < 1)
    return false;
  const Vec3 start = x;
  const double scale = voxel;
  Vec3 p = x;
  bool settled = false;
  for (int it = 0; it < ProjectionIterations && !settled; ++it)
  {
    Vec3 J[7];
    double g[7];
    const Vec3 g0 = balls.PowerGradient(regions.Id[0], p);
    const double p0 = balls.Power(regions.Id[0], p);
    for (int j = 0; j < k; ++j)
    {
      const int r = regions.Id[std::size_t(j + 1)];
      J[j] = balls.PowerGradient(r, p) - g0;
      g[j] = balls.Power(r, p) - p0;
    }
    Vec3 step{};
    if (k <= 3)
    {
      std::array<std::array<double, 3>, 3> A{};
      std::array<double, 3> b{}, y{};
      for (int i = 0; i < k; ++i)
      {
        b[std::size_t(i)] = g[i];
        for (int l = 0; l < k; ++l)
          A[std::size_t(i)][std::size_t(l)] = Dot(J[i], J[l]);
      }
      if (!SolveSmall(A, b, k, y))
        return false;
      for (int i = 0; i < k; ++i)
        step += (-y[std::size_t(i)]) * J[i];
    }
    else
    {
      std::array<std::array<double, 3>, 3> A{};
      std::array<double, 3> b{}, y{};
      for (int j = 0; j < k; ++j)
      {
        const double Jj[3] = { J[j].x, J[j].y, J[j].z };
        for (int r = 0; r < 3; ++r)
        {
          b[std::size_t(r)] -= Jj[r] * g[j];
          for (int c = 0; c < 3; ++c)
            A[std::size_t(r)][std::size_t(c)] += Jj[r] * Jj[c];
        }
      }
      if (!SolveSmall(A, b, 3, y))
        return false;
      step = { y[0], y[1], y[2] };
    }
    const double length = Norm(step);
    if (!std::isfinite(length))
      return false;
    if (length > ProjectionMaximumStepVoxels * scale)
      step = (ProjectionMaximumStepVoxels * scale / length) * step;
    p += step;
    if (Norm(p - start) > ProjectionMaximumMoveVoxels * scale)
      return false;
    // Newton's error after a step of length d is about d^2 / r: a step
    // below 1e-9 voxels leaves rounding.
    settled = length <= 1e-9 * scale;
  }
  if (k <= 3)
  {
    // Consistent equations must hold to rounding; a residual means the
    // equations have no common point near here (voxel topology that the
    // balls do not have).
    const double p0 = balls.Power(regions.Id[0], p);
    const Vec3 g0 = balls.PowerGradient(regions.Id[0], p);
    for (int j = 0; j < k; ++j)
    {
      const int r = regions.Id[std::size_t(j + 1)];
      const double gradient = Norm(balls.PowerGradient(r, p) - g0);
      if (!(std::abs(balls.Power(r, p) - p0) <= 1e-11 * scale * std::max(gradient, 1e-300)))
        return false;
    }
  }
  x = p;
  return true;
}

/// Labels the grid's voxel centres by the power diagram of the balls
/// restricted to their union; ties go to the smaller index.
void LabelBalls(const Balls& balls, const Grid3D& g, std::vector<int>& labels)
{
  const std::size_t n = balls.C.size();
  labels.assign(g.Size(), -1);
  std::vector<double> best(g.Size(), 0.0); // the outside's power
  for (std::size_t b = 0; b < n; ++b)
  {
    int lo[3], hi[3];
    const double c[3] = { balls.C[b].x, balls.C[b].y, balls.C[b].z };
    const int size[3] = { g.nx, g.ny, g.nz };
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = std::max(0, int(std::floor((c[a] - balls.R[b] - g.origin[a]) / g.spacing[a])));
      hi[a] = std::min(size[a] - 1, int(std::ceil((c[a] + balls.R[b] - g.origin[a]) / g.spacing[a])));
    }
    const double r2 = balls.R[b] * balls.R[b];
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i)
        {
          const Vec3 x{ g.origin[0] + i * g.spacing[0], g.origin[1] + j * g.spacing[1], g.origin[2] + k * g.spacing[2] };
          const double power = Length2(x - balls.C[b]) - r2;
          const std::size_t v = (std::size_t(k) * std::size_t(g.ny) + std::size_t(j)) * std::size_t(g.nx) + std::size_t(i);
          if (power < best[v])
          {
            best[v] = power;
            labels[v] = int(b);
          }
        }
  }
}

/// Two balls that do not overlap must not share a vertex: where their
/// voxels touch (across a face, an edge or a corner) the shallower voxel
/// becomes outside. One pass settles every pair: each touching pair is seen
/// while both are still labelled, and carving never adds a label.
void SeparateDisjointBalls(const Balls& balls, const Grid3D& g, std::vector<int>& labels)
{
  const std::size_t n = balls.C.size();
  const double reach = 2.0 * std::sqrt(3.0) * std::max({ g.spacing[0], g.spacing[1], g.spacing[2] });
  bool any = false;
  for (std::size_t a = 0; a < n && !any; ++a)
    for (std::size_t b = a + 1; b < n && !any; ++b)
      any = !balls.Overlap(a, b) && Norm(balls.C[a] - balls.C[b]) < balls.R[a] + balls.R[b] + reach;
  if (!any)
    return;
  auto centre = [&](long long i, long long j, long long k) {
    return Vec3{ g.origin[0] + double(i) * g.spacing[0], g.origin[1] + double(j) * g.spacing[1],
      g.origin[2] + double(k) * g.spacing[2] };
  };
  auto depth = [&](int l, Vec3 x) { return -balls.Power(l, x) / balls.R[std::size_t(l)]; };
  for (long long k = 0; k < g.nz; ++k)
    for (long long j = 0; j < g.ny; ++j)
      for (long long i = 0; i < g.nx; ++i)
      {
        const std::size_t v = std::size_t((k * g.ny + j) * g.nx + i);
        for (int d = 0; d < 27 && labels[v] >= 0; ++d)
        {
          const long long ii = i + d % 3 - 1, jj = j + (d / 3) % 3 - 1, kk = k + d / 9 - 1;
          if (d == 13 || ii < 0 || jj < 0 || kk < 0 || ii >= g.nx || jj >= g.ny || kk >= g.nz)
            continue;
          const std::size_t w = std::size_t((kk * g.ny + jj) * g.nx + ii);
          const int a = labels[v], b = labels[w];
          if (b < 0 || a == b || balls.Overlap(std::size_t(a), std::size_t(b)))
            continue;
          if (depth(a, centre(i, j, k)) < depth(b, centre(ii, jj, kk)))
            labels[v] = -1;
          else
            labels[w] = -1;
        }
      }
}

/**
 * How far a 2 x 2 x 2 block of labels (index dx + 2 dy + 4 dz) is from one
 * of the four shapes a partition into convex cells has at a point: one
 * region, a film (two), a border (three wedges) or a tetrahedral corner
 * (four regions, all six pairs touching). Counted: 2 x 2 squares with four
 * label changes (a checkerboard edge or four regions at one edge), labels
 * whose voxels or whose complement fall apart within the block (sheets
 * touching at an edge or a point), more than four labels, four labels with
 * a pair that does not touch. Checked by enumeration: the 4^8 blocks of up
 * to four labels that count zero are exactly those four shapes.
 */
int BlockViolations(const std::array<int, 8>& L)
{
  if (std::all_of(L.begin(), L.end(), [&](int l) { return l == L[0]; }))
    return 0;
  int violations = 0;
  for (int a = 0; a < 3; ++a)
  {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    for (int s = 0; s < 2; ++s)
    {
      const int o[4] = { s << a, (s << a) | (1 << u), (s << a) | (1 << u) | (1 << v), (s << a) | (1 << v) };
      int changes = 0;
      for (int c = 0; c < 4; ++c)
        changes += L[std::size_t(o[c])] != L[std::size_t(o[(c + 1) % 4])] ? 1 : 0;
      violations += changes == 4 ? 1 : 0;
    }
  }
  // Connected parts of {o : (L[o] == label) == inside} along block faces.
  auto parts = [&](int label, bool inside) {
    int seen = 0, count = 0;
    for (int start = 0; start < 8; ++start)
    {
      if ((seen >> start & 1) || (L[std::size_t(start)] == label) != inside)
        continue;
      ++count;
      int stack[8], n = 0;
      stack[n++] = start;
      seen |= 1 << start;
      while (n > 0)
      {
        const int x = stack[--n];
        for (int a = 0; a < 3; ++a)
        {
          const int y = x ^ (1 << a);
          if (!(seen >> y & 1) && (L[std::size_t(y)] == label) == inside)
          {
            seen |= 1 << y;
            stack[n++] = y;
          }
        }
      }
    }
    return count;
  };
  int distinct[8], nd = 0;
  for (const int l : L)
    if (std::find(distinct, distinct + nd, l) == distinct + nd)
      distinct[nd++] = l;
  for (int i = 0; i < nd; ++i)
    violations += (parts(distinct[i], true) > 1 ? 1 : 0) + (parts(distinct[i], false) > 1 ? 1 : 0);
  if (nd > 4)
    violations += nd - 4;
  if (nd == 4)
  {
    int pairs = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
      {
        bool touch = false;
        for (int o = 0; o < 8 && !touch; ++o)
          for (int a = 0; a < 3 && !touch; ++a)
            touch = L[std::size_t(o)] == distinct[i] && L[std::size_t(o ^ (1 << a))] == distinct[j];
        pairs += touch ? 1 : 0;
      }
    violations += pairs < 6 ? 1 : 0;
  }
  return violations;
}

/**
 * Relabels the voxels the balls leave least certain until every block has
 * one of the four shapes BlockViolations accepts: sampled at voxel centres,
 * a border running obliquely to the grid leaves checkerboard edges and
 * pinched sheets, and a tetrahedral corner can come out as two corners
 * joined by four walls at one edge. A change gives a voxel the label of a
 * region present in its block (or the outside) and costs the distance from
 * its centre to the boundary it crosses (the power difference over its
 * gradient; at most MaximumRelabelVoxels): the cheapest change that lowers
 * the violations of the blocks around it is made, or, where no single
 * change does, the cheapest pair within the block. The total falls at every
 * change, so the repair ends. No change makes a label vanish, nor gives a
 * voxel a ball disjoint from a ball labelled next to it. Returns the blocks
 * still in violation (zero in every configuration the tests build).
 */
std::size_t RepairLabelTopology(const Balls& balls, const Grid3D& g, std::vector<int>& labels, std::size_t& changed)
{
  const long long n[3] = { g.nx, g.ny, g.nz };
  const long long cn[3] = { n[0] + 1, n[1] + 1, n[2] + 1 };
  using Index = std::array<long long, 3>;
  auto inGrid = [&](const Index& p) {
    return p[0] >= 0 && p[1] >= 0 && p[2] >= 0 && p[0] < n[0] && p[1] < n[1] && p[2] < n[2];
  };
  auto voxel = [&](const Index& p) { return std::size_t((p[2] * n[1] + p[1]) * n[0] + p[0]); };
  auto label = [&](const Index& p) { return inGrid(p) ? labels[voxel(p)] : -1; };
  auto block = [&](const Index& c) {
    std::array<int, 8> L;
    for (int o = 0; o < 8; ++o)
      L[std::size_t(o)] = label({ c[0] - 1 + (o & 1), c[1] - 1 + (o >> 1 & 1), c[2] - 1 + (o >> 2 & 1) });
    return L;
  };
  // The violations of the blocks around the given voxels (each block once).
  auto around = [&](const Index* p, int count) {
    Index seen[16];
    int ns = 0, sum = 0;
    for (int i = 0; i < count; ++i)
      for (int o = 0; o < 8; ++o)
      {
        const Index c{ p[i][0] + (o & 1), p[i][1] + (o >> 1 & 1), p[i][2] + (o >> 2 & 1) };
        if (std::find(seen, seen + ns, c) != seen + ns)
          continue;
        seen[ns++] = c;
        sum += BlockViolations(block(c));
      }
    return sum;
  };
  const double maximumCost = MaximumRelabelVoxels * std::max({ g.spacing[0], g.spacing[1], g.spacing[2] });
  auto cost = [&](const Index& p, int to) {
    const int from = labels[voxel(p)];
    const Vec3 x{ g.origin[0] + double(p[0]) * g.spacing[0], g.origin[1] + double(p[1]) * g.spacing[1],
      g.origin[2] + double(p[2]) * g.spacing[2] };
    const double gradient = Norm(balls.PowerGradient(to, x) - balls.PowerGradient(from, x));
    const double c = gradient > 0.0 ? (balls.Power(to, x) - balls.Power(from, x)) / gradient : 0.0;
    return to != from && gradient > 0.0 && c <= maximumCost ? c : std::numeric_limits<double>::infinity();
  };
  std::vector<std::size_t> population(balls.C.size(), 0);
  for (const int l : labels)
    if (l >= 0)
      ++population[std::size_t(l)];
  auto allowed = [&](const Index& p, int to) {
    const int from = labels[voxel(p)];
    if (from >= 0 && population[std::size_t(from)] <= 1)
      return false;
    if (to < 0)
      return true;
    for (int d = 0; d < 27; ++d)
    {
      const int l = label({ p[0] + d % 3 - 1, p[1] + (d / 3) % 3 - 1, p[2] + d / 9 - 1 });
      if (d != 13 && l >= 0 && l != to && !balls.Overlap(std::size_t(l), std::size_t(to)))
        return false;
    }
    return true;
  };
  auto relabel = [&](const Index& p, int to) {
    int& l = labels[voxel(p)];
    if (l >= 0)
      --population[std::size_t(l)];
    l = to;
    if (l >= 0)
      ++population[std::size_t(l)];
  };

  std::vector<char> queued(std::size_t(cn[0] * cn[1] * cn[2]), 0);
  auto cornerId = [&](const Index& c) { return std::size_t((c[2] * cn[1] + c[1]) * cn[0] + c[0]); };
  std::vector<Index> work;
  for (long long K = 0; K < cn[2]; ++K)
    for (long long J = 0; J < cn[1]; ++J)
      for (long long I = 0; I < cn[0]; ++I)
        if (BlockViolations(block({ I, J, K })) > 0)
        {
          queued[cornerId({ I, J, K })] = 1;
          work.push_back({ I, J, K });
        }
  changed = 0;
  for (std::size_t w = 0; w < work.size(); ++w)
  {
    const Index c = work[w];
    queued[cornerId(c)] = 0;
    const std::array<int, 8> L = block(c);
    if (BlockViolations(L) == 0)
      continue;
    Index voxels[8];
    int nv = 0;
    for (int o = 0; o < 8; ++o)
    {
      const Index p{ c[0] - 1 + (o & 1), c[1] - 1 + (o >> 1 & 1), c[2] - 1 + (o >> 2 & 1) };
      if (inGrid(p))
        voxels[nv++] = p;
    }
    int candidates[9], nc = 0;
    candidates[nc++] = -1;
    for (const int l : L)
      if (std::find(candidates, candidates + nc, l) == candidates + nc)
        candidates[nc++] = l;

    // The cheapest single change that helps, else the cheapest pair.
    double bestCost = std::numeric_limits<double>::infinity();
    Index best[2];
    int bestLabel[2] = { 0, 0 }, bestCount = 0;
    for (int i = 0; i < nv; ++i)
    {
      const int from = labels[voxel(voxels[i])];
      const int before = around(&voxels[i], 1);
      for (int k = 0; k < nc; ++k)
      {
        const int to = candidates[k];
        const double price = cost(voxels[i], to);
        if (!(price < bestCost) || !allowed(voxels[i], to))
          continue;
        relabel(voxels[i], to);
        const int after = around(&voxels[i], 1);
        relabel(voxels[i], from);
        if (after < before)
        {
          bestCost = price;
          best[0] = voxels[i];
          bestLabel[0] = to;
          bestCount = 1;
        }
      }
    }
    for (int i = 0; i < nv && bestCount == 0; ++i)
      for (int j = i + 1; j < nv; ++j)
      {
        const Index pair[2] = { voxels[i], voxels[j] };
        const int from[2] = { labels[voxel(pair[0])], labels[voxel(pair[1])] };
        const int before = around(pair, 2);
        for (int ki = 0; ki < nc; ++ki)
          for (int kj = 0; kj < nc; ++kj)
          {
            const int to[2] = { candidates[ki], candidates[kj] };
            const double price = cost(pair[0], to[0]) + cost(pair[1], to[1]);
            if (!(price < bestCost) || !allowed(pair[0], to[0]) || !allowed(pair[1], to[1]))
              continue;
            relabel(pair[0], to[0]);
            relabel(pair[1], to[1]);
            const int after = around(pair, 2);
            relabel(pair[1], from[1]);
            relabel(pair[0], from[0]);
            if (after < before)
            {
              bestCost = price;
              best[0] = pair[0];
              best[1] = pair[1];
              bestLabel[0] = to[0];
              bestLabel[1] = to[1];
            }
          }
      }
    if (!std::isfinite(bestCost))
      continue; // stuck: left for the projection's fallback
    if (bestCount == 0)
      bestCount = 2;
    for (int i = 0; i < bestCount; ++i)
    {
      relabel(best[i], bestLabel[i]);
      ++changed;
      for (int o = 0; o < 8; ++o)
      {
        const Index b{ best[i][0] + (o & 1), best[i][1] + (o >> 1 & 1), best[i][2] + (o >> 2 & 1) };
        if (!queued[cornerId(b)])
        {
          queued[cornerId(b)] = 1;
          work.push_back(b);
        }
      }
    }
  }
  std::size_t remaining = 0;
  for (long long K = 0; K < cn[2]; ++K)
    for (long long J = 0; J < cn[1]; ++J)
      for (long long I = 0; I < cn[0]; ++I)
        remaining += BlockViolations(block({ I, J, K })) > 0 ? 1 : 0;
  return remaining;
}


/// True where triangle t of pair r faces along the exact film normal
/// grad(p_a - p_b) at its centroid and is not flat.
bool FacesItsFilm(const Balls& balls, const std::vector<Vec3>& X, const Triangle& t, const RegionPair& r,
  double voxelArea)
{
  const Vec3 n = TriangleNormal(X, t);
  const Vec3 c = (1.0 / 3.0) * (X[t[0]] + X[t[1]] + X[t[2]]);
  const Vec3 g = balls.PowerGradient(r[0], c) - balls.PowerGradient(r[1], c);
  const double nn = Norm(n);
  return nn > MinimumProjectedArea * voxelArea && Dot(n, g) > MinimumProjectedCosine * nn * Norm(g);
}

/// The ball foam between projection and output: triangles that edge
/// collapses can remove (Alive), vertices that lose all their triangles.
struct BallMesh
{
  const Balls& B;
  double Voxel;
  std::vector<Vec3> X;
  std::vector<RegionSet> Regions;    ///< per vertex
  std::vector<Triangle> Triangles;
  std::vector<RegionPair> Pairs;     ///< per triangle
  std::vector<char> Alive;           ///< per triangle
  std::vector<std::vector<std::size_t>> VertexTriangles;

  bool Faces(const Triangle& t, const RegionPair& r) const { return FacesItsFilm(B, X, t, r, Voxel * Voxel); }
  /// Three vertices on one border (sharing three regions): a sliver between
  /// the border curve and its chord, whatever the positions.
  bool Sliver(const Triangle& t) const
  {
    int common = 0;
    const RegionSet& a = Regions[t[0]];
    for (int i = 0; i < a.Count; ++i)
    {
      const int r = a.Id[std::size_t(i)];
      auto has = [r](const RegionSet& s) { return std::find(s.Id.begin(), s.Id.begin() + s.Count, r) != s.Id.begin() + s.Count; };
      common += has(Regions[t[1]]) && has(Regions[t[2]]) ? 1 : 0;
    }
    return common >= 3;
  }
};

/**
 * The two triangles of every quad: the split with fewer slivers, then
 * fewer triangles facing away from their film, then the shorter diagonal
 * (a quad with three corners on a border has one split that joins the
 * fourth corner to the middle one).
 */
void SplitBallQuads(const QuadMesh& m, BallMesh& b)
{
  b.Triangles.clear();
  b.Pairs.clear();
  for (std::size_t q = 0; q < m.Quads.size(); ++q)
  {
    const Quad& Q = m.Quads[q];
    const std::array<Triangle, 2> splits[2] = { { Triangle{ Q[0], Q[1], Q[2] }, Triangle{ Q[0], Q[2], Q[3] } },
      { Triangle{ Q[0], Q[1], Q[3] }, Triangle{ Q[1], Q[2], Q[3] } } };
    double score[2];
    for (int s = 0; s < 2; ++s)
    {
      score[s] = 0.0;
      for (const Triangle& t : splits[s])
        score[s] += (b.Sliver(t) ? 4.0 : 0.0) + (b.Faces(t, m.Regions[q]) ? 0.0 : 2.0);
    }
    const int shorter = Length2(b.X[Q[0]] - b.X[Q[2]]) <= Length2(b.X[Q[1]] - b.X[Q[3]]) ? 0 : 1;
    const int pick = score[0] == score[1] ? shorter : (score[0] < score[1] ? 0 : 1);
    for (const Triangle& t : splits[pick])
    {
      b.Triangles.push_back(t);
      b.Pairs.push_back(m.Regions[q]);
    }
  }
  b.Alive.assign(b.Triangles.size(), 1);
  b.VertexTriangles.assign(b.X.size(), {});
  for (std::size_t t = 0; t < b.Triangles.size(); ++t)
    for (const std::size_t v : b.Triangles[t])
      b.VertexTriangles[v].push_back(t);
}

/**
 * Collapses border vertex v onto its border neighbour w if the mesh stays
 * what it was: the edge is a border edge, the vertices next to both are
 * exactly the third corners of the edge's triangles (no fold, no duplicate
 * triangle), and every triangle that moves still faces its film. The
 * triangles on the edge go; the others keep their vertex order, so every
 * bubble stays closed and oriented.
 */
bool CollapseOnto(BallMesh& b, std::size_t v, std::size_t w)
{
  std::vector<std::size_t> onEdge, moving, third, common;
  for (const std::size_t t : b.VertexTriangles[v])
  {
    if (!b.Alive[t])
      continue;
    const Triangle& T = b.Triangles[t];
    if (T[0] == w || T[1] == w || T[2] == w)
    {
      onEdge.push_back(t);
      third.push_back(T[0] != v && T[0] != w ? T[0] : (T[1] != v && T[1] != w ? T[1] : T[2]));
    }
    else
      moving.push_back(t);
  }
  if (onEdge.empty() || (onEdge.size() == 2 && b.Pairs[onEdge[0]] == b.Pairs[onEdge[1]]))
    return false;
  auto neighbours = [&](std::size_t x) {
    std::vector<std::size_t> n;
    for (const std::size_t t : b.VertexTriangles[x])
      if (b.Alive[t])
        for (const std::size_t y : b.Triangles[t])
          if (y != x)
            n.push_back(y);
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
    return n;
  };
  const std::vector<std::size_t> nv = neighbours(v), nw = neighbours(w);
  std::set_intersection(nv.begin(), nv.end(), nw.begin(), nw.end(), std::back_inserter(common));
  std::sort(third.begin(), third.end());
  third.erase(std::unique(third.begin(), third.end()), third.end());
  if (common != third)
    return false;
  // The triangles around w afterwards: every edge at w must still be a
  // film edge (two triangles, one pair) or a border of three films (a
  // triangle with two border edges would otherwise merge two borders into
  // one edge of four triangles).
  std::vector<std::pair<Triangle, RegionPair>> after;
  for (const std::size_t t : b.VertexTriangles[w])
    if (b.Alive[t] && std::find(onEdge.begin(), onEdge.end(), t) == onEdge.end())
      after.push_back({ b.Triangles[t], b.Pairs[t] });
  for (const std::size_t t : moving)
  {
    Triangle T = b.Triangles[t];
    std::replace(T.begin(), T.end(), v, w);
    if (!b.Faces(T, b.Pairs[t]))
      return false;
    after.push_back({ T, b.Pairs[t] });
  }
  for (const auto& [T, pair] : after)
    for (const std::size_t y : T)
    {
      if (y == w)
        continue;
      RegionPair pairs[8];
      int count = 0;
      for (const auto& [U, other] : after)
        if (std::find(U.begin(), U.end(), y) != U.end() && count < 8)
          pairs[count++] = other;
      const bool film = count == 2 && pairs[0] == pairs[1];
      const bool border = count == 3 && pairs[0] != pairs[1] && pairs[1] != pairs[2] && pairs[0] != pairs[2];
      if (!film && !border)
        return false;
    }
  for (const std::size_t t : onEdge)
    b.Alive[t] = 0;
  for (const std::size_t t : moving)
  {
    std::replace(b.Triangles[t].begin(), b.Triangles[t].end(), v, w);
    b.VertexTriangles[w].push_back(t);
  }
  b.VertexTriangles[v].clear();
  return true;
}

/// Removes slivers (a voxel border's staircase: a film one quad wide
/// between steps) by collapsing one of their border vertices (never a
/// corner) onto a neighbour on the same border, shorter edges first.
void CollapseSlivers(BallMesh& b)
{
  for (bool changed = true; changed;)
  {
    changed = false;
    for (std::size_t t = 0; t < b.Triangles.size(); ++t)
    {
      if (!b.Alive[t] || !b.Sliver(b.Triangles[t]))
        continue;
      const Triangle T = b.Triangles[t];
      std::array<std::pair<double, int>, 3> edges;
      for (int k = 0; k < 3; ++k)
        edges[std::size_t(k)] = { Length2(b.X[T[std::size_t(k)]] - b.X[T[std::size_t((k + 1) % 3)]]), k };
      std::sort(edges.begin(), edges.end());
      bool done = false;
      for (const auto& [length, k] : edges)
        for (int d = 0; d < 2 && !done; ++d)
        {
          const std::size_t v = T[std::size_t((k + d) % 3)], w = T[std::size_t((k + 1 - d) % 3)];
          done = b.Regions[v].Count == 3 && CollapseOnto(b, v, w);
        }
      changed = changed || done;
    }
  }
}

/// Tangential passes: a film vertex (two regions, no border edge) moves
/// toward the mean of its neighbours, a border vertex (three regions, two
/// border edges) toward the mean of its two border neighbours, and each is
/// projected back; corners stay on their points.
void SmoothAlongBalls(BallMesh& b, const std::vector<char>& onGeometry)
{
  std::vector<Triangle> alive;
  std::vector<RegionPair> pairs;
  for (std::size_t t = 0; t < b.Triangles.size(); ++t)
    if (b.Alive[t])
    {
      alive.push_back(b.Triangles[t]);
      pairs.push_back(b.Pairs[t]);
    }
  FilmGraph graph;
  BuildFilmGraph(alive, pairs, b.X.size(), graph);
  std::vector<Vec3> next;
  for (int pass = 0; pass < TangentialPasses; ++pass)
  {
    next = b.X;
    for (std::size_t v = 0; v < b.X.size(); ++v)
    {
      const bool film = b.Regions[v].Count == 2 && graph.BorderDegree[v] == 0;
      const bool border = b.Regions[v].Count == 3 && graph.BorderDegree[v] == 2;
      Vec3 target;
      if (!onGeometry[v] || !(film || border) || !SmoothingTarget(b.X, graph, v, target))
        continue;
      Vec3 x = b.X[v] + SmoothingLambda * (target - b.X[v]);
      if (Project(b.B, b.Regions[v], b.Voxel, x))
        next[v] = x;
    }
    b.X.swap(next);
  }
}

/// The live triangles and the vertices they use, renumbered in order.
void CompactBallMesh(const BallMesh& b, FoamSurface& out)
{
  std::vector<std::size_t> index(b.X.size(), std::numeric_limits<std::size_t>::max());
  out = FoamSurface{};
  for (std::size_t t = 0; t < b.Triangles.size(); ++t)
  {
    if (!b.Alive[t])
      continue;
    Triangle T = b.Triangles[t];
    for (std::size_t& v : T)
    {
      if (index[v] == std::numeric_limits<std::size_t>::max())
      {
        index[v] = out.X.size();
        out.X.push_back(b.X[v]);
      }
      v = index[v];
    }
    out.Triangles.push_back(T);
    out.Regions.push_back(b.Pairs[t]);
  }
}

} // namespace

bool ExtractLabelSurface(const LabelVolume& labels, FoamSurface& out, std::string& error,
  const LabelSurfaceOptions& options)
{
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

bool MakeBallFoam(const std::vector<Vec3>& centers, const std::vector<double>& radii, double edgeLength,
  FoamSurface& out, std::string& error, BallFoamReport* report)
{
  if (centers.empty())
  {
    error = "no balls: give at least one centre and one radius";
    return false;
  }
  if (centers.size() != radii.size())
  {
    std::ostringstream msg;
    msg << centers.size() << " centres but " << radii.size() << " radii; give one radius per ball";
    error = msg.str();
    return false;
  }
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < centers.size(); ++k)
  {
    if (!Finite(centers[k]))
    {
      std::ostringstream msg;
      msg << "ball " << k << " has a centre that is not finite; give finite coordinates";
      error = msg.str();
      return false;
    }
    if (!(std::isfinite(radii[k]) && radii[k] > 0.0))
    {
      std::ostringstream msg;
      msg << "ball " << k << " has radius " << radii[k] << "; give a positive finite radius";
      error = msg.str();
      return false;
    }
    smallest = std::min(smallest, radii[k]);
  }
  if (!std::isfinite(edgeLength))
  {
    error = "the edge length is not finite; give a positive edge length, or 0 for the smallest radius / 8";
    return false;
  }
  const double h = edgeLength > 0.0 ? edgeLength : smallest / 8.0;

  // The grid: the balls' bounding box, centred, padded so the outside
  // surrounds the union on the grid itself.
  Vec3 lo = centers[0], hi = centers[0];
  for (std::size_t k = 0; k < centers.size(); ++k)
  {
    const Vec3 r{ radii[k], radii[k], radii[k] };
    const Vec3 l = centers[k] - r, u = centers[k] + r;
    lo = { std::min(lo.x, l.x), std::min(lo.y, l.y), std::min(lo.z, l.z) };
    hi = { std::max(hi.x, u.x), std::max(hi.y, u.y), std::max(hi.z, u.z) };
  }
  LabelVolume volume;
  Grid3D& g = volume.Grid;
  double voxels = 1.0;
  for (int a = 0; a < 3; ++a)
  {
    const double extent = Component(hi, a) - Component(lo, a);
    const double sides = std::ceil(extent / h) + 1.0 + 2.0 * BallPaddingVoxels;
    voxels *= sides;
    if (!(voxels <= double(kDefaultMaximumVoxels)))
    {
      std::ostringstream msg;
      msg << "edge length " << h << " needs more than " << kDefaultMaximumVoxels
          << " voxels for the balls' extent; give a larger edge length (the extent is " << extent << " along "
          << "xyz"[a] << ")";
      error = msg.str();
      return false;
    }
    const int n = int(sides);
    (a == 0 ? g.nx : (a == 1 ? g.ny : g.nz)) = n;
    g.spacing[a] = h;
    g.origin[a] = 0.5 * (Component(lo, a) + Component(hi, a)) - 0.5 * double(n - 1) * h;
  }

  const Balls balls{ centers, radii };
  LabelBalls(balls, g, volume.Labels);
  SeparateDisjointBalls(balls, g, volume.Labels);
  std::size_t relabelled = 0;
  const std::size_t unresolved = RepairLabelTopology(balls, g, volume.Labels, relabelled);
  std::vector<std::size_t> count(centers.size(), 0);
  for (const int l : volume.Labels)
    if (l >= 0)
      ++count[std::size_t(l)];
  for (std::size_t k = 0; k < centers.size(); ++k)
    if (count[k] == 0)
    {
      std::ostringstream msg;
      msg << "ball " << k << " is hidden: no voxel of the union is nearer to it (in power, |x - c|^2 - r^2) than "
          << "to the other balls at edge length " << h
          << "; the other balls cover it: remove it or make it larger (or, if it is only thinner than a voxel, "
          << "give a smaller edge length)";
      error = msg.str();
      return false;
    }

  QuadMesh m;
  ExtractQuads(volume, LabelSurfaceOptions{}.SmoothingIterations, m);
  BallMesh b{ balls, h, m.X, std::vector<RegionSet>(m.X.size()), {}, {}, {}, {} };
  for (std::size_t q = 0; q < m.Quads.size(); ++q)
    for (const std::size_t v : m.Quads[q])
    {
      b.Regions[v].Add(m.Regions[q][0]);
      b.Regions[v].Add(m.Regions[q][1]);
    }
  for (RegionSet& r : b.Regions)
    std::sort(r.Id.begin(), r.Id.begin() + r.Count);
  std::vector<char> reverted(b.X.size(), 0);
  for (std::size_t v = 0; v < b.X.size(); ++v)
    reverted[v] = Project(balls, b.Regions[v], h, b.X[v]) ? 0 : 1;
  SplitBallQuads(m, b);
  CollapseSlivers(b);
  std::vector<char> onGeometry(reverted.size());
  for (std::size_t v = 0; v < reverted.size(); ++v)
    onGeometry[v] = reverted[v] ? 0 : 1;
  SmoothAlongBalls(b, onGeometry);

  // Voxel topology the repair could not settle can leave a projected
  // triangle folded or flat: its vertices go back to where the voxel
  // smoothing put them, a few rounds outward. Should a flat one remain,
  // the smoothed voxel foam itself is returned rather than a broken one.
  bool settled = false;
  for (int round = 0; round < 8 && !settled; ++round)
  {
    settled = true;
    for (std::size_t t = 0; t < b.Triangles.size(); ++t)
      if (b.Alive[t] && !b.Faces(b.Triangles[t], b.Pairs[t]))
        for (const std::size_t v : b.Triangles[t])
          if (!reverted[v])
          {
            b.X[v] = m.X[v];
            reverted[v] = 1;
            settled = false;
          }
  }
  bool flat = false;
  for (std::size_t t = 0; t < b.Triangles.size() && !flat; ++t)
    flat = b.Alive[t] && !(Norm(TriangleNormal(b.X, b.Triangles[t])) > MinimumProjectedArea * h * h);
  FoamSurface foam;
  std::size_t offGeometry = 0;
  if (flat)
  {
    Triangulate(m, foam);
    offGeometry = foam.X.size();
  }
  else
  {
    CompactBallMesh(b, foam);
    for (std::size_t v = 0; v < reverted.size(); ++v)
      offGeometry += reverted[v] && !b.VertexTriangles[v].empty() ? 1 : 0;
  }
  if (!SelfCheck(foam, "MakeBallFoam", error))
    return false;
  out = std::move(foam);
  if (report)
  {
    report->Voxels = g.Size();
    report->RelabelledVoxels = relabelled;
    report->UnresolvedBlocks = unresolved;
    report->OffGeometryVertices = offGeometry;
  }
  return true;
}

} // namespace bubbleflow
