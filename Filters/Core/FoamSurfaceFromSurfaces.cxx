/**
 * @file FoamSurfaceFromSurfaces.cxx
 * @brief Separate 3D bubbles that touch become a foam: the hand-over from
 * SurfaceSolver to FoamSurfaceSolver (FoamSurfaceSolver::ContinueSurfaces)
 * and the contact test that decides it (SurfacesTouch).
 */
#include "FoamSurfaceContact.h"
#include "FoamSurfaceFromSurfaces.h"
#include "FoamSurfaceSolver.h"

#include <algorithm>
#include <limits>

namespace bubbleflow
{

bool SurfacesTouch(const SurfaceMesh& mesh, double gap)
{
  const int n = ComponentCount(mesh);
  if (n < 2 || !(gap > 0.0))
  {
    return false;
  }
  // Bounding boxes first: most steps of separate bubbles end here, in one
  // pass over the points.
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::vector<Vec3> lo(n, Vec3{ inf, inf, inf }), hi(n, Vec3{ -inf, -inf, -inf });
  for (std::size_t t = 0; t < mesh.Triangles.size(); ++t)
  {
    const int k = mesh.Component[t];
    for (std::size_t v : mesh.Triangles[t])
    {
      const Vec3 p = mesh.X[v];
      lo[k] = { std::min(lo[k].x, p.x), std::min(lo[k].y, p.y), std::min(lo[k].z, p.z) };
      hi[k] = { std::max(hi[k].x, p.x), std::max(hi[k].y, p.y), std::max(hi[k].z, p.z) };
    }
  }
  bool close = false;
  for (int a = 0; a < n && !close; ++a)
  {
    for (int b = a + 1; b < n && !close; ++b)
    {
      close = lo[a].x <= hi[b].x + gap && lo[b].x <= hi[a].x + gap && lo[a].y <= hi[b].y + gap &&
        lo[b].y <= hi[a].y + gap && lo[a].z <= hi[b].z + gap && lo[b].z <= hi[a].z + gap;
    }
  }
  if (!close)
  {
    return false;
  }
  const FoamSurface foam = FoamFromSurface(mesh);
  FoamConnectivity links;
  BuildFoamConnectivity(foam, links);
  return !FindFoamContacts(foam, links, gap).empty();
}

bool FoamSurfaceSolver::ContinueSurfaces(const SurfaceSolver& surfaces, std::string& error)
{
  const SurfaceMesh& mesh = surfaces.Surface();
  const int n = ComponentCount(mesh);
  std::vector<double> targets(n), starts(n);
  for (int k = 0; k < n; ++k)
  {
    targets[k] = surfaces.TargetVolumeAt(k, std::numeric_limits<double>::infinity());
    starts[k] = surfaces.TargetVolumeAt(k, 0.0);
  }
  FoamSurfaceSolver next;
  next.SetParameters(this->Params);
  next.SetDrive(this->DriveSource);
  // The surfaces' film goes on: their thickness at the current positions
  // (each bubble's liquid exactly), each bubble a cluster until it merges.
  next.SetFilmParameters(surfaces.GetFilmParameters());
  FoamSurface foam = FoamFromSurface(mesh);
  foam.H = surfaces.FilmThickness();
  if (!next.SetFoam(foam, targets, error))
  {
    return false;
  }
  next.StartVolume = starts;
  next.CurrentTime = surfaces.Time();
  next.Steps = surfaces.StepCount();
  // The surfaces' own edge length, not the mean of the foam's first mesh.
  next.EdgeLength = surfaces.ResolvedEdgeLength();
  const double L = this->Params.EdgeLength > 0.0 ? this->Params.EdgeLength : next.EdgeLength;
  if (!next.MergeContacts(L))
  {
    error = next.Error;
    return false;
  }
  next.UpdateDiagnostics();
  *this = std::move(next);
  return true;
}

} // namespace bubbleflow
