/**
 * @file FlowSimulation.h
 * @brief A bubble simulation over frames, with its time cache (VTK-free).
 *
 * One of three representations, each with its own solver behind the same
 * time loop: separate closed curves (BubbleSolver, the default after
 * Reset), a 2D foam network of films and junctions (FoamSolver, after
 * SetNetwork), closed triangle surfaces in 3D (SurfaceSolver, after
 * SetSurface) or a 3D foam of films meeting along Plateau borders
 * (FoamSurfaceSolver, after SetFoamSurface). Owns what a temporal filter keeps between requests: the solver, the
 * static field or the target that changes in time (TargetField.h), the
 * current frame and snapshots every SnapshotInterval frames, so a request
 * for an earlier frame replays at most that many frames. Frame f is the
 * state after f x StepsPerFrame steps (time f x StepsPerFrame x TimeStep).
 * The result of a frame depends only on the inputs, never on the order in
 * which frames were asked for: the target is pure in time and snapshots are
 * exact copies.
 *
 * A target's fields are loaded by the caller: when a frame needs a field
 * that is not loaded yet, AdvanceTo stops before that frame and says which
 * field time it needs (the filter then asks its pipeline for that time and
 * calls AdvanceTo again).
 */
#ifndef bubbleflow_FlowSimulation_h
#define bubbleflow_FlowSimulation_h

#include "BubbleSolver.h"
#include "FieldArrays3D.h"
#include "FoamSolver.h"
#include "FoamSurfaceSolver.h"
#include "KeyframedSurfaceDrive.h"
#include "RigidMotion3D.h"
#include "SurfaceRegionDrive.h"
#include "SurfaceSolver.h"
#include "TargetField.h"

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <variant>

namespace bubbleflow
{

class FlowSimulation
{
public:
  FlowSimulation() = default;
  FlowSimulation(const FlowSimulation&) = delete;
  FlowSimulation& operator=(const FlowSimulation&) = delete;

  /// Starts over: no loops, no field, frame 0, no snapshots.
  void Reset(const SolverParameters& p, int stepsPerFrame);
  /// A static driver field (nullptr: none).
  void SetStaticField(std::shared_ptr<const FieldArrays> field);
  const FieldArrays* GetStaticField() const { return this->StaticField.get(); }
  /// A static 3D driver field for surfaces (nullptr: none); its drive
  /// follows the parameters' ForceModel. False with `error` (no field kept)
  /// when the drive cannot use it (an array the model needs is missing).
  bool SetStaticField3D(std::shared_ptr<const FieldArrays3D> field, std::string& error);
  const FieldArrays3D* StaticField3D() const { return this->Field3D.get(); }
  /// Moves the 3D field (set first with SetStaticField3D, the field at
  /// referenceTime) by a rigid track: the surfaces follow a moving 3D target
  /// (MovingSurfaceDrive, with feed-forward). Reset or SetStaticField3D stop it.
  void SetFieldMotion3D(const RigidMotionTrack3D& track, double referenceTime);
  const MovingSurfaceDrive* FieldMotion3D() const { return this->Moving3D.get(); }
  /// 3D fields at a grid of times (a series, a morph) drive the surfaces
  /// instead of the static 3D field; AdvanceTo asks for the keyframes it needs.
  void SetKeyframes3D(std::unique_ptr<KeyframedSurfaceDrive> keyframes);
  KeyframedSurfaceDrive* Keyframes3D() const { return this->Keyframed3D.get(); }
  /// A target that changes in time (replaces the static field); owned.
  void SetTarget(std::unique_ptr<TargetFieldProvider> target);
  TargetFieldProvider* Target() const { return this->TargetField.get(); }
  /// Adds a loop (BubbleSolver::AddLoop / AddLoopFollowingTarget).
  void AddLoop(const std::vector<Vec2>& points, double targetArea);
  void AddLoopFollowingTarget(const std::vector<Vec2>& points, double share = 1.0);
  /// Simulates a foam network instead of loops (FoamSolver::SetNetwork);
  /// false with `error` on a network the solver refuses.
  bool SetNetwork(const FoamNetwork& net, std::string& error);
  /// Simulates closed triangle surfaces instead of loops
  /// (SurfaceSolver::SetSurface); false with `error` when refused.
  bool SetSurface(const SurfaceMesh& mesh, const std::vector<double>& targetVolumes, std::string& error);
  /// Simulates a 3D foam (FoamSurfaceSolver::SetFoam); false with `error`
  /// when refused. The 3D field drives its outer films.
  bool SetFoamSurface(const FoamSurface& foam, const std::vector<double>& targetVolumes, std::string& error);
  /// The film (FilmThickness.h) of the surfaces SetSurface loads from now on
  /// (Reset keeps it): set it before SetSurface so the film starts at its
  /// InitialThickness.
  void SetFilmParameters(const FilmParameters& p) { this->Film = p; }
  const FilmParameters& GetFilmParameters() const { return this->Film; }

  enum class Representation
  {
    Loops,   ///< BubbleSolver
    Network, ///< FoamSolver
    Surface, ///< SurfaceSolver
    Foam3D   ///< FoamSurfaceSolver
  };
  Representation Kind() const { return static_cast<Representation>(this->Solver_.index()); }
  /// After the loops: stores frame 0 and sizes the snapshot interval so that
  /// `numberOfFrames` frames keep about SnapshotBudget vertices.
  void Start(int numberOfFrames);

  struct Result
  {
    enum class State
    {
      Done,      ///< the requested frame is the current state
      NeedField, ///< load the target's field at FieldTime, then call again
      Aborted,   ///< stopped at a frame boundary by the abort callback
      Failed,    ///< the solver stopped: Error, at step Step (time Time)
    };
    State Status{ State::Done };
    double FieldTime{ 0.0 };
    /// The times the next frame covers: fields for them must stay loaded.
    double WindowStart{ 0.0 }, WindowEnd{ 0.0 };
    std::string Error;
    /// Solver steps this call computed (a replayed snapshot counts again).
    long long StepsTaken{ 0 };
    long long Step{ 0 };
    double Time{ 0.0 };
  };
  struct Callbacks
  {
    std::function<void(double)> Progress; ///< fraction of the steps done, [0, 1]
    std::function<bool()> Abort;          ///< true: stop at this frame boundary
  };
  /// Brings the state to `frame` (restoring the nearest snapshot at or
  /// before it when it lies behind the current frame).
  Result AdvanceTo(int frame, const Callbacks& callbacks = Callbacks());

  int Frame() const { return this->CurrentFrame; }
  /// The solver of the current representation (Kind()); asking for another
  /// one throws std::bad_variant_access.
  BubbleSolver& Solver() { return std::get<BubbleSolver>(this->Solver_); }
  const BubbleSolver& Solver() const { return std::get<BubbleSolver>(this->Solver_); }
  FoamSolver& Foam() { return std::get<FoamSolver>(this->Solver_); }
  const FoamSolver& Foam() const { return std::get<FoamSolver>(this->Solver_); }
  FoamSurfaceSolver& Foam3D() { return std::get<FoamSurfaceSolver>(this->Solver_); }
  const FoamSurfaceSolver& Foam3D() const { return std::get<FoamSurfaceSolver>(this->Solver_); }
  SurfaceSolver& Surface() { return std::get<SurfaceSolver>(this->Solver_); }
  const SurfaceSolver& Surface() const { return std::get<SurfaceSolver>(this->Solver_); }
  /// Vertices in the current state (any representation).
  std::size_t VertexCount() const;
  int StepsPerFrame() const { return this->Steps; }
  int SnapshotInterval() const { return this->Interval; }

  /// Snapshots are kept every k frames, k growing with the bubble size so
  /// that they hold about this many vertices in all.
  static constexpr double SnapshotBudget = 4.0e6;

private:
  using AnySolver = std::variant<BubbleSolver, FoamSolver, SurfaceSolver, FoamSurfaceSolver>;
  /// Separate 3D bubbles run as surfaces until two touch; then they become
  /// a foam (FoamSurfaceFromSurfaces.h) and the run goes on as one. False
  /// with `error` if the hand-over failed.
  bool FoamIfTouching(std::string& error);
  /// Reattaches the field and target to the solver (after a snapshot copy).
  void Attach(AnySolver& solver) const;
  const SolverParameters& Parameters() const;
  /// True (with `result` set) when the steps through [t0, t1] need a field.
  bool NeedsField(double t0, double t1, Result& result) const;

  AnySolver Solver_;
  std::shared_ptr<const FieldArrays> StaticField;
  DriverFieldView StaticView;
  std::unique_ptr<TargetFieldProvider> TargetField;
  std::shared_ptr<const FieldArrays3D> Field3D;
  SurfaceRegionDrive Drive3D; ///< samples Field3D; every surface solver points here
  std::unique_ptr<MovingSurfaceDrive> Moving3D; ///< Drive3D moved (a moving 3D target), or none
  std::unique_ptr<KeyframedSurfaceDrive> Keyframed3D; ///< 3D fields in time, or none
  /// The drive surface solvers use: Moving3D, Drive3D, or none.
  const SurfaceDrive* SurfaceDrivePointer() const;
  FilmParameters Film;
  int Steps{ 1 };
  int CurrentFrame{ 0 };
  int Interval{ 1 };
  std::map<int, AnySolver> Snapshots;
};

} // namespace bubbleflow

#endif
