// BubbleFlow: sampling a driver field. See DriverFieldView.h.
#include "DriverFieldView.h"

#include <algorithm>

namespace bubbleflow
{

bool DriverFieldView::SampleAt(Vec2 p, Sample& s, unsigned want) const
{
  const int nx = this->Grid.nx;
  const int ny = this->Grid.ny;
  if (nx < 2 || ny < 2)
  {
    return false;
  }
  const double fx = (p.x - this->Grid.origin[0]) / this->Grid.spacing[0];
  const double fy = (p.y - this->Grid.origin[1]) / this->Grid.spacing[1];
  if (!(fx >= 0.0 && fy >= 0.0 && fx <= nx - 1 && fy <= ny - 1))
  {
    return false; // outside the field (or NaN): no force
  }
  int i0 = static_cast<int>(fx);
  int j0 = static_cast<int>(fy);
  i0 = std::min(i0, nx - 2);
  j0 = std::min(j0, ny - 2);
  const double tx = fx - i0;
  const double ty = fy - j0;
  const std::size_t k00 = static_cast<std::size_t>(j0) * nx + i0;
  const std::size_t k10 = k00 + 1;
  const std::size_t k01 = k00 + nx;
  const std::size_t k11 = k01 + 1;
  auto lerp2 = [&](const float* a) {
    return (1.0 - ty) * ((1.0 - tx) * a[k00] + tx * a[k10]) + ty * ((1.0 - tx) * a[k01] + tx * a[k11]);
  };
  s.Rho = ((want & WantRho) && this->Field) ? lerp2(this->Field) : 0.0;
  if ((want & WantGradient) && this->GradientX && this->GradientY)
  {
    s.Gradient = { lerp2(this->GradientX), lerp2(this->GradientY) };
  }
  else
  {
    s.Gradient = { 0.0, 0.0 };
  }
  if ((want & WantCoarse) && this->HasCoarse())
  {
    s.RhoCoarse = lerp2(this->FieldCoarse);
    s.GradientCoarse = { lerp2(this->GradientCoarseX), lerp2(this->GradientCoarseY) };
  }
  else
  {
    s.RhoCoarse = 0.0;
    s.GradientCoarse = { 0.0, 0.0 };
  }
  const float* d = this->SignedDistance;
  s.Phi = ((want & WantPhi) && d) ? lerp2(d) : 0.0;
  if ((want & WantPhiGradient) && d)
  {
    // Exact gradient of the bilinear interpolant.
    s.PhiGradient = { ((1.0 - ty) * (d[k10] - d[k00]) + ty * (d[k11] - d[k01])) / this->Grid.spacing[0],
      ((1.0 - tx) * (d[k01] - d[k00]) + tx * (d[k11] - d[k10])) / this->Grid.spacing[1] };
  }
  else
  {
    s.PhiGradient = { 0.0, 0.0 };
  }
  return true;
}

DriverFieldView FieldArrays::View() const
{
  auto ptr = [](const std::vector<float>& v) { return v.empty() ? nullptr : v.data(); };
  DriverFieldView view;
  view.Grid = this->Grid;
  view.Field = ptr(this->Field);
  view.GradientX = ptr(this->GradientX);
  view.GradientY = ptr(this->GradientY);
  view.SignedDistance = ptr(this->SignedDistance);
  view.FieldCoarse = ptr(this->FieldCoarse);
  view.GradientCoarseX = ptr(this->GradientCoarseX);
  view.GradientCoarseY = ptr(this->GradientCoarseY);
  return view;
}

std::size_t FieldArrays::Bytes() const
{
  return sizeof(float) *
    (this->Field.size() + this->GradientX.size() + this->GradientY.size() + this->SignedDistance.size() +
      this->FieldCoarse.size() + this->GradientCoarseX.size() + this->GradientCoarseY.size());
}

bool FieldArrays::SameAs(const FieldArrays& o) const
{
  const Grid2D& a = this->Grid;
  const Grid2D& b = o.Grid;
  return a.nx == b.nx && a.ny == b.ny && a.origin[0] == b.origin[0] && a.origin[1] == b.origin[1] &&
    a.spacing[0] == b.spacing[0] && a.spacing[1] == b.spacing[1] && this->TargetArea == o.TargetArea &&
    this->Field == o.Field && this->GradientX == o.GradientX && this->GradientY == o.GradientY &&
    this->SignedDistance == o.SignedDistance && this->FieldCoarse == o.FieldCoarse &&
    this->GradientCoarseX == o.GradientCoarseX && this->GradientCoarseY == o.GradientCoarseY;
}

} // namespace bubbleflow
