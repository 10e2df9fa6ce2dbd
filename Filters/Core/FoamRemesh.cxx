/**
 * @file FoamRemesh.cxx
 * @brief Remeshing a foam network film by film (FoamSolver.h step 1): edges
 * kept in [0.5, 1.5] x EdgeLength, junctions fixed, and the vertex arrays
 * renumbered compactly.
 */
#include "FoamSolver.h"
#include "CurveMath.h"

#include <cmath>
#include <limits>

namespace bubbleflow
{

namespace
{
/// Largest number of new vertices one film may get by splitting (memory
/// guard; the solver reports a runaway long before).
constexpr double MaxFilmVertices = 2e7;

/// One film's positions and velocities while it is resampled. Open films
/// keep their first and last vertex (junctions); closed films are cyclic.
struct FilmSamples
{
  std::vector<Vec2> X, V;
  bool Closed{ false };

  void Collapse(double h)
  {
    for (int pass = 0; pass < 64; ++pass)
    {
      const std::size_t n = this->X.size();
      const std::size_t minimum = this->Closed ? 3 : 2;
      const std::size_t edges = this->Closed ? n : n - 1;
      std::vector<char> removed(n, 0);
      std::size_t kept = n;
      bool any = false;
      for (std::size_t i = 0; i < edges && kept > minimum; ++i)
      {
        const std::size_t j = i + 1 == n ? 0 : i + 1;
        if (removed[i] || removed[j] || !(Norm(this->X[j] - this->X[i]) < 0.5 * h))
        {
          continue;
        }
        const bool fixedI = !this->Closed && i == 0;
        const bool fixedJ = !this->Closed && j == n - 1;
        if (fixedI && fixedJ)
        {
          continue; // a film of one edge between two junctions stays
        }
        if (fixedJ)
        {
          removed[i] = 1; // the interior vertex goes, the junction stays
        }
        else
        {
          if (!fixedI)
          {
            this->X[i] = 0.5 * (this->X[i] + this->X[j]);
            this->V[i] = 0.5 * (this->V[i] + this->V[j]);
          }
          removed[j] = 1;
          ++i; // j is gone; its next edge waits for the next pass
        }
        --kept;
        any = true;
      }
      if (!any)
      {
        return;
      }
      std::size_t m = 0;
      for (std::size_t i = 0; i < n; ++i)
      {
        if (!removed[i])
        {
          this->X[m] = this->X[i];
          this->V[m] = this->V[i];
          ++m;
        }
      }
      this->X.resize(m);
      this->V.resize(m);
    }
  }

  void Split(double h)
  {
    const std::size_t n = this->X.size();
    const std::size_t edges = this->Closed ? n : n - 1;
    double extra = 0.0;
    for (std::size_t i = 0; i < edges; ++i)
    {
      const double l = Norm(this->X[i + 1 == n ? 0 : i + 1] - this->X[i]);
      if (l > 1.5 * h)
      {
        extra += std::ceil(l / h) - 1.0;
      }
    }
    if (!(extra > 0.0) || static_cast<double>(n) + extra > MaxFilmVertices)
    {
      return;
    }
    std::vector<Vec2> nx, nv;
    nx.reserve(n + static_cast<std::size_t>(extra));
    nv.reserve(nx.capacity());
    for (std::size_t i = 0; i < n; ++i)
    {
      nx.push_back(this->X[i]);
      nv.push_back(this->V[i]);
      if (i == edges)
      {
        break;
      }
      const std::size_t j = i + 1 == n ? 0 : i + 1;
      const double l = Norm(this->X[j] - this->X[i]);
      if (!(l > 1.5 * h))
      {
        continue;
      }
      // Outer spline points: the neighbours, or at a junction the end itself.
      const Vec2 p0 = this->Closed ? this->X[(i + n - 1) % n] : this->X[i == 0 ? 0 : i - 1];
      const Vec2 p3 = this->Closed ? this->X[(j + 1) % n] : this->X[j + 1 < n ? j + 1 : j];
      const int pieces = static_cast<int>(std::ceil(l / h));
      for (int k = 1; k < pieces; ++k)
      {
        const double u = static_cast<double>(k) / pieces;
        nx.push_back(CatmullRom(p0, this->X[i], this->X[j], p3, u));
        nv.push_back((1.0 - u) * this->V[i] + u * this->V[j]);
      }
    }
    this->X.swap(nx);
    this->V.swap(nv);
  }
};
} // namespace

bool FoamSolver::NeedsRemesh() const
{
  const double h = this->EdgeLength;
  if (!(h > 0.0))
  {
    return false;
  }
  const double lo2 = 0.25 * h * h, hi2 = 2.25 * h * h;
  const std::vector<Vec2>& x = this->Net.X;
  for (const FoamFilm& f : this->Net.Films)
  {
    const std::vector<std::size_t>& p = f.Points;
    const std::size_t edges = p.size() - 1;
    const bool twoJunctions = !f.Closed() && edges == 1;
    for (std::size_t k = 0; k < edges; ++k)
    {
      const Vec2 e = x[p[k + 1]] - x[p[k]];
      const double l2 = Dot(e, e);
      if (l2 > hi2 || (l2 < lo2 && !twoJunctions && !(f.Closed() && edges <= 3)))
      {
        return true;
      }
    }
  }
  return false;
}

void FoamSolver::Remesh()
{
  const double h = this->EdgeLength;
  const bool resample = this->Params.Remesh && h > 0.0;
  const std::vector<Vec2>& x = this->Net.X;
  const std::vector<Vec2>& v = this->Net.V;
  constexpr std::size_t Unset = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> endId(x.size(), Unset); // junction: old id -> new id
  std::vector<Vec2> nx, nv;
  nx.reserve(x.size() + x.size() / 8);
  nv.reserve(nx.capacity());
  auto junction = [&](std::size_t old) {
    if (endId[old] == Unset)
    {
      endId[old] = nx.size();
      nx.push_back(x[old]);
      nv.push_back(v[old]);
    }
    return endId[old];
  };
  FilmSamples s;
  for (FoamFilm& f : this->Net.Films)
  {
    s.Closed = f.Closed();
    const std::size_t n = s.Closed ? f.Points.size() - 1 : f.Points.size();
    s.X.resize(n);
    s.V.resize(n);
    for (std::size_t k = 0; k < n; ++k)
    {
      s.X[k] = x[f.Points[k]];
      s.V[k] = v[f.Points[k]];
    }
    if (resample)
    {
      s.Collapse(h);
      s.Split(h);
    }
    const std::size_t m = s.X.size();
    std::vector<std::size_t> ids(s.Closed ? m + 1 : m);
    const std::size_t first = s.Closed ? 0 : 1;
    const std::size_t last = s.Closed ? m : m - 1;
    if (!s.Closed)
    {
      ids.front() = junction(f.Points.front());
    }
    for (std::size_t k = first; k < last; ++k)
    {
      ids[k] = nx.size();
      nx.push_back(s.X[k]);
      nv.push_back(s.V[k]);
    }
    if (s.Closed)
    {
      ids.back() = ids.front();
    }
    else
    {
      ids.back() = junction(f.Points.back());
    }
    f.Points.swap(ids);
  }
  this->Net.X.swap(nx);
  this->Net.V.swap(nv);
  this->CurvatureData.assign(this->Net.X.size(), 0.0);
  this->DriveData.assign(this->Net.X.size(), Vec2{});
  this->Orphans = false;
}

} // namespace bubbleflow
