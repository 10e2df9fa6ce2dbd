// BubbleFlow: remeshing a bubble loop to its target edge length. See BubbleSolver.h.
#include "BubbleSolver.h"
#include "CurveMath.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace bubbleflow
{

namespace
{
/// Largest number of vertices a loop may reach by splitting (protects the
/// session's memory against a blow-up; the solver reports a runaway well
/// before, see RunawayGrowthFactor in BubbleSolver.cxx).
constexpr std::size_t MaxLoopVertices = 20000000;
} // namespace

void BubbleSolver::RemeshLoop(BubbleLoop& loop) const
{
  const double h = this->EdgeLength;
  if (!(h > 0.0))
  {
    return;
  }
  std::vector<Vec2>& x = loop.X;
  std::vector<Vec2>& v = loop.V;
  const double refine = this->Params.CurvatureRefinement;

  // Target length of edge (i, i+1): EdgeLength, or with CurvatureRefinement
  // c > 0, EdgeLength / (1 + c h kappa) where the curve bends (kappa the
  // larger curvature of the edge's ends), never below EdgeLength / 8.
  std::vector<double> target;
  auto updateTargets = [&]() {
    if (!(refine > 0.0))
    {
      return;
    }
    const std::size_t n = x.size();
    std::vector<double> kappa(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      const Vec2 ep = x[i] - x[(i + n - 1) % n];
      const Vec2 en = x[(i + 1) % n] - x[i];
      const double lp = Norm(ep), ln = Norm(en);
      kappa[i] = (lp > 0.0 && ln > 0.0) ? std::abs(Cross(ep, en)) / (lp * ln) / (0.5 * (lp + ln)) : 0.0;
    }
    target.resize(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      const double k = std::max(kappa[i], kappa[(i + 1) % n]);
      target[i] = std::max(h / 8.0, h / (1.0 + refine * h * k));
    }
  };
  auto edgeTarget = [&](std::size_t i) { return refine > 0.0 ? target[i] : h; };

  // Collapse edges shorter than half their target into their midpoint
  // (repeat until none).
  for (int pass = 0; pass < 64; ++pass)
  {
    const std::size_t n = x.size();
    if (n <= 3)
    {
      break;
    }
    updateTargets();
    bool any = false;
    if (refine > 0.0)
    {
      for (std::size_t i = 0; i < n; ++i)
      {
        const Vec2 e = x[i + 1 == n ? 0 : i + 1] - x[i];
        const double lo = 0.5 * target[i];
        any = any || Dot(e, e) < lo * lo;
      }
    }
    else
    {
      // The common case, uniform edges: a branch-free scan (every step).
      const double lo2 = 0.25 * h * h;
      for (std::size_t i = 0; i + 1 < n; ++i)
      {
        const Vec2 e = x[i + 1] - x[i];
        any |= Dot(e, e) < lo2;
      }
      const Vec2 e = x[0] - x[n - 1];
      any |= Dot(e, e) < lo2;
    }
    if (!any)
    {
      break;
    }
    std::vector<Vec2> nx, nv;
    nx.reserve(n);
    nv.reserve(n);
    std::vector<char> removed(n, 0);
    std::size_t kept = n;
    for (std::size_t i = 0; i < n && kept > 3; ++i)
    {
      const std::size_t j = (i + 1) % n;
      if (removed[i] || removed[j])
      {
        continue;
      }
      if (Norm(x[j] - x[i]) < 0.5 * edgeTarget(i))
      {
        // merge j into i; i takes the midpoint
        x[i] = 0.5 * (x[i] + x[j]);
        v[i] = 0.5 * (v[i] + v[j]);
        removed[j] = 1;
        --kept;
        ++i; // j is gone; its next edge is checked in the next pass
      }
    }
    for (std::size_t i = 0; i < n; ++i)
    {
      if (!removed[i])
      {
        nx.push_back(x[i]);
        nv.push_back(v[i]);
      }
    }
    x.swap(nx);
    v.swap(nv);
  }

  // Split edges longer than 1.5 x their target into pieces of at most the
  // target, new points on a Catmull-Rom spline through the neighbours,
  // velocities interpolated.
  updateTargets();
  const std::size_t n = x.size();
  // Counted in double: with a tiny EdgeLength, l / h may not fit an integer.
  double extraCount = 0.0;
  const double hi2 = 2.25 * h * h;
  for (std::size_t i = 0; i < n; ++i)
  {
    const Vec2 e = x[i + 1 == n ? 0 : i + 1] - x[i];
    const double l2 = Dot(e, e);
    if (refine > 0.0 ? l2 > 2.25 * target[i] * target[i] : l2 > hi2)
    {
      extraCount += std::ceil(std::sqrt(l2) / edgeTarget(i)) - 1.0;
    }
  }
  if (!(extraCount > 0.0) || static_cast<double>(n) + extraCount > static_cast<double>(MaxLoopVertices))
  {
    return;
  }
  const std::size_t extra = static_cast<std::size_t>(extraCount);
  std::vector<Vec2> nx, nv;
  nx.reserve(n + extra);
  nv.reserve(n + extra);
  for (std::size_t i = 0; i < n; ++i)
  {
    const std::size_t j = (i + 1) % n;
    nx.push_back(x[i]);
    nv.push_back(v[i]);
    const double l = Norm(x[j] - x[i]);
    const double he = edgeTarget(i);
    if (l > 1.5 * he)
    {
      const int pieces = static_cast<int>(std::ceil(l / he));
      const Vec2 p0 = x[(i + n - 1) % n];
      const Vec2 p3 = x[(j + 1) % n];
      for (int k = 1; k < pieces; ++k)
      {
        const double u = static_cast<double>(k) / pieces;
        nx.push_back(CatmullRom(p0, x[i], x[j], p3, u));
        nv.push_back((1.0 - u) * v[i] + u * v[j]);
      }
    }
  }
  x.swap(nx);
  v.swap(nv);
}

} // namespace bubbleflow
