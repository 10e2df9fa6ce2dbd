// BubbleFlow: targets that change in time. See TargetField.h.
#include "TargetField.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bubbleflow
{

namespace
{
/// Relative tolerance under which two times are the same time.
inline double TimeTolerance(double t)
{
  return 1e-9 * std::max(1.0, std::abs(t));
}

/// Below this |grad phi|^2 (phi's gradient far from 1: a medial axis, a
/// blend of two distant shapes) the level set's normal velocity is not
/// measured.
constexpr double MinimumDistanceGradient2 = 0.25;

/// What is left of a change made `elapsed` ago, ramped over `ramp` (1 at
/// the change, 0 from `ramp` on): 1 - smoothstep(elapsed / ramp).
inline double RampResidual(double elapsed, double ramp)
{
  if (!(ramp > 0.0) || elapsed >= ramp)
  {
    return 0.0;
  }
  const double s = std::max(0.0, elapsed / ramp);
  return 1.0 - s * s * (3.0 - 2.0 * s);
}

inline Vec2 TransposeTimes(const double* a, Vec2 g)
{
  return { a[0] * g.x + a[2] * g.y, a[1] * g.x + a[3] * g.y };
}
} // namespace

//------------------------------------------------------------------------------
TimeGrid TimeGrid::List(std::vector<double> times)
{
  times.erase(std::remove_if(times.begin(), times.end(), [](double t) { return !std::isfinite(t); }),
    times.end());
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  TimeGrid g;
  g.Times = std::move(times);
  g.Count = g.Times.size();
  return g;
}

TimeGrid TimeGrid::Regular(double start, double end, double step)
{
  TimeGrid g;
  if (!std::isfinite(start))
  {
    return g;
  }
  g.Start = start;
  g.End = std::isfinite(end) && end > start ? end : start;
  g.Step = std::isfinite(step) && step > 0.0 ? step : std::max(g.End - start, 1.0);
  const double n = std::floor((g.End - start) / g.Step + 1e-9);
  // A grid longer than this is not a grid a pipeline can be asked for.
  const double cap = static_cast<double>(std::numeric_limits<std::size_t>::max() / 4);
  g.Regulars = static_cast<std::size_t>(std::min(n, cap)) + 1;
  const double last = start + static_cast<double>(g.Regulars - 1) * g.Step;
  g.Count = g.Regulars + (g.End - last > TimeTolerance(g.End) ? 1 : 0);
  return g;
}

double TimeGrid::At(std::size_t i) const
{
  if (!this->Times.empty() || this->Count == 0)
  {
    return this->Times.empty() ? 0.0 : this->Times[std::min(i, this->Times.size() - 1)];
  }
  return i < this->Regulars ? this->Start + static_cast<double>(i) * this->Step : this->End;
}

std::size_t TimeGrid::Floor(double t) const
{
  if (this->Count == 0 || !std::isfinite(t))
  {
    return 0;
  }
  const double u = t + TimeTolerance(t);
  if (!this->Times.empty())
  {
    const auto it = std::upper_bound(this->Times.begin(), this->Times.end(), u);
    return it == this->Times.begin() ? 0 : static_cast<std::size_t>(it - this->Times.begin()) - 1;
  }
  if (this->Count > this->Regulars && u >= this->End)
  {
    return this->Count - 1;
  }
  const double k = std::floor((u - this->Start) / this->Step);
  if (!(k > 0.0))
  {
    return 0;
  }
  return static_cast<std::size_t>(std::min(k, static_cast<double>(this->Regulars - 1)));
}

bool TimeGrid::Find(double t, std::size_t& index) const
{
  if (this->Count == 0)
  {
    return false;
  }
  index = this->Floor(t);
  return std::abs(this->At(index) - t) <= TimeTolerance(t);
}

//------------------------------------------------------------------------------
bool TargetFrame::Sample(Vec2 x, DriverFieldView::Sample& s, unsigned want) const
{
  const Vec2 y = this->Mapped ? Vec2{ this->A[0] * x.x + this->A[1] * x.y + this->B.x,
                                  this->A[2] * x.x + this->A[3] * x.y + this->B.y }
                              : x;
  if (!this->Fields[0] || !this->Fields[0]->SampleAt(y, s, want))
  {
    return false;
  }
  if (this->Weight > 0.0 && this->Fields[1])
  {
    DriverFieldView::Sample s1;
    if (!this->Fields[1]->SampleAt(y, s1, want))
    {
      return false;
    }
    const double w = this->Weight, c = 1.0 - w;
    s.Rho = c * s.Rho + w * s1.Rho;
    s.Gradient = c * s.Gradient + w * s1.Gradient;
    s.Phi = c * s.Phi + w * s1.Phi;
    s.PhiGradient = c * s.PhiGradient + w * s1.PhiGradient;
    s.RhoCoarse = c * s.RhoCoarse + w * s1.RhoCoarse;
    s.GradientCoarse = c * s.GradientCoarse + w * s1.GradientCoarse;
  }
  if (this->Mapped)
  {
    // F_world(x) = F(A x + B): world gradients are A^T times the field's.
    s.Gradient = TransposeTimes(this->A, s.Gradient);
    s.GradientCoarse = TransposeTimes(this->A, s.GradientCoarse);
    s.Phi *= this->DistanceScale;
    s.PhiGradient = this->DistanceScale * TransposeTimes(this->A, s.PhiGradient);
  }
  return true;
}

bool TargetFrame::HasVelocity() const
{
  return this->Rigid ||
    (this->Rate > 0.0 && this->Fields[0] && this->Fields[1] && this->Fields[0]->SignedDistance &&
      this->Fields[1]->SignedDistance);
}

Vec2 TargetFrame::Velocity(Vec2 x) const
{
  if (this->Rigid)
  {
    const Vec2 d = x - this->Center;
    return this->Linear +
      Vec2{ -this->AngularRate * d.y + this->Dilation * d.x, this->AngularRate * d.x + this->Dilation * d.y };
  }
  if (!this->HasVelocity())
  {
    return {};
  }
  const Vec2 y = this->Mapped ? Vec2{ this->A[0] * x.x + this->A[1] * x.y + this->B.x,
                                  this->A[2] * x.x + this->A[3] * x.y + this->B.y }
                              : x;
  const unsigned want = DriverFieldView::WantPhi | DriverFieldView::WantPhiGradient;
  DriverFieldView::Sample s0, s1;
  if (!this->Fields[0]->SampleAt(y, s0, want) || !this->Fields[1]->SampleAt(y, s1, want))
  {
    return {};
  }
  const double w = this->Weight;
  const double phiRate = this->DistanceScale * (s1.Phi - s0.Phi) * this->Rate;
  const Vec2 g = this->DistanceScale *
    TransposeTimes(this->A, (1.0 - w) * s0.PhiGradient + w * s1.PhiGradient);
  const double g2 = Dot(g, g);
  if (!(g2 >= MinimumDistanceGradient2))
  {
    return {};
  }
  return (-phiRate / g2) * g;
}

bool TargetFrame::HasCoarse() const
{
  return this->Fields[0] && this->Fields[0]->HasCoarse() &&
    (!(this->Weight > 0.0) || !this->Fields[1] || this->Fields[1]->HasCoarse());
}

//------------------------------------------------------------------------------
void TargetFieldProvider::AreaJumps(double, double, std::vector<std::pair<double, double>>& out) const
{
  out.clear();
}

double TargetFieldProvider::RampedArea(double t, double startArea, double rampTime) const
{
  double area = this->AreaAt(t) + (startArea - this->AreaAt(0.0)) * RampResidual(t, rampTime);
  if (rampTime > 0.0)
  {
    std::vector<std::pair<double, double>> jumps;
    this->AreaJumps(std::max(0.0, t - rampTime), t, jumps);
    for (const auto& j : jumps)
    {
      area -= j.second * RampResidual(t - j.first, rampTime);
    }
  }
  return area;
}

//------------------------------------------------------------------------------
KeyframedTargetField::KeyframedTargetField(
  TimeGrid times, Interpolation interpolation, std::size_t budgetBytes)
  : Grid(std::move(times))
  , Mode(interpolation)
  , Budget(budgetBytes)
{
}

void KeyframedTargetField::Bracket(double t, std::size_t& k0, std::size_t& k1, double& weight) const
{
  k0 = this->Grid.Floor(t);
  k1 = k0;
  weight = 0.0;
  if (this->Mode == Interpolation::Hold || k0 + 1 >= this->Grid.Size() ||
    t + TimeTolerance(t) < this->Grid.At(0))
  {
    return;
  }
  k1 = k0 + 1;
  const double t0 = this->Grid.At(k0), t1 = this->Grid.At(k1);
  weight = std::min(1.0, std::max(0.0, (t - t0) / (t1 - t0)));
}

void KeyframedTargetField::FieldRange(double t0, double t1, std::size_t& first, std::size_t& last) const
{
  std::size_t a, b;
  double w;
  this->Bracket(t0, first, b, w);
  this->Bracket(t1, a, last, w);
  last = std::max(last, first);
}

bool KeyframedTargetField::FrameAt(double t, TargetFrame& frame) const
{
  frame = TargetFrame();
  std::size_t k0, k1;
  double w;
  this->Bracket(t, k0, k1, w);
  const auto f0 = this->Fields.find(k0);
  if (f0 == this->Fields.end())
  {
    return false;
  }
  frame.Fields[0] = &f0->second.View;
  if (k1 != k0)
  {
    const auto f1 = this->Fields.find(k1);
    if (f1 == this->Fields.end())
    {
      return false;
    }
    frame.Fields[1] = &f1->second.View;
    frame.Weight = w;
    frame.Rate = 1.0 / (this->Grid.At(k1) - this->Grid.At(k0));
  }
  frame.Area = this->AreaAt(t);
  return true;
}

bool KeyframedTargetField::NeedsField(double t0, double t1, double rampTime, double& time) const
{
  std::size_t first, last;
  this->FieldRange(t0, t1, first, last);
  for (std::size_t k = first; k <= last; ++k)
  {
    if (!this->HasField(k))
    {
      time = this->Grid.At(k);
      return true;
    }
  }
  // The areas of the ramps: at t = 0, and of every jump still ramping.
  std::size_t z0, z1;
  double w;
  this->Bracket(0.0, z0, z1, w);
  const std::size_t from = std::min(z0, this->Grid.Floor(std::max(0.0, t0 - rampTime)));
  const std::size_t to = std::max(z1, last);
  for (std::size_t k = from; k <= to; ++k)
  {
    if (!this->HasArea(k))
    {
      time = this->Grid.At(k);
      return true;
    }
  }
  return false;
}

double KeyframedTargetField::AreaAt(double t) const
{
  std::size_t k0, k1;
  double w;
  this->Bracket(t, k0, k1, w);
  const auto a0 = this->Areas.find(k0);
  const double area0 = a0 == this->Areas.end() ? 0.0 : a0->second;
  if (!(w > 0.0))
  {
    return area0;
  }
  const auto a1 = this->Areas.find(k1);
  return a1 == this->Areas.end() ? area0 : (1.0 - w) * area0 + w * a1->second;
}

void KeyframedTargetField::AreaJumps(
  double t0, double t1, std::vector<std::pair<double, double>>& out) const
{
  out.clear();
  if (this->Mode != Interpolation::Hold || this->Grid.Empty())
  {
    return; // blended areas are continuous
  }
  const std::size_t last = this->Grid.Floor(t1);
  for (std::size_t k = this->Grid.Floor(t0) + 1; k <= last; ++k)
  {
    const auto a = this->Areas.find(k), b = this->Areas.find(k - 1);
    if (a != this->Areas.end() && b != this->Areas.end() && this->Grid.At(k) > t0)
    {
      out.emplace_back(this->Grid.At(k), a->second - b->second);
    }
  }
}

void KeyframedTargetField::Insert(
  std::size_t index, std::shared_ptr<const FieldArrays> field, double keepFrom, double keepTo)
{
  if (!field)
  {
    return;
  }
  this->Areas[index] = field->TargetArea;
  if (!this->HaveGrid)
  {
    this->FirstGrid = field->Grid;
    this->HaveGrid = true;
  }
  Slot& slot = this->Fields[index];
  slot.Arrays = std::move(field);
  slot.View = slot.Arrays->View();

  std::size_t keepFirst, keepLast;
  this->FieldRange(keepFrom, keepTo, keepFirst, keepLast);
  const double middle = 0.5 * (keepFrom + keepTo);
  std::size_t total = 0;
  for (const auto& f : this->Fields)
  {
    total += f.second.Arrays->Bytes();
  }
  while (total > this->Budget)
  {
    auto victim = this->Fields.end();
    double farthest = -1.0;
    for (auto it = this->Fields.begin(); it != this->Fields.end(); ++it)
    {
      const bool kept = it->first == index || (it->first >= keepFirst && it->first <= keepLast);
      const double d = std::abs(this->Grid.At(it->first) - middle);
      if (!kept && d > farthest)
      {
        farthest = d;
        victim = it;
      }
    }
    if (victim == this->Fields.end())
    {
      break; // everything left is needed now
    }
    total -= victim->second.Arrays->Bytes();
    this->Fields.erase(victim);
  }
}

const Grid2D* KeyframedTargetField::ReferenceGrid() const
{
  return this->HaveGrid ? &this->FirstGrid : nullptr;
}

//------------------------------------------------------------------------------
RigidMotionTargetField::RigidMotionTargetField(
  std::shared_ptr<const FieldArrays> reference, double referenceTime, RigidMotionTrack track)
  : Reference(std::move(reference))
  , Motion(std::move(track))
{
  this->View = this->Reference->View();
  this->ReferencePose = this->Motion.At(referenceTime);
}

bool RigidMotionTargetField::FrameAt(double t, TargetFrame& frame) const
{
  frame = TargetFrame();
  const Pose p = this->Motion.At(t);
  const PoseRate r = this->Motion.RateAt(t);
  const Pose& ref = this->ReferencePose;
  const Vec2 c = this->Motion.Center();
  // World point at t -> still target -> world point at the reference pose:
  // y = c + o_r + (s_r / s) R(theta_r - theta) (x - c - o).
  const double k = ref.Scale / p.Scale;
  const double ca = std::cos(ref.Angle - p.Angle), sa = std::sin(ref.Angle - p.Angle);
  frame.Fields[0] = &this->View;
  frame.Mapped = true;
  frame.A[0] = k * ca;
  frame.A[1] = -k * sa;
  frame.A[2] = k * sa;
  frame.A[3] = k * ca;
  const Vec2 q = c + p.Offset;
  frame.B = c + ref.Offset - Vec2{ frame.A[0] * q.x + frame.A[1] * q.y, frame.A[2] * q.x + frame.A[3] * q.y };
  frame.DistanceScale = p.Scale / ref.Scale;
  frame.Area = this->AreaAt(t);
  frame.Rigid = true;
  frame.Center = q;
  frame.Linear = r.Offset;
  frame.AngularRate = r.Angle;
  frame.Dilation = r.Scale / p.Scale;
  return true;
}

double RigidMotionTargetField::AreaAt(double t) const
{
  const double s = this->Motion.At(t).Scale / this->ReferencePose.Scale;
  return this->Reference->TargetArea * s * s;
}

} // namespace bubbleflow
