/**
 * @file FoamGeometry.cxx
 * @brief The foam network's masses, area gradients, Gram matrix and pressure
 * displacement (FoamGeometry.h), moved unchanged out of FoamSolver.cxx.
 */
#include "FoamGeometry.h"
#include "DriveSampler.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bubbleflow
{
namespace detail
{

namespace
{
constexpr std::size_t NoVertex = std::numeric_limits<std::size_t>::max();

/// The isotropic part of a junction's mass, as a fraction of its normal
/// mass's trace: keeps the tensor invertible where the films meeting there
/// are (nearly) parallel.
constexpr double JunctionIsotropicShare = 0.05;
} // namespace

/// Lumped masses (NodeMasses); lengths of zero are floored.
void LumpedMasses(const std::vector<FoamFilm>& films, const std::vector<Vec2>& x, double h, NodeMasses& mass)
{
  const double floor = std::numeric_limits<double>::min() * 1e10 + h * 1e-9;
  mass.M.assign(x.size(), 0.0);
  mass.Block.assign(x.size(), NoVertex);
  mass.T.clear();
  // The normal mass of a film end at junction v: (l / 2) n n^T of its end edge.
  auto addEnd = [&](std::size_t v, Vec2 e) {
    if (mass.Block[v] == NoVertex)
    {
      mass.Block[v] = mass.T.size();
      mass.T.emplace_back();
    }
    NodeMasses::Tensor& t = mass.T[mass.Block[v]];
    const double l = Norm(e);
    if (l > 0.0)
    {
      const Vec2 n{ e.y / l, -e.x / l };
      t.XX += 0.5 * l * n.x * n.x;
      t.XY += 0.5 * l * n.x * n.y;
      t.YY += 0.5 * l * n.y * n.y;
    }
  };
  for (const FoamFilm& f : films)
  {
    const std::vector<std::size_t>& p = f.Points;
    const std::size_t n = p.size();
    for (std::size_t k = 0; k + 1 < n; ++k)
    {
      const double l = Norm(x[p[k + 1]] - x[p[k]]);
      mass.M[p[k]] += 0.5 * l;
      mass.M[p[k + 1]] += 0.5 * l;
    }
    if (!f.Closed() && n >= 2)
    {
      addEnd(p[0], x[p[1]] - x[p[0]]);
      addEnd(p[n - 1], x[p[n - 2]] - x[p[n - 1]]);
    }
  }
  for (double& m : mass.M)
  {
    m = std::max(m, floor);
  }
  for (NodeMasses::Tensor& t : mass.T)
  {
    const double iso = std::max(JunctionIsotropicShare * (t.XX + t.YY), floor);
    t.XX += iso;
    t.YY += iso;
    const double det = t.XX * t.YY - t.XY * t.XY;
    t.IXX = t.YY / det;
    t.IXY = -t.XY / det;
    t.IYY = t.XX / det;
  }
}

/// Area gradients: 1/2 J (x_{k+1} - x_{k-1}) of the Left region inside a
/// film (grad, the Right region's is its negative); at film ends the halves
/// of the edges meeting there, per (vertex, region), summed over the films.
/// The junction entries come in one block per vertex (unused slots have
/// Region < 0), without sorting.
void AreaGradients(const std::vector<FoamFilm>& films, const std::vector<Vec2>& x, std::vector<Vec2>& grad,
  std::vector<JunctionGradient>& junction)
{
  grad.resize(x.size());
  junction.clear();
  std::vector<std::size_t> block(x.size(), NoVertex); // vertex -> its block's start
  std::vector<std::size_t> order, count;
  for (const FoamFilm& f : films)
  {
    if (f.Closed())
    {
      continue;
    }
    for (std::size_t v : { f.Points.front(), f.Points.back() })
    {
      if (block[v] == NoVertex)
      {
        block[v] = order.size();
        order.push_back(v);
        count.push_back(0);
      }
      ++count[block[v]]; // a junction of degree d borders at most d regions
    }
  }
  std::size_t total = 0;
  for (std::size_t k = 0; k < order.size(); ++k)
  {
    const std::size_t start = total;
    total += count[k];
    count[k] = start;
  }
  junction.assign(total, JunctionGradient{ 0, -2, Vec2{} });
  for (std::size_t k = 0; k < order.size(); ++k)
  {
    block[order[k]] = count[k];
    const std::size_t end = k + 1 < order.size() ? count[k + 1] : total;
    for (std::size_t i = count[k]; i < end; ++i)
    {
      junction[i].Vertex = order[k];
    }
  }
  auto add = [&](std::size_t v, int r, Vec2 g) {
    for (std::size_t i = block[v]; i < junction.size() && junction[i].Vertex == v; ++i)
    {
      if (junction[i].Region == r || junction[i].Region < 0)
      {
        junction[i].Region = r;
        junction[i].G = junction[i].G + g;
        return;
      }
    }
  };
  for (const FoamFilm& f : films)
  {
    const std::vector<std::size_t>& p = f.Points;
    const bool closed = f.Closed();
    const std::size_t n = closed ? p.size() - 1 : p.size();
    for (std::size_t k = closed ? 0 : 1; k < (closed ? n : n - 1); ++k)
    {
      grad[p[k]] = 0.5 * Perp(x[p[k + 1 == n ? 0 : k + 1]] - x[p[k == 0 ? n - 1 : k - 1]]);
    }
    if (!closed)
    {
      // Relative to the end itself: the absolute terms cancel between the
      // two films of a region at the junction.
      const Vec2 gs = 0.5 * Perp(x[p[1]] - x[p[0]]);
      const Vec2 ge = -0.5 * Perp(x[p[n - 2]] - x[p[n - 1]]);
      for (int side = 0; side < 2; ++side)
      {
        const int r = side == 0 ? f.Left : f.Right;
        const double sign = side == 0 ? 1.0 : -1.0;
        if (r >= 0)
        {
          add(p[0], r, sign * gs);
          add(p[n - 1], r, sign * ge);
        }
      }
    }
  }
}

/// G_rs = sum_i grad_i A_r . grad_i A_s / m_i (sparse: regions that share a film).
Eigen::SparseMatrix<double> GramMatrix(const std::vector<FoamFilm>& films, const std::vector<Vec2>& grad,
  const std::vector<JunctionGradient>& junction, const NodeMasses& mass, std::size_t regions)
{
  std::vector<Eigen::Triplet<double>> triplets;
  for (const FoamFilm& f : films)
  {
    const std::vector<std::size_t>& p = f.Points;
    const bool closed = f.Closed();
    const std::size_t n = closed ? p.size() - 1 : p.size();
    double w = 0.0;
    for (std::size_t k = closed ? 0 : 1; k < (closed ? n : n - 1); ++k)
    {
      w += Dot(grad[p[k]], grad[p[k]]) / mass.M[p[k]];
    }
    if (f.Left >= 0)
    {
      triplets.emplace_back(f.Left, f.Left, w);
    }
    if (f.Right >= 0)
    {
      triplets.emplace_back(f.Right, f.Right, w);
    }
    if (f.Left >= 0 && f.Right >= 0)
    {
      triplets.emplace_back(f.Left, f.Right, -w);
      triplets.emplace_back(f.Right, f.Left, -w);
    }
  }
  for (std::size_t i = 0; i < junction.size();)
  {
    std::size_t j = i;
    while (j < junction.size() && junction[j].Vertex == junction[i].Vertex)
    {
      ++j;
    }
    for (std::size_t a = i; a < j; ++a)
    {
      for (std::size_t b = i; b < j && junction[a].Region >= 0; ++b)
      {
        if (junction[b].Region < 0)
        {
          continue;
        }
        triplets.emplace_back(
          junction[a].Region, junction[b].Region, Dot(junction[a].G, mass.Over(junction[a].Vertex, junction[b].G)));
      }
    }
    i = j;
  }
  Eigen::SparseMatrix<double> G(static_cast<Eigen::Index>(regions), static_cast<Eigen::Index>(regions));
  G.setFromTriplets(triplets.begin(), triplets.end());
  return G;
}

/// x += sum_r lambda_r grad A_r / m.
void ApplyPressure(const std::vector<FoamFilm>& films, const std::vector<Vec2>& grad,
  const std::vector<JunctionGradient>& junction, const NodeMasses& mass, const std::vector<double>& lambda,
  std::vector<Vec2>& x)
{
  auto lam = [&](int r) { return r >= 0 ? lambda[r] : 0.0; };
  for (const FoamFilm& f : films)
  {
    const std::vector<std::size_t>& p = f.Points;
    const bool closed = f.Closed();
    const std::size_t n = closed ? p.size() - 1 : p.size();
    const double dl = lam(f.Left) - lam(f.Right);
    for (std::size_t k = closed ? 0 : 1; k < (closed ? n : n - 1); ++k)
    {
      x[p[k]] = x[p[k]] + (dl / mass.M[p[k]]) * grad[p[k]];
    }
  }
  for (const JunctionGradient& j : junction)
  {
    if (j.Region < 0)
    {
      continue;
    }
    x[j.Vertex] = x[j.Vertex] + mass.Over(j.Vertex, lambda[j.Region] * j.G);
  }
}
} // namespace detail
} // namespace bubbleflow
