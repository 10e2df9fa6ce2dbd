// BubbleFlow: a keyframed rigid motion of a 3D target. See RigidMotion3D.h.
#include "RigidMotion3D.h"

#include <algorithm>
#include <cmath>

namespace bubbleflow
{

Vec3 RotateAbout(Vec3 a, double angle, Vec3 v)
{
  const double c = std::cos(angle), s = std::sin(angle);
  return c * v + s * Cross(a, v) + ((1.0 - c) * Dot(a, v)) * a;
}

bool RigidMotionTrack3D::Set(const std::vector<double>& times, const std::vector<Vec3>& offsets,
  const std::vector<double>& angles, const std::vector<double>& scales, Vec3 center, Vec3 axis,
  MotionInterpolation interpolation, std::string& error)
{
  const double length = Norm(axis);
  if (!Finite(axis) || !(length > 0.0))
  {
    error = "RotationAxis (" + std::to_string(axis.x) + ", " + std::to_string(axis.y) + ", " +
      std::to_string(axis.z) + ") must be a finite vector of nonzero length (the axis the "
      "KeyframeAngles turn about; default 0 0 1)";
    return false;
  }
  if (!Finite(center))
  {
    error = "the Center of rotation and scale must be finite";
    return false;
  }
  std::vector<Vec2> xy(offsets.size()), z(offsets.size());
  for (std::size_t k = 0; k < offsets.size(); ++k)
  {
    xy[k] = { offsets[k].x, offsets[k].y };
    z[k] = { offsets[k].z, 0.0 };
  }
  RigidMotionTrack plane, depth;
  if (!plane.Set(times, xy, angles, scales, { center.x, center.y }, interpolation, error) ||
    !depth.Set(times, z, {}, {}, {}, interpolation, error))
  {
    return false;
  }
  this->Plane = std::move(plane);
  this->Depth = std::move(depth);
  this->CenterPoint = center;
  this->UnitAxis = (1.0 / length) * axis;
  return true;
}

Pose3 RigidMotionTrack3D::At(double t) const
{
  const Pose p = this->Plane.At(t);
  return { { p.Offset.x, p.Offset.y, this->Depth.At(t).Offset.x }, p.Angle, p.Scale };
}

PoseRate3 RigidMotionTrack3D::RateAt(double t) const
{
  const PoseRate r = this->Plane.RateAt(t);
  return { { r.Offset.x, r.Offset.y, this->Depth.RateAt(t).Offset.x }, r.Angle, r.Scale };
}

Vec3 RigidMotionTrack3D::Apply(const Pose3& p, Vec3 y) const
{
  const Vec3 c = this->CenterPoint;
  return c + p.Offset + p.Scale * RotateAbout(this->UnitAxis, p.Angle, y - c);
}

Vec3 RigidMotionTrack3D::Invert(const Pose3& p, Vec3 x) const
{
  const Vec3 c = this->CenterPoint;
  return c + (1.0 / p.Scale) * RotateAbout(this->UnitAxis, -p.Angle, x - c - p.Offset);
}

Vec3 RigidMotionTrack3D::VelocityAt(double t, Vec3 x) const
{
  const Pose3 p = this->At(t);
  const PoseRate3 r = this->RateAt(t);
  const Vec3 arm = x - (this->CenterPoint + p.Offset);
  return r.Offset + r.Angle * Cross(this->UnitAxis, arm) + (r.Scale / p.Scale) * arm;
}

std::vector<Vec3> RigidMotionTrack3D::Offsets() const
{
  const std::vector<Vec2> xy = this->Plane.Offsets(), z = this->Depth.Offsets();
  std::vector<Vec3> out(xy.size());
  for (std::size_t k = 0; k < xy.size(); ++k)
  {
    out[k] = { xy[k].x, xy[k].y, k < z.size() ? z[k].x : 0.0 };
  }
  return out;
}

bool RigidMotionTrack3D::Unscaled() const
{
  const std::vector<double>& s = this->Plane.Scales();
  return std::all_of(s.begin(), s.end(), [](double v) { return v == 1.0; });
}

//------------------------------------------------------------------------------
MovingSurfaceDrive::MovingSurfaceDrive(const SurfaceDrive* still, RigidMotionTrack3D track, double referenceTime)
  : Still(still)
  , Motion(std::move(track))
  , Reference(this->Motion.At(referenceTime))
{
}

void MovingSurfaceDrive::Acceleration(const Vec3* x, const Vec3* n, std::size_t count, double t, Vec3* out) const
{
  if (!this->Still)
  {
    std::fill(out, out + count, Vec3{});
    return;
  }
  // World -> the still target -> the field's frame (the pose at the
  // reference time); directions turn by the angle between the two poses.
  const Pose3 now = this->Motion.At(t);
  const Vec3 a = this->Motion.Axis();
  const double turn = this->Reference.Angle - now.Angle;
  this->Points.resize(count);
  this->Normals.resize(count);
  for (std::size_t i = 0; i < count; ++i)
  {
    this->Points[i] = this->Motion.Apply(this->Reference, this->Motion.Invert(now, x[i]));
    this->Normals[i] = RotateAbout(a, turn, n[i]);
  }
  this->Still->Acceleration(this->Points.data(), this->Normals.data(), count, t, out);
  for (std::size_t i = 0; i < count; ++i)
  {
    out[i] = RotateAbout(a, -turn, out[i]);
  }
}

//------------------------------------------------------------------------------
namespace
{
/// Lattice coordinates (voxel units) of world point p.
Vec3 LatticeOf(const Grid3D& g, Vec3 p)
{
  return { (p.x - g.origin[0]) / g.spacing[0], (p.y - g.origin[1]) / g.spacing[1],
    (p.z - g.origin[2]) / g.spacing[2] };
}

Vec3 WorldOf(const Grid3D& g, int i, int j, int k)
{
  return { g.origin[0] + i * g.spacing[0], g.origin[1] + j * g.spacing[1], g.origin[2] + k * g.spacing[2] };
}

/// Trilinear value of `at(i, j, k)` at lattice point u; `outside` gives a
/// corner beyond the lattice (or clamps when `clamp`).
template <class At>
double Trilinear(const Grid3D& g, Vec3 u, At at, bool clamp, double outside)
{
  const double c[3] = { u.x, u.y, u.z };
  const int n[3] = { g.nx, g.ny, g.nz };
  int i0[3];
  double f[3];
  for (int d = 0; d < 3; ++d)
  {
    double v = c[d];
    if (clamp)
    {
      v = std::clamp(v, 0.0, static_cast<double>(n[d] - 1));
    }
    i0[d] = static_cast<int>(std::floor(v));
    f[d] = v - i0[d];
  }
  double value = 0.0;
  for (int corner = 0; corner < 8; ++corner)
  {
    double w = 1.0;
    int ijk[3];
    bool in = true;
    for (int d = 0; d < 3; ++d)
    {
      const int bit = (corner >> d) & 1;
      ijk[d] = i0[d] + bit;
      w *= bit ? f[d] : 1.0 - f[d];
      if (clamp)
      {
        ijk[d] = std::clamp(ijk[d], 0, n[d] - 1);
      }
      in = in && ijk[d] >= 0 && ijk[d] < n[d];
    }
    if (w != 0.0)
    {
      value += w * (in ? at(ijk[0], ijk[1], ijk[2]) : outside);
    }
  }
  return value;
}

std::size_t IndexOf(const Grid3D& g, int i, int j, int k)
{
  return (static_cast<std::size_t>(k) * g.ny + j) * g.nx + i;
}
} // namespace

bool VolumeMaskCentroid(const Grid3D& grid, const std::uint8_t* mask, Vec3& centroid)
{
  double sum[3] = { 0.0, 0.0, 0.0 };
  std::size_t n = 0;
  for (int k = 0; k < grid.nz; ++k)
    for (int j = 0; j < grid.ny; ++j)
      for (int i = 0; i < grid.nx; ++i)
        if (mask[IndexOf(grid, i, j, k)])
        {
          sum[0] += i;
          sum[1] += j;
          sum[2] += k;
          ++n;
        }
  if (n == 0)
  {
    return false;
  }
  centroid = { grid.origin[0] + grid.spacing[0] * sum[0] / n, grid.origin[1] + grid.spacing[1] * sum[1] / n,
    grid.origin[2] + grid.spacing[2] * sum[2] / n };
  return true;
}

void MoveVolumeMask(const RigidMotionTrack3D& track, const Pose3& p, const Grid3D& grid,
  const std::uint8_t* mask, std::vector<std::uint8_t>& out)
{
  // The still mask is a union of voxel cubes; a moved voxel is inside when
  // at least half of its 3 x 3 x 3 sample points fall in them (a trilinear
  // blend of the 0/1 values would cut convex edges and fill concave ones).
  out.assign(grid.Size(), 0);
  const double h[3] = { grid.spacing[0], grid.spacing[1], grid.spacing[2] };
  for (int k = 0; k < grid.nz; ++k)
    for (int j = 0; j < grid.ny; ++j)
      for (int i = 0; i < grid.nx; ++i)
      {
        const Vec3 c = WorldOf(grid, i, j, k);
        int inside = 0;
        for (int s = 0; s < 27; ++s)
        {
          const Vec3 d{ (s % 3 - 1) * h[0] / 3.0, (s / 3 % 3 - 1) * h[1] / 3.0, (s / 9 - 1) * h[2] / 3.0 };
          const Vec3 u = LatticeOf(grid, track.Invert(p, c + d));
          const long a = std::lround(u.x), b = std::lround(u.y), e = std::lround(u.z);
          if (a >= 0 && b >= 0 && e >= 0 && a < grid.nx && b < grid.ny && e < grid.nz &&
            mask[IndexOf(grid, int(a), int(b), int(e))])
          {
            ++inside;
          }
        }
        out[IndexOf(grid, i, j, k)] = inside >= 14 ? 1 : 0;
      }
}

void MoveVolumeValues(const RigidMotionTrack3D& track, const Pose3& p, const Grid3D& grid,
  const std::vector<double>& values, std::vector<double>& out)
{
  out.assign(grid.Size(), 0.0);
  auto at = [&](int i, int j, int k) { return values[IndexOf(grid, i, j, k)]; };
  for (int k = 0; k < grid.nz; ++k)
    for (int j = 0; j < grid.ny; ++j)
      for (int i = 0; i < grid.nx; ++i)
      {
        const Vec3 u = LatticeOf(grid, track.Invert(p, WorldOf(grid, i, j, k)));
        out[IndexOf(grid, i, j, k)] = Trilinear(grid, u, at, true, 0.0);
      }
}

std::size_t CountClippedVoxels(
  const RigidMotionTrack3D& track, const Pose3& p, const Grid3D& grid, const std::uint8_t* mask)
{
  std::size_t clipped = 0;
  for (int k = 0; k < grid.nz; ++k)
    for (int j = 0; j < grid.ny; ++j)
      for (int i = 0; i < grid.nx; ++i)
      {
        if (!mask[IndexOf(grid, i, j, k)])
        {
          continue;
        }
        const Vec3 u = LatticeOf(grid, track.Apply(p, WorldOf(grid, i, j, k)));
        if (u.x < -0.5 || u.y < -0.5 || u.z < -0.5 || u.x > grid.nx - 0.5 || u.y > grid.ny - 0.5 ||
          u.z > grid.nz - 0.5)
        {
          ++clipped;
        }
      }
  return clipped;
}

} // namespace bubbleflow
