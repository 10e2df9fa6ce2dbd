#include "vtkBubbleFlowFilterInternals.h"

#include "FlowSimulation.h"
#include "TargetField.h"
#include "vtkBubbleFlowConversion.h"
#include "vtkBubbleFlowExecutive.h"
#include "vtkCellData.h"
#include "vtkBubbleFlowPipelineHelpers.h"
#include "vtkFoamNetworkConversion.h"
#include "vtkFoamSurfaceConversion.h"
#include "vtkMotion3DConversion.h"
#include "vtkSurfaceConversion.h"

#include "vtkDemandDrivenPipeline.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationExecutivePortKey.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <string>
#include <vector>

using bubbleflow::FlowSimulation;
using bubbleflow::Vec2;

namespace
{
/// The pipeline modified time of the algorithm feeding `inInfo` (0 if none):
/// changes when anything upstream changes, not when another time is asked.
vtkMTimeType ProducerPipelineMTime(vtkInformation* inInfo)
{
  vtkExecutive* producer = inInfo ? vtkExecutive::PRODUCER()->GetExecutive(inInfo) : nullptr;
  vtkDemandDrivenPipeline* dd = vtkDemandDrivenPipeline::SafeDownCast(producer);
  return dd ? dd->GetPipelineMTime() : 0;
}

bool SameTime(double a, double b)
{
  return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a));
}
} // namespace

namespace vtkBubbleFlowFilterDetail
{
/// The solver's parameters from the filter's properties.
bubbleflow::SolverParameters ParametersOf(vtkBubbleFlowFilter* f)
{
  bubbleflow::SolverParameters p;
  p.SurfaceTension = f->GetSurfaceTension();
  p.DrivingStrength = f->GetDrivingStrength();
  p.Attenuation = f->GetAttenuation();
  p.TimeStep = f->GetTimeStep();
  p.EdgeLength = f->GetEdgeLength();
  p.Model = static_cast<bubbleflow::ForceModel>(f->GetForceModel());
  p.NormalForceOnly = f->GetNormalForceOnly() != 0;
  p.RegionWidth = f->GetRegionWidth();
  p.AreaRampTime = f->GetAreaRampTime();
  p.CurvatureRefinement = f->GetCurvatureRefinement();
  p.BlurAnnealTime = f->GetBlurAnnealTime();
  p.TargetVelocityFeedForward = f->GetTargetVelocityFeedForward() != 0;
  return p;
}

/// A driver field image into core arrays (the first field of a run warns
/// about what it lacks); false after an error, reported on `f`.
bool ReadField(vtkBubbleFlowFilter* f, vtkImageData* field, bool first, bool temporal,
  bubbleflow::FieldArrays& out)
{
  bubbleflow::DriverFieldNeeds needs;
  needs.Model = static_cast<bubbleflow::ForceModel>(f->GetForceModel());
  needs.TargetArea = f->GetAreaMode() == vtkBubbleFlowFilter::AREA_TARGET;
  needs.WarnNoCoarse = first && f->GetBlurAnnealTime() > 0.0;
  needs.AllArrays = !temporal;
  std::string error, warning;
  const bool ok = bubbleflow::FieldArraysFromImage(field, needs, out, error, warning);
  if (!warning.empty())
  {
    vtkWarningWithObjectMacro(f, << "BlurAnnealTime is " << f->GetBlurAnnealTime() << " but " << warning);
  }
  if (!ok)
  {
    vtkErrorWithObjectMacro(f, << error);
  }
  return ok;
}
} // namespace vtkBubbleFlowFilterDetail

using vtkBubbleFlowFilterDetail::ParametersOf;
using vtkBubbleFlowFilterDetail::ReadField;

vtkStandardNewMacro(vtkBubbleFlowFilter);

vtkBubbleFlowFilter::vtkBubbleFlowFilter()
  : Internal(new Internals)
{
  this->SetNumberOfInputPorts(2);
  // The defaults have one home: bubbleflow::SolverParameters.
  const bubbleflow::SolverParameters defaults;
  this->SurfaceTension = defaults.SurfaceTension;
  this->DrivingStrength = defaults.DrivingStrength;
  this->Attenuation = defaults.Attenuation;
  this->TimeStep = defaults.TimeStep;
  this->EdgeLength = defaults.EdgeLength;
  this->ForceModel = static_cast<int>(defaults.Model);
  this->RegionWidth = defaults.RegionWidth;
  this->AreaRampTime = defaults.AreaRampTime;
  this->CurvatureRefinement = defaults.CurvatureRefinement;
  this->BlurAnnealTime = defaults.BlurAnnealTime;
  this->NormalForceOnly = defaults.NormalForceOnly ? 1 : 0;
  this->TargetVelocityFeedForward = defaults.TargetVelocityFeedForward ? 1 : 0;
  const bubbleflow::FilmParameters film; // and the film's: bubbleflow::FilmParameters
  this->SimulateFilm = film.Enabled ? 1 : 0;
  this->InitialThickness = film.InitialThickness;
  this->InitialThicknessGradient = film.InitialThicknessGradient;
  this->Gravity[0] = film.Gravity.x;
  this->Gravity[1] = film.Gravity.y;
  this->Gravity[2] = film.Gravity.z;
  this->DrainageRate = film.DrainageRate;
  this->FilmDiffusion = film.Diffusion;
}

vtkBubbleFlowFilter::~vtkBubbleFlowFilter() = default;

vtkExecutive* vtkBubbleFlowFilter::CreateDefaultExecutive()
{
  return vtkBubbleFlowExecutive::New();
}

void vtkBubbleFlowFilter::FieldRequestFailed()
{
  Internals& I = *this->Internal;
  vtkErrorMacro(<< "The DriverField input failed to produce its field for time " << I.FieldRequestTime
                << "; frames that need it cannot be computed. Check the pipeline that feeds it.");
  // The next request starts from a field that loaded (cached frames stay valid).
  I.FieldRequestTime = I.FieldGrid.At(0);
}

int vtkBubbleFlowFilter::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 0)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
    return 1;
  }
  if (port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
    return 1;
  }
  return 0;
}

void vtkBubbleFlowFilter::ReadFieldTime(vtkInformation* fieldInfo)
{
  Internals& I = *this->Internal;
  I.FieldTemporal = false;
  if (!fieldInfo)
  {
    return;
  }
  using SDDP = vtkStreamingDemandDrivenPipeline;
  if (fieldInfo->Has(SDDP::TIME_STEPS()) && fieldInfo->Length(SDDP::TIME_STEPS()) > 0)
  {
    const double* steps = fieldInfo->Get(SDDP::TIME_STEPS());
    I.FieldGrid = bubbleflow::TimeGrid::List(
      std::vector<double>(steps, steps + fieldInfo->Length(SDDP::TIME_STEPS())));
    I.FieldTemporal = !I.FieldGrid.Empty();
    if (I.FieldTemporal)
    {
      I.FieldRange[0] = I.FieldGrid.At(0);
      I.FieldRange[1] = I.FieldGrid.At(I.FieldGrid.Size() - 1);
    }
  }
  else if (fieldInfo->Has(SDDP::TIME_RANGE()) && fieldInfo->Length(SDDP::TIME_RANGE()) >= 2)
  {
    const double* range = fieldInfo->Get(SDDP::TIME_RANGE());
    if (std::isfinite(range[0]) && std::isfinite(range[1]) && range[1] >= range[0])
    {
      I.FieldRange[0] = range[0];
      I.FieldRange[1] = range[1];
      const double interval =
        this->FieldSampleInterval > 0.0 ? this->FieldSampleInterval : this->StepsPerFrame * this->TimeStep;
      I.FieldGrid = bubbleflow::TimeGrid::Regular(range[0], range[1], interval);
      I.FieldTemporal = true;
    }
  }
  if (I.FieldTemporal)
  {
    I.FieldRequestTime = I.FieldGrid.At(0); // a new pipeline starts from the first field
  }
}

int vtkBubbleFlowFilter::RequestInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  if (!(this->TimeStep > 0.0) || !std::isfinite(this->TimeStep))
  {
    vtkErrorMacro(<< "TimeStep must be a positive finite number (got " << this->TimeStep << ").");
    return 0;
  }
  Internals& I = *this->Internal;
  this->ReadFieldTime(
    inputVector[1]->GetNumberOfInformationObjects() > 0 ? inputVector[1]->GetInformationObject(0) : nullptr);
  const double frameDt = this->StepsPerFrame * this->TimeStep;
  I.Frames = this->NumberOfFrames;
  if (I.FieldTemporal && this->CoverFieldTimeRange)
  {
    // a relative tolerance so that a field ending on a frame time ends there
    const double needed = std::ceil(I.FieldRange[1] / frameDt * (1.0 - 1e-12) - 1e-9);
    if (needed > MaximumCoveredFrames)
    {
      vtkWarningMacro(<< "The DriverField's time range ends at " << I.FieldRange[1] << ", "
                      << needed << " frames of " << frameDt << " time units; only " << MaximumCoveredFrames
                      << " are made. Raise StepsPerFrame or TimeStep, or rescale the field's time.");
    }
    I.Frames = static_cast<int>(std::max<double>(I.Frames, std::min<double>(needed, MaximumCoveredFrames)));
  }
  std::vector<double> times(static_cast<std::size_t>(I.Frames) + 1);
  for (std::size_t k = 0; k < times.size(); ++k)
  {
    times[k] = static_cast<double>(k) * frameDt;
  }
  outInfo->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), times.data(),
    static_cast<int>(times.size()));
  double range[2] = { times.front(), times.back() };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
  return 1;
}

int vtkBubbleFlowFilter::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  // The simulation time is ours: the bubbles are read at their own (static)
  // state; a static field too; a temporal field at the time the simulation
  // needs next (VTK forwards time through port 0 only: we set port 1's).
  for (int port = 0; port < 2; ++port)
  {
    vtkInformation* inInfo = inputVector[port]->GetInformationObject(0);
    if (!inInfo)
    {
      continue;
    }
    if (port == 1 && this->Internal->FieldTemporal)
    {
      inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP(), this->Internal->FieldRequestTime);
    }
    else
    {
      inInfo->Remove(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
    }
    if (port == 1)
    {
      bubbleflow::RequestWholeImage(inInfo); // every rank needs the whole driver field
    }
  }
  return 1;
}

int vtkBubbleFlowFilter::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  try
  {
    return this->Execute(request, inputVector, outputVector);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "Bubble Flow failed: " << e.what());
  }
  catch (...)
  {
    vtkErrorMacro(<< "Bubble Flow failed with an unknown error.");
  }
  request->Remove(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING());
  this->Internal->Valid = false;
  return 0;
}

int vtkBubbleFlowFilter::Execute(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  using SDDP = vtkStreamingDemandDrivenPipeline;
  request->Remove(SDDP::CONTINUE_EXECUTING());
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkInformation* fieldInfo =
    inputVector[1]->GetNumberOfInformationObjects() > 0 ? inputVector[1]->GetInformationObject(0) : nullptr;
  vtkImageData* field = fieldInfo ? vtkImageData::GetData(fieldInfo) : nullptr;
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkPolyData* output = vtkPolyData::GetData(outInfo);
  Internals& I = *this->Internal;

  std::string error;
  if (!bubbleflow::BubbleSolver::ValidateParameters(ParametersOf(this), error))
  {
    vtkErrorMacro(<< error << ".");
    I.Valid = false;
    return 0;
  }

  // Which frame is asked for: the last one at or before the requested time.
  const double frameDt = this->StepsPerFrame * this->TimeStep;
  int frame = 0;
  if (outInfo->Has(SDDP::UPDATE_TIME_STEP()))
  {
    const double t = outInfo->Get(SDDP::UPDATE_TIME_STEP());
    if (std::isfinite(t) && t > 0.0)
    {
      // a relative tolerance so that t_k itself maps to frame k
      const double k = std::floor(t / frameDt * (1.0 + 1e-12) + 1e-9);
      frame = static_cast<int>(std::min<double>(k, I.Frames));
    }
  }

  if (!input || input->GetNumberOfCells() == 0)
  {
    // An empty piece (another MPI rank, or nothing connected yet).
    I.Valid = false;
    output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), frame * frameDt);
    return 1;
  }

  const bool haveField = field != nullptr && field->GetNumberOfPoints() > 0;
  const bool temporal = haveField && I.FieldTemporal;
  const vtkMTimeType fieldStamp =
    !haveField ? 0 : (temporal ? ProducerPipelineMTime(fieldInfo) : field->GetMTime());
  const bool sameSetup = I.Valid && I.FilterMTime == this->GetMTime() &&
    I.InputMTime == input->GetMTime() && I.HadField == haveField && I.WasTemporal == temporal;
  bool stale = !sameSetup || (haveField && I.FieldMTime != fieldStamp);
  if (stale && sameSetup && haveField && !temporal && this->StaticFieldUnchanged(field))
  {
    // A new data object with the old content (ParaView's post filter hands
    // out a fresh copy when another consumer asks the field for another
    // time): keep the run instead of simulating from t = 0 again.
    I.FieldMTime = fieldStamp;
    stale = false;
  }
  if (stale)
  {
    I.Valid = false;
    if (!this->ResetSimulation(input, haveField ? field : nullptr, temporal))
    {
      return 0;
    }
    I.FilterMTime = this->GetMTime();
    I.InputMTime = input->GetMTime();
    I.HadField = haveField;
    I.WasTemporal = temporal;
    I.FieldMTime = fieldStamp;
    I.Valid = true;
  }
  if (temporal && !this->LoadFieldTime(field))
  {
    I.Valid = false;
    return 0;
  }
  return this->Advance(request, frame, output);
}

int vtkBubbleFlowFilter::Advance(vtkInformation* request, int frame, vtkPolyData* output)
{
  using SDDP = vtkStreamingDemandDrivenPipeline;
  Internals& I = *this->Internal;
  FlowSimulation::Result result;
  if (I.Mode == Internals::TargetMode::Unknown)
  {
    result.Status = FlowSimulation::Result::State::NeedField; // the first field decides the mode
    result.FieldTime = I.FieldGrid.At(0);
  }
  else
  {
    FlowSimulation::Callbacks callbacks;
    callbacks.Progress = [this](double f) { this->UpdateProgress(f); };
    callbacks.Abort = [this]() { return this->GetAbortExecute() != 0; };
    result = I.Simulation.AdvanceTo(frame, callbacks);
    this->StepsComputed += result.StepsTaken;
  }
  switch (result.Status)
  {
    case FlowSimulation::Result::State::NeedField:
      if (SameTime(result.FieldTime, I.FieldRequestTime))
      {
        vtkErrorMacro(<< "The DriverField input gave no usable field for time " << result.FieldTime
                      << " (one of its published times); check the pipeline that feeds it.");
        I.Valid = false;
        return 0;
      }
      // Ask the DriverField input for that time and run this request again.
      I.FieldRequestTime = result.FieldTime;
      I.WindowStart = result.WindowStart;
      I.WindowEnd = result.WindowEnd;
      request->Set(SDDP::CONTINUE_EXECUTING(), 1);
      return 1;
    case FlowSimulation::Result::State::Failed:
      vtkErrorMacro(<< "The simulation stopped at step " << result.Step << " (t = " << result.Time
                    << "): " << result.Error << ".");
      I.Valid = false;
      return 0;
    case FlowSimulation::Result::State::Done:
    case FlowSimulation::Result::State::Aborted:
      break;
  }
  this->WriteOutput(output);
  const double frameDt = this->StepsPerFrame * this->TimeStep; // as the TIME_STEPS
  output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), I.Simulation.Frame() * frameDt);
  return 1;
}

bool vtkBubbleFlowFilter::ResetSimulation(vtkPolyData* input, vtkImageData* field, bool temporal)
{
  Internals& I = *this->Internal;
  if (field && bubbleflow::IsVolumeImage(field))
  {
    return this->ResetSurfaceSimulation(input, field, temporal);
  }
  std::shared_ptr<bubbleflow::FieldArrays> staticField;
  if (field && !temporal)
  {
    staticField = std::make_shared<bubbleflow::FieldArrays>();
    if (!ReadField(this, field, true, false, *staticField))
    {
      return false;
    }
  }
  I.Simulation.Reset(ParametersOf(this), this->StepsPerFrame);
  I.Simulation.SetStaticField(staticField);
  I.Keyframes = nullptr;
  I.Mode = temporal ? Internals::TargetMode::Unknown : Internals::TargetMode::None;
  const bool followField = field && this->AreaMode == AREA_TARGET;
  if (!this->LoadBubbles(input, staticField.get(), temporal, followField))
  {
    return false;
  }
  if (this->Equilibrate)
  {
    const bool foam = I.Simulation.Kind() == FlowSimulation::Representation::Network;
    if (field || !foam)
    {
      vtkWarningMacro(<< "Equilibrate relaxes a free foam (a film network or several loops without a "
                         "DriverField); it is ignored here and the bubbles move by the flow.");
    }
    if (foam)
    {
      I.Simulation.Foam().SetEquilibrate(true); // the solver ignores it while a field is set
    }
  }
  I.Simulation.Start(I.Frames);
  return true;
}

bool vtkBubbleFlowFilter::StaticFieldUnchanged(vtkImageData* field)
{
  Internals& I = *this->Internal;
  std::string error;
  if (bubbleflow::IsVolumeImage(field))
  {
    const bubbleflow::FieldArrays3D* current = I.Simulation.StaticField3D();
    bubbleflow::FieldArrays3D now;
    return current &&
      bubbleflow::FieldArrays3DFromImage(field, this->ForceModel, this->AreaMode == AREA_TARGET, now, error) &&
      now.SameAs(*current);
  }
  const bubbleflow::FieldArrays* current = I.Simulation.GetStaticField();
  if (!current)
  {
    return false;
  }
  bubbleflow::DriverFieldNeeds needs;
  needs.Model = static_cast<bubbleflow::ForceModel>(this->ForceModel);
  needs.TargetArea = this->AreaMode == AREA_TARGET;
  needs.AllArrays = true;
  bubbleflow::FieldArrays now;
  std::string warning;
  return bubbleflow::FieldArraysFromImage(field, needs, now, error, warning) && now.SameAs(*current);
}

bool vtkBubbleFlowFilter::ApplyFilmParameters()
{
  bubbleflow::FilmParameters film;
  film.Enabled = this->SimulateFilm != 0;
  film.InitialThickness = this->InitialThickness;
  film.InitialThicknessGradient = this->InitialThicknessGradient;
  film.Gravity = { this->Gravity[0], this->Gravity[1], this->Gravity[2] };
  film.DrainageRate = this->DrainageRate;
  film.Diffusion = this->FilmDiffusion;
  std::string error;
  if (film.Enabled && !bubbleflow::ValidateFilmParameters(film, error))
  {
    vtkErrorMacro(<< "The soap film's parameters are not valid: " << error
                  << " (or turn SimulateFilm off).");
    return false;
  }
  this->Internal->Simulation.SetFilmParameters(film);
  return true;
}

void vtkBubbleFlowFilter::WriteOutput(vtkPolyData* output)
{
  FlowSimulation& sim = this->Internal->Simulation;
  switch (sim.Kind())
  {
    case FlowSimulation::Representation::Surface:
      bubbleflow::PolyDataFromSurface(sim.Surface(), output);
      bubbleflow::AddFilmArrays(sim.Surface(), output);
      return;
    case FlowSimulation::Representation::Foam3D:
      bubbleflow::PolyDataFromFoamSolver(sim.Foam3D(), this->OutputMode == FILMS, output);
      return;
    case FlowSimulation::Representation::Network:
      bubbleflow::PolyDataFromFoam(sim.Foam(), this->OutputMode == FILMS, output);
      return;
    case FlowSimulation::Representation::Loops:
      break;
  }
  if (this->OutputMode == FILMS)
  {
    bubbleflow::FilmsFromSolver(sim.Solver(), output);
    return;
  }
  bubbleflow::PolyDataFromSolver(sim.Solver(), output);
}

void vtkBubbleFlowFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SurfaceTension: " << this->SurfaceTension << "\n";
  os << indent << "DrivingStrength: " << this->DrivingStrength << "\n";
  os << indent << "Attenuation: " << this->Attenuation << "\n";
  os << indent << "TimeStep: " << this->TimeStep << "\n";
  os << indent << "StepsPerFrame: " << this->StepsPerFrame << "\n";
  os << indent << "NumberOfFrames: " << this->NumberOfFrames << "\n";
  os << indent << "EdgeLength: " << this->EdgeLength << "\n";
  os << indent << "ForceModel: " << this->ForceModel << "\n";
  os << indent << "AreaMode: " << this->AreaMode << "\n";
  os << indent << "RegionWidth: " << this->RegionWidth << "\n";
  os << indent << "AreaRampTime: " << this->AreaRampTime << "\n";
  os << indent << "CurvatureRefinement: " << this->CurvatureRefinement << "\n";
  os << indent << "BlurAnnealTime: " << this->BlurAnnealTime << "\n";
  os << indent << "NormalForceOnly: " << this->NormalForceOnly << "\n";
  os << indent << "TargetInterpolation: " << this->TargetInterpolation << "\n";
  os << indent << "TargetVelocityFeedForward: " << this->TargetVelocityFeedForward << "\n";
  os << indent << "CoverFieldTimeRange: " << this->CoverFieldTimeRange << "\n";
  os << indent << "FieldSampleInterval: " << this->FieldSampleInterval << "\n";
  os << indent << "UseTargetMotionPose: " << this->UseTargetMotionPose << "\n";
  os << indent << "OutputMode: " << this->OutputMode << "\n";
  os << indent << "Equilibrate: " << this->Equilibrate << "\n";
  os << indent << "SimulateFilm: " << this->SimulateFilm << "\n";
  os << indent << "InitialThickness: " << this->InitialThickness << "\n";
  os << indent << "InitialThicknessGradient: " << this->InitialThicknessGradient << "\n";
  os << indent << "Gravity: " << this->Gravity[0] << " " << this->Gravity[1] << " " << this->Gravity[2] << "\n";
  os << indent << "DrainageRate: " << this->DrainageRate << "\n";
  os << indent << "FilmDiffusion: " << this->FilmDiffusion << "\n";
}
