/**
 * @file SurfaceRegionDrive.h
 * @brief The force models of BubbleSolver.h on 3D surfaces: a SurfaceDrive
 * sampling the arrays of a DriverField3D trilinearly (issue 13; the 2D rules
 * are DriveSampler.h's).
 *
 * VTK-free. At a vertex x with unit outward normal n the drive a is, with
 * rho the blurred band (Field), phi the signed distance (world units, < 0
 * inside), both sampled trilinearly:
 *  - Region (the default): a = -w s(phi(x) / w) d, s(u) = u / sqrt(1 + u^2),
 *    w = RegionWidth and d the direction: the vertex normal n (the 2D rule,
 *    the default) or the unit gradient of the trilinear phi
 *    (DistanceGradient); linear (-phi d) within w of the target's surface,
 *    saturating at w far away;
 *  - Gradient (the source paper's): a = grad rho, the trilinear blend of
 *    GradientX/Y/Z (the field's own differences, as the 2D rule samples its
 *    Sobel arrays);
 *  - LogGradient (Fattal's): a = grad rho / (max(rho, 0) + LogEpsilon);
 *  - SignedDistance (Shi & Yu): a = -phi grad phi, grad phi the exact
 *    gradient of the trilinear interpolant.
 * The solver multiplies by DrivingStrength V_f and, with NormalForceOnly,
 * keeps the normal part (the 2D solver does both in DriveSampler). A vertex
 * outside the volume (or on a face of a one-voxel-thick volume) gets no
 * drive, as in 2D. The 3D field has no coarse arrays, so BlurAnnealTime has
 * no effect here.
 * The field is static (a moving 3D target wraps it: MovingSurfaceDrive,
 * RigidMotion3D.h) and not owned:
 * the arrays must outlive the drive's use of them.
 */
#ifndef bubbleflow_SurfaceRegionDrive_h
#define bubbleflow_SurfaceRegionDrive_h

#include "DriverField3D.h"
#include "SurfaceSolver.h"

#include <cstddef>
#include <string>

namespace bubbleflow
{

/// The arrays of a 3D driver field (Grid3D order, DriverField3DResult's
/// meaning), not owned. Only the ones the force model needs must be set.
struct SurfaceFieldArrays
{
  const float* SignedDistance{ nullptr }; ///< Region, SignedDistance (and Sample())
  const float* Field{ nullptr };          ///< LogGradient
  const float* GradientX{ nullptr };      ///< Gradient, LogGradient
  const float* GradientY{ nullptr };
  const float* GradientZ{ nullptr };
};

class SurfaceRegionDrive : public SurfaceDrive
{
public:
  enum class Direction : int
  {
    VertexNormal = 0,     ///< along the surface's own normal (the 2D rule)
    DistanceGradient = 1, ///< along grad phi (undefined on the target's medial axis)
  };

  /**
   * The Region model on the signed distance `phi` (Grid3D order, world units,
   * < 0 inside; DriverField3DResult::SignedDistance) on `grid`, with the
   * width w (world units, > 0: SolverParameters::RegionWidth). False with a
   * message (drive unchanged) if the grid has a side under 2 voxels, phi is
   * missing or w is not a positive finite length.
   */
  bool SetField(const Grid3D& grid, const float* phi, double regionWidth, std::string& error);

  /**
   * The model p.Model on `arrays`, with p.RegionWidth (Region) and
   * p.LogEpsilon (LogGradient). False with a message (drive unchanged) if the
   * grid has a side under 2 voxels or bad spacing, an array the model needs
   * is missing, or the model's parameter is not usable. A SignedDistance
   * given with another model is kept for Sample().
   */
  bool SetFields(const Grid3D& grid, const SurfaceFieldArrays& arrays, const SolverParameters& p, std::string& error);

  void SetDirection(Direction d) { this->Along = d; }
  Direction GetDirection() const { return this->Along; }
  ForceModel GetModel() const { return this->Model; }
  /// True once a field is set (for any model).
  bool HasField() const { return this->Ready; }

  /// Trilinear phi at world point p (and its gradient if `gradient` is given);
  /// false outside the volume or without a signed distance.
  bool Sample(Vec3 p, double& phi, Vec3* gradient = nullptr) const;

  void Acceleration(const Vec3* x, const Vec3* n, std::size_t count, double t, Vec3* out) const override;

private:
  /// Where a point falls in the lattice: the cell's first voxel and the
  /// fractions along x, y, z.
  struct Cell
  {
    std::size_t Base{ 0 };
    double T[3]{ 0.0, 0.0, 0.0 };
  };
  bool Locate(Vec3 p, Cell& c) const;
  double Lerp(const float* a, const Cell& c) const;
  /// Exact gradient of the trilinear interpolant of `a` in cell c, per world unit.
  Vec3 LerpGradient(const float* a, const Cell& c) const;
  static bool CheckGrid(const Grid3D& grid, const char* what, std::string& error);
  Vec3 ModelAcceleration(Vec3 x, Vec3 n) const;

  Grid3D Grid;
  SurfaceFieldArrays Arrays;
  ForceModel Model{ ForceModel::Region };
  bool Ready{ false };
  double Width{ 4.0 };
  double Epsilon{ 1e-8 };
  Direction Along{ Direction::VertexNormal };
};

} // namespace bubbleflow

#endif
