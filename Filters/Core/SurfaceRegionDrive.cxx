/**
 * @file SurfaceRegionDrive.cxx
 * @brief The 3D Region force (SurfaceRegionDrive.h).
 */
#include "SurfaceRegionDrive.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace bubbleflow
{

bool SurfaceRegionDrive::SetField(const Grid3D& grid, const float* phi, double regionWidth, std::string& error)
{
  if (grid.nx < 2 || grid.ny < 2 || grid.nz < 2)
  {
    std::ostringstream os;
    os << "the 3D Region force needs a volume of at least 2 voxels on every side (got " << grid.nx << " x "
       << grid.ny << " x " << grid.nz << ")";
    error = os.str();
    return false;
  }
  if (!phi)
  {
    error = "the 3D Region force needs the target's signed distance (ComputeSignedDistance on)";
    return false;
  }
  for (double h : grid.spacing)
  {
    if (!(std::isfinite(h) && h > 0.0))
    {
      error = "the volume spacing must be positive and finite";
      return false;
    }
  }
  if (!(std::isfinite(regionWidth) && regionWidth > 0.0))
  {
    std::ostringstream os;
    os << "RegionWidth must be a positive, finite length in world units (got " << regionWidth << ")";
    error = os.str();
    return false;
  }
  this->Grid = grid;
  this->Phi = phi;
  this->Width = regionWidth;
  return true;
}

bool SurfaceRegionDrive::Sample(Vec3 p, double& phi, Vec3* gradient) const
{
  const Grid3D& g = this->Grid;
  if (!this->Phi)
  {
    return false;
  }
  const double f[3] = { (p.x - g.origin[0]) / g.spacing[0], (p.y - g.origin[1]) / g.spacing[1],
    (p.z - g.origin[2]) / g.spacing[2] };
  const int n[3] = { g.nx, g.ny, g.nz };
  int i0[3];
  double t[3];
  for (int a = 0; a < 3; ++a)
  {
    if (!(f[a] >= 0.0 && f[a] <= n[a] - 1))
    {
      return false; // also NaN
    }
    i0[a] = std::min(static_cast<int>(f[a]), n[a] - 2);
    t[a] = f[a] - i0[a];
  }
  const std::size_t sx = 1, sy = static_cast<std::size_t>(g.nx), sz = sy * g.ny;
  const float* d = this->Phi + i0[2] * sz + i0[1] * sy + i0[0];
  // Corners c[k][j][i] of the cell.
  const double c000 = d[0], c001 = d[sx], c010 = d[sy], c011 = d[sy + sx];
  const double c100 = d[sz], c101 = d[sz + sx], c110 = d[sz + sy], c111 = d[sz + sy + sx];
  const double x00 = c000 + t[0] * (c001 - c000), x01 = c010 + t[0] * (c011 - c010);
  const double x10 = c100 + t[0] * (c101 - c100), x11 = c110 + t[0] * (c111 - c110);
  const double y0 = x00 + t[1] * (x01 - x00), y1 = x10 + t[1] * (x11 - x10);
  phi = y0 + t[2] * (y1 - y0);
  if (gradient)
  {
    const double dx0 = (1.0 - t[1]) * (c001 - c000) + t[1] * (c011 - c010);
    const double dx1 = (1.0 - t[1]) * (c101 - c100) + t[1] * (c111 - c110);
    const double dy0 = (1.0 - t[0]) * (c010 - c000) + t[0] * (c011 - c001);
    const double dy1 = (1.0 - t[0]) * (c110 - c100) + t[0] * (c111 - c101);
    gradient->x = ((1.0 - t[2]) * dx0 + t[2] * dx1) / g.spacing[0];
    gradient->y = ((1.0 - t[2]) * dy0 + t[2] * dy1) / g.spacing[1];
    gradient->z = (y1 - y0) / g.spacing[2];
  }
  return true;
}

void SurfaceRegionDrive::Acceleration(const Vec3* x, const Vec3* n, std::size_t count, double, Vec3* out) const
{
  const double invW = 1.0 / this->Width;
  const bool alongGradient = this->Along == Direction::DistanceGradient;
  for (std::size_t v = 0; v < count; ++v)
  {
    double phi = 0.0;
    Vec3 grad{};
    if (!this->Sample(x[v], phi, alongGradient ? &grad : nullptr))
    {
      out[v] = {};
      continue;
    }
    Vec3 dir = n[v];
    if (alongGradient)
    {
      const double len = Norm(grad);
      dir = len > 0.0 ? (1.0 / len) * grad : Vec3{};
    }
    const double u = phi * invW;
    out[v] = (-this->Width * u / std::sqrt(1.0 + u * u)) * dir;
  }
}

} // namespace bubbleflow
