/**
 * @file SurfaceRegionDrive.h
 * @brief The Region force of the 2D default model on 3D surfaces: a
 * SurfaceDrive sampling the exact signed distance of a DriverField3D
 * (issue 13; the 2D rule is DriveSampler.h's Region).
 *
 * VTK-free. At a vertex x with unit outward normal n the drive is
 *   a = -w s(phi(x) / w) d,  s(u) = u / sqrt(1 + u^2),
 * phi the signed distance (world units, < 0 inside) sampled trilinearly,
 * w = RegionWidth, and d the direction: the vertex normal n (the 2D rule,
 * the default) or the unit gradient of the trilinear phi (DistanceGradient).
 * The solver multiplies by DrivingStrength V_f and, with NormalForceOnly,
 * keeps the normal part, so with the default direction a = -V_f w s(phi/w) n:
 * linear (-V_f phi n) within w of the target's surface, saturating at V_f w
 * far away. A vertex outside the volume (or on a face of a one-voxel-thick
 * volume) gets no drive, as in 2D.
 * The field is static (a moving 3D target is a later issue) and not owned:
 * the signed distance must outlive the drive's use of it.
 */
#ifndef bubbleflow_SurfaceRegionDrive_h
#define bubbleflow_SurfaceRegionDrive_h

#include "DriverField3D.h"
#include "SurfaceSolver.h"

#include <string>

namespace bubbleflow
{

class SurfaceRegionDrive : public SurfaceDrive
{
public:
  enum class Direction : int
  {
    VertexNormal = 0,     ///< along the surface's own normal (the 2D rule)
    DistanceGradient = 1, ///< along grad phi (undefined on the target's medial axis)
  };

  /**
   * Uses the signed distance `phi` (Grid3D order, world units, < 0 inside;
   * DriverField3DResult::SignedDistance) on `grid`, and the width w (world
   * units, > 0: SolverParameters::RegionWidth). False with a message (drive
   * unchanged) if the grid has a side under 2 voxels, phi is missing or w is
   * not a positive finite length.
   */
  bool SetField(const Grid3D& grid, const float* phi, double regionWidth, std::string& error);
  void SetDirection(Direction d) { this->Along = d; }
  Direction GetDirection() const { return this->Along; }
  bool HasField() const { return this->Phi != nullptr; }

  /// Trilinear phi at world point p (and its gradient if `gradient` is given);
  /// false outside the volume.
  bool Sample(Vec3 p, double& phi, Vec3* gradient = nullptr) const;

  void Acceleration(const Vec3* x, const Vec3* n, std::size_t count, double t, Vec3* out) const override;

private:
  Grid3D Grid;
  const float* Phi{ nullptr };
  double Width{ 4.0 };
  Direction Along{ Direction::VertexNormal };
};

} // namespace bubbleflow

#endif
