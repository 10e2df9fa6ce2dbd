/**
 * @file FoamSurfaceTension.h
 * @brief The linear system of the 3D foam step's semi-implicit tension
 * (FoamSurfaceSolver.h, step 1): (M + s K) x = b, M the lumped vertex
 * areas, K the cotangent stiffness of every triangle, s = dt^2 sigma, in
 * compressed rows assembled from the foam's connectivity (no triplets, no
 * sort), solved by a conjugate gradient for the three coordinates at once.
 *
 * VTK-free. The preconditioner inverts exactly each small group of
 * strongly coupled vertices and is Jacobi elsewhere. Why: a film shrinking
 * toward a T1 leaves needle triangles along the short border between two
 * corners (the remesher never collapses an edge between two corners); their
 * cotangents reach 1e5, so two corners are tied together far more tightly
 * than to anything else. Jacobi cannot see such a pair: at the end of the
 * 1000-bubble packing's relaxation its CG took 1200 iterations a step (and
 * Eigen's incomplete Cholesky 380); with the pairs inverted exactly, 45.
 * Where no triangle is that bad the groups are empty and this is the
 * Jacobi-preconditioned CG.
 */
#ifndef bubbleflow_FoamSurfaceTension_h
#define bubbleflow_FoamSurfaceTension_h

#include "FoamSurface.h"

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace bubbleflow
{

class FoamTensionSystem
{
public:
  /// M + s K for the foam (c its connectivity, mass its lumped vertex
  /// areas); triangles of zero area add no stiffness, and an angle above
  /// 150 degrees (a cap) counts as 150 degrees (the .cxx says why).
  void Assemble(const FoamSurface& foam, const FoamConnectivity& c, const std::vector<double>& mass, double s);

  /**
   * Solves the system for the right-hand side b, from the guess in x.
   * Each coordinate stops when its residual is within `tolerance` of its
   * right-hand side's norm (Eigen's ConjugateGradient criterion), after at
   * most maxIterations products. Returns the products made (the slowest
   * coordinate's), -1 if a value is not finite, -2 if it has not converged
   * after maxIterations (x holds the last iterate).
   */
  int Solve(const std::vector<Vec3>& b, std::vector<Vec3>& x, double tolerance, int maxIterations, int threads);

  /// Vertices in groups inverted exactly (0: the preconditioner is Jacobi).
  std::size_t GroupedVertices() const { return this->GroupVertex.size(); }

private:
  void BuildPreconditioner(const FoamConnectivity& c, const std::vector<double>& edgeWeight);
  /// (group, vertex) for every vertex of a strongly coupled group, by group.
  void StrongGroups(const FoamConnectivity& c, const std::vector<double>& edgeWeight,
    std::vector<std::pair<std::size_t, std::size_t>>& byGroup) const;
  /// Inverts the group's block of the matrix (Jacobi stays if that fails).
  void AddGroup(const std::vector<std::size_t>& members);
  void Precondition(const Vec3* r, Vec3* z, int threads) const;

  // Off-diagonal entries in compressed rows, the diagonal apart.
  std::vector<std::size_t> RowStart;
  std::vector<std::uint32_t> Column;
  std::vector<double> Value, Diagonal;
  /// Per vertex: 1 / diagonal, 0 for a vertex of a group.
  std::vector<double> InverseDiagonal;
  /// Group g: vertices GroupVertex[GroupStart[g] .. GroupStart[g + 1]), its
  /// inverse (row-major, symmetric) from GroupInverse[InverseStart[g]].
  std::vector<std::size_t> GroupStart, GroupVertex, InverseStart;
  std::vector<double> GroupInverse;
  std::vector<Vec3> R, Z, P, Q;
  std::vector<double> EdgeWeight; ///< scratch of Assemble
};

} // namespace bubbleflow

#endif
