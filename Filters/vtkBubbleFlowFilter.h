// BubbleFlow bubble flow filter.
/**
 * @class vtkBubbleFlowFilter
 * @brief Advances soap bubbles in time: 2D loops, 2D foams (films meeting
 * at junctions) or 3D closed surfaces, optionally driven toward a target
 * shape, as a temporal filter.
 *
 * Port 0: vtkPolyData in one of three representations, told apart by the
 * data (vtkBubbleFlowConversion, vtkFoamNetworkConversion,
 * vtkSurfaceConversion):
 *  - loops: one or more closed loops (polygons, or polylines whose last
 *    point repeats the first) in a plane z = const; each loop is one bubble.
 *    Clockwise loops are reoriented; consecutive duplicate points are
 *    dropped; an open polyline is closed with a warning. Loops with fewer
 *    than 3 distinct points, NaN coordinates, zero area or crossing
 *    themselves are errors. One loop runs the curve solver (BubbleSolver);
 *    several run as a foam (FoamSolver): they never cross, and where two
 *    press together their films merge into one shared wall with two
 *    junctions. With a DriverField each gets its share of the field's
 *    TargetArea, in proportion to the input's TargetArea cell array (Bubble
 *    Seed writes one per bubble: one per letter of a word) or else to its
 *    own area. With a DriverField that changes in time (a file series, a
 *    morph, Text Target words in time, Target Motion) each bubble follows
 *    that share of the field's TargetArea at the time, ramped over
 *    AreaRampTime as one bubble's area is, contact and walls kept.
 *  - a film network (a cell array Regions, 2 components: the bubble on the
 *    left and on the right of each polyline, -1 outside): films whose end
 *    points are shared point ids, as Foam Seed writes them (FoamSolver:
 *    tension on every film, 120 degree junctions, one pressure per bubble
 *    keeping every area exact, T1 transitions); field data TargetArea gives
 *    each bubble's area (scaled to the field's TargetArea with a field;
 *    with a field that changes in time, each bubble follows its share of it).
 *    Only the outside films feel the driving force; inner walls are free.
 *  - 3D: triangles spread in z (ParaView's Sphere, an STL, Bubble Seed with
 *    Dimension 3): closed surfaces (SurfaceSolver: tension sigma H n over
 *    the lumped vertex area, semi-implicit; exact volume per connected
 *    surface; remeshing to EdgeLength). Coincident points are merged and
 *    each surface oriented outward; open, non-manifold or self-intersecting
 *    surfaces are errors, as are 3D surfaces mixed with polylines and a 2D
 *    DriverField with a 3D bubble (and 2D loops with a 3D DriverField).
 *    With a 3D DriverField (Image To Driver Field of a volume: more than
 *    one point along z; field data TargetVolume) each surface is driven
 *    along its vertex normals by the chosen ForceModel, sampled trilinearly
 *    (SurfaceRegionDrive), and with AreaMode Target the surfaces share the
 *    field's TargetVolume in proportion to their own volumes, ramped over
 *    AreaRampTime. Cubic voxels only. A 3D field moved by Target Motion
 *    (translations and turns about RotationAxis, scales 1) is computed once
 *    and moved rigidly (MovingSurfaceDrive, RigidMotion3D.h), single and
 *    separate surfaces damped relative to the target's velocity
 *    (TargetVelocityFeedForward) with their volumes exact. A 3D series in time
 *    (TIME_STEPS: a .vti series, a morph's keyframe volumes) is held or
 *    blended (TargetInterpolation, KeyframedSurfaceDrive.h; ForceModel
 *    Region), each volume loaded once, the volumes following TargetVolume
 *    ramped. Scaled volumes and 3D foams on a moving or changing target are
 *    refused with a message naming what works.
 *
 * Port 1 (optional, "DriverField"): the output of vtkImageToDriverField
 * (point arrays DriverField, DriverGradient, SignedDistance, and with its
 * CoarseBlurSigma > 0 DriverFieldCoarse and DriverGradientCoarse; field data
 * TargetArea). Without it the bubbles move by surface tension alone. Vertices
 * outside the field's bounds feel no driving force.
 *
 * A DriverField that changes in time (its pipeline publishes TIME_STEPS or
 * TIME_RANGE; the flow's time and the field's time are one axis): each step
 * reads the target at its own simulation time, "the field at time t" of
 * Filters/Core/TargetField.h, so the solver does not know where it comes
 * from. VTK forwards time through input port 0 only, so the flow sets
 * UPDATE_TIME_STEP on port 1 itself and loops with CONTINUE_EXECUTING (as
 * vtkTemporalStatistics does), asking for one field time per pass (its
 * executive, vtkBubbleFlowExecutive, ends the loop with an error when the
 * upstream fails at a time, where VTK 9.2 would repeat the pass forever):
 *  - with TIME_STEPS (a file series, keyframes) it asks for each step's own
 *    time, exactly the published value, so a series reads each file once;
 *    TargetInterpolation Hold takes the latest field at or before t, Linear
 *    blends the two bracketing fields (blended signed distances morph the
 *    shape, METHOD.md section 5; DriverField, its gradient and TargetArea
 *    are blended the same way);
 *  - with a TIME_RANGE only (a continuous source) it samples the field every
 *    FieldSampleInterval (default: one frame, StepsPerFrame x TimeStep) and
 *    holds or blends between samples: re-running the upstream field
 *    computation every step would cost far more than the steps themselves;
 *  - with the pose of Target Motion in the field's field data (the
 *    TargetMotion* arrays, passed on by Image To Driver Field) and
 *    UseTargetMotionPose on, it asks for the field once, at the field's first
 *    time, and moves that still field rigidly: the field at time t is it
 *    sampled at inverse-transformed points, the target area is scaled by
 *    the pose's scale squared, and nothing is recomputed per frame.
 * Fields beyond a memory budget are dropped and fetched again when needed;
 * every field is a pure function of its time, so frames stay bit-identical
 * whatever the request order. The bubble's area follows the field's
 * TargetArea; every change (the start, and every jump of a held keyframe)
 * is reached along a smoothstep over AreaRampTime. With
 * TargetVelocityFeedForward the attenuation damps the velocity relative to
 * the target's own, a_att = -Attenuation (v - u_T), which removes the lag
 * Attenuation u / DrivingStrength behind a target moving at u: u_T is exact
 * for Target Motion's pose; for other fields blended Linearly it is the
 * normal velocity of the signed distance's level set, -(d phi/dt) grad phi /
 * |grad phi|^2 (held fields have no velocity).
 *
 * Physics (BubbleSolver, METHOD.md): tension sigma kappa N with unit line
 * density, semi-implicit so any TimeStep is stable at any resolution; exact
 * area correction per loop toward an absolute target; the driving
 * acceleration of ForceModel, normal part only; velocities attenuated as
 * exp(-Attenuation t); remeshing every step to [0.5, 1.5] x EdgeLength.
 *
 * Time: frame k (k = 0 ... NumberOfFrames) is at t_k = k StepsPerFrame
 * TimeStep; with a temporal DriverField and CoverFieldTimeRange on, the
 * frames extend at least to the field's last time (rounded up to a frame).
 * The filter advertises TIME_STEPS and TIME_RANGE. A request for
 * time t returns the last frame at or before t (clamped into range), stamped
 * with DATA_TIME_STEP. The state is cached: a later frame continues from the
 * cache, an earlier one restarts from the nearest snapshot; any parameter or
 * input change resets. Results are bit-identical whatever the request order.
 *
 * Output: vtkPolyData. 2D, OutputMode BUBBLES (default): one closed
 * vtkPolyLine per bubble (the first point id repeated at the end; ParaView
 * draws it as a curve and VTK's XML writers round-trip it), z = 0, walls
 * shared by two bubbles repeated in both; cell arrays BubbleId, Area,
 * TargetArea. OutputMode FILMS: one polyline per film, junction points
 * shared, cell array Regions, point array JunctionDegree (the form read
 * back as a network). Point arrays Velocity (3), Curvature, DrivingForce
 * (3). 3D: the triangles, point arrays Velocity, Curvature (mean curvature
 * H = kappa_1 + kappa_2), DrivingForce, Normals, with SimulateFilm
 * FilmThickness and FilmColor; cell BubbleId; field data Volume and
 * TargetVolume per bubble (and LiquidVolume with the film). A 3D foam (an
 * input with a two-component cell array Regions: Foam Seed with Dimension
 * 3, or a Films output read back) runs FoamSurfaceSolver: OutputMode
 * BUBBLES writes one closed surface per bubble (shared films repeated, cell
 * BubbleId), FILMS each triangle once (cell Regions); both with point
 * arrays Velocity, Curvature, DrivingForce, JunctionDegree (films meeting
 * at the point: 1 inside a film, 3 on a Plateau border) and field data
 * Volume, TargetVolume and Pressure per bubble; a 3D DriverField drives
 * the outer films. Always field data SimulationTime and StepCount.
 */
#ifndef vtkBubbleFlowFilter_h
#define vtkBubbleFlowFilter_h

#include "BubbleFlowFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"

#include <memory>
#include <string>
#include <vector>

class vtkImageData;
class vtkPolyData;
namespace bubbleflow
{
struct FieldArrays;
struct SurfaceMesh;
}

class BUBBLEFLOWFILTERS_EXPORT vtkBubbleFlowFilter : public vtkPolyDataAlgorithm
{
public:
  static vtkBubbleFlowFilter* New();
  vtkTypeMacro(vtkBubbleFlowFilter, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum ForceModelType
  {
    GRADIENT = 0,        ///< V_f grad(rho): the source paper
    LOG_GRADIENT = 1,    ///< V_f grad(rho)/(rho+eps): Fattal & Lischinski
    SIGNED_DISTANCE = 2, ///< -V_f phi grad(phi): Shi & Yu
    REGION = 3           ///< -V_f w s(phi/w) n, s(u) = u/sqrt(1+u^2): region force (default)
  };
  enum AreaModeType
  {
    AREA_TARGET = 0, ///< each bubble's area becomes the field's TargetArea
    AREA_INPUT = 1   ///< each bubble keeps its input area
  };
  enum OutputModeType
  {
    BUBBLES = 0, ///< one closed polyline per bubble, shared walls repeated (cell BubbleId, Area, TargetArea)
    FILMS = 1    ///< one polyline per film, junction points shared (cell Regions, point JunctionDegree)
  };
  enum TargetInterpolationType
  {
    HOLD = 0,  ///< a temporal field: the latest field at or before t
    LINEAR = 1 ///< a temporal field: the two bracketing fields blended
  };

  /// Largest number of frames CoverFieldTimeRange adds.
  static constexpr int MaximumCoveredFrames = 1000000;

  /// Connect the driver field (port 1). Optional.
  void SetDriverFieldConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }

  ///@{
  /// Surface tension sigma (force per length over line density; length/time^2
  /// times length). >= 0. Default 0.5.
  vtkSetClampMacro(SurfaceTension, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(SurfaceTension, double);
  ///@}

  ///@{
  /// Driving strength V_f: for Region and SignedDistance a stiffness in
  /// 1/time^2; for Gradient and LogGradient an acceleration scale. Default 4.
  vtkSetClampMacro(DrivingStrength, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(DrivingStrength, double);
  ///@}

  ///@{
  /// Momentum attenuation gamma, 1/time: velocities decay as exp(-gamma t).
  /// Default 4: critical damping 2 sqrt(DrivingStrength) of the Region well.
  vtkSetClampMacro(Attenuation, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(Attenuation, double);
  ///@}

  ///@{
  /// Time step, time units, > 0. Default 0.1.
  vtkSetMacro(TimeStep, double);
  vtkGetMacro(TimeStep, double);
  ///@}

  ///@{
  /// Steps between output frames, >= 1. Default 10.
  vtkSetClampMacro(StepsPerFrame, int, 1, VTK_INT_MAX);
  vtkGetMacro(StepsPerFrame, int);
  ///@}

  ///@{
  /// Number of frames after the initial one (frames 0..NumberOfFrames). Default 60.
  vtkSetClampMacro(NumberOfFrames, int, 0, 10000000);
  vtkGetMacro(NumberOfFrames, int);
  ///@}

  ///@{
  /// Target edge length for remeshing, world units; 0 (default) uses the mean
  /// initial edge length.
  vtkSetClampMacro(EdgeLength, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(EdgeLength, double);
  ///@}

  ///@{
  /// Driving force model (ForceModelType). Default REGION.
  vtkSetClampMacro(ForceModel, int, GRADIENT, REGION);
  vtkGetMacro(ForceModel, int);
  ///@}

  ///@{
  /// Target area of each bubble (AreaModeType). Default AREA_TARGET; without
  /// a driver field the input area is kept.
  vtkSetClampMacro(AreaMode, int, AREA_TARGET, AREA_INPUT);
  vtkGetMacro(AreaMode, int);
  ///@}

  ///@{
  /// Width of the linear zone of the Region force, world units. Default 4.
  vtkSetClampMacro(RegionWidth, double, 1e-12, VTK_DOUBLE_MAX);
  vtkGetMacro(RegionWidth, double);
  ///@}

  ///@{
  /// Time over which a bubble's area ramps smoothly to its target, time
  /// units. Default 20: long enough for the bubble to grow from a seed inside
  /// the shape into thin parts (the strokes of a letter) without bulging out.
  vtkSetClampMacro(AreaRampTime, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(AreaRampTime, double);
  ///@}

  ///@{
  /// Extra resolution where the curve bends: edges target EdgeLength / (1 +
  /// c EdgeLength kappa), at least EdgeLength / 8. 0 (default) keeps edges
  /// uniform.
  vtkSetClampMacro(CurvatureRefinement, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(CurvatureRefinement, double);
  ///@}

  ///@{
  /// Coarse-to-fine anneal of the band blur for the Gradient and LogGradient
  /// models, time units, >= 0: the field and gradient move from the driver
  /// field's coarse arrays (DriverFieldCoarse, DriverGradientCoarse; set
  /// CoarseBlurSigma on vtkImageToDriverField) to the fine ones along
  /// smoothstep(t / BlurAnnealTime), fine only from t = BlurAnnealTime on.
  /// 0 (default) is off. Without the coarse arrays it warns and runs with
  /// the fine field. The other models ignore it.
  vtkSetClampMacro(BlurAnnealTime, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(BlurAnnealTime, double);
  ///@}

  ///@{
  /// How foams are written (OutputModeType): 2D bubbles and 3D foams.
  /// Default BUBBLES. Separate 3D surfaces are always written as triangles.
  vtkSetClampMacro(OutputMode, int, BUBBLES, FILMS);
  vtkGetMacro(OutputMode, int);
  ///@}

  ///@{
  /// Keep only the normal component of the driving force. Default on.
  vtkSetMacro(NormalForceOnly, vtkTypeBool);
  vtkGetMacro(NormalForceOnly, vtkTypeBool);
  vtkBooleanMacro(NormalForceOnly, vtkTypeBool);
  ///@}

  ///@{
  /// How a temporal DriverField is read between its times
  /// (TargetInterpolationType). Default HOLD.
  vtkSetClampMacro(TargetInterpolation, int, HOLD, LINEAR);
  vtkGetMacro(TargetInterpolation, int);
  ///@}

  ///@{
  /// Damp the velocity relative to a moving target's own velocity (see the
  /// class comment). Default on; no effect on a static field.
  vtkSetMacro(TargetVelocityFeedForward, vtkTypeBool);
  vtkGetMacro(TargetVelocityFeedForward, vtkTypeBool);
  vtkBooleanMacro(TargetVelocityFeedForward, vtkTypeBool);
  ///@}

  ///@{
  /// With a temporal DriverField, extend the frames to at least the field's
  /// last time: NumberOfFrames becomes max(NumberOfFrames, ceil(T_end /
  /// (StepsPerFrame TimeStep))), at most MaximumCoveredFrames. Default on.
  vtkSetMacro(CoverFieldTimeRange, vtkTypeBool);
  vtkGetMacro(CoverFieldTimeRange, vtkTypeBool);
  vtkBooleanMacro(CoverFieldTimeRange, vtkTypeBool);
  ///@}

  ///@{
  /// Time between two samples of a DriverField that publishes a TIME_RANGE
  /// but no TIME_STEPS (and no Target Motion pose), time units, >= 0. 0
  /// (default) samples once per frame (StepsPerFrame x TimeStep); TimeStep
  /// samples every step (each sample re-runs the field's pipeline).
  vtkSetClampMacro(FieldSampleInterval, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(FieldSampleInterval, double);
  ///@}

  ///@{
  /// Recognise Target Motion's pose in the DriverField's field data and move
  /// one still field rigidly instead of sampling the field in time. Default
  /// on. Off: the field is read as any continuous temporal field.
  vtkSetMacro(UseTargetMotionPose, vtkTypeBool);
  vtkGetMacro(UseTargetMotionPose, vtkTypeBool);
  vtkBooleanMacro(UseTargetMotionPose, vtkTypeBool);
  ///@}

  ///@{
  /// Relax a free foam to rest instead of simulating its motion (a film
  /// network, or several loops, without a DriverField): each step is one
  /// iteration of a minimisation of the film length at fixed areas
  /// (bubbleflow::FoamSolver's Equilibrate, its own pseudo time step and
  /// momentum; SurfaceTension sets only the scale, TimeStep and Attenuation
  /// are not used for the motion), so Plateau's 120 degrees and the
  /// curvature law hold within a few tens of steps; once the shape stops
  /// changing (and the areas have ramped to their targets) the foam is at
  /// rest and later frames repeat it. The simulation time still advances by
  /// TimeStep per step. Ignored (with a warning) with a DriverField and for
  /// a single loop or 3D surfaces. Default off.
  vtkSetMacro(Equilibrate, vtkTypeBool);
  vtkGetMacro(Equilibrate, vtkTypeBool);
  vtkBooleanMacro(Equilibrate, vtkTypeBool);
  ///@}

  ///@{
  /// The soap film on 3D bubbles (bubbleflow::FilmParameters, METHOD.md
  /// section 10): each point carries liquid, so a film that stretches thins;
  /// with Gravity the film drains downhill (the shape does not feel it), the
  /// total liquid conserved exactly and never below a 10 nm black film.
  /// Output: point arrays FilmThickness (nm) and FilmColor (the interference
  /// colour as unsigned char RGB: colour by it with MapScalars off), field
  /// data LiquidVolume. An input with a FilmThickness point array (a
  /// previous run's output) continues that film. Default on (carried
  /// without gravity it costs 3 to 6 % of a step); ignored for 2D bubbles.
  vtkSetMacro(SimulateFilm, vtkTypeBool);
  vtkGetMacro(SimulateFilm, vtkTypeBool);
  vtkBooleanMacro(SimulateFilm, vtkTypeBool);
  /// Thickness at the start, nm (> 0; default 500: a second-order magenta-blue).
  vtkSetMacro(InitialThickness, double);
  vtkGetMacro(InitialThickness, double);
  /// Change of the starting thickness per world unit of height (up is
  /// -Gravity, +z without gravity), nm; negative: thicker at the bottom, as a
  /// film that has drained. Default 0.
  vtkSetMacro(InitialThicknessGradient, double);
  vtkGetMacro(InitialThicknessGradient, double);
  /// Gravity for the drainage, world units per time^2 (default 0 0 0: no
  /// drainage; try 0 0 -0.05 for a bubble of radius ~20).
  vtkSetVector3Macro(Gravity, double);
  vtkGetVector3Macro(Gravity, double);
  /// How fast a 1 um film slides per unit of tangential gravity (>= 0, default 1).
  vtkSetMacro(DrainageRate, double);
  vtkGetMacro(DrainageRate, double);
  /// How fast the thickness evens out along the film, world units^2 per
  /// time (>= 0, default 0): a diffusion standing in for the Marangoni flow
  /// of a real film; about 0.05 R^2 evens a bubble of radius R out over
  /// tens of time units.
  vtkSetMacro(FilmDiffusion, double);
  vtkGetMacro(FilmDiffusion, double);
  ///@}

  /// Solver steps computed since this filter was made (a diagnostic of the
  /// frame cache: asking for the next frame costs StepsPerFrame steps, an
  /// input change restarts from frame 0 or the nearest snapshot).
  vtkGetMacro(StepsComputed, vtkIdType);

protected:
  vtkBubbleFlowFilter();
  ~vtkBubbleFlowFilter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  /// vtkBubbleFlowExecutive: ends a CONTINUE_EXECUTING loop whose upstream fails.
  vtkExecutive* CreateDefaultExecutive() override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double SurfaceTension = 0.5;
  vtkIdType StepsComputed = 0;
  double DrivingStrength = 4.0;
  double Attenuation = 4.0;
  double TimeStep = 0.1;
  int StepsPerFrame = 10;
  int NumberOfFrames = 60;
  double EdgeLength = 0.0;
  int ForceModel = REGION;
  int AreaMode = AREA_TARGET;
  double RegionWidth = 4.0;
  double AreaRampTime = 20.0;
  double CurvatureRefinement = 0.0;
  double BlurAnnealTime = 0.0;
  vtkTypeBool NormalForceOnly = 1;
  int TargetInterpolation = HOLD;
  vtkTypeBool TargetVelocityFeedForward = 1;
  vtkTypeBool CoverFieldTimeRange = 1;
  double FieldSampleInterval = 0.0;
  vtkTypeBool UseTargetMotionPose = 1;
  int OutputMode = BUBBLES;
  vtkTypeBool Equilibrate = 0;
  vtkTypeBool SimulateFilm = 1;
  double InitialThickness = 500.0;
  double InitialThicknessGradient = 0.0;
  double Gravity[3] = { 0.0, 0.0, 0.0 };
  double DrainageRate = 1.0;
  double FilmDiffusion = 0.0;

private:
  vtkBubbleFlowFilter(const vtkBubbleFlowFilter&) = delete;
  void operator=(const vtkBubbleFlowFilter&) = delete;

  int Execute(vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector);
  /// Brings the simulation to `frame` and writes it into output, or asks the
  /// DriverField input for the next field it needs (CONTINUE_EXECUTING).
  int Advance(vtkInformation* request, int frame, vtkPolyData* output);
  /// Rebuilds the simulation from the inputs (frame 0); false after an error.
  bool ResetSimulation(vtkPolyData* input, vtkImageData* field, bool temporal);
  /// True when a static field with a new MTime holds the arrays the run
  /// already uses (read as ResetSimulation would read them).
  bool StaticFieldUnchanged(vtkImageData* field);
  /// The film parameters from the properties into the simulation; false
  /// (reported) when they are not valid.
  bool ApplyFilmParameters();
  /// SetSurface of the input's surface, continuing its FilmThickness array;
  /// false with `error`.
  bool LoadSurface(vtkPolyData* input, const std::vector<double>& volumes, const bubbleflow::SurfaceMesh& mesh,
    bool pointsKept, std::string& error);
  /// The input's 3D foam (cell array Regions) into the simulation; with
  /// totalTargetVolume > 0 its bubbles share that volume. False with `error`.
  bool LoadFoamSurface(vtkPolyData* input, double totalTargetVolume, std::string& error);
  /// ResetSimulation for a 3D DriverField: closed surfaces driven by it.
  bool ResetSurfaceSimulation(vtkPolyData* input, vtkImageData* field, bool temporal);
  /// The input's bubbles into the (reset) simulation, as loops, a film
  /// network or surfaces; false after an error.
  bool LoadBubbles(vtkPolyData* input, const bubbleflow::FieldArrays* staticField, bool temporal, bool followField);
  /// The simulation's current state into `output` (by representation and OutputMode).
  void WriteOutput(vtkPolyData* output);
  /// Takes the temporal field delivered on port 1 (at the time last asked
  /// for) into the simulation's target; false after an error.
  bool LoadFieldTime(vtkImageData* field);
  /// LoadFieldTime for 3D fields in time (KeyframedSurfaceDrive).
  bool LoadFieldTime3D(vtkImageData* field);
  /// Reads the DriverField input's TIME_STEPS / TIME_RANGE (RequestInformation).
  void ReadFieldTime(vtkInformation* fieldInfo);

  friend class vtkBubbleFlowExecutive;
  /// The DriverField input failed for the time last asked for (called by
  /// the executive): reports it and goes back to the field's first time.
  void FieldRequestFailed();

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
