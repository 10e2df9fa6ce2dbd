/**
 * @file SurfaceRegionDrive.cxx
 * @brief The 3D force models (SurfaceRegionDrive.h).
 */
#include "SurfaceRegionDrive.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace bubbleflow
{

namespace
{
const char* ModelName(ForceModel m)
{
  switch (m)
  {
    case ForceModel::Gradient:
      return "Gradient";
    case ForceModel::LogGradient:
      return "LogGradient";
    case ForceModel::SignedDistance:
      return "SignedDistance";
    case ForceModel::Region:
      return "Region";
  }
  return "unknown";
}

bool CheckWidth(double regionWidth, std::string& error)
{
  if (std::isfinite(regionWidth) && regionWidth > 0.0)
  {
    return true;
  }
  std::ostringstream os;
  os << "RegionWidth must be a positive, finite length in world units (got " << regionWidth << ")";
  error = os.str();
  return false;
}
} // namespace

bool SurfaceRegionDrive::CheckGrid(const Grid3D& grid, const char* what, std::string& error)
{
  if (grid.nx < 2 || grid.ny < 2 || grid.nz < 2)
  {
    std::ostringstream os;
    os << "the 3D " << what << " force needs a volume of at least 2 voxels on every side (got " << grid.nx
       << " x " << grid.ny << " x " << grid.nz << ")";
    error = os.str();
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
  return true;
}

bool SurfaceRegionDrive::SetField(const Grid3D& grid, const float* phi, double regionWidth, std::string& error)
{
  if (!CheckGrid(grid, "Region", error))
  {
    return false;
  }
  if (!phi)
  {
    error = "the 3D Region force needs the target's signed distance (ComputeSignedDistance on)";
    return false;
  }
  if (!CheckWidth(regionWidth, error))
  {
    return false;
  }
  this->Grid = grid;
  this->Arrays = SurfaceFieldArrays{};
  this->Arrays.SignedDistance = phi;
  this->Model = ForceModel::Region;
  this->Width = regionWidth;
  this->Ready = true;
  return true;
}

bool SurfaceRegionDrive::SetFields(
  const Grid3D& grid, const SurfaceFieldArrays& arrays, const SolverParameters& p, std::string& error)
{
  const char* name = ModelName(p.Model);
  if (!CheckGrid(grid, name, error))
  {
    return false;
  }
  const bool band = p.Model == ForceModel::Gradient || p.Model == ForceModel::LogGradient;
  const bool distance = p.Model == ForceModel::Region || p.Model == ForceModel::SignedDistance;
  if (distance && !arrays.SignedDistance)
  {
    std::ostringstream os;
    os << "the 3D " << name << " force needs the target's signed distance (ComputeSignedDistance on)";
    error = os.str();
    return false;
  }
  if (band && !(arrays.GradientX && arrays.GradientY && arrays.GradientZ))
  {
    std::ostringstream os;
    os << "the 3D " << name << " force needs the three components of the driver field's gradient";
    error = os.str();
    return false;
  }
  if (p.Model == ForceModel::LogGradient)
  {
    if (!arrays.Field)
    {
      error = "the 3D LogGradient force needs the blurred band (the driver field itself)";
      return false;
    }
    if (!(std::isfinite(p.LogEpsilon) && p.LogEpsilon > 0.0))
    {
      std::ostringstream os;
      os << "LogEpsilon must be positive and finite (got " << p.LogEpsilon << ")";
      error = os.str();
      return false;
    }
  }
  if (p.Model == ForceModel::Region && !CheckWidth(p.RegionWidth, error))
  {
    return false;
  }
  this->Grid = grid;
  this->Arrays = arrays;
  this->Model = p.Model;
  this->Width = p.Model == ForceModel::Region ? p.RegionWidth : this->Width;
  this->Epsilon = p.LogEpsilon;
  this->Ready = true;
  return true;
}

bool SurfaceRegionDrive::Locate(Vec3 p, Cell& c) const
{
  const Grid3D& g = this->Grid;
  const double f[3] = { (p.x - g.origin[0]) / g.spacing[0], (p.y - g.origin[1]) / g.spacing[1],
    (p.z - g.origin[2]) / g.spacing[2] };
  const int n[3] = { g.nx, g.ny, g.nz };
  int i0[3];
  for (int a = 0; a < 3; ++a)
  {
    if (!(f[a] >= 0.0 && f[a] <= n[a] - 1))
    {
      return false; // also NaN
    }
    i0[a] = std::min(static_cast<int>(f[a]), n[a] - 2);
    c.T[a] = f[a] - i0[a];
  }
  c.Base = (static_cast<std::size_t>(i0[2]) * g.ny + i0[1]) * g.nx + i0[0];
  return true;
}

double SurfaceRegionDrive::Lerp(const float* a, const Cell& c) const
{
  const std::size_t sy = static_cast<std::size_t>(this->Grid.nx), sz = sy * this->Grid.ny;
  const float* d = a + c.Base;
  const double* t = c.T;
  const double x00 = d[0] + t[0] * (d[1] - d[0]), x01 = d[sy] + t[0] * (d[sy + 1] - d[sy]);
  const double x10 = d[sz] + t[0] * (d[sz + 1] - d[sz]);
  const double x11 = d[sz + sy] + t[0] * (d[sz + sy + 1] - d[sz + sy]);
  const double y0 = x00 + t[1] * (x01 - x00), y1 = x10 + t[1] * (x11 - x10);
  return y0 + t[2] * (y1 - y0);
}

Vec3 SurfaceRegionDrive::LerpGradient(const float* a, const Cell& c) const
{
  const Grid3D& g = this->Grid;
  const std::size_t sx = 1, sy = static_cast<std::size_t>(g.nx), sz = sy * g.ny;
  const float* d = a + c.Base;
  const double* t = c.T;
  // Corners c[k][j][i] of the cell.
  const double c000 = d[0], c001 = d[sx], c010 = d[sy], c011 = d[sy + sx];
  const double c100 = d[sz], c101 = d[sz + sx], c110 = d[sz + sy], c111 = d[sz + sy + sx];
  const double dx0 = (1.0 - t[1]) * (c001 - c000) + t[1] * (c011 - c010);
  const double dx1 = (1.0 - t[1]) * (c101 - c100) + t[1] * (c111 - c110);
  const double dy0 = (1.0 - t[0]) * (c010 - c000) + t[0] * (c011 - c001);
  const double dy1 = (1.0 - t[0]) * (c110 - c100) + t[0] * (c111 - c101);
  const double x00 = c000 + t[0] * (c001 - c000), x01 = c010 + t[0] * (c011 - c010);
  const double x10 = c100 + t[0] * (c101 - c100), x11 = c110 + t[0] * (c111 - c110);
  const double y0 = x00 + t[1] * (x01 - x00), y1 = x10 + t[1] * (x11 - x10);
  return { ((1.0 - t[2]) * dx0 + t[2] * dx1) / g.spacing[0], ((1.0 - t[2]) * dy0 + t[2] * dy1) / g.spacing[1],
    (y1 - y0) / g.spacing[2] };
}

bool SurfaceRegionDrive::Sample(Vec3 p, double& phi, Vec3* gradient) const
{
  Cell c;
  if (!this->Arrays.SignedDistance || !this->Locate(p, c))
  {
    return false;
  }
  phi = this->Lerp(this->Arrays.SignedDistance, c);
  if (gradient)
  {
    *gradient = this->LerpGradient(this->Arrays.SignedDistance, c);
  }
  return true;
}

Vec3 SurfaceRegionDrive::ModelAcceleration(Vec3 x, Vec3 n) const
{
  Cell c;
  if (!this->Locate(x, c))
  {
    return {};
  }
  const SurfaceFieldArrays& f = this->Arrays;
  switch (this->Model)
  {
    case ForceModel::Region:
    {
      Vec3 dir = n;
      if (this->Along == Direction::DistanceGradient)
      {
        const Vec3 grad = this->LerpGradient(f.SignedDistance, c);
        const double len = Norm(grad);
        dir = len > 0.0 ? (1.0 / len) * grad : Vec3{};
      }
      const double u = this->Lerp(f.SignedDistance, c) / this->Width;
      return (-this->Width * u / std::sqrt(1.0 + u * u)) * dir;
    }
    case ForceModel::Gradient:
      return { this->Lerp(f.GradientX, c), this->Lerp(f.GradientY, c), this->Lerp(f.GradientZ, c) };
    case ForceModel::LogGradient:
    {
      const double scale = 1.0 / (std::max(this->Lerp(f.Field, c), 0.0) + this->Epsilon);
      return scale * Vec3{ this->Lerp(f.GradientX, c), this->Lerp(f.GradientY, c), this->Lerp(f.GradientZ, c) };
    }
    case ForceModel::SignedDistance:
      return (-this->Lerp(f.SignedDistance, c)) * this->LerpGradient(f.SignedDistance, c);
  }
  return {};
}

void SurfaceRegionDrive::Acceleration(const Vec3* x, const Vec3* n, std::size_t count, double, Vec3* out) const
{
  if (!this->Ready)
  {
    std::fill(out, out + count, Vec3{});
    return;
  }
  for (std::size_t v = 0; v < count; ++v)
  {
    out[v] = this->ModelAcceleration(x[v], n[v]);
  }
}

} // namespace bubbleflow
