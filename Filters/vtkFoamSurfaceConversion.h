// BubbleFlow: conversions between vtkPolyData and the VTK-free 3D foam
// (private).
//
// The one home of the 3D foam representation: triangles with a
// two-component cell array Regions (vtkPolyData polygons: Foam Seed with
// Dimension 3, a Bubble Flow Films output read back) <-> bubbleflow::FoamSurface,
// and a foam -> the Bubble Flow / Foam Seed output in either OutputMode.
// Problems are reported as text for the calling filter to print.
#ifndef vtkFoamSurfaceConversion_h
#define vtkFoamSurfaceConversion_h

#include "FoamSurface.h"

#include <string>
#include <vector>

class vtkPolyData;

namespace bubbleflow
{
class FoamSurfaceSolver;

/// True when a 3D input (polygons) is meant as a foam: it has a cell array
/// Regions (FoamSurfaceFromPolyData refuses one without two components).
bool IsFoamSurfaceInput(vtkPolyData* input);

/**
 * The input's triangles with their Regions as a foam: exactly coincident
 * points are merged, the point array Velocity is kept when present (one
 * 3-component tuple per point), the field array TargetVolume (one value per
 * bubble) goes to `targetVolumes` when present. With `readFilm`, the
 * point array FilmThickness (nm, one value per input point; a Films or
 * Bubbles output read back) becomes foam.H. False with `error` when the
 * input is not a foam Bubble Flow can run (ValidateFoam's reasons, a
 * Regions array that is not integral, a polygon that is not a triangle, a
 * FilmThickness that is not one finite value >= 0 per point).
 */
bool FoamSurfaceFromPolyData(vtkPolyData* input, FoamSurface& foam, std::string& error,
  std::vector<double>* targetVolumes = nullptr, bool readFilm = false);

/// What goes with a foam into a polydata beyond its geometry.
struct FoamSurfaceArrays
{
  std::vector<double> Volume, TargetVolume, Pressure; ///< per bubble (field data)
  std::vector<double> Curvature;                      ///< per foam vertex (optional)
  std::vector<Vec3> Drive;                            ///< per foam vertex (optional)
  std::vector<double> Thickness;                      ///< film, nm per foam vertex (optional)
  double LiquidVolume{ 0.0 };                         ///< with Thickness: the total liquid
  double Time{ 0.0 };
  long long Steps{ 0 };
  bool HasClock{ false }; ///< write SimulationTime and StepCount
};

/**
 * The foam into `output`. films true: each triangle once, cell array
 * Regions (2 components, the normal points from the first into the
 * second), point arrays JunctionDegree (films meeting at the point),
 * Velocity, Curvature, DrivingForce. films false (Bubbles): one closed
 * surface per bubble (shared films repeated, facing out of each), cell
 * array BubbleId, the same point arrays. With a film (arrays.Thickness)
 * also FilmThickness, FilmColor and LiquidVolume (AddFilmArrays). Both:
 * field data Volume and
 * TargetVolume (one tuple per bubble), Pressure, and with a clock
 * SimulationTime and StepCount.
 */
void PolyDataFromFoamSurface(const FoamSurface& foam, const FoamSurfaceArrays& arrays, bool films, vtkPolyData* output);

/// The solver's state (PolyDataFromFoamSurface with its volumes, targets,
/// pressures, curvature, drive, clock and film).
void PolyDataFromFoamSolver(FoamSurfaceSolver& solver, bool films, vtkPolyData* output);

} // namespace bubbleflow

#endif
