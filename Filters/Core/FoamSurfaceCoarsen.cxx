/**
 * @file FoamSurfaceCoarsen.cxx
 * @brief CoarsenFoamSurface (FoamSurfaceCoarsen.h): the remesher's passes
 * with a higher collapse threshold.
 */
#include "FoamSurfaceCoarsen.h"

#include "FoamSurfaceRemeshInternal.h"

namespace bubbleflow
{

FoamRemeshStats CoarsenFoamSurface(FoamSurface& foam, double L, std::vector<double>* carried, int maxPasses)
{
  FoamRemeshStats total;
  if (!(L > 0.0) || !std::isfinite(L) || foam.Triangles.empty() || foam.Regions.size() != foam.Triangles.size())
  {
    return total;
  }
  // The film thickness rides along as in RemeshFoamSurface.
  if (!carried && !foam.H.empty())
  {
    carried = &foam.H;
  }
  else if (carried && carried != &foam.H)
  {
    foam.H.clear();
  }
  for (int pass = 0; pass < maxPasses; ++pass)
  {
    const std::size_t before = foam.X.size();
    FoamRemeshStats stats;
    foam_remesh_detail::FoamRemesher r(foam, L, carried);
    r.SetFilmCollapseLength(kCoarsenCollapseRatio * L);
    r.SplitPhase(stats);
    r.ZipPhase(stats);
    r.CollapsePhase(stats);
    r.FlipPhase(stats);
    r.Relax();
    total.Splits += stats.Splits;
    total.Collapses += stats.Collapses;
    total.Flips += stats.Flips;
    total.Zips += stats.Zips;
    if (100 * (before - std::min(before, foam.X.size())) < before)
    {
      break;
    }
  }
  return total;
}

} // namespace bubbleflow
