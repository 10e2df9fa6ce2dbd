/**
 * @file FoamSurfaceFilm.h
 * @brief The soap film on a 3D foam (issue 22, METHOD.md section 10): the
 * thickness FoamSurface::H per vertex, its liquid, drainage and spreading
 * on the non-manifold mesh of films, the foam counterpart of
 * FilmThickness.h (whose shared pieces it uses: the triangle's drainage
 * fluxes, the stretch, the translation fit).
 *
 * VTK-free. The liquid of a vertex is H_i m_i with m_i its lumped area (a
 * third of every triangle at it, of all its films): the foam's liquid is
 * sum H_i m_i, the lumped integral of h dA over every film once.
 *
 * Plateau borders: a border vertex is shared by three films (a corner by
 * six) and has one thickness, so its liquid is the border's, common to the
 * films that meet there. Drainage and spreading reach it from the triangles
 * of every film at it, so liquid passes from film to film through the
 * borders, as in a real foam, whose films drain into their Plateau borders
 * and the borders carry it down. Its stretch is that of its whole lumped
 * area (the area gradient at it: on a border at 120 degrees the films'
 * conormals cancel and what remains is the change of its three films' area).
 *
 * The unit of conservation is the cluster: a set of bubbles joined by
 * shared films or vertices (FoamClusters). Liquid cannot pass between
 * bubbles that do not touch, and inside a cluster it passes between films
 * through the borders, so no smaller unit is kept when the film drains
 * (a per-film account would need one thickness per film at each border
 * vertex). Each cluster's liquid stays its total to rounding (1e-15
 * relative measured; 1e-9 promised) through steps, remeshing and contact
 * merges; when two clusters touch and merge, the merged cluster's total is
 * the sum of theirs.
 */
#ifndef bubbleflow_FoamSurfaceFilm_h
#define bubbleflow_FoamSurfaceFilm_h

#include "FilmThickness.h"
#include "FoamSurface.h"

#include <cstddef>
#include <vector>

namespace bubbleflow
{

/**
 * The clusters of the foam: bubbles joined by a shared film (a triangle
 * with a bubble on each side) or a shared vertex. `bubbleCluster` receives
 * each bubble's cluster (0 .. count - 1, in order of the lowest bubble id)
 * and `vertexCluster` (if given) each vertex's. Returns the count.
 */
int FoamClusters(const FoamSurface& foam, std::vector<int>& bubbleCluster, std::vector<int>* vertexCluster = nullptr);

/// The starting thickness per vertex: InitialThickness and its gradient
/// (FilmParameters), the gradient's height measured from each cluster's
/// mid-height, at least the floor.
std::vector<double> FoamInitialThickness(const FoamSurface& foam, const FilmParameters& p);

/// Liquid per cluster: sum over the cluster's vertices of H_i m_i
/// (compensated sums), m the lumped vertex areas.
std::vector<double> FoamClusterLiquid(const FoamSurface& foam, const std::vector<double>& mass,
  const std::vector<int>& vertexCluster, int clusters);

/**
 * One explicit drainage step of length dt on the liquid per vertex of a
 * foam (FilmThickness.h's scheme on every triangle of every film: each
 * triangle's fluxes between its corners, the same amount leaving one and
 * reaching the other, a donor's outgoing fluxes scaled so that it never
 * drains below the floor). `mass` the lumped vertex areas. Nothing without
 * gravity or with DrainageRate 0.
 */
class FoamFilmDrainage
{
public:
  void Step(const FoamSurface& foam, const FilmParameters& p, double dt, const std::vector<double>& mass,
    std::vector<double>& liquid);

private:
  std::vector<double> Thickness, Flux, Out;
};

/**
 * Spreading of the thickness for a time dt as FilmThickness.h's
 * DiffuseFilm, per triangle: across each edge of each triangle the flux
 * D max(0, cot(opposite angle) / 2) (h_i - h_j), explicit substeps that
 * keep it stable (at most 256). Antisymmetric: the liquid is unchanged.
 */
void DiffuseFoamFilm(const FoamSurface& foam, const std::vector<double>& mass, double D, double dt,
  std::vector<double>& liquid, std::vector<double>& scratch);

} // namespace bubbleflow

#endif
