/**
 * @file FoamSolver.h
 * @brief 2D foams: the hyperbolic geometric flow of Ishida et al. 2017 on a
 * network of films that meet at junctions (FoamNetwork.h), with one exact
 * area constraint per bubble, free junctions and T1 transitions.
 *
 * VTK-free. One Step() has BubbleSolver's stages (METHOD.md sections 1, 6):
 *   0. every 4th step, pinch-off (FoamPinch.cxx): a film that crosses
 *      itself loses the fold between its crossing edges (a lone bubble keeps
 *      its largest positive piece, as BubbleSolver), and a junction whose
 *      films cross each other moves to the crossing, the sliver between cut;
 *      T1: an open film between two junctions shorter than 0.1 x EdgeLength
 *      (HGF's threshold) collapses into a four-fold vertex that splits the
 *      other way (a short film perpendicular to the old one, between the two
 *      regions that did not touch). Contact: outside films of two different
 *      bubbles closer than 0.5 x EdgeLength merge, where they face each
 *      other, into one shared wall with a new junction at each end;
 *   1. remesh every film so its edges lie in [0.5, 1.5] x EdgeLength;
 *      junctions are never moved or removed, velocities are interpolated;
 *   2. v* = v + dt (a_tension + a_drive), x* = x + dt v*. Tension is the
 *      negative length gradient over lumped masses on every vertex (sigma
 *      kappa N inside a film, sigma times the sum of the unit tangents of its
 *      films at a junction: zero exactly at 120 deg; masses as NodeMasses:
 *      a junction's is the normal mass of its film ends), treated semi-implicitly
 *      over the whole network: (M + sigma dt^2 K) x* = M (x + dt v + dt^2
 *      a_drive), K the edge-length-weighted graph Laplacian, solved by
 *      Jacobi-preconditioned conjugate gradients (symmetric positive
 *      definite; condition number about 1 + 4 sigma dt^2 / h^2). For a lone
 *      closed film it is BubbleSolver's cyclic tridiagonal system. The last
 *      step's bubble pressures enter the right-hand side as a force, so
 *      the rest state is the exact tension-pressure balance for any dt;
 *   3. exact areas for all bubbles at once (the pressures' change):
 *      x += sum_r lambda_r grad A_r / m,
 *      with G lambda = A_0 - A(x), G_rs = sum_i grad_i A_r . grad_i A_s / m_i
 *      (Surface Evolver's string model), repeated (Newton, G factored once
 *      per step by a sparse LDL^T) until every area is within 1e-13
 *      relative;
 *   4. v = exp(-Attenuation dt) (x_new - x) / dt, or with a moving target
 *      and TargetVelocityFeedForward the feed-forward form of BubbleSolver.
 * The drive (BubbleSolver's force models, same sampling) acts only on films
 * with the outside on one side, along their outward normal; walls inside
 * the foam are free. Units: world units, time units, line density 1.
 *
 * Equilibrate (SetEquilibrate, FoamEquilibrium.cxx): a free foam (no field,
 * no target) relaxes to rest instead of following its dynamics. The same
 * step minimises the film length at fixed areas: its time step is a pseudo
 * time step sized to the foam's slowest mode (about 0.6 R / sqrt(sigma),
 * R the mean bubble radius; ramped up from an eighth of it and halved with
 * the momentum dropped whenever the length grows, as in FIRE, Bitzek et al.
 * 2006), with a per-step momentum factor of 0.4 in place of Attenuation,
 * the tension solved by a sparse LDL^T (conjugate gradients need
 * sqrt(sigma dt^2) / h iterations there) and the first pressures fitted to
 * the tension by least squares. Its fixed point is the flow's rest state:
 * the same discrete balance of tension and pressure. Once an iteration
 * changes the shape by less than EquilibriumTolerance x EdgeLength (rigid
 * moves taken out, no junction moves more, no film vertex more along its
 * normal) with every area at its final target, the foam is at rest
 * (velocities zero) and later steps only advance the time.
 *
 * Value semantics: copies are independent snapshots; the field and target
 * pointers are shared and not owned.
 */
#ifndef bubbleflow_FoamSolver_h
#define bubbleflow_FoamSolver_h

#include "BubbleSolver.h"
#include "FoamNetwork.h"

#include <string>
#include <vector>

namespace bubbleflow
{

class TargetFieldProvider;

/// Equilibrate's default stop: the largest change of the shape in one
/// iteration (rigid moves and sliding along the films taken out), in
/// EdgeLength. The shape converges geometrically (by about 0.6 to 0.8 per
/// iteration), so it is then within a few times that of rest: the junction
/// angles of the double bubble and the 19-bubble cluster of
/// TestFoamEquilibrium within 1e-4 deg of their fully converged values.
/// Lower values may never be reached (FoamEquilibrium.cxx says why).
constexpr double DefaultEquilibriumTolerance = 1e-4;

namespace detail
{
/// The lumped masses of a foam's vertices (internal to the solver): m I
/// inside a film (half its two edges); at a junction the normal mass of the
/// film ends there, M_j = sum_f (l_f / 2) n_f n_f^T (l_f, n_f: length and
/// unit normal of film f's edge at the junction), plus a small isotropic
/// part. Normal forces (pressure, the drive, curvature) move a film by
/// its normal offset, and a junction with this mass by the offset that best
/// continues every film's (exactly, where the offsets agree), so it neither
/// lags nor outruns the films it joins; at 120 degrees it is (3 h / 4) I, half
/// the isotropic lumped mass.
struct NodeMasses
{
  struct Tensor
  {
    double XX{ 0.0 }, XY{ 0.0 }, YY{ 0.0 };    ///< the mass
    double IXX{ 0.0 }, IXY{ 0.0 }, IYY{ 0.0 }; ///< its inverse
  };
  std::vector<double> M;          ///< isotropic mass (unused at a junction)
  std::vector<std::size_t> Block; ///< vertex -> its tensor in T, or npos
  std::vector<Tensor> T;

  bool IsJunction(std::size_t i) const { return this->Block[i] != static_cast<std::size_t>(-1); }
  /// M_i v
  Vec2 Times(std::size_t i, Vec2 v) const
  {
    if (!this->IsJunction(i))
    {
      return this->M[i] * v;
    }
    const Tensor& t = this->T[this->Block[i]];
    return { t.XX * v.x + t.XY * v.y, t.XY * v.x + t.YY * v.y };
  }
  /// M_i^-1 v
  Vec2 Over(std::size_t i, Vec2 v) const
  {
    if (!this->IsJunction(i))
    {
      return (1.0 / this->M[i]) * v;
    }
    const Tensor& t = this->T[this->Block[i]];
    return { t.IXX * v.x + t.IXY * v.y, t.IXY * v.x + t.IYY * v.y };
  }
};
} // namespace detail

class FoamSolver
{
public:
  using Status = BubbleSolver::Status;

  /// Stored as given; Step() checks them (BubbleSolver::ValidateParameters).
  void SetParameters(const SolverParameters& p) { this->Params = p; }
  const SolverParameters& GetParameters() const { return this->Params; }
  /// The field must outlive the solver's use of it; nullptr: tension only.
  void SetField(const DriverFieldView* field) { this->Field = field; }
  /// A target that changes in time (TargetField.h): while set, the drive and
  /// the feed-forward come from it and the static field is ignored. Not owned.
  void SetTarget(const TargetFieldProvider* target) { this->Target = target; }
  const TargetFieldProvider* GetTarget() const { return this->Target; }

  /// Validates (ValidateNetwork) and takes the network, restarting time at 0.
  /// Each region's area ramps from its current area to TargetArea over
  /// AreaRampTime, as in BubbleSolver. False (solver unchanged) with `error`
  /// on bad input.
  bool SetNetwork(const FoamNetwork& net, std::string& error);
  /// Each region follows its share of a changing target's area
  /// (BubbleSolver::AddLoopFollowingTarget for every bubble at once): while
  /// a target is set, region r's area is shares[r] x the target's
  /// RampedArea, ramped from its own area at t = 0 and through every jump
  /// of the target's area over AreaRampTime; without a target, the
  /// network's TargetArea as before. Call after SetNetwork (which clears
  /// the shares). False (nothing changed) with `error` unless there is one
  /// positive finite share per region; the shares need not sum to 1.
  bool SetAreaShares(const std::vector<double>& shares, std::string& error);
  /// The shares of SetAreaShares (empty: the regions keep their TargetArea).
  const std::vector<double>& AreaShares() const { return this->Shares; }

  /// Advances one time step. On failure LastError() says why.
  Status Step();

  double Time() const { return this->CurrentTime; }
  long long StepCount() const { return this->Steps; }
  const FoamNetwork& Network() const { return this->Net; }
  /// Per vertex, the last step: signed curvature (positive where a film
  /// bends towards its Left region, as a CCW loop's convex side), 0 at
  /// junctions.
  const std::vector<double>& Curvature() const { return this->CurvatureData; }
  /// Per vertex driving acceleration of the last step (zero on inside walls).
  const std::vector<Vec2>& Drive() const { return this->DriveData; }
  /// Target area of region r now (after the ramp: the network's TargetArea).
  double CurrentTargetArea(int region) const;
  /// Target area of region r at time t.
  double TargetAreaAt(int region, double t) const;
  /// Topology events so far: T1 transitions, and contacts merged into walls.
  long long T1Count() const { return this->T1s; }
  long long MergeCount() const { return this->Merges; }
  /// Folds of films cut off so far (pinch-off, as BubbleSolver's step 5).
  long long PinchOffCount() const { return this->PinchOffs; }
  /// Junctions moved to where two of their films crossed so far.
  long long ZipCount() const { return this->Zips; }
  const std::string& LastError() const { return this->Error; }
  /// The edge length used for remeshing (EdgeLength, or the mean initial
  /// edge length) and the T1 threshold (0.1 of it).
  double ResolvedEdgeLength() const { return this->EdgeLength; }
  /// Per region, the area multiplier lambda of the last step (its pressure
  /// times dt^2): the pressure displaced each vertex of the region's
  /// boundary by lambda grad A / m, about lambda along the outward normal;
  /// (sigma / R) dt^2 for a circle at rest (Laplace).
  const std::vector<double>& LastCorrection() const { return this->Lambda; }
  /// Per region, the pressure of the last step, LastCorrection / dt^2 (dt:
  /// the step's, Equilibrate's pseudo time step there); at rest sigma kappa
  /// = p_Left - p_Right on every film. Zeros before the first step.
  std::vector<double> Pressures() const;
  /// Work of the last step: conjugate-gradient iterations of the tension
  /// solve, and Newton steps of the area correction.
  int LastTensionIterations() const { return this->TensionIterations; }
  int LastAreaIterations() const { return this->AreaIterations; }
  /// Recomputes Curvature and Drive at the current positions.
  void UpdateDiagnostics();

  /// Relax a free foam to rest (see the file comment) instead of
  /// simulating its motion; applies while no field and no target is set and
  /// SurfaceTension > 0 (Equilibrating()). Set before the first Step().
  void SetEquilibrate(bool on) { this->Equilibrate = on; }
  bool GetEquilibrate() const { return this->Equilibrate; }
  /// The stop of Equilibrate (DefaultEquilibriumTolerance): the largest
  /// shape change per iteration, in EdgeLength; > 0.
  void SetEquilibriumTolerance(double tolerance) { this->RestTolerance = tolerance; }
  double GetEquilibriumTolerance() const { return this->RestTolerance; }
  /// True when Step() relaxes the foam rather than simulating it.
  bool Equilibrating() const;
  /// Equilibrate: the foam came to rest; later steps leave it unchanged.
  bool AtRest() const { return this->Resting; }
  /// Equilibrate: the shape change of the last iteration over EdgeLength
  /// (the value compared with the tolerance); -1 before one.
  double EquilibriumMotion() const { return this->Motion; }
  /// Equilibrate: the largest net force on a vertex after the last
  /// iteration, |sigma grad L - sum_r p_r grad A_r| / sigma (film vertices:
  /// its normal part), dimensionless; -1 before one. A diagnostic: at a
  /// junction it includes the pull of the neighbours' spacing.
  double EquilibriumResidual() const { return this->Residual; }
  /// Equilibrate: the iterations that moved the foam (steps until at rest).
  long long EquilibriumIterations() const { return this->RelaxIterations; }
  /// Equilibrate: the pseudo time step of the last iteration, and how often
  /// the length grew (the momentum was dropped and the step halved).
  double EquilibriumTimeStep() const { return this->StepDt; }
  long long EquilibriumRestarts() const { return this->RelaxRestarts; }

private:
  // FoamRemesh.cxx
  /// True if some edge is out of [0.5, 1.5] x EdgeLength (or vertices are
  /// orphaned), so Remesh has work.
  bool NeedsRemesh() const;
  /// Resamples every film's interior; renumbers vertices compactly (ends
  /// first where they appear), dropping vertices no film uses.
  void Remesh();
  // FoamTopology.cxx
  /// Performs every T1 due; returns how many.
  int PerformT1s();
  bool T1(std::size_t film);
  // FoamPinch.cxx
  /// Cuts the folds of films that cross themselves; returns how many cuts.
  int PinchOffFilms();
  /// Moves junctions to where two of their films cross; returns how many.
  int ZipJunctions();
  // FoamContact.cxx
  /// Merges outside films of different bubbles that touch; returns how many.
  int MergeContacts();
  bool MergeAt(std::size_t filmA, std::size_t k, std::size_t filmB, const std::vector<std::size_t>& partner);
  // FoamSolver.cxx
  void ResolveScales();
  void ComputeDrive(bool curvature);
  void BuildEdges();
  void SolveTension();
  /// Conjugate gradients for the tension displacement d; returns the iterations.
  int SolveTensionSystem(double s, std::vector<Vec2>& d);
  bool CorrectAreas(double t);
  Status Move();
  // FoamEquilibrium.cxx
  /// Equilibrate, before the tension solve: the pseudo time step, the
  /// momentum factor and (first iteration) the fitted pressures.
  void BeginRelaxation();
  /// Equilibrate, after the move: the step's length test and the rest test.
  void EndRelaxation();
  /// Least-squares pressures of the current shape into Lambda (scaled by StepDt^2).
  void FitPressures();
  /// The tension system of SolveTensionSystem by a sparse LDL^T.
  void SolveTensionDirect(double s, std::vector<Vec2>& d);
  /// Total length of the films, and the largest net force over sigma
  /// (EquilibriumResidual).
  double TotalFilmLength() const;
  double NetForceResidual();
  /// The largest move of this iteration that changed the shape (junctions,
  /// and film vertices along their normal), world units.
  double ShapeChange() const;

  SolverParameters Params;
  const DriverFieldView* Field{ nullptr };
  const TargetFieldProvider* Target{ nullptr };
  FoamNetwork Net;
  std::vector<double> StartArea;
  std::vector<double> Shares; ///< per region: its share of a changing target's area (empty: none)
  std::vector<double> CurvatureData;
  std::vector<Vec2> DriveData;
  std::vector<double> Lambda;  ///< per region: pressure x dt^2 of the last step
  double LambdaTimeStep{ 0.0 }; ///< the dt Lambda was computed with (0: none yet)
  double CurrentTime{ 0.0 };
  long long Steps{ 0 };
  long long T1s{ 0 };
  long long Merges{ 0 };
  long long PinchOffs{ 0 };
  long long Zips{ 0 };
  double EdgeLength{ 0.0 };
  double InitialScale{ 0.0 };
  std::size_t InitialVertexCount{ 0 };
  int TensionIterations{ 0 };
  int AreaIterations{ 0 };
  bool Orphans{ false }; ///< a topology change left vertices no film uses
  /// This step's time step and velocity factor: TimeStep and
  /// exp(-Attenuation TimeStep), or Equilibrate's pseudo step and momentum.
  double StepDt{ 0.0 };
  double StepDamp{ 0.0 };
  // Equilibrate
  bool Equilibrate{ false };
  double RestTolerance{ DefaultEquilibriumTolerance };
  bool Resting{ false };
  double Residual{ -1.0 };
  double RelaxDt{ 0.0 };      ///< the next iteration's pseudo time step
  double RelaxDtMax{ 0.0 };   ///< its ceiling (0: not sized yet)
  double RelaxLength{ 0.0 };  ///< film length before this iteration's move
  std::vector<Vec2> RelaxStart; ///< positions before this iteration's move
  double Motion{ -1.0 };      ///< ShapeChange / EdgeLength of the last iteration
  long long RelaxIterations{ 0 };
  long long RelaxRestarts{ 0 };
  std::string Error;
  // Scratch, reused across steps: the network's edges, masses, CG vectors.
  struct Edge
  {
    std::size_t A, B;
  };
  std::vector<Edge> Edges;
  std::vector<double> EdgeWeight;
  detail::NodeMasses Mass;
  std::vector<Vec2> Xs, Rhs, CgR, CgZ, CgP, CgQ, CgD;
};

} // namespace bubbleflow

#endif
