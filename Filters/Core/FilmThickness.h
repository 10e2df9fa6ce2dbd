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

#include <algorithm>
#include <array>
#include <cmath>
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

// Pieces shared by the film of single bubbles (SurfaceSolverFilm.cxx) and
// of foams (FoamSurfaceFilm.cxx).

/// Adds vertex weight a, direction n and normal displacement dn to the
/// sums S = (sum a n n^T as xx, yy, zz, xy, xz, yz; sum a dn n) of
/// FitFilmTranslation.
inline void AddTranslationSample(std::array<double, 9>& S, const Vec3& n, double a, double dn)
{
  S[0] += a * n.x * n.x;
  S[1] += a * n.y * n.y;
  S[2] += a * n.z * n.z;
  S[3] += a * n.x * n.y;
  S[4] += a * n.x * n.z;
  S[5] += a * n.y * n.z;
  S[6] += a * dn * n.x;
  S[7] += a * dn * n.y;
  S[8] += a * dn * n.z;
}

/// The translation U fitting U . n_i ~ dn_i in the least-squares sense
/// from AddTranslationSample's sums (0 when the system is singular).
Vec3 FitFilmTranslation(const std::array<double, 9>& S);

/// A vertex's thickness h after its film grew in area by exp(-x) (x the
/// step's -dA/A, clamped to [-1, 1]): h exp(x), never thinned below
/// FilmFloorThickness by it (one at or below the floor is not thinned).
inline double StretchedThickness(double h, double x)
{
  x = x < -1.0 ? -1.0 : (x > 1.0 ? 1.0 : x);
  // exp(x); a step stretches by a small fraction: the series to x^3 is
  // exact to 1e-10 below |x| = 0.01 and far cheaper.
  double stretch = (x < 0.01 && x > -0.01) ? 1.0 + x * (1.0 + x * (0.5 + x / 6.0)) : std::exp(x);
  if (stretch < 1.0)
  {
    // Stretching thins a film to the black film's floor, no further (as
    // drainage); the bubble's total is kept by the next rescale.
    stretch = h > FilmFloorThickness ? std::max(stretch, FilmFloorThickness / h) : 1.0;
  }
  return h * stretch;
}

/**
 * The drainage fluxes of one triangle (corners p[0..2], thicknesses
 * h[0..2]; see the file comment): flux[k] from corner k to corner k + 1
 * (mod 3) per unit time, before the donors' floor shares. Zero for a
 * degenerate triangle. Does not depend on the corners' order.
 */
inline void DrainageTriangleFluxes(
  const Vec3& p0, const Vec3& p1, const Vec3& p2, const double h[3], const Vec3& g, double rate, double flux[3])
{
  const Vec3 cross = Cross(p1 - p0, p2 - p0);
  const double len = Norm(cross);
  if (!(len > 0.0))
  {
    flux[0] = flux[1] = flux[2] = 0.0;
    return;
  }
  const double ref2 = 1.0 / (DrainageReferenceThickness * DrainageReferenceThickness);
  const Vec3 n = (1.0 / len) * cross;
  const Vec3 gt = g - Dot(g, n) * n;
  const Vec3 centroid = (1.0 / 3.0) * (p0 + p1 + p2);
  const Vec3* corner[3] = { &p0, &p1, &p2 };
  for (int k = 0; k < 3; ++k)
  {
    const int l = k == 2 ? 0 : k + 1;
    const Vec3& xi = *corner[k];
    const Vec3& xj = *corner[l];
    // The dual segment from the edge's midpoint to the centroid, turned
    // in the triangle's plane: its normal nu points from i's side to j's
    // ((c - m) x n for a counter-clockwise triangle), |nu| its length.
    const Vec3 nu = Cross(centroid - 0.5 * (xi + xj), n);
    const double q = rate * Dot(gt, nu);
    const double hu = q > 0.0 ? h[k] : h[l];
    flux[k] = q * hu * (hu * hu * ref2);
  }
}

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
