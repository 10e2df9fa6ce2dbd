/**
 * @file FoamSurfaceSolver.h
 * @brief 3D foams: the hyperbolic geometric flow of Ishida et al. 2017 on a
 * network of films that meet along Plateau borders (METHOD.md section 8),
 * the 3D counterpart of FoamSolver and the multi-bubble sibling of
 * SurfaceSolver.
 *
 * VTK-free. The state is a FoamSurface (FoamSurface.h). One Step():
 *   0. remesh (Remesh on, RemeshFoamSurface): HGF's bounds around
 *      L = EdgeLength (or the mean initial edge length), borders kept as
 *      feature curves;
 *   1. semi-implicit tension on every film with the last step's pressures:
 *      (M + dt^2 sigma K) x* = M (x + dt v + dt^2 a_drive) + dt^2 sum_b p_b
 *      grad V_b, M the lumped vertex areas (a border vertex sums its three
 *      films), K the cotangent stiffness of all triangles (K x = dArea/dx,
 *      positive semidefinite for any mesh), solved by a conjugate gradient
 *      warm-started from the predictor, Jacobi-preconditioned but for the
 *      groups of strongly coupled vertices that needle triangles make,
 *      which it inverts exactly (FoamSurfaceTension.h);
 *   2. exact volumes: x = x* + sum_b lambda_b M^-1 grad V_b, with G lambda =
 *      V_target - V (G_rs = sum_i grad_i V_r . grad_i V_s / m_i, Surface
 *      Evolver's Gram system), Newton steps until every bubble is within
 *      1e-13 of its target (relative); p_b += lambda_b / dt^2. So at rest the
 *      step's fixed point is the discrete equilibrium sigma dA/dx = sum_b
 *      p_b dV_b/dx exactly, whatever dt (a correction that carried the whole
 *      pressure would balance the tension at the shrunk x*, which along a
 *      border tilts the films by an angle that grows with dt: 1.5 degrees at
 *      dt 0.1, measured);
 *   3. v = exp(-Attenuation dt) (x_new - x) / dt;
 *   with a film (FilmParameters::Enabled, FoamSurfaceFilm.h): before step
 *   1, at the step's geometry, each cluster's thickness rescaled to its
 *   liquid, then drained and spread; after step 3 thinned by the move's
 *   own stretching;
 *   4. contact (FoamSurfaceContact.h): where the outer films of two bubbles
 *      come within half an edge length of each other away from any border
 *      they share, the foam is relabelled on voxels and re-extracted with
 *      those films merged into one shared wall (new borders around it), the
 *      volumes restored at once; bubbles never pass through each other.
 * The drive (SurfaceDrive, the 3D field) acts on the vertices of the outer
 * films only (those with the outside on one side), along their outward
 * normals; inner walls are free. Shares SolverParameters with the other
 * solvers: SurfaceTension, Attenuation, TimeStep, EdgeLength, Remesh,
 * AreaRampTime, DrivingStrength, NormalForceOnly.
 * Units: world lengths, simulation time, surface density 1. Pressures()
 * at rest are Laplace's (a sphere: 2 sigma / R).
 * Topology changes handled: contact merging (step 4). Not yet: T1
 * (a film shrinking to nothing between borders, a border shrinking between
 * two corners); the remesher refuses collapses that would change the
 * films' or borders' connectivity, so such a film stays, small.
 */
#ifndef bubbleflow_FoamSurfaceSolver_h
#define bubbleflow_FoamSurfaceSolver_h

#include "BubbleSolver.h"
#include "FoamSurface.h"
#include "FoamSurfaceFilm.h"
#include "FoamSurfaceRemesh.h"
#include "FoamSurfaceTension.h"
#include "SurfaceSolver.h" // SurfaceDrive

#include <string>
#include <utility>
#include <vector>

namespace bubbleflow
{

class FoamSurfaceSolver
{
public:
  using Status = BubbleSolver::Status;

  void SetParameters(const SolverParameters& p) { this->Params = p; }
  const SolverParameters& GetParameters() const { return this->Params; }

  /**
   * Takes the foam (checked with ValidateFoam) and restarts the clock.
   * targetVolumes[b] is bubble b's absolute target volume; a missing or <= 0
   * entry keeps its own volume. False (solver unchanged) with a message if
   * the foam is refused or a target is not finite.
   */
  bool SetFoam(const FoamSurface& foam, const std::vector<double>& targetVolumes, std::string& error);

  /**
   * Takes over separate bubbles from a SurfaceSolver whose bubbles touched
   * (FoamSurfaceFromSurfaces.cxx): its surfaces become bubbles {k, -1}
   * with their velocities, each bubble keeps its start and target volume
   * (the ramp goes on), the clock goes on from its time and step count,
   * and the touching films merge at once into shared walls. The solver's
   * parameters and drive must be set first. False with `error` (solver
   * unchanged) if the surfaces cannot make a foam.
   */
  bool ContinueSurfaces(const SurfaceSolver& surfaces, std::string& error);

  /**
   * The film (FoamSurfaceFilm.h; on by default). Enabling it on a foam
   * without a thickness starts one at InitialThickness (as SetFoam does
   * with a foam whose H is empty); disabling drops it. SetFoam keeps a
   * foam's own H (a film read back) when the film is on.
   */
  void SetFilmParameters(const FilmParameters& p);
  const FilmParameters& GetFilmParameters() const { return this->Film; }
  /// Replaces the thickness (nm, one finite value >= 0 per foam vertex; the
  /// film is switched on); false with `error` otherwise.
  bool SetFilmThickness(const std::vector<double>& thicknessNm, std::string& error);
  /// Liquid per vertex at the current positions (nm x world area), each
  /// cluster's scaled to its total; empty without a film.
  std::vector<double> FilmLiquid() const;
  /// Thickness per vertex at the current positions, nm (empty without a film).
  std::vector<double> FilmThickness() const;
  /// The total liquid, sum of FilmLiquid (compensated; 0 without a film).
  double LiquidVolume() const;
  /// Each cluster's liquid total (FoamSurfaceFilm.h: the unit conserved).
  const std::vector<double>& ClusterLiquid() const { return this->LiquidTotal; }

  /// Not owned; it must outlive the solver's use of it. nullptr: tension only.
  void SetDrive(const SurfaceDrive* drive) { this->DriveSource = drive; }

  /// Advances one time step. On failure LastError() says why.
  Status Step();

  double Time() const { return this->CurrentTime; }
  long long StepCount() const { return this->Steps; }
  const FoamSurface& Foam() const { return this->State; }
  /// The connectivity of Foam() (rebuilt after every change).
  const FoamConnectivity& Connectivity() const { return this->Links; }
  int BubbleCount() const { return static_cast<int>(this->TargetVolume.size()); }
  std::vector<double> Volumes() const { return FoamVolumes(this->State); }
  double TargetVolumeAt(int bubble, double t) const;
  double CurrentTargetVolume(int bubble) const { return this->TargetVolumeAt(bubble, this->CurrentTime); }
  /// Pressure of each bubble (the outside is 0), accumulated over the steps.
  const std::vector<double>& Pressures() const { return this->Pressure; }
  /// Mean curvature per vertex: |dArea/dx| / m signed by the vertex normal
  /// (normals from Regions[0] into Regions[1]): 2/R on a bubble of radius R;
  /// computed by UpdateDiagnostics (SetFoam and the output call it).
  const std::vector<double>& MeanCurvature() const { return this->Curvature; }
  /// Driving acceleration per vertex of the last step (zero off the outer films).
  const std::vector<Vec3>& Drive() const { return this->DriveAcceleration; }
  const FoamRemeshStats& LastRemesh() const { return this->Remeshed; }
  /// Matrix products of the last tension solve (its slowest coordinate's).
  int LastSolverIterations() const { return this->Iterations; }
  /// Newton steps of the last volume correction.
  int LastVolumeIterations() const { return this->VolumeIterations; }
  /// Contacts the last step merged (0: none).
  std::size_t LastContacts() const { return this->Contacts; }
  /// Wall-clock seconds of the last Step() per stage (a debug counter for
  /// benchmarks; steady_clock, negligible cost).
  struct StageSeconds
  {
    double Remesh{ 0.0 };  ///< step 0 and its connectivity
    double Tension{ 0.0 }; ///< masses, normals, drive and the tension solve
    double Volumes{ 0.0 }; ///< the volume correction
    double Move{ 0.0 };
    double Contact{ 0.0 }; ///< contact search (and merging, when there is one)
    double Film{ 0.0 };    ///< the soap film's share of Tension and Move (FoamSurfaceFilm.h)
  };
  const StageSeconds& LastStepSeconds() const { return this->StageTimes; }
  const std::string& LastError() const { return this->Error; }
  double ResolvedEdgeLength() const { return this->EdgeLength; }
  /// Recomputes MeanCurvature and Drive at the current positions.
  void UpdateDiagnostics();

  /// grad_i V_b per vertex: vertex v's (bubble, gradient) pairs are
  /// Items[Start[v] .. Start[v + 1]).
  struct VolumeGradient
  {
    using Item = std::pair<int, Vec3>;
    struct Range
    {
      const Item* First;
      const Item* Last;
      const Item* begin() const { return this->First; }
      const Item* end() const { return this->Last; }
    };
    std::vector<std::size_t> Start;
    std::vector<Item> Items;
    Range Of(std::size_t v) const { return { this->Items.data() + this->Start[v], this->Items.data() + this->Start[v + 1] }; }
  };

private:
  void ComputeMassesAndNormals();
  /// MeanCurvature (UpdateDiagnostics only: the step does not use it).
  void ComputeCurvature();
  void ComputeDriveAcceleration();
  bool SolveTension();
  bool CorrectVolumes();
  Status Move();
  /// Step 4 (see the file comment); false with Error if a merge failed.
  bool MergeContacts(double L);
  /// The film (FoamSurfaceFilm.cxx): a new one at InitialThickness (or the
  /// foam's own H), the clusters and their totals from H at the current
  /// positions, the step's rescale, drainage and spreading, the move's
  /// stretch, and the totals carried through a contact merge.
  void StartFilm();
  void CountLiquid();
  void ConserveAndSpreadFilm();
  void StretchFilm();
  void MergeFilmClusters();

  SolverParameters Params;
  const SurfaceDrive* DriveSource{ nullptr };
  FoamSurface State;
  FoamConnectivity Links;
  std::vector<double> TargetVolume, StartVolume, Pressure, Curvature, Mass;
  std::vector<Vec3> DriveAcceleration, OuterNormal, Xstar, Rhs;
  FoamTensionSystem Tension;
  std::vector<char> Outer;
  VolumeGradient Gradient;
  std::vector<Vec3> TriangleNormal; ///< scratch of VolumeGradients
  FilmParameters Film;
  std::vector<double> LiquidTotal; ///< per cluster
  std::vector<int> BubbleCluster, VertexCluster;
  std::vector<Vec3> FilmGradient; ///< dArea/dx / m before the move
  FoamFilmDrainage Drainage;
  std::vector<double> FilmLiquidScratch, FilmScratch;
  double CurrentTime{ 0.0 };
  long long Steps{ 0 };
  double EdgeLength{ 0.0 };
  double InitialScale{ 0.0 };
  std::size_t InitialVertexCount{ 0 };
  int Iterations{ 0 };
  int VolumeIterations{ 0 };
  std::size_t Contacts{ 0 };
  StageSeconds StageTimes;
  FoamRemeshStats Remeshed;
  std::string Error;
};

} // namespace bubbleflow

#endif
