/**
 * @file FoamSurfaceTension.cxx
 * @brief The 3D foam's tension system and its conjugate gradient
 * (FoamSurfaceTension.h).
 */
#include "FoamSurfaceTension.h"

#include "SurfaceParallel.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

namespace bubbleflow
{
using surface_detail::ParallelFor;
using surface_detail::ParallelSums;

namespace
{
/// Two vertices are strongly coupled when their entry is this large
/// against the geometric mean of their diagonals. Measured on the
/// 1000-bubble packing's worst step (1200 Jacobi iterations): 0.3 gave 67
/// iterations, 0.2 gave 45, 0.1 gave 34 but with 40 times the groups, whose
/// dense products then cost more than the iterations saved.
constexpr double StrongCoupling = 0.2;
/// A triangle's cotangent enters the stiffness at least at this value: an
/// angle above MaxStiffAngle (a cap) counts as that angle. Why: the exact
/// stiffness is positive semi-definite, but a cap's cotangent (-1e8 at
/// 179.9999 degrees) cancels against its two needle angles' and leaves the
/// system all but singular. On the ellipsoid of 12 bubbles after its
/// contact merge (docs/foams.md) the smallest LDLT pivot of M + s K fell to
/// 4e-7 against a largest of 2e7, the CG's answer was off the direct one by
/// 4e-4 (relative), the caps and needles grew from 37 to 636 in ten steps
/// and the CG then ran 21782 iterations a step without converging. Raising
/// a negative cotangent keeps every triangle's block positive semi-definite
/// (cot a cot b + cot b cot c + cot c cot a only grows from its exact 1) and
/// stiffer; with the caps so bounded the CG stayed under 40 iterations on
/// the same run. Below MaxStiffAngle (every triangle of a foam near rest,
/// whose remesher keeps the films Delaunay) nothing changes.
constexpr double MaxStiffAngleDegrees = 150.0;
const double MinCotangent = 1.0 / std::tan(MaxStiffAngleDegrees * 3.14159265358979323846 / 180.0);
/// The largest group inverted exactly (a few corners and their needles).
constexpr std::size_t MaxGroupSize = 8;

inline Vec3 Hadamard(Vec3 a, Vec3 b) { return { a.x * b.x, a.y * b.y, a.z * b.z }; }

/// num[k] / den[k] per coordinate, 0 where it has converged or den[k] <= 0.
Vec3 Ratios(const std::array<double, 3>& num, const std::array<double, 3>& den, const std::array<bool, 3>& done)
{
  const auto ratio = [&](int k) { return done[k] || !(den[k] > 0.0) ? 0.0 : num[k] / den[k]; };
  return { ratio(0), ratio(1), ratio(2) };
}

std::size_t FindRoot(std::vector<std::size_t>& parent, std::size_t i)
{
  while (parent[i] != i)
  {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}
} // namespace

void FoamTensionSystem::Assemble(
  const FoamSurface& foam, const FoamConnectivity& c, const std::vector<double>& mass, double s)
{
  const std::size_t nv = foam.X.size(), ne = c.Edges.size();
  // Each triangle's cotangent weights go to its edges (edge k + 1 faces
  // corner k): one pass, no triplets to sort.
  std::vector<double>& weight = this->EdgeWeight;
  weight.assign(ne, 0.0);
  for (std::size_t t = 0; t < foam.Triangles.size(); ++t)
  {
    const Triangle& tri = foam.Triangles[t];
    const double area2 = Norm(Cross(foam.X[tri[1]] - foam.X[tri[0]], foam.X[tri[2]] - foam.X[tri[0]]));
    if (!(area2 > 0.0))
    {
      continue;
    }
    for (int k = 0; k < 3; ++k)
    {
      const Vec3 o = foam.X[tri[k]];
      const double cot = std::max(Dot(foam.X[tri[(k + 1) % 3]] - o, foam.X[tri[(k + 2) % 3]] - o) / area2, MinCotangent);
      weight[c.TriangleEdges[t][(k + 1) % 3]] += 0.5 * s * cot;
    }
  }
  this->RowStart.assign(nv + 1, 0);
  for (const auto& e : c.Edges)
  {
    ++this->RowStart[e[0] + 1];
    ++this->RowStart[e[1] + 1];
  }
  for (std::size_t v = 0; v < nv; ++v)
  {
    this->RowStart[v + 1] += this->RowStart[v];
  }
  // The edges are sorted by (low end, high end): filling in their order puts
  // every row's columns in ascending order.
  this->Column.resize(this->RowStart[nv]);
  this->Value.resize(this->RowStart[nv]);
  this->Diagonal.assign(mass.begin(), mass.end());
  std::vector<std::size_t> fill(this->RowStart.begin(), this->RowStart.end() - 1);
  for (std::size_t e = 0; e < ne; ++e)
  {
    const std::size_t a = c.Edges[e][0], b = c.Edges[e][1];
    this->Column[fill[a]] = static_cast<std::uint32_t>(b);
    this->Value[fill[a]++] = -weight[e];
    this->Column[fill[b]] = static_cast<std::uint32_t>(a);
    this->Value[fill[b]++] = -weight[e];
    this->Diagonal[a] += weight[e];
    this->Diagonal[b] += weight[e];
  }
  this->BuildPreconditioner(c, weight);
}

void FoamTensionSystem::BuildPreconditioner(const FoamConnectivity& c, const std::vector<double>& weight)
{
  const std::size_t nv = this->Diagonal.size();
  this->InverseDiagonal.resize(nv);
  for (std::size_t v = 0; v < nv; ++v)
  {
    this->InverseDiagonal[v] = 1.0 / this->Diagonal[v];
  }
  this->GroupStart.assign(1, 0);
  this->GroupVertex.clear();
  this->InverseStart.assign(1, 0);
  this->GroupInverse.clear();
  std::vector<std::pair<std::size_t, std::size_t>> byGroup;
  this->StrongGroups(c, weight, byGroup);
  for (std::size_t i = 0; i < byGroup.size();)
  {
    std::size_t j = i;
    std::vector<std::size_t> members;
    for (; j < byGroup.size() && byGroup[j].first == byGroup[i].first; ++j)
    {
      members.push_back(byGroup[j].second);
    }
    this->AddGroup(members);
    i = j;
  }
}

void FoamTensionSystem::StrongGroups(const FoamConnectivity& c, const std::vector<double>& weight,
  std::vector<std::pair<std::size_t, std::size_t>>& byGroup) const
{
  byGroup.clear();
  std::vector<std::pair<double, std::size_t>> strong;
  for (std::size_t e = 0; e < c.Edges.size(); ++e)
  {
    const std::size_t a = c.Edges[e][0], b = c.Edges[e][1];
    const double coupling = std::abs(weight[e]) / std::sqrt(this->Diagonal[a] * this->Diagonal[b]);
    if (coupling > StrongCoupling)
    {
      strong.emplace_back(-coupling, e);
    }
  }
  if (strong.empty())
  {
    return;
  }
  // Strongest first, each group at most MaxGroupSize: union-find.
  std::sort(strong.begin(), strong.end());
  std::vector<std::size_t> parent(this->Diagonal.size()), size(this->Diagonal.size(), 1);
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& item : strong)
  {
    const std::size_t ra = FindRoot(parent, c.Edges[item.second][0]);
    const std::size_t rb = FindRoot(parent, c.Edges[item.second][1]);
    if (ra != rb && size[ra] + size[rb] <= MaxGroupSize)
    {
      parent[std::max(ra, rb)] = std::min(ra, rb);
      size[std::min(ra, rb)] += size[std::max(ra, rb)];
    }
  }
  // (root, vertex): each group's vertices together, in ascending order.
  for (const auto& item : strong)
  {
    for (const std::size_t v : c.Edges[item.second])
    {
      byGroup.emplace_back(FindRoot(parent, v), v);
    }
  }
  std::sort(byGroup.begin(), byGroup.end());
  byGroup.erase(std::unique(byGroup.begin(), byGroup.end()), byGroup.end());
}

void FoamTensionSystem::AddGroup(const std::vector<std::size_t>& members)
{
  // The group's block of the matrix, inverted by Cholesky (a principal
  // block of a positive definite matrix); should that fail, its vertices
  // stay with Jacobi.
  const Eigen::Index n = static_cast<Eigen::Index>(members.size());
  Eigen::MatrixXd block = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index a = 0; a < n; ++a)
  {
    const std::size_t v = members[static_cast<std::size_t>(a)];
    block(a, a) = this->Diagonal[v];
    for (std::size_t k = this->RowStart[v]; k < this->RowStart[v + 1]; ++k)
    {
      const auto hit = std::find(members.begin(), members.end(), this->Column[k]);
      if (hit != members.end())
      {
        block(a, hit - members.begin()) = this->Value[k];
      }
    }
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(block);
  if (n < 2 || llt.info() != Eigen::Success)
  {
    return;
  }
  const Eigen::MatrixXd inverse = llt.solve(Eigen::MatrixXd::Identity(n, n));
  for (Eigen::Index a = 0; a < n; ++a)
  {
    this->GroupVertex.push_back(members[static_cast<std::size_t>(a)]);
    this->InverseDiagonal[members[static_cast<std::size_t>(a)]] = 0.0;
    for (Eigen::Index b = 0; b < n; ++b)
    {
      this->GroupInverse.push_back(inverse(a, b));
    }
  }
  this->GroupStart.push_back(this->GroupVertex.size());
  this->InverseStart.push_back(this->GroupInverse.size());
}

void FoamTensionSystem::Precondition(const Vec3* r, Vec3* z, int threads) const
{
  const double* inverse = this->InverseDiagonal.data();
  ParallelFor(this->Diagonal.size(), threads, [=](std::size_t v) { z[v] = inverse[v] * r[v]; });
  ParallelFor(this->GroupStart.size() - 1, threads, [&](std::size_t g) {
    const std::size_t begin = this->GroupStart[g], n = this->GroupStart[g + 1] - begin;
    const double* block = this->GroupInverse.data() + this->InverseStart[g];
    for (std::size_t a = 0; a < n; ++a)
    {
      Vec3 sum{};
      for (std::size_t b = 0; b < n; ++b)
      {
        sum += block[a * n + b] * r[this->GroupVertex[begin + b]];
      }
      z[this->GroupVertex[begin + a]] = sum;
    }
  });
}

int FoamTensionSystem::Solve(const std::vector<Vec3>& b, std::vector<Vec3>& x, double tolerance, int maxIterations,
  int threads)
{
  const std::size_t nv = this->Diagonal.size();
  this->R.resize(nv);
  this->Z.resize(nv);
  this->P.resize(nv);
  this->Q.resize(nv);
  const double* diagonal = this->Diagonal.data();
  const double* value = this->Value.data();
  const std::uint32_t* column = this->Column.data();
  const std::size_t* rowStart = this->RowStart.data();
  auto multiply = [=](const Vec3* p, std::size_t v) {
    Vec3 out = diagonal[v] * p[v];
    for (std::size_t e = rowStart[v]; e < rowStart[v + 1]; ++e)
    {
      out += value[e] * p[column[e]];
    }
    return out;
  };
  const Vec3* bp = b.data();
  Vec3* xp = x.data();
  Vec3* rp = this->R.data();
  Vec3* zp = this->Z.data();
  Vec3* pp = this->P.data();
  Vec3* qp = this->Q.data();
  const auto squares = [](Vec3 u, Vec3 w, std::array<double, 3>& acc) {
    acc[0] += u.x * w.x;
    acc[1] += u.y * w.y;
    acc[2] += u.z * w.z;
  };
  const std::array<double, 3> bb = ParallelSums<3>(nv, threads, [=](std::size_t v, std::array<double, 3>& acc) {
    squares(bp[v], bp[v], acc);
  });
  std::array<double, 3> rr = ParallelSums<3>(nv, threads, [=](std::size_t v, std::array<double, 3>& acc) {
    rp[v] = bp[v] - multiply(xp, v);
    squares(rp[v], rp[v], acc);
  });
  // Each coordinate is its own system with the same matrix: one pass over
  // the matrix serves all three, a coordinate that has converged stops
  // moving (so each ends where a separate solve would).
  std::array<double, 3> threshold{};
  std::array<bool, 3> done{};
  const auto converged = [&]() {
    for (int k = 0; k < 3; ++k)
    {
      threshold[k] = std::max(tolerance * tolerance * bb[k], std::numeric_limits<double>::min());
      done[k] = done[k] || bb[k] == 0.0 || rr[k] < threshold[k];
    }
    return done[0] && done[1] && done[2];
  };
  if (bb[0] == 0.0 || bb[1] == 0.0 || bb[2] == 0.0)
  {
    // A zero right-hand side has the solution zero (as Eigen's CG returns).
    const Vec3 keep{ bb[0] == 0.0 ? 0.0 : 1.0, bb[1] == 0.0 ? 0.0 : 1.0, bb[2] == 0.0 ? 0.0 : 1.0 };
    ParallelFor(nv, threads, [=](std::size_t v) { xp[v] = Hadamard(keep, xp[v]); });
  }
  if (converged())
  {
    return 0;
  }
  this->Precondition(rp, zp, threads);
  std::array<double, 3> rz = ParallelSums<3>(nv, threads, [=](std::size_t v, std::array<double, 3>& acc) {
    pp[v] = zp[v];
    squares(rp[v], zp[v], acc);
  });
  int it = 0;
  while (it < maxIterations)
  {
    const std::array<double, 3> pq = ParallelSums<3>(nv, threads, [=](std::size_t v, std::array<double, 3>& acc) {
      qp[v] = multiply(pp, v);
      squares(pp[v], qp[v], acc);
    });
    const Vec3 alpha = Ratios(rz, pq, done);
    rr = ParallelSums<3>(nv, threads, [=](std::size_t v, std::array<double, 3>& acc) {
      xp[v] += Hadamard(alpha, pp[v]);
      rp[v] = rp[v] - Hadamard(alpha, qp[v]);
      squares(rp[v], rp[v], acc);
    });
    ++it;
    if (!std::isfinite(rr[0] + rr[1] + rr[2]))
    {
      return -1;
    }
    if (converged())
    {
      return it;
    }
    this->Precondition(rp, zp, threads);
    const std::array<double, 3> next = ParallelSums<3>(nv, threads, [=](std::size_t v, std::array<double, 3>& acc) {
      squares(rp[v], zp[v], acc);
    });
    const Vec3 beta = Ratios(next, rz, done);
    ParallelFor(nv, threads, [=](std::size_t v) { pp[v] = zp[v] + Hadamard(beta, pp[v]); });
    rz = next;
  }
  return -2;
}

} // namespace bubbleflow
