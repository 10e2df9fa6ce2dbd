// BubbleFlow: conversions between vtkPolyData triangle surfaces and the
// VTK-free 3D core (private).
//
// The one home of the 3D representation: closed triangle surfaces in
// (vtkPolyData polygons, e.g. ParaView's Sphere source, an STL, Bubble Seed
// with Dimension 3) <-> bubbleflow::SurfaceMesh, and the surface solver's
// state -> the Bubble Flow output. Problems are reported as text for the
// calling filter to print.
#ifndef vtkSurfaceConversion_h
#define vtkSurfaceConversion_h

#include "FieldArrays3D.h"
#include "SurfaceMesh.h"

#include <string>
#include <vector>

class vtkImageData;
class vtkPolyData;

namespace bubbleflow
{
class SurfaceSolver;

/// Which representation a Bubble Flow input holds.
enum class InputDimension
{
  Empty,  ///< nothing to simulate
  Curves, ///< 2D: loops or a film network (polylines, polygons in a plane)
  Surface ///< 3D: closed triangle surfaces
};

/// 3D when the input has polygons spread in z (a closed surface always is);
/// 2D loops lie in a plane z = const. `error` is set (and Empty returned)
/// when a 3D surface is mixed with polylines, vertices or strips, or when
/// it has polygons that are not triangles.
InputDimension ClassifyBubbleInput(vtkPolyData* input, std::string& error);

/// The input's triangles as a cleaned surface (CleanSurface: coincident
/// points merged, each component oriented outward); `warnings` says what
/// was repaired. False with `error` when it cannot be a bubble.
/// With `componentTargetVolumes`: the input's cell array TargetVolume per
/// connected surface (Bubble Seed's part volumes; the value of the
/// surface's first triangle), or empty when the array is missing, not
/// positive, or triangles were dropped by the repair. With `pointsKept`:
/// true when mesh.X is the input's points in their order (nothing merged
/// or dropped), so point arrays of the input apply to the mesh.
bool SurfaceFromPolyData(vtkPolyData* input, SurfaceMesh& mesh, std::string& error,
  std::vector<std::string>& warnings, std::vector<double>* componentTargetVolumes = nullptr,
  bool* pointsKept = nullptr);

/// The input's point array FilmThickness (nm) for a surface read from it,
/// to continue a film: empty when the input has none. False with `error`
/// when it cannot be continued (not one finite value >= 0 per point, or the
/// points were merged or dropped by the repair: pointsKept false).
bool FilmThicknessFromPolyData(vtkPolyData* input, bool pointsKept, std::vector<double>& thicknessNm,
  std::string& error);

/// The film of `solver` into `output` (PolyDataFromSurface's): point arrays
/// FilmThickness (nm) and FilmColor (unsigned char RGB, the interference
/// colour at normal incidence under D65: ThinFilmOptics' FilmColorTable;
/// draw it with MapScalars off) and field data LiquidVolume (the total
/// liquid, nm x world area). Nothing when the solver has no film.
void AddFilmArrays(const SurfaceSolver& solver, vtkPolyData* output);
/// The same arrays from a thickness per output point (nm) and the total
/// liquid (3D foams: vtkFoamSurfaceConversion). Nothing when `thicknessNm`
/// is empty or not one value per point of `output`.
void AddFilmArrays(const std::vector<double>& thicknessNm, double liquidVolume, vtkPolyData* output);

/// True for an image with more than one point along z (a 3D driver field or
/// target volume); a 2D image has one.
bool IsVolumeImage(vtkImageData* image);

/// A 3D DriverField image (Image To Driver Field of a volume) into core
/// arrays: SignedDistance for the Region and SignedDistance models,
/// DriverField + DriverGradient (3 components) for Gradient and LogGradient,
/// and with `needVolume` the field data TargetVolume (> 0). False with
/// `error` saying what is missing or wrong (non-cubic or non-positive
/// spacing, fewer than 2 points along a side, a non-identity direction).
bool FieldArrays3DFromImage(
  vtkImageData* field, int forceModel, bool needVolume, FieldArrays3D& out, std::string& error);

/// The solver's surfaces as triangles: point arrays Velocity (3), Curvature
/// (mean curvature H = kappa_1 + kappa_2, 2/R on a sphere), DrivingForce (3),
/// Normals (3); cell BubbleId; field data Volume and TargetVolume (one tuple
/// per bubble), SimulationTime, StepCount.
void PolyDataFromSurface(SurfaceSolver& solver, vtkPolyData* output);
} // namespace bubbleflow

#endif
