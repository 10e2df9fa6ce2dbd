// BubbleFlow: 3D foams <-> vtkPolyData. See vtkFoamSurfaceConversion.h.
#include "vtkFoamSurfaceConversion.h"

#include "FoamSurfaceSolver.h"
#include "vtkSurfaceConversion.h" // AddFilmArrays

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkTypeInt64Array.h"

#include <cmath>
#include <map>
#include <sstream>
#include <tuple>

namespace bubbleflow
{

namespace
{

vtkDataArray* RegionsArray(vtkPolyData* input)
{
  vtkDataArray* regions = input ? input->GetCellData()->GetArray("Regions") : nullptr;
  return regions && regions->GetNumberOfComponents() == 2 ? regions : nullptr;
}

vtkSmartPointer<vtkDoubleArray> NewArray(const char* name, int components, vtkIdType tuples)
{
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(tuples);
  return a;
}

void AddFieldValues(vtkPolyData* output, const char* name, const std::vector<double>& values)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  for (double v : values)
  {
    a->InsertNextValue(v);
  }
  output->GetFieldData()->AddArray(a);
}

} // namespace

bool IsFoamSurfaceInput(vtkPolyData* input)
{
  return input && input->GetCellData()->GetArray("Regions") != nullptr && input->GetNumberOfPolys() > 0;
}

bool FoamSurfaceFromPolyData(
  vtkPolyData* input, FoamSurface& foam, std::string& error, std::vector<double>* targetVolumes, bool readFilm)
{
  foam = FoamSurface{};
  vtkDataArray* regions = RegionsArray(input);
  vtkDataArray* named = input ? input->GetCellData()->GetArray("Regions") : nullptr;
  if (!regions && named)
  {
    std::ostringstream os;
    os << "The input's cell array 'Regions' has " << named->GetNumberOfComponents()
       << " components; a 3D foam needs two per triangle (the bubble on each side, -1 outside). Fix the "
          "array, or remove it (Pass Arrays) to run the surfaces as separate bubbles.";
    error = os.str();
    return false;
  }
  if (!regions)
  {
    error = "The input has no two-component cell array 'Regions' (the bubbles on either side of each triangle); "
            "make a 3D foam with Foam Seed (Dimension 3) or read back a Bubble Flow Films output.";
    return false;
  }
  const vtkIdType first = input->GetNumberOfVerts() + input->GetNumberOfLines();
  const vtkIdType nt = input->GetNumberOfPolys();
  if (regions->GetNumberOfTuples() < first + nt)
  {
    std::ostringstream os;
    os << "The input's Regions array has " << regions->GetNumberOfTuples() << " tuples for " << first + nt
       << " cells: give one pair per cell.";
    error = os.str();
    return false;
  }
  // Merge exactly coincident points: a Bubbles output or an STL-like
  // export repeats the points of shared films.
  std::map<std::tuple<double, double, double>, std::size_t> index;
  std::vector<std::size_t> remap(static_cast<std::size_t>(input->GetNumberOfPoints()));
  vtkDataArray* velocity = input->GetPointData()->GetArray("Velocity");
  const bool withVelocity = velocity && velocity->GetNumberOfComponents() == 3 &&
    velocity->GetNumberOfTuples() == input->GetNumberOfPoints();
  vtkDataArray* film = readFilm ? input->GetPointData()->GetArray("FilmThickness") : nullptr;
  if (film)
  {
    const vtkIdType np = input->GetNumberOfPoints();
    if (film->GetNumberOfComponents() != 1 || film->GetNumberOfTuples() != np)
    {
      std::ostringstream os;
      os << "The input's point array FilmThickness has " << film->GetNumberOfTuples() << " tuples of "
         << film->GetNumberOfComponents() << " components for " << np
         << " points; a film thickness is one value (nm) per point. Remove the array to start a new "
            "film at InitialThickness.";
      error = os.str();
      return false;
    }
    for (vtkIdType i = 0; i < np; ++i)
    {
      const double h = film->GetComponent(i, 0);
      if (!(h >= 0.0) || !std::isfinite(h))
      {
        std::ostringstream os;
        os << "The input's FilmThickness at point " << i << " is " << h
           << "; a film thickness is a finite number of nanometres, 0 or more.";
        error = os.str();
        return false;
      }
    }
  }
  for (vtkIdType i = 0; i < input->GetNumberOfPoints(); ++i)
  {
    double x[3];
    input->GetPoint(i, x);
    const auto key = std::make_tuple(x[0], x[1], x[2]);
    auto hit = index.find(key);
    if (hit == index.end())
    {
      hit = index.emplace(key, foam.X.size()).first;
      foam.X.push_back({ x[0], x[1], x[2] });
      if (withVelocity)
      {
        double v[3];
        velocity->GetTuple(i, v);
        foam.V.push_back({ v[0], v[1], v[2] });
      }
      if (film)
      {
        // Coincident points (a Bubbles output's repeated walls) carry the
        // same thickness: the first one's is kept.
        foam.H.push_back(film->GetComponent(i, 0));
      }
    }
    remap[static_cast<std::size_t>(i)] = hit->second;
  }
  vtkCellArray* polys = input->GetPolys();
  vtkIdType npts;
  const vtkIdType* pts;
  vtkIdType cell = first;
  std::vector<char> used(foam.X.size(), 0);
  for (polys->InitTraversal(); polys->GetNextCell(npts, pts); ++cell)
  {
    if (npts != 3)
    {
      error = "The foam has a polygon that is not a triangle (cell " + std::to_string(cell) +
        "); apply Triangulate first.";
      return false;
    }
    const double a = regions->GetComponent(cell, 0), b = regions->GetComponent(cell, 1);
    if (!(a == std::floor(a) && b == std::floor(b) && std::abs(a) < 1e9 && std::abs(b) < 1e9))
    {
      error = "The input's Regions of cell " + std::to_string(cell) +
        " are not whole numbers: give bubble ids (0, 1, ...) or -1 for the outside.";
      return false;
    }
    Triangle t{ remap[static_cast<std::size_t>(pts[0])], remap[static_cast<std::size_t>(pts[1])],
      remap[static_cast<std::size_t>(pts[2])] };
    for (std::size_t v : t)
    {
      used[v] = 1;
    }
    foam.Triangles.push_back(t);
    foam.Regions.push_back({ static_cast<int>(a), static_cast<int>(b) });
  }
  // Points no triangle uses (other cells' points) are dropped.
  std::vector<std::size_t> keep(foam.X.size(), 0);
  std::size_t n = 0;
  for (std::size_t v = 0; v < foam.X.size(); ++v)
  {
    keep[v] = n;
    if (used[v])
    {
      foam.X[n] = foam.X[v];
      if (!foam.V.empty())
      {
        foam.V[n] = foam.V[v];
      }
      if (!foam.H.empty())
      {
        foam.H[n] = foam.H[v];
      }
      ++n;
    }
  }
  foam.X.resize(n);
  if (!foam.V.empty())
  {
    foam.V.resize(n);
  }
  if (!foam.H.empty())
  {
    foam.H.resize(n);
  }
  for (Triangle& t : foam.Triangles)
  {
    for (std::size_t& v : t)
    {
      v = keep[v];
    }
  }
  std::string why;
  if (!ValidateFoam(foam, why))
  {
    error = "The input cannot be a 3D foam: " + why + ".";
    return false;
  }
  if (targetVolumes)
  {
    targetVolumes->clear();
    vtkDataArray* target = input->GetFieldData()->GetArray("TargetVolume");
    if (target && target->GetNumberOfTuples() == FoamBubbleCount(foam))
    {
      for (vtkIdType b = 0; b < target->GetNumberOfTuples(); ++b)
      {
        targetVolumes->push_back(target->GetComponent(b, 0));
      }
    }
  }
  return true;
}

void PolyDataFromFoamSurface(const FoamSurface& foam, const FoamSurfaceArrays& arrays, bool films, vtkPolyData* output)
{
  FoamConnectivity links;
  BuildFoamConnectivity(foam, links);
  // Films: the foam as it is. Bubbles: one closed surface per bubble, its
  // vertices mapped back to the foam's for the point arrays.
  SurfaceMesh bubbles;
  std::vector<std::size_t> sourceVertex;
  if (!films)
  {
    bubbles = FoamBubbles(foam, nullptr, &sourceVertex);
  }
  const std::vector<Vec3>& X = films ? foam.X : bubbles.X;
  const vtkIdType n = static_cast<vtkIdType>(X.size());
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  auto velocity = NewArray("Velocity", 3, n);
  auto curvature = NewArray("Curvature", 1, n);
  auto drive = NewArray("DrivingForce", 3, n);
  vtkNew<vtkIntArray> junction;
  junction->SetName("JunctionDegree");
  junction->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    const std::size_t k = films ? static_cast<std::size_t>(i) : sourceVertex[static_cast<std::size_t>(i)];
    const Vec3 x = foam.X[k];
    const Vec3 v = k < foam.V.size() ? foam.V[k] : Vec3{};
    const Vec3 d = k < arrays.Drive.size() ? arrays.Drive[k] : Vec3{};
    points->SetPoint(i, x.x, x.y, x.z);
    velocity->SetTuple3(i, v.x, v.y, v.z);
    curvature->SetValue(i, k < arrays.Curvature.size() ? arrays.Curvature[k] : 0.0);
    drive->SetTuple3(i, d.x, d.y, d.z);
    junction->SetValue(i, links.JunctionDegree[k]);
  }
  const std::vector<Triangle>& T = films ? foam.Triangles : bubbles.Triangles;
  vtkNew<vtkCellArray> polys;
  polys->AllocateExact(static_cast<vtkIdType>(T.size()), 3 * T.size());
  for (const Triangle& t : T)
  {
    const vtkIdType ids[3] = { static_cast<vtkIdType>(t[0]), static_cast<vtkIdType>(t[1]),
      static_cast<vtkIdType>(t[2]) };
    polys->InsertNextCell(3, ids);
  }
  output->Initialize();
  output->SetPoints(points);
  output->SetPolys(polys);
  if (films)
  {
    vtkNew<vtkIntArray> regions;
    regions->SetName("Regions");
    regions->SetNumberOfComponents(2);
    regions->SetNumberOfTuples(static_cast<vtkIdType>(T.size()));
    for (std::size_t t = 0; t < T.size(); ++t)
    {
      regions->SetTypedComponent(static_cast<vtkIdType>(t), 0, foam.Regions[t][0]);
      regions->SetTypedComponent(static_cast<vtkIdType>(t), 1, foam.Regions[t][1]);
    }
    output->GetCellData()->AddArray(regions);
  }
  else
  {
    vtkNew<vtkIntArray> bubbleId;
    bubbleId->SetName("BubbleId");
    bubbleId->SetNumberOfTuples(static_cast<vtkIdType>(T.size()));
    for (std::size_t t = 0; t < T.size(); ++t)
    {
      bubbleId->SetValue(static_cast<vtkIdType>(t), bubbles.Component[t]);
    }
    output->GetCellData()->AddArray(bubbleId);
  }
  output->GetPointData()->AddArray(velocity);
  output->GetPointData()->SetVectors(velocity);
  output->GetPointData()->AddArray(curvature);
  output->GetPointData()->SetScalars(curvature);
  output->GetPointData()->AddArray(drive);
  output->GetPointData()->AddArray(junction);
  if (!arrays.Thickness.empty() && arrays.Thickness.size() == foam.X.size())
  {
    std::vector<double> h(static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < h.size(); ++i)
    {
      h[i] = arrays.Thickness[films ? i : sourceVertex[i]];
    }
    AddFilmArrays(h, arrays.LiquidVolume, output);
  }
  AddFieldValues(output, "Volume", arrays.Volume.empty() ? FoamVolumes(foam) : arrays.Volume);
  AddFieldValues(output, "TargetVolume", arrays.TargetVolume.empty() ? FoamVolumes(foam) : arrays.TargetVolume);
  if (!arrays.Pressure.empty())
  {
    AddFieldValues(output, "Pressure", arrays.Pressure);
  }
  if (arrays.HasClock)
  {
    AddFieldValues(output, "SimulationTime", { arrays.Time });
    vtkNew<vtkTypeInt64Array> steps;
    steps->SetName("StepCount");
    steps->InsertNextValue(arrays.Steps);
    output->GetFieldData()->AddArray(steps);
  }
}

void PolyDataFromFoamSolver(FoamSurfaceSolver& solver, bool films, vtkPolyData* output)
{
  solver.UpdateDiagnostics();
  FoamSurfaceArrays arrays;
  arrays.Volume = solver.Volumes();
  for (int b = 0; b < solver.BubbleCount(); ++b)
  {
    arrays.TargetVolume.push_back(solver.CurrentTargetVolume(b));
  }
  arrays.Pressure = solver.Pressures();
  arrays.Curvature = solver.MeanCurvature();
  arrays.Drive = solver.Drive();
  arrays.Thickness = solver.FilmThickness();
  arrays.LiquidVolume = arrays.Thickness.empty() ? 0.0 : solver.LiquidVolume();
  arrays.Time = solver.Time();
  arrays.Steps = solver.StepCount();
  arrays.HasClock = true;
  PolyDataFromFoamSurface(solver.Foam(), arrays, films, output);
}

} // namespace bubbleflow
