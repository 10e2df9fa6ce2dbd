/**
 * @file DriveSampler.h
 * @brief The driving acceleration of one step at a curve vertex (VTK-free,
 * internal to the core): the force models of BubbleSolver.h on a static
 * driver field or on a target's frame at the step's time.
 *
 * Shared by BubbleSolver (closed loops) and FoamSolver (the outside films of
 * a foam), so both sample the field by exactly the same rule. Not part of
 * the public API.
 */
#ifndef bubbleflow_DriveSampler_h
#define bubbleflow_DriveSampler_h

#include "BubbleSolver.h"
#include "DriverFieldView.h"
#include "TargetField.h"

#include <algorithm>
#include <cmath>

namespace bubbleflow
{
namespace detail
{
inline Vec2 Perp(Vec2 t)
{
  // Outward normal of a counter-clockwise edge direction.
  return { t.y, -t.x };
}

/// Unit outward vertex normal from the chord x_{i+1} - x_{i-1}: the
/// length-weighted mean of the two edge normals (zero for a zero chord).
inline Vec2 ChordNormal(Vec2 chord)
{
  const double len = Norm(chord);
  return len > 0.0 ? (1.0 / len) * Perp(chord) : Vec2{};
}

/// Bilinear SignedDistance of `v` at world point p (SampleAt's rule); false
/// outside the grid.
inline bool LerpDistance(const DriverFieldView& v, Vec2 p, double& phi)
{
  const int nx = v.Grid.nx, ny = v.Grid.ny;
  const double fx = (p.x - v.Grid.origin[0]) / v.Grid.spacing[0];
  const double fy = (p.y - v.Grid.origin[1]) / v.Grid.spacing[1];
  if (!(fx >= 0.0 && fy >= 0.0 && fx <= nx - 1 && fy <= ny - 1))
  {
    return false;
  }
  const int i0 = std::min(static_cast<int>(fx), nx - 2);
  const int j0 = std::min(static_cast<int>(fy), ny - 2);
  const double tx = fx - i0, ty = fy - j0;
  const float* d = v.SignedDistance + static_cast<std::size_t>(j0) * nx + i0;
  phi = (1.0 - ty) * ((1.0 - tx) * d[0] + tx * d[1]) + ty * ((1.0 - tx) * d[nx] + tx * d[nx + 1]);
  return true;
}

inline bool HasDistanceGrid(const DriverFieldView* v)
{
  return v && v->SignedDistance && v->Grid.nx >= 2 && v->Grid.ny >= 2;
}

/// The driving acceleration of one step at a vertex: the force model on the
/// static field (with the inline Region hot path) or on a target's frame.
struct DriveSampler
{
  const SolverParameters* P{ nullptr };
  const DriverFieldView* Static{ nullptr }; ///< the static field, or
  const TargetFrame* Frame{ nullptr };      ///< the target at this step's time
  bool Active{ false };
  unsigned Want{ 0 };
  bool Anneal{ false };
  double FineWeight{ 1.0 };
  double InvW{ 0.0 }, RegionScale{ 0.0 };
  // The Region hot path on the static field, and on a target's frame.
  bool RegionFast{ false };
  bool RegionFrame{ false };
  int Gnx{ 0 }, Gny{ 0 };
  double Ox{ 0.0 }, Oy{ 0.0 }, Isx{ 0.0 }, Isy{ 0.0 }, MaxX{ 0.0 }, MaxY{ 0.0 };
  const float* Phi{ nullptr };

  DriveSampler(const SolverParameters& p, const DriverFieldView* field, const TargetFrame* frame,
    double fineWeight)
    : P(&p)
    , Static(frame ? nullptr : field)
    , Frame(frame)
    , Active(p.DrivingStrength > 0.0 && (frame != nullptr || field != nullptr))
    , InvW(1.0 / p.RegionWidth)
    , RegionScale(p.DrivingStrength * p.RegionWidth)
  {
    switch (p.Model)
    {
      case ForceModel::Gradient:
        this->Want = DriverFieldView::WantGradient;
        break;
      case ForceModel::LogGradient:
        this->Want = DriverFieldView::WantRho | DriverFieldView::WantGradient;
        break;
      case ForceModel::SignedDistance:
        this->Want = DriverFieldView::WantPhi | DriverFieldView::WantPhiGradient;
        break;
      case ForceModel::Region:
        this->Want = DriverFieldView::WantPhi; // sampled inline on a static field
        break;
    }
    // Coarse-to-fine anneal of the band blur (Gradient and LogGradient only):
    // the coarse field is not sampled once the fine weight is 1.
    const bool bandModel = p.Model == ForceModel::Gradient || p.Model == ForceModel::LogGradient;
    const bool coarse = frame ? frame->HasCoarse() : (field && field->HasCoarse());
    this->FineWeight = fineWeight;
    this->Anneal = this->Active && bandModel && fineWeight < 1.0 && coarse;
    if (this->Anneal)
    {
      this->Want |= DriverFieldView::WantCoarse;
    }
    this->RegionFast = this->Active && this->Static && p.Model == ForceModel::Region &&
      this->Static->SignedDistance != nullptr && this->Static->Grid.nx >= 2 && this->Static->Grid.ny >= 2;
    this->RegionFrame = this->Active && frame && p.Model == ForceModel::Region &&
      HasDistanceGrid(frame->Fields[0]) && (!(frame->Weight > 0.0) || HasDistanceGrid(frame->Fields[1]));
    if (this->RegionFast)
    {
      const Grid2D& g = this->Static->Grid;
      this->Gnx = g.nx;
      this->Gny = g.ny;
      this->Ox = g.origin[0];
      this->Oy = g.origin[1];
      this->Isx = 1.0 / g.spacing[0];
      this->Isy = 1.0 / g.spacing[1];
      this->MaxX = this->Gnx - 1;
      this->MaxY = this->Gny - 1;
      this->Phi = this->Static->SignedDistance;
    }
  }

  /// The Region force -V_f w s(phi / w) n, s(u) = u / sqrt(1 + u^2), along
  /// the normal of `chord`: the normal's and the sigmoid's square roots folded
  /// into one (the sigmoid is linear near the outline, saturates far away,
  /// and is far cheaper than tanh).
  Vec2 Region(double phi, Vec2 chord, double lc2) const
  {
    const double u = phi * this->InvW;
    return (-this->RegionScale * u / std::sqrt((1.0 + u * u) * lc2)) * Perp(chord);
  }

  /// The Region force on a target's frame: the (mapped, blended) distance
  /// sampled inline.
  Vec2 RegionOnFrame(Vec2 x, Vec2 chord) const
  {
    const TargetFrame& f = *this->Frame;
    const double lc2 = Dot(chord, chord);
    const Vec2 y = f.Mapped ? Vec2{ f.A[0] * x.x + f.A[1] * x.y + f.B.x, f.A[2] * x.x + f.A[3] * x.y + f.B.y } : x;
    double phi = 0.0, phi1 = 0.0;
    if (!(lc2 > 0.0) || !LerpDistance(*f.Fields[0], y, phi))
    {
      return {};
    }
    if (f.Weight > 0.0)
    {
      if (!LerpDistance(*f.Fields[1], y, phi1))
      {
        return {};
      }
      phi = (1.0 - f.Weight) * phi + f.Weight * phi1;
    }
    return this->Region(f.DistanceScale * phi, chord, lc2);
  }

  /// The drive at vertex x whose neighbours span `chord` (x_{i+1} - x_{i-1}).
  Vec2 Drive(Vec2 x, Vec2 chord) const
  {
    if (!this->Active)
    {
      return {};
    }
    if (this->RegionFast)
    {
      // The hot path of the default model: phi sampled inline (bilinear, as SampleAt).
      const double lc2 = Dot(chord, chord);
      const double fx = (x.x - this->Ox) * this->Isx;
      const double fy = (x.y - this->Oy) * this->Isy;
      if (!(fx >= 0.0 && fy >= 0.0 && fx <= this->MaxX && fy <= this->MaxY && lc2 > 0.0))
      {
        return {};
      }
      const int i0 = std::min(static_cast<int>(fx), this->Gnx - 2);
      const int j0 = std::min(static_cast<int>(fy), this->Gny - 2);
      const double tx = fx - i0, ty = fy - j0;
      const float* d = this->Phi + static_cast<std::size_t>(j0) * this->Gnx + i0;
      const double phi = (1.0 - ty) * ((1.0 - tx) * d[0] + tx * d[1]) +
        ty * ((1.0 - tx) * d[this->Gnx] + tx * d[this->Gnx + 1]);
      return this->Region(phi, chord, lc2);
    }
    if (this->RegionFrame)
    {
      return this->RegionOnFrame(x, chord);
    }
    const SolverParameters& p = *this->P;
    DriverFieldView::Sample s;
    const bool sampled = this->Frame ? this->Frame->Sample(x, s, this->Want)
                                     : (p.Model != ForceModel::Region && this->Static->SampleAt(x, s, this->Want));
    if (!sampled)
    {
      return {}; // outside the field, or Region without a SignedDistance
    }
    if (this->Anneal)
    {
      const double c = 1.0 - this->FineWeight;
      s.Rho = c * s.RhoCoarse + this->FineWeight * s.Rho;
      s.Gradient = c * s.GradientCoarse + this->FineWeight * s.Gradient;
    }
    Vec2 a{};
    switch (p.Model)
    {
      case ForceModel::Gradient:
        a = p.DrivingStrength * s.Gradient;
        break;
      case ForceModel::LogGradient:
        a = (p.DrivingStrength / (std::max(s.Rho, 0.0) + p.LogEpsilon)) * s.Gradient;
        break;
      case ForceModel::SignedDistance:
        a = (-p.DrivingStrength * s.Phi) * s.PhiGradient;
        break;
      case ForceModel::Region:
      {
        const double lc2 = Dot(chord, chord);
        return lc2 > 0.0 ? this->Region(s.Phi, chord, lc2) : Vec2{}; // already normal
      }
    }
    if (p.NormalForceOnly)
    {
      const Vec2 nrm = ChordNormal(chord);
      a = Dot(a, nrm) * nrm;
    }
    return a;
  }
};
} // namespace detail
} // namespace bubbleflow

#endif
