/**
 * @file BubbleSolver.h
 * @brief 2D soap bubbles as closed curves: the hyperbolic geometric flow of
 * Ishida et al. 2017 (surface tension plus exact area preservation), steered by
 * a driver field (Fattal & Lischinski 2004 and the remedies of METHOD.md).
 *
 * VTK-free. Each bubble is a closed counter-clockwise loop of vertices with
 * velocities. One Step() is (METHOD.md section 1):
 *   0. remesh so every edge length lies in [0.5, 1.5] x EdgeLength;
 *   1. v* = v + dt (sigma kappa N + a_drive), with the tension part treated
 *      semi-implicitly (a cyclic tridiagonal solve per loop), so any time step
 *      is stable at any resolution;
 *   2. x* = x + dt v*;
 *   3. exact area correction along unit vertex normals (quadratic in the
 *      offset), toward the loop's absolute target area;
 *   4. v = exp(-Attenuation dt) (x_new - x) / dt; with a moving target and
 *      TargetVelocityFeedForward, v = u_T + exp(-Attenuation dt) ((x_new -
 *      x) / dt - u_T), the exact step of a_att = -Attenuation (v - u_T);
 *   5. pinch-off (front tracking), checked every 4th step (the check costs
 *      about as much as a step): if the loop crosses itself (the two
 *      sides of a thin protrusion pushed through each other), it is cut and
 *      reconnected at its crossings (SplitAtSelfCrossings, LoopChecks.h) and
 *      only the piece of largest positive area is kept, with the bubble's
 *      identity, target-area bookkeeping (absolute A_0) and the velocities
 *      of its vertices. Inverted lobes (negative area, winding number -1,
 *      which the region force would inflate without bound) and every other
 *      positive piece (a film pinched off outside the target, droplets) are
 *      dropped; the next step's exact area correction restores the bubble's
 *      area. A loop that never crosses itself is untouched (bit for bit).
 * The field is a static DriverFieldView (SetField) or a target that changes
 * in time (SetTarget, TargetField.h: "the field at time t"), read at each
 * step's start for the drive and at its end for the area and u_T.
 * Units: lengths in world units, time in simulation time units, line density 1.
 */
#ifndef bubbleflow_BubbleSolver_h
#define bubbleflow_BubbleSolver_h

#include "DriverFieldView.h"
#include "Grid2D.h"

#include <cstdint>
#include <string>
#include <vector>

namespace bubbleflow
{

class TargetFieldProvider;

/// How the driver field accelerates the curve.
enum class ForceModel : int
{
  /// a = V_f grad(rho): the source paper's force on the blurred outline band.
  Gradient = 0,
  /// a = V_f grad(rho) / (rho + eps): Fattal's log-gradient form.
  LogGradient = 1,
  /// a = -V_f phi grad(phi): signed-distance feedback (Shi & Yu 2005).
  SignedDistance = 2,
  /// a = -V_f w s(phi / w) n with s(u) = u / sqrt(1 + u^2): region force
  /// along the curve normal, pushing out where the curve is inside the target
  /// and in where outside; linear (stiffness V_f) within w of the outline,
  /// saturating at V_f w beyond.
  Region = 3,
};

/// The solver's parameters. These defaults are the project's defaults: the
/// filter (vtkBubbleFlowFilter) starts from them, and paraview_plugin.xml
/// repeats them. Tuned on shapes in general (METHOD.md section 3): a stiff,
/// critically damped region force with tension weak enough for sharp corners.
struct SolverParameters
{
  double SurfaceTension{ 0.5 };  ///< sigma, length^3/time^2 at unit line density
  double DrivingStrength{ 4.0 }; ///< V_f: Region/SignedDistance stiffness, 1/time^2
  double Attenuation{ 4.0 };     ///< gamma, 1/time: velocity decays as exp(-gamma t); 2 sqrt(V_f) is critical
  double TimeStep{ 0.1 };        ///< dt, time units; keep dt sqrt(V_f) below about 0.5
  double EdgeLength{ 0.0 };      ///< target edge length; <= 0: mean initial edge length
  ForceModel Model{ ForceModel::Region };
  bool NormalForceOnly{ true };  ///< keep only the normal part of the drive
  bool Remesh{ true };
  /// Width w of the linear zone of the Region force, world units.
  double RegionWidth{ 4.0 };
  /// Fattal's epsilon for LogGradient, relative to max rho (= 1).
  double LogEpsilon{ 1e-8 };
  /// Time over which each loop's target area ramps from its start value.
  double AreaRampTime{ 20.0 };
  /// Resolution where the curve bends: edge targets EdgeLength / (1 + c h
  /// kappa), at least EdgeLength / 8. 0 keeps edges uniform.
  double CurvatureRefinement{ 0.0 };
  /// Coarse-to-fine anneal of the band blur for Gradient and LogGradient,
  /// time units: with the field's coarse arrays, rho and grad rho are
  /// (1 - a) coarse + a fine with a = smoothstep(t / BlurAnnealTime), so the
  /// wide blur captures the curve first and the fine one sharpens corners
  /// (a = 1 from t = BlurAnnealTime on). 0 (or no coarse arrays): fine only.
  /// Other models ignore it.
  double BlurAnnealTime{ 0.0 };
  /// With a target that moves (SetTarget), damp the velocity relative to the
  /// target's own velocity u_T: a_att = -Attenuation (v - u_T), which removes
  /// the lag Attenuation u / DrivingStrength behind a target moving at u
  /// (METHOD.md section 5). Off: damping on the absolute velocity, as the
  /// source paper. A static field has no velocity: no effect.
  bool TargetVelocityFeedForward{ true };
};

struct BubbleLoop
{
  std::vector<Vec2> X;
  std::vector<Vec2> V;
  double TargetArea{ 0.0 };     ///< absolute target A_0 (reached after the ramp)
  double StartArea{ 0.0 };      ///< area when the loop was added
  /// The area follows the target's (SetTarget) over time instead of TargetArea.
  bool FollowsTarget{ false };
  /// The share of the target's area this loop follows (several bubbles on one target).
  double AreaShare{ 1.0 };
  /// Per-vertex outputs of the last step.
  std::vector<double> Curvature;
  std::vector<Vec2> Drive;
  double LastCorrection{ 0.0 }; ///< area-correction offset d of the last step
  std::size_t InitialVertexCount{ 0 };
};

enum class LoopStatus : int
{
  Ok = 0,
  TooFewPoints,
  NonFinitePoint,
  ZeroArea,
};

/// Human-readable reason for a LoopStatus.
const char* LoopStatusMessage(LoopStatus s);

/**
 * Cleans a raw loop: drops a repeated closing point and consecutive duplicate
 * points (closer than `tolerance`), reorients clockwise loops, and checks it
 * still has at least 3 points, finite coordinates and nonzero area.
 */
LoopStatus CleanLoop(std::vector<Vec2>& points, double tolerance);

double SignedArea(const std::vector<Vec2>& x);
double Perimeter(const std::vector<Vec2>& x);
Vec2 AreaCentroid(const std::vector<Vec2>& x);

class BubbleSolver
{
public:
  enum class Status : int
  {
    Ok = 0,
    NonFinite,   ///< a NaN or infinity appeared
    Runaway,     ///< a loop grew beyond any sensible size
    BadParameters,
    MissingField, ///< the target's field for this time is not loaded
  };

  /// Checks the parameters; false with a message a user can act on.
  static bool ValidateParameters(const SolverParameters& p, std::string& error);

  void SetParameters(const SolverParameters& p) { this->Params = p; }
  const SolverParameters& GetParameters() const { return this->Params; }

  /// The field must outlive the solver's use of it; nullptr: tension only.
  void SetField(const DriverFieldView* field) { this->Field = field; }
  /// A target that changes in time (TargetField.h): while set, the drive, the
  /// areas of loops that follow it and the feed-forward come from it, and the
  /// static field is ignored. Not owned; it must outlive the solver's use of
  /// it. Copies of the solver share it. nullptr: none.
  void SetTarget(const TargetFieldProvider* target) { this->Target = target; }
  const TargetFieldProvider* GetTarget() const { return this->Target; }

  /// Adds a cleaned CCW loop at rest. targetArea <= 0 keeps its own area.
  void AddLoop(const std::vector<Vec2>& points, double targetArea);
  /// Adds a cleaned CCW loop at rest whose area follows `share` times the
  /// target's (TargetFieldProvider::RampedArea from its own area over
  /// AreaRampTime).
  void AddLoopFollowingTarget(const std::vector<Vec2>& points, double share = 1.0);
  void Clear();

  /// Recomputes each loop's Curvature and Drive at its current positions.
  void UpdateDiagnostics();

  /// Advances one time step. On failure LastError() says why.
  Status Step();

  double Time() const { return this->CurrentTime; }
  long long StepCount() const { return this->Steps; }
  const std::vector<BubbleLoop>& Loops() const { return this->LoopsData; }
  std::vector<BubbleLoop>& Loops() { return this->LoopsData; }
  const std::string& LastError() const { return this->Error; }
  /// Target area of loop k at the current time (after the ramp: TargetArea).
  double CurrentTargetArea(std::size_t k) const;
  /// Target area of loop k at time t (smooth ramp from StartArea over
  /// AreaRampTime; for a loop that follows a target, its RampedArea).
  double TargetAreaAt(std::size_t k, double t) const;
  /// Weight a of the fine field at time t under BlurAnnealTime (1 when off).
  double FineBlurWeightAt(double t) const;
  /// The edge length used for remeshing (resolved from the first loops).
  double ResolvedEdgeLength() const { return this->EdgeLength; }
  /// How many times a loop crossed itself and was pinched off (step 5) so far.
  long long PinchOffCount() const { return this->PinchOffs; }
  /// Step 5 on loop k alone: cuts it at its self-crossings and keeps the
  /// piece of largest positive area (velocities carried, other per-vertex
  /// outputs resized). False (loop untouched) if it does not cross itself.
  bool PinchOff(std::size_t k);

private:
  void RemeshLoop(BubbleLoop& loop) const;
  /// Driving acceleration per vertex; with `edgeLengths`, also stores each
  /// edge's length there; with `curvature`, the loop's Curvature output.
  void ComputeDrive(BubbleLoop& loop, std::vector<double>* edgeLengths, bool curvature) const;
  Status StepLoop(std::size_t k);
  /// Semi-implicit tension and drive: the loop's predicted positions x* into ScratchXs.
  void SolveTension(const BubbleLoop& loop);
  /// The exact area correction d of loop k along the normals of ScratchXs
  /// (into ScratchN); `area` is the predicted area A(x*).
  double AreaCorrection(std::size_t k, double& area);
  /// x = x* + d n; the velocities from the move, attenuated (feed-forward).
  Status MoveLoop(BubbleLoop& loop, double d, double area);

  SolverParameters Params;
  const DriverFieldView* Field{ nullptr };
  const TargetFieldProvider* Target{ nullptr };
  std::vector<BubbleLoop> LoopsData;
  double CurrentTime{ 0.0 };
  long long Steps{ 0 };
  long long PinchOffs{ 0 };
  double EdgeLength{ 0.0 };
  double InitialScale{ 0.0 };
  std::string Error;
  // scratch buffers reused across steps
  std::vector<double> ScratchA, ScratchB, ScratchC, ScratchR, ScratchS, ScratchT;
  std::vector<double> ScratchU, ScratchCP;
  std::vector<Vec2> ScratchXs, ScratchN;
};

} // namespace bubbleflow

#endif
