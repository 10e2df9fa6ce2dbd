// BubbleFlow: conversions between VTK data and the VTK-free core. See vtkBubbleFlowConversion.h.
#include "vtkBubbleFlowConversion.h"

#include "LoopChecks.h"
#include "vtkBubbleFlowPipelineHelpers.h"
#include "vtkFoamNetworkConversion.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkTypeInt64Array.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace bubbleflow
{
namespace
{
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

/// One input cell as a cleaned loop; false with `error` if it is no bubble.
bool ReadLoop(vtkPolyData* input, vtkIdType npts, const vtkIdType* pts, bool isLine,
  vtkIdType cellIndex, std::vector<Vec2>& loop, std::string& error, std::vector<std::string>& warnings)
{
  loop.clear();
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
      std::ostringstream os;
      os << "Input polyline " << cellIndex
         << " is open (its last point differs from its first); it is closed by joining its ends.";
      warnings.push_back(os.str());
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
  std::ostringstream os;
  const LoopStatus st = CleanLoop(loop, 1e-12 * std::max(extent, 1.0));
  if (st != LoopStatus::Ok)
  {
    os << "Input cell " << cellIndex << " cannot be a bubble: " << LoopStatusMessage(st)
       << ". Give each bubble as a closed loop of at least 3 distinct finite points.";
    error = os.str();
    return false;
  }
  LoopIntersection crossing;
  if (LoopSelfIntersects(loop, &crossing))
  {
    os << "Input cell " << cellIndex << " cannot be a bubble: it crosses itself (edges " << crossing.EdgeA
       << " and " << crossing.EdgeB << " meet near (" << crossing.Point.x << ", " << crossing.Point.y
       << ")). Give each bubble as a simple closed loop.";
    error = os.str();
    return false;
  }
  return true;
}

/// Checks the geometry of a driver field image; false with `error`.
bool CheckFieldGeometry(vtkImageData* field, std::string& error)
{
  int dims[3];
  field->GetDimensions(dims);
  std::ostringstream os;
  if (dims[2] != 1)
  {
    os << "The DriverField input is a 3D image (" << dims[0] << " x " << dims[1] << " x " << dims[2]
       << "); connect the 2D output of Image To Driver Field.";
    error = os.str();
    return false;
  }
  if (dims[0] < 2 || dims[1] < 2)
  {
    error = "The DriverField input must be at least 2 x 2 pixels.";
    return false;
  }
  return true;
}

/// The field's TargetArea (field data); false with `error` when unusable.
bool ReadTargetArea(vtkImageData* field, double& area, std::string& error)
{
  vtkDataArray* ta = field->GetFieldData()->GetArray("TargetArea");
  if (!ta || ta->GetNumberOfTuples() < 1)
  {
    error = "The DriverField input has no 'TargetArea' field data; produce it with Image To Driver "
            "Field, or set AreaMode to Input.";
    return false;
  }
  area = ta->GetComponent(0, 0);
  if (!(area > 0.0) || !std::isfinite(area))
  {
    std::ostringstream os;
    os << "The driver field's TargetArea is " << area
       << "; the target mask is empty. Check the reader's Threshold and InvertMask.";
    error = os.str();
    return false;
  }
  return true;
}

vtkDataArray* FieldArray(vtkFieldData* fd, const char* name, int components, vtkIdType minTuples)
{
  vtkDataArray* a = fd ? fd->GetArray(name) : nullptr;
  return a && a->GetNumberOfComponents() == components && a->GetNumberOfTuples() >= minTuples ? a : nullptr;
}

void SetFieldArray(vtkFieldData* fd, const char* name, int components, const std::vector<double>& values)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(static_cast<vtkIdType>(values.size() / static_cast<std::size_t>(components)));
  std::copy(values.begin(), values.end(), a->GetPointer(0));
  fd->RemoveArray(name);
  fd->AddArray(a);
}

vtkSmartPointer<vtkDoubleArray> NamedTuples(const char* name, int components, vtkIdType n)
{
  vtkSmartPointer<vtkDoubleArray> a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(n);
  return a;
}

/// Curvature and DrivingForce point arrays: per network vertex, or per
/// written point through `ids` (the vertex each point copies).
void AddVertexArrays(vtkPolyData* output, const std::vector<std::size_t>* ids,
  const std::vector<double>& curvature, const std::vector<Vec2>& drive)
{
  const vtkIdType n = output->GetNumberOfPoints();
  vtkSmartPointer<vtkDoubleArray> c = NamedTuples("Curvature", 1, n);
  vtkSmartPointer<vtkDoubleArray> d = NamedTuples("DrivingForce", 3, n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    const std::size_t v = ids ? (*ids)[static_cast<std::size_t>(i)] : static_cast<std::size_t>(i);
    c->SetValue(i, v < curvature.size() ? curvature[v] : 0.0);
    const Vec2 a = v < drive.size() ? drive[v] : Vec2{};
    d->SetTuple3(i, a.x, a.y, 0.0);
  }
  output->GetPointData()->AddArray(c);
  output->GetPointData()->SetScalars(c);
  output->GetPointData()->AddArray(d);
}

void AddTimeFieldData(vtkPolyData* output, double t, long long steps)
{
  vtkNew<vtkDoubleArray> time;
  time->SetName("SimulationTime");
  time->InsertNextValue(t);
  vtkNew<vtkTypeInt64Array> count;
  count->SetName("StepCount");
  count->InsertNextValue(steps);
  output->GetFieldData()->AddArray(time);
  output->GetFieldData()->AddArray(count);
}
} // namespace

//------------------------------------------------------------------------------
bool LoopsFromPolyData(vtkPolyData* input, std::vector<std::vector<Vec2>>& loops, std::string& error,
  std::vector<std::string>& warnings, std::vector<double>* targetAreas)
{
  loops.clear();
  // vtkPolyData numbers its cells verts, lines, polys, strips; loops are
  // read polygons first.
  vtkDataArray* cellTarget = input->GetCellData()->GetArray("TargetArea");
  if (targetAreas)
  {
    targetAreas->clear();
    if (cellTarget && cellTarget->GetNumberOfTuples() == input->GetNumberOfCells())
    {
      const vtkIdType verts = input->GetVerts()->GetNumberOfCells();
      const vtkIdType lines = input->GetLines()->GetNumberOfCells();
      const vtkIdType polys = input->GetPolys()->GetNumberOfCells();
      for (vtkIdType i = 0; i < polys; ++i)
      {
        targetAreas->push_back(cellTarget->GetComponent(verts + lines + i, 0));
      }
      for (vtkIdType i = 0; i < lines; ++i)
      {
        targetAreas->push_back(cellTarget->GetComponent(verts + i, 0));
      }
    }
  }
  vtkIdType cellIndex = 0;
  vtkIdType npts;
  const vtkIdType* pts;
  std::vector<Vec2> loop;
  vtkCellArray* cells[2] = { input->GetPolys(), input->GetLines() }; // polygons first
  for (int kind = 0; kind < 2; ++kind)
  {
    for (cells[kind]->InitTraversal(); cells[kind]->GetNextCell(npts, pts); ++cellIndex)
    {
      if (!ReadLoop(input, npts, pts, kind == 1, cellIndex, loop, error, warnings))
      {
        return false;
      }
      loops.push_back(loop);
    }
  }
  if (loops.empty())
  {
    error = "The input has no polygons or polylines; give each bubble as a closed loop (for example "
            "from Bubble Seed).";
    return false;
  }
  if (input->GetVerts()->GetNumberOfCells() > 0 || input->GetStrips()->GetNumberOfCells() > 0)
  {
    warnings.emplace_back(
      "Vertices and triangle strips in the input are ignored; only polygons and polylines are bubbles.");
  }
  return true;
}

//------------------------------------------------------------------------------
bool FieldArraysFromImage(vtkImageData* field, const DriverFieldNeeds& needs, FieldArrays& out,
  std::string& error, std::string& warning)
{
  if (!CheckFieldGeometry(field, error))
  {
    return false;
  }
  vtkPointData* pd = field->GetPointData();
  const bool distanceModel = needs.Model == ForceModel::Region || needs.Model == ForceModel::SignedDistance;
  vtkDataArray* rho = pd->GetArray("DriverField");
  vtkDataArray* grad = pd->GetArray("DriverGradient");
  vtkDataArray* phi = pd->GetArray("SignedDistance");
  if (distanceModel && !phi)
  {
    error = "The DriverField input has no point array 'SignedDistance', which the chosen ForceModel "
            "needs; connect the output of Image To Driver Field.";
    return false;
  }
  if (!distanceModel && (!rho || !grad || grad->GetNumberOfComponents() < 2))
  {
    error = "The DriverField input needs point arrays 'DriverField' and 'DriverGradient' (3 "
            "components) for the chosen ForceModel; connect the output of Image To Driver Field.";
    return false;
  }
  const std::size_t n = static_cast<std::size_t>(field->GetNumberOfPoints());
  out = FieldArrays();
  const bool band = needs.AllArrays || !distanceModel;
  if (band)
  {
    out.Field.assign(n, 0.0f);
    out.GradientX.assign(n, 0.0f);
    out.GradientY.assign(n, 0.0f);
    CopyComponent(rho, 0, out.Field);
    if (grad && grad->GetNumberOfComponents() >= 2)
    {
      CopyComponent(grad, 0, out.GradientX);
      CopyComponent(grad, 1, out.GradientY);
    }
  }
  if (phi)
  {
    CopyComponent(phi, 0, out.SignedDistance);
  }
  // The coarse field of a coarse-to-fine anneal, when the field has it.
  vtkDataArray* rhoCoarse = pd->GetArray("DriverFieldCoarse");
  vtkDataArray* gradCoarse = pd->GetArray("DriverGradientCoarse");
  const bool haveCoarse = rhoCoarse && gradCoarse && gradCoarse->GetNumberOfComponents() >= 2 &&
    rhoCoarse->GetNumberOfTuples() == static_cast<vtkIdType>(n) &&
    gradCoarse->GetNumberOfTuples() == static_cast<vtkIdType>(n);
  if (haveCoarse && band)
  {
    CopyComponent(rhoCoarse, 0, out.FieldCoarse);
    CopyComponent(gradCoarse, 0, out.GradientCoarseX);
    CopyComponent(gradCoarse, 1, out.GradientCoarseY);
  }
  else if (!haveCoarse && needs.WarnNoCoarse && !distanceModel)
  {
    warning = "the DriverField input has no 'DriverFieldCoarse' and 'DriverGradientCoarse' arrays; "
              "set CoarseBlurSigma on Image To Driver Field. Running with the fine field only.";
  }
  out.Grid = ImageGrid(field);
  if (!(out.Grid.spacing[0] > 0.0) || !(out.Grid.spacing[1] > 0.0))
  {
    error = "The DriverField input has a non-positive spacing.";
    return false;
  }
  return !needs.TargetArea || ReadTargetArea(field, out.TargetArea, error);
}

//------------------------------------------------------------------------------
void PolyDataFromSolver(BubbleSolver& solver, vtkPolyData* output)
{
  solver.UpdateDiagnostics();
  const auto& loops = solver.Loops();
  vtkIdType total = 0;
  for (const auto& l : loops)
  {
    total += static_cast<vtkIdType>(l.X.size());
  }
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(total);
  auto vectors = [total](const char* name, int components) {
    vtkSmartPointer<vtkDoubleArray> a = vtkSmartPointer<vtkDoubleArray>::New();
    a->SetName(name);
    a->SetNumberOfComponents(components);
    a->SetNumberOfTuples(total);
    return a;
  };
  vtkSmartPointer<vtkDoubleArray> velocity = vectors("Velocity", 3);
  vtkSmartPointer<vtkDoubleArray> curvature = vectors("Curvature", 1);
  vtkSmartPointer<vtkDoubleArray> drive = vectors("DrivingForce", 3);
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
    area->InsertNextValue(SignedArea(l.X));
    targetArea->InsertNextValue(solver.CurrentTargetArea(k));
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
  AddTimeFieldData(output, solver.Time(), solver.StepCount());
}

//------------------------------------------------------------------------------
void FilmsFromSolver(BubbleSolver& solver, vtkPolyData* output)
{
  solver.UpdateDiagnostics();
  std::vector<std::vector<Vec2>> loops;
  std::vector<double> targets;
  for (std::size_t k = 0; k < solver.Loops().size(); ++k)
  {
    loops.push_back(solver.Loops()[k].X);
    targets.push_back(solver.CurrentTargetArea(k));
  }
  FoamNetwork net = NetworkFromLoops(loops, targets);
  // NetworkFromLoops numbers the vertices loop after loop, as Loops() holds them.
  std::vector<double> curvature;
  std::vector<Vec2> drive;
  net.V.clear();
  for (const BubbleLoop& l : solver.Loops())
  {
    net.V.insert(net.V.end(), l.V.begin(), l.V.end());
    for (std::size_t i = 0; i < l.X.size(); ++i)
    {
      curvature.push_back(i < l.Curvature.size() ? l.Curvature[i] : 0.0);
      drive.push_back(i < l.Drive.size() ? l.Drive[i] : Vec2{});
    }
  }
  FilmsToPolyData(net, output);
  AddVertexArrays(output, nullptr, curvature, drive);
  AddTimeFieldData(output, solver.Time(), solver.StepCount());
}

//------------------------------------------------------------------------------
void PolyDataFromFoam(FoamSolver& solver, bool films, vtkPolyData* output)
{
  solver.UpdateDiagnostics();
  FoamNetwork net = solver.Network();
  for (std::size_t r = 0; r < net.TargetArea.size(); ++r)
  {
    net.TargetArea[r] = solver.CurrentTargetArea(static_cast<int>(r));
  }
  if (films)
  {
    FilmsToPolyData(net, output);
    AddVertexArrays(output, nullptr, solver.Curvature(), solver.Drive());
  }
  else
  {
    std::vector<std::size_t> ids;
    BubblesToPolyData(net, output, &ids);
    AddVertexArrays(output, &ids, solver.Curvature(), solver.Drive());
    // Velocity per written point, from the network's vertex it copies.
    vtkSmartPointer<vtkDoubleArray> velocity = NamedTuples("Velocity", 3, static_cast<vtkIdType>(ids.size()));
    for (std::size_t i = 0; i < ids.size(); ++i)
    {
      const Vec2 v = ids[i] < net.V.size() ? net.V[ids[i]] : Vec2{};
      velocity->SetTuple3(static_cast<vtkIdType>(i), v.x, v.y, 0.0);
    }
    output->GetPointData()->AddArray(velocity);
    output->GetPointData()->SetVectors(velocity);
  }
  AddTimeFieldData(output, solver.Time(), solver.StepCount());
}

//------------------------------------------------------------------------------
void WriteMotionTrack(vtkFieldData* fd, const RigidMotionTrack& track, double time)
{
  const Pose p = track.At(time);
  const PoseRate r = track.RateAt(time);
  const Vec2 c = track.Center();
  SetFieldArray(fd, MotionArrays::Time, 1, { time });
  SetFieldArray(fd, MotionArrays::Pose, 4, { p.Offset.x, p.Offset.y, p.Angle, p.Scale });
  SetFieldArray(fd, MotionArrays::Velocity, 4, { r.Offset.x, r.Offset.y, r.Angle, r.Scale });
  SetFieldArray(fd, MotionArrays::Center, 2, { c.x, c.y });
  std::vector<double> offsets;
  for (const Vec2& o : track.Offsets())
  {
    offsets.push_back(o.x);
    offsets.push_back(o.y);
  }
  SetFieldArray(fd, MotionArrays::Times, 1, track.Times());
  SetFieldArray(fd, MotionArrays::Offsets, 2, offsets);
  SetFieldArray(fd, MotionArrays::Angles, 1, track.Angles());
  SetFieldArray(fd, MotionArrays::Scales, 1, track.Scales());
  SetFieldArray(fd, MotionArrays::Interpolation, 1, { static_cast<double>(track.Interpolation()) });
}

bool ReadMotionTrack(vtkFieldData* fd, RigidMotionTrack& track, double& time, std::string& error)
{
  error.clear();
  vtkDataArray* times = FieldArray(fd, MotionArrays::Times, 1, 0);
  if (!times)
  {
    return false; // not a moving target
  }
  const vtkIdType n = times->GetNumberOfTuples();
  vtkDataArray* t = FieldArray(fd, MotionArrays::Time, 1, 1);
  vtkDataArray* center = FieldArray(fd, MotionArrays::Center, 2, 1);
  vtkDataArray* offsets = FieldArray(fd, MotionArrays::Offsets, 2, n);
  vtkDataArray* angles = FieldArray(fd, MotionArrays::Angles, 1, n);
  vtkDataArray* scales = FieldArray(fd, MotionArrays::Scales, 1, n);
  vtkDataArray* mode = FieldArray(fd, MotionArrays::Interpolation, 1, 1);
  if (!t || !center || !offsets || !angles || !scales || !mode)
  {
    error = "The DriverField input carries an incomplete Target Motion pose (field data " +
      std::string(MotionArrays::Times) + " without the other TargetMotion arrays); connect Target "
      "Motion's output through Image To Driver Field unchanged, or turn UseTargetMotionPose off.";
    return false;
  }
  std::vector<double> kt(static_cast<std::size_t>(n)), ka(kt.size()), ks(kt.size());
  std::vector<Vec2> ko(kt.size());
  for (vtkIdType k = 0; k < n; ++k)
  {
    const std::size_t i = static_cast<std::size_t>(k);
    kt[i] = times->GetComponent(k, 0);
    ko[i] = { offsets->GetComponent(k, 0), offsets->GetComponent(k, 1) };
    ka[i] = angles->GetComponent(k, 0);
    ks[i] = scales->GetComponent(k, 0);
  }
  const MotionInterpolation interp =
    mode->GetComponent(0, 0) == 1.0 ? MotionInterpolation::Smooth : MotionInterpolation::Linear;
  if (!track.Set(kt, ko, ka, ks, { center->GetComponent(0, 0), center->GetComponent(0, 1) }, interp, error))
  {
    error = "The DriverField input carries an invalid Target Motion pose: " + error + ".";
    return false;
  }
  time = t->GetComponent(0, 0);
  if (!std::isfinite(time))
  {
    error = "The DriverField input carries a Target Motion pose without a finite time.";
    return false;
  }
  return true;
}
} // namespace bubbleflow
