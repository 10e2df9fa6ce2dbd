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

#include "SurfaceMesh.h"

#include <string>
#include <vector>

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
bool SurfaceFromPolyData(
  vtkPolyData* input, SurfaceMesh& mesh, std::string& error, std::vector<std::string>& warnings);

/// The solver's surfaces as triangles: point arrays Velocity (3), Curvature
/// (mean curvature H = kappa_1 + kappa_2, 2/R on a sphere), DrivingForce (3),
/// Normals (3); cell BubbleId; field data Volume and TargetVolume (one tuple
/// per bubble), SimulationTime, StepCount.
void PolyDataFromSurface(SurfaceSolver& solver, vtkPolyData* output);
} // namespace bubbleflow

#endif
