/**
 * @file FoamSurfaceBallLabels.cxx
 * @brief MakeBallFoam's voxel stage: the power diagram of the balls
 * restricted to their union, sampled at the voxel centres of a grid around
 * them, disjoint balls kept apart, then the voxel topology repaired so that
 * every 2 x 2 x 2 block is one of the shapes a partition into convex cells
 * has at a point. FoamSurfaceBalls.cxx extracts and projects the result.
 */
#include "FoamSurfaceBuildInternal.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

namespace bubbleflow
{
namespace foam_build_detail
{
namespace
{
/// The topology repair moves a voxel's label across a boundary at most
/// this far from the voxel's centre (in voxels).
constexpr double MaximumRelabelVoxels = 1.5;
/// Padding around the balls, voxels (the outside must surround the union).
constexpr int BallPaddingVoxels = 2;

/// The grid of spacing h: the balls' bounding box, centred, padded so the
/// outside surrounds the union on the grid itself.
bool BallGrid(const Balls& balls, double h, Grid3D& g, std::string& error)
{
  const std::vector<Vec3>& centers = balls.C;
  const std::vector<double>& radii = balls.R;
  Vec3 lo = centers[0], hi = centers[0];
  for (std::size_t k = 0; k < centers.size(); ++k)
  {
    const Vec3 r{ radii[k], radii[k], radii[k] };
    const Vec3 l = centers[k] - r, u = centers[k] + r;
    lo = { std::min(lo.x, l.x), std::min(lo.y, l.y), std::min(lo.z, l.z) };
    hi = { std::max(hi.x, u.x), std::max(hi.y, u.y), std::max(hi.z, u.z) };
  }
  double voxels = 1.0;
  for (int a = 0; a < 3; ++a)
  {
    const double extent = Component(hi, a) - Component(lo, a);
    const double sides = std::ceil(extent / h) + 1.0 + 2.0 * BallPaddingVoxels;
    voxels *= sides;
    if (!(voxels <= double(kDefaultMaximumVoxels)))
    {
      std::ostringstream msg;
      msg << "edge length " << h << " needs more than " << kDefaultMaximumVoxels
          << " voxels for the balls' extent; give a larger edge length (the extent is " << extent << " along "
          << "xyz"[a] << ")";
      error = msg.str();
      return false;
    }
    const int n = int(sides);
    (a == 0 ? g.nx : (a == 1 ? g.ny : g.nz)) = n;
    g.spacing[a] = h;
    g.origin[a] = 0.5 * (Component(lo, a) + Component(hi, a)) - 0.5 * double(n - 1) * h;
  }
  return true;
}

/// Labels the grid's voxel centres by the power diagram of the balls
/// restricted to their union; ties go to the smaller index.
void LabelBalls(const Balls& balls, const Grid3D& g, std::vector<int>& labels)
{
  const std::size_t n = balls.C.size();
  labels.assign(g.Size(), -1);
  std::vector<double> best(g.Size(), 0.0); // the outside's power
  for (std::size_t b = 0; b < n; ++b)
  {
    int lo[3], hi[3];
    const double c[3] = { balls.C[b].x, balls.C[b].y, balls.C[b].z };
    const int size[3] = { g.nx, g.ny, g.nz };
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = std::max(0, int(std::floor((c[a] - balls.R[b] - g.origin[a]) / g.spacing[a])));
      hi[a] = std::min(size[a] - 1, int(std::ceil((c[a] + balls.R[b] - g.origin[a]) / g.spacing[a])));
    }
    const double r2 = balls.R[b] * balls.R[b];
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i)
        {
          const Vec3 x{ g.origin[0] + i * g.spacing[0], g.origin[1] + j * g.spacing[1], g.origin[2] + k * g.spacing[2] };
          const double power = Length2(x - balls.C[b]) - r2;
          const std::size_t v = (std::size_t(k) * std::size_t(g.ny) + std::size_t(j)) * std::size_t(g.nx) + std::size_t(i);
          if (power < best[v])
          {
            best[v] = power;
            labels[v] = int(b);
          }
        }
  }
}

/// Whether two balls that do not overlap come within two voxel diagonals
/// of each other, so that their voxels may touch.
bool DisjointBallsNear(const Balls& balls, const Grid3D& g)
{
  const std::size_t n = balls.C.size();
  const double reach = 2.0 * std::sqrt(3.0) * std::max({ g.spacing[0], g.spacing[1], g.spacing[2] });
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      if (!balls.Overlap(a, b) && Norm(balls.C[a] - balls.C[b]) < balls.R[a] + balls.R[b] + reach)
        return true;
  return false;
}

} // namespace

bool LabelBallGrid(const Balls& balls, double h, LabelVolume& volume, BallGridCounts& counts, std::string& error)
{
  if (!BallGrid(balls, h, volume.Grid, error))
    return false;
  const Grid3D& g = volume.Grid;
  LabelBalls(balls, g, volume.Labels);
  if (DisjointBallsNear(balls, g))
    SeparateRegions(balls, g, volume.Labels);
  const double maximumCost = MaximumRelabelVoxels * std::max({ g.spacing[0], g.spacing[1], g.spacing[2] });
  counts.Unresolved = RepairLabelTopology(balls, g, volume.Labels, balls.C.size(), maximumCost, counts.Relabelled);
  std::vector<std::size_t> count(balls.C.size(), 0);
  for (const int l : volume.Labels)
    if (l >= 0)
      ++count[std::size_t(l)];
  for (std::size_t k = 0; k < balls.C.size(); ++k)
    if (count[k] == 0)
    {
      std::ostringstream msg;
      msg << "ball " << k << " is hidden: no voxel of the union is nearer to it (in power, |x - c|^2 - r^2) than "
          << "to the other balls at edge length " << h
          << "; the other balls cover it: remove it or make it larger (or, if it is only thinner than a voxel, "
          << "give a smaller edge length)";
      error = msg.str();
      return false;
    }
  return true;
}

} // namespace foam_build_detail
} // namespace bubbleflow
