/**
 * @file FoamSurfaceBalls.cxx
 * @brief MakeBallFoam: the union of balls split by its power diagram. The
 * voxel stage (FoamSurfaceBallLabels.cxx) labels and repairs a grid, the
 * quads come from ExtractLabelSurface's pieces (FoamSurfaceLabels.cxx), and
 * this file projects every vertex onto the exact spheres, radical planes,
 * circles, axes and points its regions name, then works on triangles: the
 * split of each quad, sliver collapses, tangential passes, and the fallback
 * to the smoothed voxel positions where the voxel topology cannot follow.
 */
#include "FoamSurfaceBuild.h"
#include "FoamSurfaceBuildInternal.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <sstream>
#include <utility>

namespace bubbleflow
{
namespace foam_build_detail
{
namespace
{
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

/// The Gauss-Newton step for the k residuals g (gradients J): of minimal
/// norm for k <= 3, least squares beyond. False when the system is singular.
bool GaussNewtonStep(const Vec3 (&J)[7], const double (&g)[7], int k, Vec3& step)
{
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
    if (!GaussNewtonStep(J, g, k, step))
      return false;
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

/// MakeBallFoam's input checks; h: the grid spacing (edgeLength, or the
/// smallest radius / 8 for edgeLength <= 0).
bool CheckBalls(const std::vector<Vec3>& centers, const std::vector<double>& radii, double edgeLength, double& h,
  std::string& error)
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
  h = edgeLength > 0.0 ? edgeLength : smallest / 8.0;
  return true;
}

/// The extracted quads on the balls: every vertex projected onto the exact
/// geometry its Regions name, the quads split, the slivers collapsed and
/// the tangential passes made. Returns, per vertex, 1 where the projection
/// failed (the vertex keeps its smoothed voxel position).
std::vector<char> PlaceOnBalls(const QuadMesh& m, BallMesh& b)
{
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
    reverted[v] = Project(b.B, b.Regions[v], b.Voxel, b.X[v]) ? 0 : 1;
  SplitBallQuads(m, b);
  CollapseSlivers(b);
  std::vector<char> onGeometry(reverted.size());
  for (std::size_t v = 0; v < reverted.size(); ++v)
    onGeometry[v] = reverted[v] ? 0 : 1;
  SmoothAlongBalls(b, onGeometry);
  return reverted;
}

/// Voxel topology the repair could not settle can leave a projected
/// triangle folded or flat: its vertices go back to where the voxel
/// smoothing put them (m.X), a few rounds outward. True when a flat one
/// remains (then the smoothed voxel foam itself is returned rather than a
/// broken one).
bool RevertFolded(const QuadMesh& m, BallMesh& b, std::vector<char>& reverted)
{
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
    flat = b.Alive[t] && !(Norm(TriangleNormal(b.X, b.Triangles[t])) > MinimumProjectedArea * b.Voxel * b.Voxel);
  return flat;
}

} // namespace
} // namespace foam_build_detail

bool MakeBallFoam(const std::vector<Vec3>& centers, const std::vector<double>& radii, double edgeLength,
  FoamSurface& out, std::string& error, BallFoamReport* report)
{
  using namespace foam_build_detail;
  double h = 0.0;
  if (!CheckBalls(centers, radii, edgeLength, h, error))
    return false;
  const Balls balls{ centers, radii };
  LabelVolume volume;
  BallGridCounts counts;
  if (!LabelBallGrid(balls, h, volume, counts, error))
    return false;

  QuadMesh m;
  ExtractQuads(volume, LabelSurfaceOptions{}.SmoothingIterations, m);
  BallMesh b{ balls, h, m.X, std::vector<RegionSet>(m.X.size()), {}, {}, {}, {} };
  std::vector<char> reverted = PlaceOnBalls(m, b);
  const bool flat = RevertFolded(m, b, reverted);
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
    report->Voxels = volume.Grid.Size();
    report->RelabelledVoxels = counts.Relabelled;
    report->UnresolvedBlocks = counts.Unresolved;
    report->OffGeometryVertices = offGeometry;
  }
  return true;
}

} // namespace bubbleflow
