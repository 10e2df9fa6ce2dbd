/**
 * @file FoamGeometry.h
 * @brief Internal to the foam solver (VTK-free): the lumped masses, area
 * gradients, the area system's Gram matrix and the pressure displacement of
 * a film network, shared by the flow's step (FoamSolver.cxx) and the
 * relaxation to rest (FoamEquilibrium.cxx). Not part of the public API.
 */
#ifndef bubbleflow_FoamGeometry_h
#define bubbleflow_FoamGeometry_h

#include "FoamSolver.h"

#include <Eigen/SparseCore>

#include <vector>

namespace bubbleflow
{
namespace detail
{

/// A region's area gradient at a junction vertex, collected film by film.
struct JunctionGradient
{
  std::size_t Vertex;
  int Region;
  Vec2 G;
};

/// Lumped masses (NodeMasses); lengths of zero are floored.
void LumpedMasses(const std::vector<FoamFilm>& films, const std::vector<Vec2>& x, double h, NodeMasses& mass);

/// Area gradients: 1/2 J (x_{k+1} - x_{k-1}) of the Left region inside a
/// film (grad, the Right region's is its negative); at film ends the halves
/// of the edges meeting there, per (vertex, region), summed over the films.
/// The junction entries come in one block per vertex (unused slots have
/// Region < 0), without sorting.
void AreaGradients(const std::vector<FoamFilm>& films, const std::vector<Vec2>& x, std::vector<Vec2>& grad,
  std::vector<JunctionGradient>& junction);

/// G_rs = sum_i grad_i A_r . grad_i A_s / m_i (sparse: regions that share a film).
Eigen::SparseMatrix<double> GramMatrix(const std::vector<FoamFilm>& films, const std::vector<Vec2>& grad,
  const std::vector<JunctionGradient>& junction, const NodeMasses& mass, std::size_t regions);

/// x += sum_r lambda_r grad A_r / m.
void ApplyPressure(const std::vector<FoamFilm>& films, const std::vector<Vec2>& grad,
  const std::vector<JunctionGradient>& junction, const NodeMasses& mass, const std::vector<double>& lambda,
  std::vector<Vec2>& x);

} // namespace detail
} // namespace bubbleflow

#endif
