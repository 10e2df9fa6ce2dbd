// BubbleFlow: film networks <-> vtkPolyData. See vtkFoamNetworkConversion.h.
#include "vtkFoamNetworkConversion.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdList.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <sstream>

namespace bubbleflow
{
namespace
{
/// End points at the same position (within tol) get the smallest of their ids.
void MergeEndPoints(vtkPoints* points, std::vector<FoamFilm>& films, double tol)
{
  std::vector<vtkIdType> ends;
  for (const FoamFilm& f : films)
  {
    ends.push_back(static_cast<vtkIdType>(f.Points.front()));
    ends.push_back(static_cast<vtkIdType>(f.Points.back()));
  }
  std::sort(ends.begin(), ends.end());
  ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
  std::vector<std::array<double, 3>> x(ends.size());
  for (std::size_t k = 0; k < ends.size(); ++k)
  {
    points->GetPoint(ends[k], x[k].data());
  }
  std::vector<std::size_t> order(ends.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a][0] < x[b][0]; });
  std::vector<vtkIdType> target(ends.begin(), ends.end());
  for (std::size_t a = 0; a < order.size(); ++a)
  {
    for (std::size_t b = a + 1; b < order.size() && x[order[b]][0] - x[order[a]][0] <= tol; ++b)
    {
      const std::size_t p = order[a], q = order[b];
      if (std::abs(x[p][1] - x[q][1]) <= tol)
      {
        const vtkIdType low = std::min(target[p], target[q]);
        target[p] = target[q] = low;
      }
    }
  }
  // Chains of near points resolve to one id: follow targets to their end.
  auto find = [&](vtkIdType id) {
    for (int hop = 0; hop < 64; ++hop)
    {
      const std::size_t k = static_cast<std::size_t>(std::lower_bound(ends.begin(), ends.end(), id) - ends.begin());
      if (k >= ends.size() || ends[k] != id || target[k] == id)
      {
        break;
      }
      id = target[k];
    }
    return id;
  };
  for (FoamFilm& f : films)
  {
    const bool closed = f.Closed();
    f.Points.front() = static_cast<std::size_t>(find(static_cast<vtkIdType>(f.Points.front())));
    f.Points.back() = closed ? f.Points.front() : static_cast<std::size_t>(find(static_cast<vtkIdType>(f.Points.back())));
  }
}

/// Reads the films' point ids and sides; false with `error`.
bool ReadFilms(vtkPolyData* in, vtkDataArray* regions, std::vector<FoamFilm>& films, int& maxRegion,
  std::string& error)
{
  std::ostringstream msg;
  vtkNew<vtkIdList> ids;
  maxRegion = OutsideRegion;
  for (vtkIdType c = 0; c < in->GetNumberOfCells() && msg.str().empty(); ++c)
  {
    const int type = in->GetCellType(c);
    const bool polygon = type == VTK_POLYGON || type == VTK_TRIANGLE || type == VTK_QUAD;
    if (!polygon && type != VTK_LINE && type != VTK_POLY_LINE)
    {
      msg << "cell " << c << " is not a polyline or a polygon (VTK cell type " << type
          << "); a film network holds polylines (films) and polygons (closed films) only";
      break;
    }
    in->GetCellPoints(c, ids);
    FoamFilm f;
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      f.Points.push_back(static_cast<std::size_t>(ids->GetId(k)));
    }
    if (polygon && !f.Points.empty())
    {
      f.Points.push_back(f.Points.front());
    }
    if (f.Points.size() < 2)
    {
      msg << "film " << c << " has " << f.Points.size()
          << " point(s); a film needs at least 2 (its two end points)";
      break;
    }
    double side[2];
    for (int s = 0; s < 2; ++s)
    {
      side[s] = regions->GetComponent(c, s);
      if (!std::isfinite(side[s]) || side[s] != std::floor(side[s]) || side[s] < OutsideRegion ||
        side[s] > 1e9)
      {
        msg << "film " << c << " has Regions " << regions->GetComponent(c, 0) << ", "
            << regions->GetComponent(c, 1) << "; region ids are whole numbers: -1 for the "
            << "outside, 0, 1, ... for the bubbles";
        break;
      }
    }
    f.Left = static_cast<int>(side[0]);
    f.Right = static_cast<int>(side[1]);
    maxRegion = std::max({ maxRegion, f.Left, f.Right });
    films.push_back(std::move(f));
  }
  if (!msg.str().empty())
  {
    error = msg.str();
    return false;
  }
  return true;
}

vtkSmartPointer<vtkDoubleArray> NamedDoubles(const char* name, int components)
{
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(components);
  return a;
}
/// The Regions array, or null with `error`.
vtkDataArray* RegionsArray(vtkPolyData* in, std::string& error)
{
  vtkDataArray* regions = in->GetCellData()->GetArray(RegionsArrayName);
  if (!regions)
  {
    error = "the input has no cell array 'Regions'; a film network needs it: 2 components per "
            "film, the bubble on the left of the polyline's direction and the one on its right "
            "(-1 = outside)";
    return nullptr;
  }
  if (regions->GetNumberOfComponents() != 2 || regions->GetNumberOfTuples() != in->GetNumberOfCells())
  {
    std::ostringstream msg;
    msg << "the cell array 'Regions' has " << regions->GetNumberOfComponents() << " component(s) and "
        << regions->GetNumberOfTuples() << " tuples for " << in->GetNumberOfCells()
        << " cells; it needs 2 components (left, right region) per film";
    error = msg.str();
    return nullptr;
  }
  return regions;
}

/// Bubble count: the TargetArea values when given, else the largest id + 1.
bool BubbleCount(vtkDataArray* targets, int maxRegion, std::size_t& bubbles, std::string& error)
{
  std::ostringstream msg;
  bubbles = targets ? static_cast<std::size_t>(targets->GetNumberOfTuples())
                    : static_cast<std::size_t>(maxRegion + 1);
  if (targets && maxRegion >= static_cast<int>(bubbles))
  {
    msg << "a film names region " << maxRegion << " but the field array 'TargetArea' has "
        << bubbles << " values (bubbles 0 .. " << static_cast<long>(bubbles) - 1
        << "); give one TargetArea per bubble or fix the Regions";
  }
  else if (bubbles == 0)
  {
    msg << "no film names a bubble (every Regions value is -1); a network needs at least one bubble";
  }
  error = msg.str();
  return error.empty();
}

/// Copies the points the films use (and their Velocity), renumbered in
/// first-use order, and moves the films into `net`.
void CopyUsedPoints(vtkPolyData* in, std::vector<FoamFilm>& films, FoamNetwork& net)
{
  std::vector<std::size_t> newId(static_cast<std::size_t>(in->GetNumberOfPoints()), static_cast<std::size_t>(-1));
  vtkDataArray* velocity = in->GetPointData()->GetArray("Velocity");
  if (velocity && velocity->GetNumberOfComponents() < 2)
  {
    velocity = nullptr;
  }
  for (FoamFilm& f : films)
  {
    for (std::size_t& id : f.Points)
    {
      if (newId[id] == static_cast<std::size_t>(-1))
      {
        double x[3];
        in->GetPoint(static_cast<vtkIdType>(id), x);
        newId[id] = net.X.size();
        net.X.push_back({ x[0], x[1] });
        if (velocity)
        {
          net.V.push_back({ velocity->GetComponent(static_cast<vtkIdType>(id), 0),
            velocity->GetComponent(static_cast<vtkIdType>(id), 1) });
        }
      }
      id = newId[id];
    }
  }
  net.Films = std::move(films);
}

/// TargetArea from the field array (0: the initial area), else the initial
/// areas. Where the initial area is not positive a placeholder goes in, so
/// ValidateNetwork names the geometric fault rather than the target.
bool SetTargets(vtkDataArray* targets, std::size_t bubbles, FoamNetwork& net, std::vector<double>& initial,
  std::string& error)
{
  net.TargetArea.assign(bubbles, 0.0);
  initial = RegionAreas(net);
  for (std::size_t k = 0; k < bubbles; ++k)
  {
    const double t = targets ? targets->GetComponent(static_cast<vtkIdType>(k), 0) : 0.0;
    if (!std::isfinite(t) || t < 0.0)
    {
      std::ostringstream msg;
      msg << "TargetArea of bubble " << k << " is " << t
          << "; give a positive area (or 0 to keep the bubble's initial area)";
      error = msg.str();
      return false;
    }
    net.TargetArea[k] = t > 0.0 ? t : (initial[k] > 0.0 ? initial[k] : 1.0);
  }
  return true;
}
} // namespace

bool NetworkFromPolyData(vtkPolyData* in, FoamNetwork& net, std::string& error)
{
  net = FoamNetwork{};
  error.clear();
  if (!in || !in->GetPoints() || in->GetNumberOfPoints() == 0 || in->GetNumberOfCells() == 0)
  {
    error = "the network input is empty; connect Foam Seed (OutputMode Films) or a polydata of films";
    return false;
  }
  vtkDataArray* regions = RegionsArray(in, error);
  std::vector<FoamFilm> films;
  int maxRegion = OutsideRegion;
  if (!regions || !ReadFilms(in, regions, films, maxRegion, error))
  {
    return false;
  }
  vtkDataArray* targets = in->GetFieldData() ? in->GetFieldData()->GetArray("TargetArea") : nullptr;
  std::size_t bubbles = 0;
  if (!BubbleCount(targets, maxRegion, bubbles, error))
  {
    return false;
  }
  double bounds[6];
  in->GetBounds(bounds);
  const double diagonal = std::hypot(bounds[1] - bounds[0], bounds[3] - bounds[2]);
  MergeEndPoints(in->GetPoints(), films, 1e-9 * std::max(diagonal, 1e-300));
  CopyUsedPoints(in, films, net);
  std::vector<double> initial;
  std::string why;
  if (!SetTargets(targets, bubbles, net, initial, error))
  {
    net = FoamNetwork{};
    return false;
  }
  if (!ValidateNetwork(net, why))
  {
    error = "the film network is not valid: " + why;
    net = FoamNetwork{};
    return false;
  }
  for (std::size_t k = 0; k < bubbles; ++k)
  {
    if (!(initial[k] > 0.0))
    {
      std::ostringstream msg;
      msg << "bubble " << k << " has area " << initial[k]
          << ": its films run clockwise around it; swap the two Regions components of its films";
      error = msg.str();
      net = FoamNetwork{};
      return false;
    }
  }
  return true;
}

void FilmsToPolyData(const FoamNetwork& net, vtkPolyData* out)
{
  out->Initialize();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(net.X.size()));
  for (std::size_t i = 0; i < net.X.size(); ++i)
  {
    points->SetPoint(static_cast<vtkIdType>(i), net.X[i].x, net.X[i].y, 0.0);
  }
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkIntArray> regions;
  regions->SetName(RegionsArrayName);
  regions->SetNumberOfComponents(2);
  regions->SetComponentName(0, "Left");
  regions->SetComponentName(1, "Right");
  for (const FoamFilm& f : net.Films)
  {
    lines->InsertNextCell(static_cast<vtkIdType>(f.Points.size()));
    for (std::size_t id : f.Points)
    {
      lines->InsertCellPoint(static_cast<vtkIdType>(id));
    }
    const int side[2] = { f.Left, f.Right };
    regions->InsertNextTypedTuple(side);
  }
  vtkNew<vtkIntArray> degree;
  degree->SetName(JunctionDegreeArrayName);
  const std::vector<int> d = JunctionDegrees(net);
  degree->SetNumberOfTuples(static_cast<vtkIdType>(d.size()));
  for (std::size_t i = 0; i < d.size(); ++i)
  {
    degree->SetValue(static_cast<vtkIdType>(i), d[i]);
  }
  out->SetPoints(points);
  out->SetLines(lines);
  out->GetCellData()->AddArray(regions);
  out->GetPointData()->AddArray(degree);
  if (net.V.size() == net.X.size() && !net.V.empty())
  {
    auto v = NamedDoubles("Velocity", 3);
    v->SetNumberOfTuples(static_cast<vtkIdType>(net.V.size()));
    for (std::size_t i = 0; i < net.V.size(); ++i)
    {
      v->SetTuple3(static_cast<vtkIdType>(i), net.V[i].x, net.V[i].y, 0.0);
    }
    out->GetPointData()->AddArray(v);
    out->GetPointData()->SetVectors(v);
  }
  auto target = NamedDoubles("TargetArea", 1);
  for (double a : net.TargetArea)
  {
    target->InsertNextValue(a);
  }
  out->GetFieldData()->AddArray(target);
}

void BubblesToPolyData(const FoamNetwork& net, vtkPolyData* out, std::vector<std::size_t>* vertexOfPoint)
{
  out->Initialize();
  const std::vector<std::vector<std::size_t>> loops = RegionLoopIds(net);
  if (vertexOfPoint)
  {
    vertexOfPoint->clear();
  }
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkIntArray> bubbleId;
  bubbleId->SetName("BubbleId");
  auto area = NamedDoubles("Area", 1);
  auto target = NamedDoubles("TargetArea", 1);
  for (std::size_t k = 0; k < loops.size(); ++k)
  {
    const std::vector<std::size_t>& l = loops[k];
    if (l.size() < 3)
    {
      continue;
    }
    const vtkIdType first = points->GetNumberOfPoints();
    lines->InsertNextCell(static_cast<vtkIdType>(l.size()) + 1);
    double s = 0.0;
    const Vec2 o = net.X[l[0]];
    for (std::size_t i = 0; i < l.size(); ++i)
    {
      const Vec2 p = net.X[l[i]];
      lines->InsertCellPoint(points->InsertNextPoint(p.x, p.y, 0.0));
      s += Cross(p - o, net.X[l[(i + 1) % l.size()]] - o);
      if (vertexOfPoint)
      {
        vertexOfPoint->push_back(l[i]);
      }
    }
    lines->InsertCellPoint(first); // closed: the first point repeats
    bubbleId->InsertNextValue(static_cast<int>(k));
    area->InsertNextValue(0.5 * s);
    target->InsertNextValue(net.TargetArea[k]);
  }
  out->SetPoints(points);
  out->SetLines(lines);
  out->GetCellData()->AddArray(bubbleId);
  out->GetCellData()->AddArray(area);
  out->GetCellData()->AddArray(target);
}
} // namespace bubbleflow
