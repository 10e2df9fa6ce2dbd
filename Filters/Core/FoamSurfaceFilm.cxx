/**
 * @file FoamSurfaceFilm.cxx
 * @brief The soap film on a 3D foam (FoamSurfaceFilm.h) and the film of
 * FoamSurfaceSolver: starting or continuing it, its liquid per cluster,
 * the rescale, drainage and spreading at a step's geometry, the stretch of
 * the move, and the clusters' totals through contact merges.
 */
#include "FoamSurfaceFilm.h"
#include "FoamSurfaceSolver.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace bubbleflow
{

namespace
{

int Find(std::vector<int>& parent, int a)
{
  while (parent[a] != a)
  {
    parent[a] = parent[parent[a]];
    a = parent[a];
  }
  return a;
}

void Join(std::vector<int>& parent, int a, int b)
{
  a = Find(parent, a);
  b = Find(parent, b);
  if (a != b)
  {
    parent[std::max(a, b)] = std::min(a, b);
  }
}

/// The bubble of a triangle (one side that is not the outside).
int TriangleBubble(const RegionPair& r) { return r[0] >= 0 ? r[0] : r[1]; }

} // namespace

int FoamClusters(const FoamSurface& foam, std::vector<int>& bubbleCluster, std::vector<int>* vertexCluster)
{
  const int n = FoamBubbleCount(foam);
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<int> vertexBubble(foam.X.size(), -1);
  for (std::size_t t = 0; t < foam.Triangles.size(); ++t)
  {
    const RegionPair& r = foam.Regions[t];
    const int b = TriangleBubble(r);
    if (b < 0)
    {
      continue;
    }
    if (r[0] >= 0 && r[1] >= 0)
    {
      Join(parent, r[0], r[1]);
    }
    for (std::size_t v : foam.Triangles[t])
    {
      if (vertexBubble[v] < 0)
      {
        vertexBubble[v] = b;
      }
      else
      {
        Join(parent, vertexBubble[v], b);
      }
    }
  }
  bubbleCluster.assign(static_cast<std::size_t>(n), -1);
  std::vector<int> id(static_cast<std::size_t>(n), -1);
  int count = 0;
  for (int b = 0; b < n; ++b)
  {
    const int root = Find(parent, b);
    if (id[root] < 0)
    {
      id[root] = count++;
    }
    bubbleCluster[b] = id[root];
  }
  if (vertexCluster)
  {
    vertexCluster->assign(foam.X.size(), 0);
    for (std::size_t v = 0; v < foam.X.size(); ++v)
    {
      (*vertexCluster)[v] = vertexBubble[v] >= 0 ? bubbleCluster[vertexBubble[v]] : 0;
    }
  }
  return count;
}

std::vector<double> FoamInitialThickness(const FoamSurface& foam, const FilmParameters& p)
{
  std::vector<int> bubbleCluster, vertexCluster;
  const int nc = FoamClusters(foam, bubbleCluster, &vertexCluster);
  const double g = Norm(p.Gravity);
  const Vec3 up = g > 0.0 ? (-1.0 / g) * p.Gravity : Vec3{ 0.0, 0.0, 1.0 };
  std::vector<double> lo(static_cast<std::size_t>(std::max(nc, 1)), HUGE_VAL), hi(lo.size(), -HUGE_VAL);
  for (std::size_t v = 0; v < foam.X.size(); ++v)
  {
    const std::size_t c = static_cast<std::size_t>(vertexCluster[v]);
    const double z = Dot(foam.X[v], up);
    lo[c] = std::min(lo[c], z);
    hi[c] = std::max(hi[c], z);
  }
  std::vector<double> h(foam.X.size(), p.InitialThickness);
  if (p.InitialThicknessGradient != 0.0)
  {
    for (std::size_t v = 0; v < foam.X.size(); ++v)
    {
      const std::size_t c = static_cast<std::size_t>(vertexCluster[v]);
      const double height = Dot(foam.X[v], up) - 0.5 * (lo[c] + hi[c]);
      h[v] = std::max(FilmFloorThickness, p.InitialThickness + p.InitialThicknessGradient * height);
    }
  }
  return h;
}

std::vector<double> FoamClusterLiquid(
  const FoamSurface& foam, const std::vector<double>& mass, const std::vector<int>& vertexCluster, int clusters)
{
  std::vector<std::vector<double>> parts(static_cast<std::size_t>(std::max(clusters, 0)));
  for (std::size_t v = 0; v < foam.H.size() && v < mass.size() && v < vertexCluster.size(); ++v)
  {
    parts[static_cast<std::size_t>(vertexCluster[v])].push_back(foam.H[v] * mass[v]);
  }
  std::vector<double> sum(parts.size(), 0.0);
  for (std::size_t c = 0; c < parts.size(); ++c)
  {
    sum[c] = TotalLiquid(parts[c]);
  }
  return sum;
}

void FoamFilmDrainage::Step(const FoamSurface& foam, const FilmParameters& p, double dt,
  const std::vector<double>& mass, std::vector<double>& liquid)
{
  const std::size_t nv = foam.X.size(), nt = foam.Triangles.size();
  if (!(p.DrainageRate > 0.0) || !(Norm(p.Gravity) > 0.0) || !(dt > 0.0) || liquid.size() != nv ||
    mass.size() != nv)
  {
    return;
  }
  this->Thickness.resize(nv);
  this->Flux.resize(3 * nt);
  this->Out.assign(nv, 0.0);
  for (std::size_t v = 0; v < nv; ++v)
  {
    this->Thickness[v] = mass[v] > 0.0 ? liquid[v] / mass[v] : 0.0;
  }
  for (std::size_t t = 0; t < nt; ++t)
  {
    const Triangle& tri = foam.Triangles[t];
    const double h[3] = { this->Thickness[tri[0]], this->Thickness[tri[1]], this->Thickness[tri[2]] };
    double* f = this->Flux.data() + 3 * t;
    DrainageTriangleFluxes(foam.X[tri[0]], foam.X[tri[1]], foam.X[tri[2]], h, p.Gravity, p.DrainageRate, f);
    for (int k = 0; k < 3; ++k)
    {
      const std::size_t donor = f[k] > 0.0 ? tri[k] : tri[k == 2 ? 0 : k + 1];
      this->Out[donor] += std::abs(f[k]);
    }
  }
  // Each donor's share of its outgoing fluxes that it can afford above the
  // floor (Out becomes the share).
  for (std::size_t v = 0; v < nv; ++v)
  {
    const double out = this->Out[v] * dt;
    const double available = std::max(0.0, liquid[v] - FilmFloorThickness * mass[v]);
    this->Out[v] = out > available ? available / out : 1.0;
  }
  for (std::size_t t = 0; t < nt; ++t)
  {
    const Triangle& tri = foam.Triangles[t];
    const double* f = this->Flux.data() + 3 * t;
    for (int k = 0; k < 3; ++k)
    {
      const std::size_t i = tri[k], j = tri[k == 2 ? 0 : k + 1];
      const std::size_t donor = f[k] > 0.0 ? i : j, receiver = f[k] > 0.0 ? j : i;
      const double moved = (this->Out[donor] * std::abs(f[k])) * dt;
      liquid[donor] -= moved;
      liquid[receiver] += moved;
    }
  }
}

void DiffuseFoamFilm(const FoamSurface& foam, const std::vector<double>& mass, double D, double dt,
  std::vector<double>& liquid, std::vector<double>& scratch)
{
  const std::size_t nv = foam.X.size(), nt = foam.Triangles.size();
  if (!(D > 0.0) || !(dt > 0.0) || liquid.size() != nv || mass.size() != nv)
  {
    return;
  }
  // Per triangle and corner k: the weight of the opposite edge, max(0, cot / 2).
  std::vector<double> weight(3 * nt, 0.0);
  scratch.assign(nv, 0.0);
  for (std::size_t t = 0; t < nt; ++t)
  {
    const Triangle& tri = foam.Triangles[t];
    for (int k = 0; k < 3; ++k)
    {
      const Vec3 a = foam.X[tri[(k + 1) % 3]] - foam.X[tri[k]], b = foam.X[tri[(k + 2) % 3]] - foam.X[tri[k]];
      const double s = Norm(Cross(a, b));
      const double w = s > 0.0 ? std::max(0.0, 0.5 * Dot(a, b) / s) : 0.0;
      weight[3 * t + k] = w;
      scratch[tri[(k + 1) % 3]] += w;
      scratch[tri[(k + 2) % 3]] += w;
    }
  }
  double rate = 0.0;
  for (std::size_t v = 0; v < nv; ++v)
  {
    if (mass[v] > 0.0)
    {
      rate = std::max(rate, D * scratch[v] / mass[v]);
    }
  }
  const int substeps = static_cast<int>(std::min(256.0, std::max(1.0, std::ceil(dt * rate / 0.45))));
  const double ds = dt / substeps;
  // Where even 256 substeps are too long (a needle triangle's cotangent
  // after a contact merge), the vertex's edges are slowed to the stable
  // limit: edge (i, j) by min(c_i, c_j), c_v = min(1, 0.45 m_v / (D ds
  // sum_j w_vj)). Still antisymmetric, and no vertex gives more than it has.
  std::vector<double> limit(nv, 1.0);
  for (std::size_t v = 0; v < nv; ++v)
  {
    const double r = D * ds * scratch[v];
    limit[v] = r > 0.45 * mass[v] ? 0.45 * mass[v] / r : 1.0;
  }
  std::vector<double>& h = scratch;
  for (int s = 0; s < substeps; ++s)
  {
    for (std::size_t v = 0; v < nv; ++v)
    {
      h[v] = mass[v] > 0.0 ? liquid[v] / mass[v] : 0.0;
    }
    for (std::size_t t = 0; t < nt; ++t)
    {
      const Triangle& tri = foam.Triangles[t];
      for (int k = 0; k < 3; ++k)
      {
        const std::size_t i = tri[(k + 1) % 3], j = tri[(k + 2) % 3];
        const double flux = D * ds * weight[3 * t + k] * std::min(limit[i], limit[j]) * (h[i] - h[j]);
        liquid[i] -= flux;
        liquid[j] += flux;
      }
    }
  }
}

// ---------------------------------------------------------------------------
// FoamSurfaceSolver's film.

void FoamSurfaceSolver::SetFilmParameters(const FilmParameters& p)
{
  this->Film = p;
  if (!p.Enabled)
  {
    this->State.H.clear();
    this->LiquidTotal.clear();
  }
  else if (this->State.H.size() != this->State.X.size() || this->LiquidTotal.empty())
  {
    this->StartFilm();
  }
}

void FoamSurfaceSolver::StartFilm()
{
  this->LiquidTotal.clear();
  if (!this->Film.Enabled || this->State.X.empty())
  {
    this->State.H.clear();
    return;
  }
  if (this->State.H.size() != this->State.X.size())
  {
    this->State.H = FoamInitialThickness(this->State, this->Film);
  }
  this->CountLiquid();
}

void FoamSurfaceSolver::CountLiquid()
{
  const int n = FoamClusters(this->State, this->BubbleCluster, &this->VertexCluster);
  this->LiquidTotal = FoamClusterLiquid(this->State, FoamVertexAreas(this->State), this->VertexCluster, n);
}

bool FoamSurfaceSolver::SetFilmThickness(const std::vector<double>& thicknessNm, std::string& error)
{
  FoamSurface trial;
  trial.X = this->State.X;
  trial.Triangles = this->State.Triangles;
  trial.Regions = this->State.Regions;
  trial.H = thicknessNm;
  if (thicknessNm.size() != this->State.X.size())
  {
    error = "the film thickness has " + std::to_string(thicknessNm.size()) + " values for " +
      std::to_string(this->State.X.size()) + " foam points: give one per point";
    return false;
  }
  if (!ValidateFoam(trial, error, false))
  {
    return false;
  }
  this->Film.Enabled = true;
  this->State.H = thicknessNm;
  this->CountLiquid();
  return true;
}

std::vector<double> FoamSurfaceSolver::FilmLiquid() const
{
  // The carried thickness at the current positions, scaled per cluster so
  // that its liquid is the cluster's total exactly.
  const FoamSurface& f = this->State;
  if (f.H.empty() || f.H.size() != f.X.size() || this->VertexCluster.size() != f.X.size())
  {
    return {};
  }
  const std::vector<double> mass = FoamVertexAreas(f);
  const std::vector<double> sum =
    FoamClusterLiquid(f, mass, this->VertexCluster, static_cast<int>(this->LiquidTotal.size()));
  std::vector<double> liquid(f.X.size());
  for (std::size_t v = 0; v < liquid.size(); ++v)
  {
    const std::size_t c = static_cast<std::size_t>(this->VertexCluster[v]);
    liquid[v] = f.H[v] * mass[v] * (sum[c] > 0.0 ? this->LiquidTotal[c] / sum[c] : 1.0);
  }
  return liquid;
}

std::vector<double> FoamSurfaceSolver::FilmThickness() const
{
  const std::vector<double> liquid = this->FilmLiquid();
  return liquid.empty() ? liquid : FilmThicknessFromLiquid(liquid, FoamVertexAreas(this->State));
}

double FoamSurfaceSolver::LiquidVolume() const { return TotalLiquid(this->FilmLiquid()); }

void FoamSurfaceSolver::ConserveAndSpreadFilm()
{
  // At the step's geometry (after remeshing; Mass the lumped areas): each
  // cluster's thickness scaled so that its liquid is its total exactly
  // (the remeshing's averages and the last move kept thickness, not
  // liquid), then drainage and spreading as liquid on these areas.
  FoamSurface& f = this->State;
  const std::size_t nv = f.X.size();
  if (f.H.size() != nv)
  {
    return;
  }
  // The remesher renumbered the vertices: their clusters again (the same
  // clusters, so the same totals).
  this->MergeFilmClusters();
  const std::size_t nc = this->LiquidTotal.size();
  std::vector<double> scale = FoamClusterLiquid(f, this->Mass, this->VertexCluster, static_cast<int>(nc));
  for (std::size_t c = 0; c < nc; ++c)
  {
    scale[c] = scale[c] > 0.0 ? this->LiquidTotal[c] / scale[c] : 1.0;
  }
  for (std::size_t v = 0; v < nv; ++v)
  {
    f.H[v] *= scale[static_cast<std::size_t>(this->VertexCluster[v])];
  }
  const bool drains = this->Film.DrainageRate > 0.0 && Norm(this->Film.Gravity) > 0.0;
  const bool spreads = this->Film.Diffusion > 0.0;
  if (!drains && !spreads)
  {
    return;
  }
  std::vector<double>& liquid = this->FilmLiquidScratch;
  liquid.resize(nv);
  for (std::size_t v = 0; v < nv; ++v)
  {
    liquid[v] = f.H[v] * this->Mass[v];
  }
  const double dt = this->Params.TimeStep;
  if (drains)
  {
    this->Drainage.Step(f, this->Film, dt, this->Mass, liquid);
  }
  if (spreads)
  {
    DiffuseFoamFilm(f, this->Mass, this->Film.Diffusion, dt, liquid, this->FilmScratch);
  }
  for (std::size_t v = 0; v < nv; ++v)
  {
    f.H[v] = this->Mass[v] > 0.0 ? liquid[v] / this->Mass[v] : f.H[v];
  }
}

void FoamSurfaceSolver::StretchFilm()
{
  // As SurfaceSolver::StretchFilm with the area gradient G_i (dArea/dx_i /
  // m_i, at the positions before the move) for H n: the film at a vertex
  // grows in area by dA/A = G_i . (d_i - U), d_i the move and U its
  // cluster's fitted translation (least squares of G_i . U ~ G_i . d_i), so
  // h *= exp(-G_i . (d_i - U)); on a border G_i sums its films'.
  FoamSurface& f = this->State;
  const std::size_t nv = f.X.size();
  if (f.H.size() != nv || this->FilmGradient.size() != nv || this->VertexCluster.size() != nv)
  {
    return;
  }
  const double dt = this->Params.TimeStep;
  const double back = dt / std::exp(-this->Params.Attenuation * dt); // V -> displacement
  std::vector<std::array<double, 9>> sums(this->LiquidTotal.size(), std::array<double, 9>{});
  for (std::size_t v = 0; v < nv; ++v)
  {
    const Vec3& g = this->FilmGradient[v];
    AddTranslationSample(sums[static_cast<std::size_t>(this->VertexCluster[v])], g, this->Mass[v],
      back * Dot(f.V[v], g));
  }
  std::vector<Vec3> translation(sums.size());
  for (std::size_t c = 0; c < sums.size(); ++c)
  {
    translation[c] = FitFilmTranslation(sums[c]);
  }
  for (std::size_t v = 0; v < nv; ++v)
  {
    const Vec3& g = this->FilmGradient[v];
    const Vec3 own = back * f.V[v] - translation[static_cast<std::size_t>(this->VertexCluster[v])];
    f.H[v] = StretchedThickness(f.H[v], -Dot(g, own));
  }
}

void FoamSurfaceSolver::MergeFilmClusters()
{
  // The clusters of the foam as it is now, each with the totals of the old
  // clusters it holds. Contact merging joins clusters and never splits one
  // (bubble ids are kept): each old cluster's total goes to the new cluster
  // of its bubbles (unchanged clusters keep theirs).
  if (this->State.H.size() != this->State.X.size())
  {
    return;
  }
  const std::vector<int> oldCluster = this->BubbleCluster;
  const std::vector<double> oldTotal = this->LiquidTotal;
  const int n = FoamClusters(this->State, this->BubbleCluster, &this->VertexCluster);
  std::vector<double> total(static_cast<std::size_t>(n), 0.0);
  std::vector<int> moved(oldTotal.size(), -1);
  bool mapped = oldCluster.size() == this->BubbleCluster.size();
  for (std::size_t b = 0; b < oldCluster.size() && mapped; ++b)
  {
    const std::size_t c = static_cast<std::size_t>(oldCluster[b]);
    mapped = c < moved.size() && (moved[c] < 0 || moved[c] == this->BubbleCluster[b]);
    if (mapped)
    {
      moved[c] = this->BubbleCluster[b];
    }
  }
  if (!mapped)
  {
    // Not a pure merge (cannot happen with contact merging): the carried
    // liquid, scaled to the old total.
    total = FoamClusterLiquid(this->State, FoamVertexAreas(this->State), this->VertexCluster, n);
    const double now = TotalLiquid(total), before = TotalLiquid(oldTotal);
    for (double& t : total)
    {
      t *= now > 0.0 ? before / now : 1.0;
    }
    this->LiquidTotal = total;
    return;
  }
  std::vector<std::vector<double>> parts(total.size());
  for (std::size_t c = 0; c < moved.size(); ++c)
  {
    if (moved[c] >= 0)
    {
      parts[static_cast<std::size_t>(moved[c])].push_back(oldTotal[c]);
    }
  }
  for (std::size_t c = 0; c < total.size(); ++c)
  {
    total[c] = TotalLiquid(parts[c]);
  }
  this->LiquidTotal = total;
}

} // namespace bubbleflow
