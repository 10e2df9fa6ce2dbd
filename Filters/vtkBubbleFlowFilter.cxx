#include "vtkBubbleFlowFilter.h"

#include "BubbleSolver.h"
#include "LoopChecks.h"
#include "vtkBubbleFlowPipelineHelpers.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTypeInt64Array.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using bubbleflow::BubbleSolver;
using bubbleflow::Vec2;

namespace
{
/// Snapshots are kept every k frames so that a backward seek replays at most
/// k frames; k grows with the bubble size to cap the memory at about
/// SnapshotBudget stored vertices.
constexpr double SnapshotBudget = 4.0e6;

/// Copies one component of a point array into floats: NaN becomes 0 (no
/// force), values beyond the float range are clamped to it.
bool CopyComponent(vtkDataArray* array, int component, std::vector<float>& out)
{
  if (!array || component >= array->GetNumberOfComponents())
  {
    return false;
  }
  const vtkIdType n = array->GetNumberOfTuples();
  out.resize(static_cast<std::size_t>(n));
  constexpr double fmax = std::numeric_limits<float>::max();
  for (vtkIdType i = 0; i < n; ++i)
  {
    // Clamped first: a double beyond the float range does not convert.
    const double v = array->GetComponent(i, component);
    out[static_cast<std::size_t>(i)] =
      std::isnan(v) ? 0.0f : static_cast<float>(std::max(-fmax, std::min(fmax, v)));
  }
  return true;
}
} // namespace

struct vtkBubbleFlowFilter::Internals
{
  bool Valid = false;
  vtkMTimeType FilterMTime = 0;
  vtkMTimeType InputMTime = 0;
  vtkMTimeType FieldMTime = 0;
  bool HadField = false;

  std::vector<float> Rho, GradX, GradY, Phi;
  std::vector<float> RhoCoarse, GradXCoarse, GradYCoarse;
  bubbleflow::DriverFieldView View;
  bool HasField = false;

  bubbleflow::SolverParameters Params;
  BubbleSolver Solver;
  int Frame = 0;
  int SnapshotInterval = 1;
  std::map<int, BubbleSolver> Snapshots;
};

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
}

vtkBubbleFlowFilter::~vtkBubbleFlowFilter() = default;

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

int vtkBubbleFlowFilter::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  if (!(this->TimeStep > 0.0) || !std::isfinite(this->TimeStep))
  {
    vtkErrorMacro(<< "TimeStep must be a positive finite number (got " << this->TimeStep << ").");
    return 0;
  }
  const double frameDt = this->StepsPerFrame * this->TimeStep;
  std::vector<double> times(static_cast<std::size_t>(this->NumberOfFrames) + 1);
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
  // The simulation time is ours: the inputs are read at their own (static)
  // state, whatever time downstream asks for.
  for (int port = 0; port < 2; ++port)
  {
    vtkInformation* inInfo = inputVector[port]->GetInformationObject(0);
    if (!inInfo)
    {
      continue;
    }
    inInfo->Remove(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
    if (port == 1)
    {
      bubbleflow::RequestWholeImage(inInfo); // every rank needs the whole driver field
    }
  }
  return 1;
}

int vtkBubbleFlowFilter::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  try
  {
    vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
    vtkImageData* field =
      inputVector[1]->GetNumberOfInformationObjects() > 0 ? vtkImageData::GetData(inputVector[1], 0) : nullptr;
    vtkInformation* outInfo = outputVector->GetInformationObject(0);
    vtkPolyData* output = vtkPolyData::GetData(outInfo);
    Internals& I = *this->Internal;

    bubbleflow::SolverParameters p;
    p.SurfaceTension = this->SurfaceTension;
    p.DrivingStrength = this->DrivingStrength;
    p.Attenuation = this->Attenuation;
    p.TimeStep = this->TimeStep;
    p.EdgeLength = this->EdgeLength;
    p.Model = static_cast<bubbleflow::ForceModel>(this->ForceModel);
    p.NormalForceOnly = this->NormalForceOnly != 0;
    p.RegionWidth = this->RegionWidth;
    p.AreaRampTime = this->AreaRampTime;
    p.CurvatureRefinement = this->CurvatureRefinement;
    p.BlurAnnealTime = this->BlurAnnealTime;
    std::string error;
    if (!BubbleSolver::ValidateParameters(p, error))
    {
      vtkErrorMacro(<< error << ".");
      I.Valid = false;
      return 0;
    }

    // Which frame is asked for: the last one at or before the requested time.
    const double frameDt = this->StepsPerFrame * this->TimeStep;
    int frame = 0;
    if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
    {
      const double t = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
      if (std::isfinite(t) && t > 0.0)
      {
        // a relative tolerance so that t_k itself maps to frame k
        const double k = std::floor(t / frameDt * (1.0 + 1e-12) + 1e-9);
        frame = static_cast<int>(std::min<double>(k, this->NumberOfFrames));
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
    const bool stale = !I.Valid || I.FilterMTime != this->GetMTime() ||
      I.InputMTime != input->GetMTime() || I.HadField != haveField ||
      (haveField && I.FieldMTime != field->GetMTime());
    if (stale)
    {
      I.Valid = false;
      I.Params = p;
      if (!this->ResetSimulation(input, haveField ? field : nullptr))
      {
        return 0;
      }
      I.FilterMTime = this->GetMTime();
      I.InputMTime = input->GetMTime();
      I.HadField = haveField;
      I.FieldMTime = haveField ? field->GetMTime() : 0;
      I.Valid = true;
    }

    if (frame < I.Frame)
    {
      auto it = I.Snapshots.upper_bound(frame);
      --it; // frame 0 is always stored
      I.Solver = it->second;
      I.Frame = it->first;
    }
    const long long stepsNeeded = static_cast<long long>(frame - I.Frame) * this->StepsPerFrame;
    long long done = 0;
    const long long progressEvery = std::max<long long>(1, stepsNeeded / 50);
    while (I.Frame < frame)
    {
      for (int s = 0; s < this->StepsPerFrame; ++s)
      {
        const BubbleSolver::Status st = I.Solver.Step();
        if (st != BubbleSolver::Status::Ok)
        {
          vtkErrorMacro(<< "The simulation stopped at step " << I.Solver.StepCount() << " (t = "
                        << I.Solver.Time() << "): " << I.Solver.LastError() << ".");
          I.Valid = false;
          return 0;
        }
        if (++done % progressEvery == 0)
        {
          this->UpdateProgress(static_cast<double>(done) / static_cast<double>(stepsNeeded));
        }
      }
      ++I.Frame;
      if (I.Frame % I.SnapshotInterval == 0)
      {
        I.Snapshots[I.Frame] = I.Solver;
      }
      if (this->GetAbortExecute())
      {
        break;
      }
    }

    this->BuildOutput(output);
    output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), I.Frame * frameDt);
    return 1;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "Bubble Flow failed: " << e.what());
  }
  catch (...)
  {
    vtkErrorMacro(<< "Bubble Flow failed with an unknown error.");
  }
  this->Internal->Valid = false;
  return 0;
}

bool vtkBubbleFlowFilter::ResetSimulation(vtkPolyData* input, vtkImageData* field)
{
  Internals& I = *this->Internal;
  const bubbleflow::SolverParameters p = I.Params;
  I.Snapshots.clear();
  I.Frame = 0;
  I.HasField = false;
  I.Solver = BubbleSolver();

  double targetArea = 0.0;
  if (field)
  {
    int dims[3];
    field->GetDimensions(dims);
    if (dims[2] != 1)
    {
      vtkErrorMacro(<< "The DriverField input is a 3D image (" << dims[0] << " x " << dims[1] << " x "
                    << dims[2] << "); connect the 2D output of Image To Driver Field.");
      return false;
    }
    if (dims[0] < 2 || dims[1] < 2)
    {
      vtkErrorMacro(<< "The DriverField input must be at least 2 x 2 pixels.");
      return false;
    }
    vtkPointData* pd = field->GetPointData();
    const bool distanceModel = p.Model == bubbleflow::ForceModel::Region ||
      p.Model == bubbleflow::ForceModel::SignedDistance;
    vtkDataArray* rho = pd->GetArray("DriverField");
    vtkDataArray* grad = pd->GetArray("DriverGradient");
    vtkDataArray* phi = pd->GetArray("SignedDistance");
    if (distanceModel && !phi)
    {
      vtkErrorMacro(<< "The DriverField input has no point array 'SignedDistance', which the chosen "
                       "ForceModel needs; connect the output of Image To Driver Field.");
      return false;
    }
    if (!distanceModel && (!rho || !grad || grad->GetNumberOfComponents() < 2))
    {
      vtkErrorMacro(<< "The DriverField input needs point arrays 'DriverField' and 'DriverGradient' "
                       "(3 components) for the chosen ForceModel; connect the output of Image To "
                       "Driver Field.");
      return false;
    }
    const std::size_t n = static_cast<std::size_t>(field->GetNumberOfPoints());
    I.Rho.assign(n, 0.0f);
    I.GradX.assign(n, 0.0f);
    I.GradY.assign(n, 0.0f);
    I.Phi.assign(n, 0.0f);
    if (rho)
    {
      CopyComponent(rho, 0, I.Rho);
    }
    if (grad && grad->GetNumberOfComponents() >= 2)
    {
      CopyComponent(grad, 0, I.GradX);
      CopyComponent(grad, 1, I.GradY);
    }
    if (phi)
    {
      CopyComponent(phi, 0, I.Phi);
    }
    // The coarse field of a coarse-to-fine anneal, when the field has it.
    vtkDataArray* rhoCoarse = pd->GetArray("DriverFieldCoarse");
    vtkDataArray* gradCoarse = pd->GetArray("DriverGradientCoarse");
    const bool haveCoarse = rhoCoarse && gradCoarse && gradCoarse->GetNumberOfComponents() >= 2 &&
      rhoCoarse->GetNumberOfTuples() == static_cast<vtkIdType>(n) &&
      gradCoarse->GetNumberOfTuples() == static_cast<vtkIdType>(n);
    I.RhoCoarse.clear();
    I.GradXCoarse.clear();
    I.GradYCoarse.clear();
    if (haveCoarse)
    {
      CopyComponent(rhoCoarse, 0, I.RhoCoarse);
      CopyComponent(gradCoarse, 0, I.GradXCoarse);
      CopyComponent(gradCoarse, 1, I.GradYCoarse);
    }
    else if (p.BlurAnnealTime > 0.0 && !distanceModel)
    {
      vtkWarningMacro(<< "BlurAnnealTime is " << p.BlurAnnealTime
                      << " but the DriverField input has no 'DriverFieldCoarse' and "
                         "'DriverGradientCoarse' arrays; set CoarseBlurSigma on Image To Driver "
                         "Field. Running with the fine field only.");
    }
    I.View = bubbleflow::DriverFieldView();
    I.View.Grid = bubbleflow::ImageGrid(field);
    if (!(I.View.Grid.spacing[0] > 0.0) || !(I.View.Grid.spacing[1] > 0.0))
    {
      vtkErrorMacro(<< "The DriverField input has a non-positive spacing.");
      return false;
    }
    I.View.Field = I.Rho.data();
    I.View.GradientX = I.GradX.data();
    I.View.GradientY = I.GradY.data();
    I.View.SignedDistance = phi ? I.Phi.data() : nullptr;
    I.View.FieldCoarse = haveCoarse ? I.RhoCoarse.data() : nullptr;
    I.View.GradientCoarseX = haveCoarse ? I.GradXCoarse.data() : nullptr;
    I.View.GradientCoarseY = haveCoarse ? I.GradYCoarse.data() : nullptr;
    I.HasField = true;

    if (this->AreaMode == AREA_TARGET)
    {
      vtkDataArray* ta = field->GetFieldData()->GetArray("TargetArea");
      if (!ta || ta->GetNumberOfTuples() < 1)
      {
        vtkErrorMacro(<< "The DriverField input has no 'TargetArea' field data; produce it with "
                         "Image To Driver Field, or set AreaMode to Input.");
        return false;
      }
      targetArea = ta->GetComponent(0, 0);
      if (!(targetArea > 0.0) || !std::isfinite(targetArea))
      {
        vtkErrorMacro(<< "The driver field's TargetArea is " << targetArea
                      << "; the target mask is empty. Check the reader's Threshold and InvertMask.");
        return false;
      }
    }
  }

  // Gather the loops: polygons first, then polylines.
  std::vector<std::vector<Vec2>> loops;
  auto addLoop = [&](vtkIdType npts, const vtkIdType* pts, bool isLine, vtkIdType cellIndex) -> bool {
    std::vector<Vec2> loop;
    loop.reserve(static_cast<std::size_t>(npts));
    for (vtkIdType i = 0; i < npts; ++i)
    {
      double x[3];
      input->GetPoint(pts[i], x);
      loop.push_back({ x[0], x[1] });
    }
    if (isLine && npts >= 2)
    {
      double a[3], b[3];
      input->GetPoint(pts[0], a);
      input->GetPoint(pts[npts - 1], b);
      const bool closed = pts[0] == pts[npts - 1] || (a[0] == b[0] && a[1] == b[1]);
      if (!closed)
      {
        vtkWarningMacro(<< "Input polyline " << cellIndex
                        << " is open (its last point differs from its first); it is closed by joining "
                           "its ends.");
      }
    }
    double extent = 0.0;
    for (const Vec2& q : loop)
    {
      if (std::isfinite(q.x) && std::isfinite(q.y))
      {
        extent = std::max({ extent, std::abs(q.x), std::abs(q.y) });
      }
    }
    const bubbleflow::LoopStatus st = bubbleflow::CleanLoop(loop, 1e-12 * std::max(extent, 1.0));
    if (st != bubbleflow::LoopStatus::Ok)
    {
      vtkErrorMacro(<< "Input cell " << cellIndex << " cannot be a bubble: "
                    << bubbleflow::LoopStatusMessage(st)
                    << ". Give each bubble as a closed loop of at least 3 distinct finite points.");
      return false;
    }
    bubbleflow::LoopIntersection crossing;
    if (bubbleflow::LoopSelfIntersects(loop, &crossing))
    {
      vtkErrorMacro(<< "Input cell " << cellIndex << " cannot be a bubble: it crosses itself (edges "
                    << crossing.EdgeA << " and " << crossing.EdgeB << " meet near (" << crossing.Point.x
                    << ", " << crossing.Point.y << ")). Give each bubble as a simple closed loop.");
      return false;
    }
    loops.push_back(std::move(loop));
    return true;
  };
  vtkIdType cellIndex = 0;
  {
    vtkCellArray* polys = input->GetPolys();
    vtkIdType npts;
    const vtkIdType* pts;
    for (polys->InitTraversal(); polys->GetNextCell(npts, pts); ++cellIndex)
    {
      if (!addLoop(npts, pts, false, cellIndex))
      {
        return false;
      }
    }
    vtkCellArray* lines = input->GetLines();
    for (lines->InitTraversal(); lines->GetNextCell(npts, pts); ++cellIndex)
    {
      if (!addLoop(npts, pts, true, cellIndex))
      {
        return false;
      }
    }
  }
  if (loops.empty())
  {
    vtkErrorMacro(<< "The input has no polygons or polylines; give each bubble as a closed loop "
                     "(for example from Bubble Seed).");
    return false;
  }
  if (input->GetVerts()->GetNumberOfCells() > 0 || input->GetStrips()->GetNumberOfCells() > 0)
  {
    vtkWarningMacro(<< "Vertices and triangle strips in the input are ignored; only polygons and "
                       "polylines are bubbles.");
  }

  I.Solver.SetParameters(p);
  I.Solver.SetField(I.HasField ? &I.View : nullptr);
  std::size_t vertices = 0;
  for (const auto& loop : loops)
  {
    I.Solver.AddLoop(loop, (I.HasField && this->AreaMode == AREA_TARGET) ? targetArea : 0.0);
    vertices += loop.size();
  }
  const double perFrame = std::max<double>(1.0, static_cast<double>(vertices));
  I.SnapshotInterval = std::max(1,
    static_cast<int>(std::ceil(perFrame * (this->NumberOfFrames + 1) / SnapshotBudget)));
  I.Snapshots[0] = I.Solver;
  return true;
}

void vtkBubbleFlowFilter::BuildOutput(vtkPolyData* output)
{
  Internals& I = *this->Internal;
  I.Solver.UpdateDiagnostics();
  const auto& loops = I.Solver.Loops();
  vtkIdType total = 0;
  for (const auto& l : loops)
  {
    total += static_cast<vtkIdType>(l.X.size());
  }
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(total);
  vtkNew<vtkDoubleArray> velocity;
  velocity->SetName("Velocity");
  velocity->SetNumberOfComponents(3);
  velocity->SetNumberOfTuples(total);
  vtkNew<vtkDoubleArray> curvature;
  curvature->SetName("Curvature");
  curvature->SetNumberOfTuples(total);
  vtkNew<vtkDoubleArray> drive;
  drive->SetName("DrivingForce");
  drive->SetNumberOfComponents(3);
  drive->SetNumberOfTuples(total);
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkIntArray> bubbleId;
  bubbleId->SetName("BubbleId");
  vtkNew<vtkDoubleArray> area;
  area->SetName("Area");
  vtkNew<vtkDoubleArray> targetArea;
  targetArea->SetName("TargetArea");

  vtkIdType offset = 0;
  for (std::size_t k = 0; k < loops.size(); ++k)
  {
    const auto& l = loops[k];
    const vtkIdType n = static_cast<vtkIdType>(l.X.size());
    lines->InsertNextCell(n + 1);
    for (vtkIdType i = 0; i < n; ++i)
    {
      const std::size_t si = static_cast<std::size_t>(i);
      points->SetPoint(offset + i, l.X[si].x, l.X[si].y, 0.0);
      velocity->SetTuple3(offset + i, l.V[si].x, l.V[si].y, 0.0);
      curvature->SetValue(offset + i, si < l.Curvature.size() ? l.Curvature[si] : 0.0);
      const Vec2 d = si < l.Drive.size() ? l.Drive[si] : Vec2{};
      drive->SetTuple3(offset + i, d.x, d.y, 0.0);
      lines->InsertCellPoint(offset + i);
    }
    lines->InsertCellPoint(offset); // closed: the first point repeats
    bubbleId->InsertNextValue(static_cast<int>(k));
    area->InsertNextValue(bubbleflow::SignedArea(l.X));
    targetArea->InsertNextValue(I.Solver.CurrentTargetArea(k));
    offset += n;
  }
  output->SetPoints(points);
  output->SetLines(lines);
  output->GetPointData()->AddArray(velocity);
  output->GetPointData()->SetVectors(velocity);
  output->GetPointData()->AddArray(curvature);
  output->GetPointData()->SetScalars(curvature);
  output->GetPointData()->AddArray(drive);
  output->GetCellData()->AddArray(bubbleId);
  output->GetCellData()->AddArray(area);
  output->GetCellData()->AddArray(targetArea);
  vtkNew<vtkDoubleArray> time;
  time->SetName("SimulationTime");
  time->InsertNextValue(I.Solver.Time());
  vtkNew<vtkTypeInt64Array> steps;
  steps->SetName("StepCount");
  steps->InsertNextValue(I.Solver.StepCount());
  output->GetFieldData()->AddArray(time);
  output->GetFieldData()->AddArray(steps);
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
}
