/**
 * @file SurfaceSolver.h
 * @brief 3D soap bubbles as closed triangle surfaces: the hyperbolic geometric
 * flow of Ishida et al. 2017 (surface tension plus exact volume preservation),
 * the 3D counterpart of BubbleSolver (METHOD.md section 7).
 *
 * VTK-free. Each bubble is one closed component of a SurfaceMesh. One Step():
 *   0. remesh (Remesh on): split edges longer than 1.5 L, collapse edges
 *      shorter than 0.5 L (and the shortest edge of a triangle with an angle
 *      under 3 degrees), Delaunay flips, tangential relaxation (HGF's bounds:
 *      L = EdgeLength, or the mean initial edge length);
 *   1. semi-implicit tension: (M + dt^2 sigma K) x* = M (x + dt v + dt^2 a_drive)
 *      with M the lumped (barycentric) vertex areas and K the cotangent
 *      stiffness matrix frozen at x (K x = dArea/dx), solved by a
 *      Jacobi-preconditioned conjugate gradient warm-started from the
 *      explicit step; any time step is stable at any resolution;
 *   2. exact volume correction per bubble: x = x* + d n (unit vertex normals
 *      of x*), d the root nearest zero of the cubic V(d) = target, toward the
 *      bubble's absolute target volume (so errors never accumulate);
 *   3. v = exp(-Attenuation dt) (x_new - x) / dt; with a moving target
 *      (SurfaceDrive::HasTargetVelocity) and TargetVelocityFeedForward,
 *      v = u_T + exp(-Attenuation dt) ((x_new - x) / dt - u_T);
 *   4. with a film (FilmParameters::Enabled): the thickness carried per
 *      vertex through the remeshing of step 0 is rescaled per bubble to
 *      its liquid at the step's geometry, drained and spread there, and
 *      thinned by the move's own stretching (FilmThickness.h).
 * Shares SolverParameters with BubbleSolver: SurfaceTension, Attenuation,
 * TimeStep, EdgeLength, Remesh, AreaRampTime (the target volume ramps from
 * the start volume like the 2D area), DrivingStrength and NormalForceOnly
 * (for a SurfaceDrive). Units: world lengths, simulation time, surface
 * density 1 (so omega_l^2 = sigma (l - 1)(l + 2) / R^2 for a sphere).
 * No collision handling and no topology change: bubbles that meet pass
 * through each other.
 */
#ifndef bubbleflow_SurfaceSolver_h
#define bubbleflow_SurfaceSolver_h

#include "BubbleSolver.h"
#include "FilmThickness.h"
#include "SurfaceMesh.h"

#include <cstdint>
#include <string>
#include <vector>

namespace bubbleflow
{

/**
 * A driving acceleration for surfaces (SurfaceRegionDrive; moved by
 * MovingSurfaceDrive for a moving target, with its velocity).
 * Acceleration() fills `out[i]` for the `count` vertices at positions `x`
 * with unit outward normals `n` at time t. The solver scales it by
 * DrivingStrength and, with NormalForceOnly, keeps its normal part.
 */
class SurfaceDrive
{
public:
  virtual ~SurfaceDrive() = default;
  virtual void Acceleration(const Vec3* x, const Vec3* n, std::size_t count, double t, Vec3* out) const = 0;
  /// True when the target moves and TargetVelocity knows its velocity at t
  /// (RigidMotion3D.h): the solver then damps the velocity relative to the
  /// target's (TargetVelocityFeedForward, as BubbleSolver does).
  virtual bool HasTargetVelocity(double /*t*/) const { return false; }
  /// The target's velocity at world point x and time t (zero if not known).
  virtual Vec3 TargetVelocity(double /*t*/, Vec3 /*x*/) const { return {}; }
  /// True when the target's volume changes in time (KeyframedSurfaceDrive.h):
  /// the bubbles then share RampedTargetVolume instead of their fixed targets.
  virtual bool FollowsTargetVolume() const { return false; }
  /// The volume the bubbles share at time t, ramped from startVolume at t = 0.
  virtual double RampedTargetVolume(double /*t*/, double startVolume, double /*rampTime*/) const
  {
    return startVolume;
  }
};

/// What one remeshing pass did (RemeshSurface).
struct RemeshStats
{
  std::size_t Splits{ 0 };
  std::size_t Collapses{ 0 };
  std::size_t Flips{ 0 };
};

/**
 * One remeshing pass toward edge length L on a closed surface whose corner
 * table is `topology` (kept up to date): splits (> 1.5 L, at the midpoint,
 * velocity averaged), collapses (< 0.5 L, or the shortest edge of a
 * triangle with an angle below 3 degrees; to the midpoint, only when the
 * link condition holds, no neighbour triangle flips over and no new edge
 * exceeds 1.5 L), Delaunay flips (which also remove angles above 177
 * degrees where the neighbour allows) and one tangential relaxation toward
 * the area-weighted centroid of each vertex's ring (velocities kept).
 * Components are preserved; the enclosed volumes change slightly (the
 * solver's next correction restores them).
 * With `thickness` (the film's thickness per vertex, FilmThickness.h;
 * same size as mesh.X, else ignored) the thickness is carried as the
 * velocities are: a split's new vertex takes its edge's mean, a collapse
 * leaves the mean of the two, relaxation and flips keep it. The liquid is
 * not conserved here: the solver rescales each bubble's thickness to its
 * liquid at the next step's geometry.
 */
RemeshStats RemeshSurface(SurfaceMesh& mesh, HalfedgeTopology& topology, double L, int threads = 0,
  std::vector<double>* thickness = nullptr);

/// How step 1's sparse system is solved (the benchmark compares them).
enum class TensionSolve : int
{
  /// Jacobi-preconditioned conjugate gradient, warm-started from the explicit
  /// step, three coordinates per matrix pass, parallel: the default.
  ConjugateGradient = 0,
  /// Eigen's SimplicialLDLT, factorised every step (the matrix changes with
  /// the positions and the connectivity): exact, serial, slower at scale.
  SparseCholesky = 1,
};

class SurfaceSolver
{
public:
  using Status = BubbleSolver::Status;

  void SetParameters(const SolverParameters& p) { this->Params = p; }
  const SolverParameters& GetParameters() const { return this->Params; }

  /**
   * Takes the surface (cleaned with CleanSurface: merged points, each
   * component reoriented to a positive volume, Component renumbered by
   * connected component) and restarts the clock. targetVolumes[k] is bubble
   * k's absolute target volume; a missing or <= 0 entry keeps its own
   * volume. False (solver unchanged) with a message if the surface is
   * refused (see CleanSurface) or a target is not finite.
   */
  bool SetSurface(const SurfaceMesh& mesh, const std::vector<double>& targetVolumes, std::string& error);

  /**
   * The film (FilmThickness.h). Enabling it on a surface without a film
   * starts one at InitialThickness (as SetSurface does); disabling drops
   * it. A running film keeps its liquid when the parameters change.
   */
  void SetFilmParameters(const FilmParameters& p);
  const FilmParameters& GetFilmParameters() const { return this->Film; }
  /// Continues a film of this thickness per vertex (nm, one per vertex of
  /// Surface(), finite and >= 0); enables the film. False with a message otherwise.
  bool SetFilmThickness(const std::vector<double>& thicknessNm, std::string& error);
  /// Liquid per vertex at the current positions (nm x world area; empty
  /// without a film): the carried thickness times the lumped areas, scaled
  /// per bubble to the bubble's liquid.
  std::vector<double> FilmLiquid() const;
  /// Thickness per vertex at the current positions, nm (empty without a film).
  std::vector<double> FilmThickness() const;
  /// The total liquid, sum of FilmLiquid (compensated sum; 0 without a film).
  double LiquidVolume() const;

  /// Not owned; it must outlive the solver's use of it (copies share it). nullptr: tension only.
  void SetDrive(const SurfaceDrive* drive) { this->DriveSource = drive; }
  void SetTensionSolve(TensionSolve method) { this->Method = method; }
  /// OpenMP threads for the per-vertex work. 0: the OpenMP default, but one
  /// thread under 20000 vertices (where a parallel region costs more than it
  /// saves on a shared 2-core machine).
  void SetThreadCount(int threads) { this->Threads = threads; }

  /// Advances one time step. On failure LastError() says why.
  Status Step();

  double Time() const { return this->CurrentTime; }
  long long StepCount() const { return this->Steps; }
  const SurfaceMesh& Surface() const { return this->Mesh; }
  /// Mean curvature H = kappa_1 + kappa_2 per vertex (2/R on a sphere, outward
  /// normals), at the start of the last step after its remeshing.
  const std::vector<double>& MeanCurvature() const { return this->Curvature; }
  /// Driving acceleration per vertex of the last step (zero without a drive).
  const std::vector<Vec3>& Drive() const { return this->DriveAcceleration; }
  /// Current volume of each bubble.
  std::vector<double> Volumes() const { return ComponentVolumes(this->Mesh); }
  /// Target volume of bubble k now (after AreaRampTime: its target).
  double CurrentTargetVolume(int component) const { return this->TargetVolumeAt(component, this->CurrentTime); }
  double TargetVolumeAt(int component, double t) const;
  /// The volume-correction offset d of each bubble in the last step (2 sigma
  /// dt^2 / R for a sphere at rest).
  const std::vector<double>& LastCorrections() const { return this->Corrections; }
  /// What the last step's remeshing did.
  const RemeshStats& LastRemesh() const { return this->Remeshed; }
  /// Conjugate-gradient iterations of the last step's tension solve.
  int LastSolverIterations() const { return this->Iterations; }
  const std::string& LastError() const { return this->Error; }
  /// Edge length used for remeshing (resolved at SetSurface).
  double ResolvedEdgeLength() const { return this->EdgeLength; }
  /// Recomputes MeanCurvature and Drive at the current positions.
  void UpdateDiagnostics();

private:
  /// Lumped masses, unit normals, K x, the mean curvature and the tension
  /// matrix M + s K (s = dt^2 sigma; Diagonal plus CSR off-diagonals) at the
  /// current positions.
  void ComputeGeometry();
  void ComputeDriveAcceleration();
  /// Step 1 into ScratchXs; false if the solve did not produce finite values.
  bool SolveTension();
  /// CG from the guess in ScratchXs for the right-hand side in ScratchQ, until
  /// the squared residual is below tol2.
  bool ConjugateGradient(double tol2);
  /// Step 1 by SimplicialLDLT on the assembled system (TensionSolve::SparseCholesky).
  bool SolveTensionCholesky(const std::vector<Vec3>& rhs);
  /// Unit area-weighted vertex normals of positions xs into Normal.
  void UnitNormals(const std::vector<Vec3>& xs);
  /// Step 2: unit normals of x* and each bubble's offset into Corrections;
  /// false (with Error) if a bubble's volume cannot be corrected.
  bool VolumeOffsets();
  /// Steps 2 and 3; Status::Ok or the guard that stopped it.
  Status CorrectAndMove();
  /// Step 4's carrying of the film through the move (FilmThickness.h).
  void StretchFilm();
  /// The film at the step's geometry: each bubble's liquid restored, then
  /// drainage and spreading.
  void ConserveAndSpreadFilm();
  /// A film of InitialThickness (none when the film is off).
  void StartFilm();
  /// Thickness and per-bubble totals from liquid per vertex.
  void SetFilmFromLiquid(const std::vector<double>& liquid);
  /// The bubble (component) of each vertex.
  std::vector<int> VertexComponents() const;
  int ThreadCount() const;

  SolverParameters Params;
  FilmParameters Film;
  /// The film's thickness per vertex (nm; empty: no film), carried through
  /// remeshing and moves, and each bubble's liquid, which only the user
  /// changes; drainage and spreading buffers.
  std::vector<double> Thickness, LiquidTotal;
  FilmDrainage Drainage;
  std::vector<double> FilmLiquidScratch, FilmScratch;
  const SurfaceDrive* DriveSource{ nullptr };
  int Threads{ 0 };
  TensionSolve Method{ TensionSolve::ConjugateGradient };
  SurfaceMesh Mesh;
  HalfedgeTopology Topology;
  std::vector<double> TargetVolume, StartVolume, Corrections;
  std::vector<double> Curvature;
  std::vector<Vec3> DriveAcceleration;
  double CurrentTime{ 0.0 };
  long long Steps{ 0 };
  double EdgeLength{ 0.0 };
  double InitialScale{ 0.0 };
  std::size_t InitialVertexCount{ 0 };
  int Iterations{ 0 };
  RemeshStats Remeshed;
  std::string Error;
  // scratch reused across steps
  std::vector<double> Mass, HalfWeight, FaceArea2;
  std::vector<Vec3> FaceCross, Normal, StiffX, ScratchXs, ScratchR, ScratchZ, ScratchP, ScratchQ;
  /// Column indices of the tension matrix: 32 bits halve their share of
  /// the memory traffic of each CG product (a surface this solver can step
  /// has far fewer than 2^32 vertices).
  using ColumnIndex = std::uint32_t;
  std::vector<std::size_t> RowStart;
  std::vector<ColumnIndex> Column;
  std::vector<double> Value, Diagonal;
  std::vector<int> VertexComponent;
};

} // namespace bubbleflow

#endif
