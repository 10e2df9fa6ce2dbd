/**
 * @file FilmThickness.h
 * @brief The thickness of a soap film on a closed triangle surface: liquid
 * carried by the vertices, thinning where the film stretches, drained by
 * gravity with the liquid conserved exactly (METHOD.md section 10, the
 * reduced model; issue 22).
 *
 * VTK-free. The liquid of a vertex is V_i = h_i A_i (nm times world area)
 * with h_i its thickness and A_i its lumped (barycentric) area, a third of
 * its triangles' areas. A film stretched by s^2 in area thins by 1 / s^2,
 * and each bubble's liquid sum V_i only changes by what drainage and
 * spreading move between its vertices (nothing, to rounding).
 *
 * Drainage is a vertex-centred finite-volume step on the barycentric dual
 * cells (METHOD.md: lubrication flux q = rho g_t h^3 / (3 mu)): in each
 * triangle the tangential gravity g_t is constant, and the flux across the
 * dual segment between corners i and j (edge midpoint to centroid, normal
 * nu pointing from i to j, |nu| its length) is
 *   F_ij = DrainageRate (g_t . nu) h_up (h_up / DrainageReferenceThickness)^2
 * with h_up the thickness of the upwind corner (i if g_t . nu > 0). The
 * same number leaves one vertex and enters the other (antisymmetric), and a
 * donor's outgoing fluxes are scaled down so that it never drains below
 * FilmFloorThickness. Explicit in time: accurate while the film slides less
 * than an edge per step; positive (above the floor) whatever the step.
 *
 * The solver (SurfaceSolver) carries the thickness h per vertex and each
 * bubble's liquid: remeshing carries h as it carries velocities (a split's
 * mean, a collapse's mean; relaxation and flips slide vertices along the
 * film, which keeps h); the flow moves each point as its bubble translates
 * plus its normal motion, and the film thins by the area that normal
 * motion adds (h *= exp(-H d_n)), so a tangential drift of the mesh does
 * not change it; at each step's geometry each bubble's h is rescaled so
 * that sum h_i A_i is the bubble's liquid exactly, and drainage and
 * spreading move liquid between vertices there (none in or out).
 */
#ifndef bubbleflow_FilmThickness_h
#define bubbleflow_FilmThickness_h

#include "SurfaceMesh.h"

#include <cstddef>
#include <string>
#include <vector>

namespace bubbleflow
{

/// Drainage never takes a film below this thickness, nm (the black film:
/// a common-black soap film is 5-30 nm and does not thin further by drainage).
constexpr double FilmFloorThickness = 10.0;
/// A film this thick (nm) slides at DrainageRate times the tangential
/// gravity; the speed goes as h^2 (lubrication: flux h^3).
constexpr double DrainageReferenceThickness = 1000.0;

struct FilmParameters
{
  /// Carry, drain and output the film thickness. On by default: carried
  /// without gravity it costs under a tenth of a 3D step (BM_SurfaceStepFilm
  /// at 1e5 vertices: 18.7 ms off, 19.3 carried on one thread, 10.2 and
  /// 10.8 on two); draining costs 60 % more, and Gravity is 0 by default.
  bool Enabled{ true };
  /// Thickness when the simulation starts, nm (> 0).
  double InitialThickness{ 500.0 };
  /// Initial thickness change per world unit of height along -Gravity
  /// (upward), nm: negative for a film thicker at the bottom. The thickness
  /// is InitialThickness at each bubble's mid-height, at least the floor.
  /// Without gravity, height is along +z.
  double InitialThicknessGradient{ 0.0 };
  /// World units per time^2. Only the film drains under it; the shape does
  /// not feel it (a real bubble's weight is negligible next to its tension).
  /// Zero by default: no length scale fits every scene (Bubble Seed in
  /// pixels, a unit sphere, a mesh in millimetres), and a zero default keeps
  /// a still bubble one colour.
  Vec3 Gravity{};
  /// Time units: a DrainageReferenceThickness film slides at DrainageRate
  /// |g_t| world units per time unit.
  double DrainageRate{ 1.0 };
  /// World units^2 per time: the film's thickness evens out along it as by
  /// diffusion, dh/dt = Diffusion x (surface Laplacian of h), the stand-in
  /// for the Marangoni flow with which a real film resists being thinned in
  /// one place (a thinner film has the higher tension and draws liquid in).
  /// An l-th spherical harmonic of h on a sphere of radius R decays as
  /// exp(-Diffusion l (l + 1) t / R^2). 0 (default): none.
  double Diffusion{ 0.0 };
};

/// False with a message a user can act on: InitialThickness not positive
/// and finite, a gradient, Gravity component or DrainageRate not finite, a
/// negative DrainageRate.
bool ValidateFilmParameters(const FilmParameters& p, std::string& error);

/// The starting liquid per vertex: InitialThickness (and its gradient)
/// times the lumped vertex areas.
std::vector<double> InitialFilmLiquid(const SurfaceMesh& mesh, const FilmParameters& p);

/// Liquid per vertex for a given thickness per vertex (nm; same size as
/// mesh.X): thickness times the lumped vertex areas.
std::vector<double> FilmLiquidFromThickness(const SurfaceMesh& mesh, const std::vector<double>& thicknessNm);

/// Thickness per vertex h = V / A for lumped areas A (0 where A is 0).
std::vector<double> FilmThicknessFromLiquid(const std::vector<double>& liquid, const std::vector<double>& areas);

/// Sum of the liquid (Neumaier-compensated: the measure of conservation
/// must not be limited by its own rounding).
double TotalLiquid(const std::vector<double>& liquid);

/// Vertex areas of `mesh` through its corner table (each vertex gathers its
/// ring: parallel, deterministic). faceArea2 receives twice each triangle's area.
void LumpedAreas(const SurfaceMesh& mesh, const HalfedgeTopology& topology, std::vector<double>& faceArea2,
  std::vector<double>& areas, int threads);

/**
 * Diffusion of the thickness along the film for a time dt (explicit, in as
 * many substeps as keep it stable and positive, at most 256): across each
 * edge (i, j) the flux D max(0, w_ij) (h_i - h_j) with w_ij the edge's
 * cotangent weight (halfWeight[h] + halfWeight[opposite h], the solver's),
 * h = liquid / area. Antisymmetric, so each bubble's liquid is unchanged to
 * rounding. Nothing to do for D or dt not positive.
 */
void DiffuseFilm(const SurfaceMesh& mesh, const HalfedgeTopology& topology, const double* halfWeight,
  const std::vector<double>& area, double D, double dt, std::vector<double>& liquid,
  std::vector<double>& scratch);

/**
 * One explicit drainage step of length dt (see the file comment) on the
 * liquid of `mesh` (same size as mesh.X); nothing to do without gravity or
 * with DrainageRate 0. Its buffers are kept across calls.
 */
class FilmDrainage
{
public:
  void Step(const SurfaceMesh& mesh, const HalfedgeTopology& topology, const FilmParameters& p, double dt,
    std::vector<double>& liquid, int threads = 1);

private:
  std::vector<double> FaceArea2, Area, Thickness, Flux, Share;
};

} // namespace bubbleflow

#endif
