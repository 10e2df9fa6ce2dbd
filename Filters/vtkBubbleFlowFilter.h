// BubbleFlow bubble flow filter.
/**
 * @class vtkBubbleFlowFilter
 * @brief Advances 2D soap bubbles (closed loops) in time, optionally driven
 * toward a target shape, as a temporal filter.
 *
 * Port 0: vtkPolyData with one or more closed loops (polygons, or polylines
 * whose last point repeats the first); each loop is one bubble. Clockwise
 * loops are reoriented; consecutive duplicate points are dropped; an open
 * polyline is closed with a warning. Loops with fewer than 3 distinct points,
 * NaN coordinates, zero area or crossing themselves are errors.
 *
 * Port 1 (optional, "DriverField"): the output of vtkImageToDriverField
 * (point arrays DriverField, DriverGradient, SignedDistance, and with its
 * CoarseBlurSigma > 0 DriverFieldCoarse and DriverGradientCoarse; field data
 * TargetArea). Without it the bubbles move by surface tension alone. Vertices
 * outside the field's bounds feel no driving force.
 *
 * Physics (BubbleSolver, METHOD.md): tension sigma kappa N with unit line
 * density, semi-implicit so any TimeStep is stable at any resolution; exact
 * area correction per loop toward an absolute target; the driving
 * acceleration of ForceModel, normal part only; velocities attenuated as
 * exp(-Attenuation t); remeshing every step to [0.5, 1.5] x EdgeLength.
 *
 * Time: frame k (k = 0 ... NumberOfFrames) is at t_k = k StepsPerFrame
 * TimeStep; the filter advertises TIME_STEPS and TIME_RANGE. A request for
 * time t returns the last frame at or before t (clamped into range), stamped
 * with DATA_TIME_STEP. The state is cached: a later frame continues from the
 * cache, an earlier one restarts from the nearest snapshot; any parameter or
 * input change resets. Results are bit-identical whatever the request order.
 *
 * Output: vtkPolyData, one closed vtkPolyLine per bubble (the first point id
 * repeated at the end; ParaView draws it as a curve and VTK's XML writers
 * round-trip it), z = 0. Point arrays Velocity (3), Curvature, DrivingForce
 * (3); cell arrays BubbleId, Area, TargetArea; field data SimulationTime and
 * StepCount.
 */
#ifndef vtkBubbleFlowFilter_h
#define vtkBubbleFlowFilter_h

#include "BubbleFlowFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"

#include <memory>

class vtkImageData;
class vtkPolyData;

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
  /// Keep only the normal component of the driving force. Default on.
  vtkSetMacro(NormalForceOnly, vtkTypeBool);
  vtkGetMacro(NormalForceOnly, vtkTypeBool);
  vtkBooleanMacro(NormalForceOnly, vtkTypeBool);
  ///@}

protected:
  vtkBubbleFlowFilter();
  ~vtkBubbleFlowFilter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double SurfaceTension = 0.5;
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

private:
  vtkBubbleFlowFilter(const vtkBubbleFlowFilter&) = delete;
  void operator=(const vtkBubbleFlowFilter&) = delete;

  /// Rebuilds the solver from the inputs (frame 0); false after an error.
  bool ResetSimulation(vtkPolyData* input, vtkImageData* field);
  /// Writes the solver's current state into output.
  void BuildOutput(vtkPolyData* output);

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
