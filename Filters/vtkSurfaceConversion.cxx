// BubbleFlow: triangle surfaces <-> the 3D core. See vtkSurfaceConversion.h.
#include "vtkSurfaceConversion.h"

#include "BubbleSolver.h"
#include "SurfaceSolver.h"
#include "ThinFilmOptics.h"
#include "vtkBubbleFlowPipelineHelpers.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkMatrix3x3.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkTypeInt64Array.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cmath>
#include <sstream>

namespace bubbleflow
{

InputDimension ClassifyBubbleInput(vtkPolyData* input, std::string& error)
{
  if (!input || input->GetNumberOfCells() == 0)
  {
    return InputDimension::Empty;
  }
  vtkCellArray* polys = input->GetPolys();
  if (polys->GetNumberOfCells() == 0)
  {
    return InputDimension::Curves;
  }
  // The extent of the polygons' points only: a 2D input may carry other points.
  double lo[3] = { HUGE_VAL, HUGE_VAL, HUGE_VAL }, hi[3] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL };
  vtkIdType npts;
  const vtkIdType* pts;
  bool allTriangles = true;
  for (polys->InitTraversal(); polys->GetNextCell(npts, pts);)
  {
    allTriangles = allTriangles && npts == 3;
    for (vtkIdType i = 0; i < npts; ++i)
    {
      double x[3];
      input->GetPoint(pts[i], x);
      for (int c = 0; c < 3; ++c)
      {
        if (std::isfinite(x[c]))
        {
          lo[c] = std::min(lo[c], x[c]);
          hi[c] = std::max(hi[c], x[c]);
        }
      }
    }
  }
  const double planar = std::max(hi[0] - lo[0], hi[1] - lo[1]);
  const double depth = hi[2] - lo[2];
  if (!(depth > 1e-9 * std::max(planar, 1e-300)))
  {
    return InputDimension::Curves; // loops in a plane z = const
  }
  if (input->GetLines()->GetNumberOfCells() > 0 || input->GetVerts()->GetNumberOfCells() > 0 ||
    input->GetStrips()->GetNumberOfCells() > 0)
  {
    error = "The input mixes a 3D surface (polygons spread in z) with polylines, vertices or triangle "
            "strips. Give either 2D bubbles (closed loops or films in a plane) or 3D bubbles (closed "
            "triangle surfaces), not both; run Triangulate on strips and Extract Surface to drop the rest.";
    return InputDimension::Empty;
  }
  if (!allTriangles)
  {
    error = "The input is a 3D surface with polygons that are not triangles; apply Triangulate first.";
    return InputDimension::Empty;
  }
  return InputDimension::Surface;
}

bool SurfaceFromPolyData(vtkPolyData* input, SurfaceMesh& mesh, std::string& error,
  std::vector<std::string>& warnings, std::vector<double>* componentTargetVolumes, bool* pointsKept)
{
  mesh = SurfaceMesh();
  const vtkIdType np = input->GetNumberOfPoints();
  mesh.X.resize(static_cast<std::size_t>(np));
  for (vtkIdType i = 0; i < np; ++i)
  {
    double x[3];
    input->GetPoint(i, x);
    mesh.X[static_cast<std::size_t>(i)] = { x[0], x[1], x[2] };
  }
  vtkCellArray* polys = input->GetPolys();
  mesh.Triangles.reserve(static_cast<std::size_t>(polys->GetNumberOfCells()));
  vtkIdType npts;
  const vtkIdType* pts;
  for (polys->InitTraversal(); polys->GetNextCell(npts, pts);)
  {
    mesh.Triangles.push_back({ static_cast<std::size_t>(pts[0]), static_cast<std::size_t>(pts[1]),
      static_cast<std::size_t>(pts[2]) });
  }
  mesh.Component.assign(mesh.Triangles.size(), 0);
  SurfaceCleanReport report;
  std::string why;
  if (!CleanSurface(mesh, why, &report))
  {
    error = "The input surface cannot be a 3D bubble: " + why;
    return false;
  }
  if (pointsKept)
  {
    *pointsKept = report.MergedVertices == 0 && report.DroppedVertices == 0 &&
      mesh.X.size() == static_cast<std::size_t>(np);
  }
  std::ostringstream os;
  if (report.MergedVertices > 0)
  {
    os << report.MergedVertices << " coincident points were merged (as in an STL file). ";
  }
  if (report.DroppedTriangles > 0)
  {
    os << report.DroppedTriangles << " collapsed triangles were dropped. ";
  }
  if (report.ReorientedTriangles > 0)
  {
    os << report.ReorientedTriangles
       << " triangles were turned to face outward with the rest of their surface. ";
  }
  if (!os.str().empty())
  {
    warnings.push_back("Input surface repaired: " + os.str());
  }
  if (componentTargetVolumes)
  {
    componentTargetVolumes->clear();
    vtkDataArray* cellTarget = input->GetCellData()->GetArray("TargetVolume");
    const vtkIdType first = input->GetVerts()->GetNumberOfCells() + input->GetLines()->GetNumberOfCells();
    if (cellTarget && report.DroppedTriangles == 0 &&
      cellTarget->GetNumberOfTuples() >= first + static_cast<vtkIdType>(mesh.Triangles.size()))
    {
      // CleanSurface keeps the triangles in input order and numbers the
      // components by their first triangle.
      std::vector<double> values(static_cast<std::size_t>(ComponentCount(mesh)), 0.0);
      std::vector<bool> seen(values.size(), false);
      bool usable = true;
      for (std::size_t t = 0; t < mesh.Triangles.size(); ++t)
      {
        const std::size_t c = static_cast<std::size_t>(mesh.Component[t]);
        if (!seen[c])
        {
          seen[c] = true;
          values[c] = cellTarget->GetComponent(first + static_cast<vtkIdType>(t), 0);
          usable = usable && values[c] > 0.0 && std::isfinite(values[c]);
        }
      }
      if (usable)
      {
        *componentTargetVolumes = std::move(values);
      }
    }
  }
  return true;
}

void PolyDataFromSurface(SurfaceSolver& solver, vtkPolyData* output)
{
  solver.UpdateDiagnostics();
  const SurfaceMesh& mesh = solver.Surface();
  const vtkIdType n = static_cast<vtkIdType>(mesh.X.size());
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  auto vectors = [n](const char* name, int components) {
    vtkSmartPointer<vtkDoubleArray> a = vtkSmartPointer<vtkDoubleArray>::New();
    a->SetName(name);
    a->SetNumberOfComponents(components);
    a->SetNumberOfTuples(n);
    return a;
  };
  vtkSmartPointer<vtkDoubleArray> velocity = vectors("Velocity", 3);
  vtkSmartPointer<vtkDoubleArray> curvature = vectors("Curvature", 1);
  vtkSmartPointer<vtkDoubleArray> drive = vectors("DrivingForce", 3);
  vtkSmartPointer<vtkDoubleArray> normals = vectors("Normals", 3);
  const std::vector<Vec3> nrm = VertexNormals(mesh);
  const std::vector<double>& H = solver.MeanCurvature();
  const std::vector<Vec3>& a = solver.Drive();
  for (vtkIdType i = 0; i < n; ++i)
  {
    const std::size_t k = static_cast<std::size_t>(i);
    const Vec3 x = mesh.X[k];
    const Vec3 v = k < mesh.V.size() ? mesh.V[k] : Vec3{};
    const Vec3 d = k < a.size() ? a[k] : Vec3{};
    points->SetPoint(i, x.x, x.y, x.z);
    velocity->SetTuple3(i, v.x, v.y, v.z);
    curvature->SetValue(i, k < H.size() ? H[k] : 0.0);
    drive->SetTuple3(i, d.x, d.y, d.z);
    normals->SetTuple3(i, nrm[k].x, nrm[k].y, nrm[k].z);
  }
  vtkNew<vtkCellArray> polys;
  polys->AllocateExact(static_cast<vtkIdType>(mesh.Triangles.size()), 3 * mesh.Triangles.size());
  vtkNew<vtkIntArray> bubbleId;
  bubbleId->SetName("BubbleId");
  bubbleId->SetNumberOfTuples(static_cast<vtkIdType>(mesh.Triangles.size()));
  for (std::size_t t = 0; t < mesh.Triangles.size(); ++t)
  {
    const vtkIdType ids[3] = { static_cast<vtkIdType>(mesh.Triangles[t][0]),
      static_cast<vtkIdType>(mesh.Triangles[t][1]), static_cast<vtkIdType>(mesh.Triangles[t][2]) };
    polys->InsertNextCell(3, ids);
    bubbleId->SetValue(static_cast<vtkIdType>(t), t < mesh.Component.size() ? mesh.Component[t] : 0);
  }
  output->SetPoints(points);
  output->SetPolys(polys);
  output->GetPointData()->AddArray(velocity);
  output->GetPointData()->SetVectors(velocity);
  output->GetPointData()->AddArray(curvature);
  output->GetPointData()->SetScalars(curvature);
  output->GetPointData()->AddArray(drive);
  output->GetPointData()->AddArray(normals);
  output->GetPointData()->SetNormals(normals);
  output->GetCellData()->AddArray(bubbleId);

  const std::vector<double> volumes = solver.Volumes();
  vtkNew<vtkDoubleArray> volume;
  volume->SetName("Volume");
  vtkNew<vtkDoubleArray> targetVolume;
  targetVolume->SetName("TargetVolume");
  for (std::size_t c = 0; c < volumes.size(); ++c)
  {
    volume->InsertNextValue(volumes[c]);
    targetVolume->InsertNextValue(solver.CurrentTargetVolume(static_cast<int>(c)));
  }
  vtkNew<vtkDoubleArray> time;
  time->SetName("SimulationTime");
  time->InsertNextValue(solver.Time());
  vtkNew<vtkTypeInt64Array> steps;
  steps->SetName("StepCount");
  steps->InsertNextValue(solver.StepCount());
  output->GetFieldData()->AddArray(volume);
  output->GetFieldData()->AddArray(targetVolume);
  output->GetFieldData()->AddArray(time);
  output->GetFieldData()->AddArray(steps);
}

bool FilmThicknessFromPolyData(
  vtkPolyData* input, bool pointsKept, std::vector<double>& thicknessNm, std::string& error)
{
  thicknessNm.clear();
  vtkDataArray* h = input->GetPointData()->GetArray("FilmThickness");
  if (!h)
  {
    return true;
  }
  const vtkIdType np = input->GetNumberOfPoints();
  if (h->GetNumberOfComponents() != 1 || h->GetNumberOfTuples() != np)
  {
    std::ostringstream os;
    os << "The input's point array FilmThickness has " << h->GetNumberOfTuples() << " tuples of "
       << h->GetNumberOfComponents() << " components for " << np
       << " points; a film thickness is one value (nm) per point. Remove the array to start a new "
          "film at InitialThickness.";
    error = os.str();
    return false;
  }
  if (!pointsKept)
  {
    error = "The input has a FilmThickness point array but its surface had coincident or unused "
            "points that were merged or dropped, so the thickness no longer matches the points. "
            "Clean the surface first (ParaView's Clean filter) or remove the array to start a new "
            "film at InitialThickness.";
    return false;
  }
  thicknessNm.resize(static_cast<std::size_t>(np));
  for (vtkIdType i = 0; i < np; ++i)
  {
    const double v = h->GetComponent(i, 0);
    if (!(v >= 0.0) || !std::isfinite(v))
    {
      std::ostringstream os;
      os << "The input's FilmThickness at point " << i << " is " << v
         << "; a film thickness is a finite number of nanometres, 0 or more.";
      error = os.str();
      thicknessNm.clear();
      return false;
    }
    thicknessNm[static_cast<std::size_t>(i)] = v;
  }
  return true;
}

void AddFilmArrays(const SurfaceSolver& solver, vtkPolyData* output)
{
  AddFilmArrays(solver.FilmThickness(), solver.LiquidVolume(), output);
}

void AddFilmArrays(const std::vector<double>& h, double liquidVolume, vtkPolyData* output)
{
  if (h.empty() || h.size() != static_cast<std::size_t>(output->GetNumberOfPoints()))
  {
    return;
  }
  // One table for the process: thickness -> sRGB every nanometre to 3 um.
  static const FilmColorTable colors;
  const vtkIdType n = static_cast<vtkIdType>(h.size());
  vtkNew<vtkDoubleArray> thickness;
  thickness->SetName("FilmThickness");
  thickness->SetNumberOfTuples(n);
  vtkNew<vtkUnsignedCharArray> rgb;
  rgb->SetName("FilmColor");
  rgb->SetNumberOfComponents(3);
  rgb->SetNumberOfTuples(n);
  unsigned char* c = rgb->GetPointer(0);
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double v = h[static_cast<std::size_t>(i)];
    thickness->SetValue(i, v);
    const std::array<std::uint8_t, 3> col = colors.Color8(v);
    c[3 * i] = col[0];
    c[3 * i + 1] = col[1];
    c[3 * i + 2] = col[2];
  }
  output->GetPointData()->AddArray(thickness);
  output->GetPointData()->AddArray(rgb);
  vtkNew<vtkDoubleArray> liquid;
  liquid->SetName("LiquidVolume");
  liquid->InsertNextValue(liquidVolume);
  output->GetFieldData()->AddArray(liquid);
}
//------------------------------------------------------------------------------
bool IsVolumeImage(vtkImageData* image)
{
  int dims[3];
  image->GetDimensions(dims);
  return dims[2] > 1;
}

namespace
{
/// One component of a point array into a float vector (missing: empty).
void CopyComponent3D(vtkDataArray* a, int component, std::vector<float>& out)
{
  out.clear();
  if (!a)
  {
    return;
  }
  const vtkIdType n = a->GetNumberOfTuples();
  out.resize(static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    out[static_cast<std::size_t>(i)] = static_cast<float>(a->GetComponent(i, component));
  }
}
} // namespace

//------------------------------------------------------------------------------
bool FieldArrays3DFromImage(
  vtkImageData* field, int forceModel, bool needVolume, FieldArrays3D& out, std::string& error)
{
  out = FieldArrays3D();
  int dims[3];
  field->GetDimensions(dims);
  std::ostringstream os;
  if (dims[0] < 2 || dims[1] < 2 || dims[2] < 2)
  {
    os << "The 3D DriverField input is " << dims[0] << " x " << dims[1] << " x " << dims[2]
       << " points; a volume needs at least 2 along every side.";
    error = os.str();
    return false;
  }
  const double* h = field->GetSpacing();
  const double hmax = std::max({ std::abs(h[0]), std::abs(h[1]), std::abs(h[2]) });
  if (!(h[0] > 0.0 && h[1] > 0.0 && h[2] > 0.0) || !std::isfinite(hmax))
  {
    os << "The 3D DriverField input has spacing (" << h[0] << ", " << h[1] << ", " << h[2]
       << "); every spacing must be positive.";
    error = os.str();
    return false;
  }
  if (hmax - std::min({ h[0], h[1], h[2] }) > 1e-6 * hmax)
  {
    os << "The 3D DriverField input has spacing (" << h[0] << ", " << h[1] << ", " << h[2]
       << "); the bubble needs cubic voxels. Resample the target (Resample To Image) before Image "
          "To Driver Field.";
    error = os.str();
    return false;
  }
  vtkMatrix3x3* dir = field->GetDirectionMatrix();
  if (dir && !dir->IsIdentity())
  {
    error = "The 3D DriverField input has a rotated direction matrix; the bubble flow needs an "
            "axis-aligned volume (reset the image's direction, or resample it).";
    return false;
  }
  vtkPointData* pd = field->GetPointData();
  const auto model = static_cast<ForceModel>(forceModel);
  const bool distanceModel = model == ForceModel::Region || model == ForceModel::SignedDistance;
  vtkDataArray* phi = pd->GetArray("SignedDistance");
  vtkDataArray* rho = pd->GetArray("DriverField");
  vtkDataArray* grad = pd->GetArray("DriverGradient");
  if (distanceModel && !phi)
  {
    error = "The 3D DriverField input has no point array 'SignedDistance', which the chosen "
            "ForceModel needs; connect the output of Image To Driver Field.";
    return false;
  }
  if (!distanceModel && (!rho || !grad || grad->GetNumberOfComponents() != 3))
  {
    error = "The 3D DriverField input needs point arrays 'DriverField' and 'DriverGradient' (3 "
            "components) for the chosen ForceModel; connect the output of Image To Driver Field.";
    return false;
  }
  if (distanceModel)
  {
    CopyComponent3D(phi, 0, out.SignedDistance);
  }
  else
  {
    CopyComponent3D(rho, 0, out.Field);
    CopyComponent3D(grad, 0, out.GradientX);
    CopyComponent3D(grad, 1, out.GradientY);
    CopyComponent3D(grad, 2, out.GradientZ);
  }
  out.Grid = VolumeGrid(field);
  if (needVolume)
  {
    vtkDataArray* tv = field->GetFieldData()->GetArray("TargetVolume");
    out.TargetVolume = tv && tv->GetNumberOfTuples() > 0 ? tv->GetComponent(0, 0) : 0.0;
    if (!tv)
    {
      error = "The 3D DriverField input has no 'TargetVolume' field data; produce it with Image To "
              "Driver Field, or set AreaMode to Input.";
      return false;
    }
    if (!(out.TargetVolume > 0.0) || !std::isfinite(out.TargetVolume))
    {
      os << "The driver field's TargetVolume is " << out.TargetVolume
         << "; the target volume is empty. Check the mask (Threshold, InvertMask).";
      error = os.str();
      return false;
    }
  }
  return true;
}

} // namespace bubbleflow
