/**
 * @file SurfaceSolverFilm.cxx
 * @brief The soap film of the 3D solver (SurfaceSolver.h, FilmThickness.h):
 * starting and continuing a film, its liquid and thickness at the current
 * positions, and the two steps of the film in SurfaceSolver::Step (the
 * rescale, drainage and spreading at the step's geometry; the stretch of
 * the move).
 */
#include "SurfaceParallel.h"
#include "SurfaceSolver.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace bubbleflow
{
using surface_detail::ParallelFor;
using surface_detail::ParallelSums;

void SurfaceSolver::StartFilm()
{
  this->Thickness.clear();
  this->LiquidTotal.clear();
  if (this->Film.Enabled && !this->Mesh.X.empty())
  {
    this->SetFilmFromLiquid(InitialFilmLiquid(this->Mesh, this->Film));
  }
}

void SurfaceSolver::SetFilmFromLiquid(const std::vector<double>& liquid)
{
  this->Thickness = FilmThicknessFromLiquid(liquid, VertexAreas(this->Mesh));
  this->LiquidTotal.assign(static_cast<std::size_t>(std::max(1, ComponentCount(this->Mesh))), 0.0);
  const std::vector<int> component = this->VertexComponents();
  for (std::size_t v = 0; v < liquid.size(); ++v)
  {
    this->LiquidTotal[static_cast<std::size_t>(component[v])] += liquid[v];
  }
}

std::vector<int> SurfaceSolver::VertexComponents() const
{
  std::vector<int> component(this->Mesh.X.size(), 0);
  for (std::size_t t = 0; t < this->Mesh.Triangles.size(); ++t)
  {
    for (std::size_t v : this->Mesh.Triangles[t])
    {
      component[v] = this->Mesh.Component[t];
    }
  }
  return component;
}

void SurfaceSolver::SetFilmParameters(const FilmParameters& p)
{
  this->Film = p;
  if (!p.Enabled)
  {
    this->Thickness.clear();
    this->LiquidTotal.clear();
  }
  else if (this->Thickness.size() != this->Mesh.X.size())
  {
    this->StartFilm();
  }
}

bool SurfaceSolver::SetFilmThickness(const std::vector<double>& thicknessNm, std::string& error)
{
  if (thicknessNm.size() != this->Mesh.X.size())
  {
    error = "the film thickness has " + std::to_string(thicknessNm.size()) + " values for " +
      std::to_string(this->Mesh.X.size()) + " surface points: give one per point";
    return false;
  }
  for (std::size_t v = 0; v < thicknessNm.size(); ++v)
  {
    if (!(thicknessNm[v] >= 0.0) || !std::isfinite(thicknessNm[v]))
    {
      error = "the film thickness of point " + std::to_string(v) + " is " + std::to_string(thicknessNm[v]) +
        "; thicknesses must be finite numbers of nanometres, 0 or more";
      return false;
    }
  }
  this->Film.Enabled = true;
  this->SetFilmFromLiquid(FilmLiquidFromThickness(this->Mesh, thicknessNm));
  return true;
}

std::vector<double> SurfaceSolver::FilmLiquid() const
{
  // The thickness carried through the step, scaled per bubble so that its
  // liquid at the current positions is the bubble's total exactly.
  if (this->Thickness.empty() || this->Thickness.size() != this->Mesh.X.size())
  {
    return {};
  }
  std::vector<double> liquid = FilmLiquidFromThickness(this->Mesh, this->Thickness);
  const std::vector<int> component = this->VertexComponents();
  std::vector<double> sum(this->LiquidTotal.size(), 0.0);
  for (std::size_t v = 0; v < liquid.size(); ++v)
  {
    sum[static_cast<std::size_t>(component[v])] += liquid[v];
  }
  for (std::size_t v = 0; v < liquid.size(); ++v)
  {
    const std::size_t c = static_cast<std::size_t>(component[v]);
    liquid[v] *= sum[c] > 0.0 ? this->LiquidTotal[c] / sum[c] : 1.0;
  }
  return liquid;
}

std::vector<double> SurfaceSolver::FilmThickness() const
{
  const std::vector<double> liquid = this->FilmLiquid();
  return liquid.empty() ? liquid : FilmThicknessFromLiquid(liquid, VertexAreas(this->Mesh));
}

double SurfaceSolver::LiquidVolume() const
{
  return TotalLiquid(this->FilmLiquid());
}

void SurfaceSolver::StretchFilm()
{
  // The film's material points move with their bubble's translation plus
  // the normal deformation (the shape flow says nothing of the film's own
  // tangential motion, and the mesh's tangential drift is not the film's).
  // The translation U of each bubble is the least-squares fit of its normal
  // displacements, U . n_i ~ d_n,i (the flow moves vertices along their
  // normals, so a bubble that only translates has d_n,i = U . n_i exactly).
  // The rest stretches the film, dA / A = H (d_n - U . n), so
  // h *= exp(-H (d_n - U . n)); otherwise each vertex keeps its thickness
  // moving from area Mass (before the move) to its new lumped area.
  const SurfaceMesh& m = this->Mesh;
  const std::size_t nv = m.X.size();
  const double dt = this->Params.TimeStep;
  const double back = dt / std::exp(-this->Params.Attenuation * dt); // V -> displacement
  std::size_t components = this->TargetVolume.size();
  for (int c : this->VertexComponent)
  {
    components = std::max(components, static_cast<std::size_t>(c) + 1);
  }
  // Per bubble: sum A n n^T (xx, yy, zz, xy, xz, yz) and sum A d_n n.
  std::vector<std::array<double, 9>> sums(components, std::array<double, 9>{});
  auto add = [&](std::size_t v, std::array<double, 9>& S) {
    AddTranslationSample(S, this->Normal[v], this->Mass[v], back * Dot(m.V[v], this->Normal[v]));
  };
  if (components == 1)
  {
    // One bubble (the usual case): the step's threads, deterministic blocks.
    sums[0] = ParallelSums<9>(nv, this->ThreadCount(), add);
  }
  else
  {
    for (std::size_t v = 0; v < nv; ++v)
    {
      add(v, sums[static_cast<std::size_t>(this->VertexComponent[v])]);
    }
  }
  std::vector<Vec3> translation(components, Vec3{});
  for (std::size_t c = 0; c < components; ++c)
  {
    translation[c] = FitFilmTranslation(sums[c]);
  }
  double* h = this->Thickness.data();
  const Vec3* fit = translation.data();
  ParallelFor(nv, this->ThreadCount(), [&, h, fit, back](std::size_t v) {
    const Vec3& n = this->Normal[v];
    const double own = back * Dot(m.V[v], n) - Dot(fit[static_cast<std::size_t>(this->VertexComponent[v])], n);
    h[v] = StretchedThickness(h[v], -this->Curvature[v] * own);
  });
}

void SurfaceSolver::ConserveAndSpreadFilm()
{
  // At the step's geometry (after remeshing; Mass the lumped areas): each
  // bubble's thickness scaled so that its liquid is its total exactly (the
  // remeshing's averages, the relaxation and the last move's tangential
  // drift kept thickness, not liquid), then drainage and spreading as
  // liquid on these areas (both move liquid between vertices, none in or out).
  const std::size_t nv = this->Mesh.X.size();
  const std::size_t nc = this->LiquidTotal.size();
  std::vector<double> scale(nc, 0.0);
  double* h = this->Thickness.data();
  if (nc == 1)
  {
    scale[0] = ParallelSums<1>(nv, this->ThreadCount(),
      [&, h](std::size_t v, std::array<double, 1>& acc) { acc[0] += h[v] * this->Mass[v]; })[0];
  }
  else
  {
    for (std::size_t v = 0; v < nv; ++v)
    {
      scale[static_cast<std::size_t>(this->VertexComponent[v])] += h[v] * this->Mass[v];
    }
  }
  for (std::size_t c = 0; c < nc; ++c)
  {
    scale[c] = scale[c] > 0.0 ? this->LiquidTotal[c] / scale[c] : 1.0;
  }
  const double* factor = scale.data();
  ParallelFor(nv, this->ThreadCount(),
    [&, h, factor](std::size_t v) { h[v] *= factor[static_cast<std::size_t>(this->VertexComponent[v])]; });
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
    liquid[v] = h[v] * this->Mass[v];
  }
  const double dt = this->Params.TimeStep;
  if (drains)
  {
    this->Drainage.Step(this->Mesh, this->Topology, this->Film, dt, liquid, this->ThreadCount());
  }
  if (spreads)
  {
    DiffuseFilm(this->Mesh, this->Topology, this->HalfWeight.data(), this->Mass, this->Film.Diffusion, dt, liquid,
      this->FilmScratch);
  }
  for (std::size_t v = 0; v < nv; ++v)
  {
    h[v] = this->Mass[v] > 0.0 ? liquid[v] / this->Mass[v] : h[v];
  }
}

} // namespace bubbleflow
