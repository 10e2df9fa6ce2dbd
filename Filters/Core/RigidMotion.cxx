// BubbleFlow: keyframed rigid motion with uniform scale. See RigidMotion.h.
#include "RigidMotion.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace bubbleflow
{

namespace
{
/// Checks one per-keyframe list: empty, or one finite value per keyframe.
bool CheckList(const char* name, std::size_t count, std::size_t keyframes, std::string& error)
{
  if (count != 0 && count != keyframes)
  {
    std::ostringstream os;
    os << name << " has " << count << " entries but KeyframeTimes has " << keyframes
       << " keyframes; give one per keyframe (or none for the default)";
    error = os.str();
    return false;
  }
  return true;
}

bool CheckFinite(const char* name, std::size_t index, double value, std::string& error)
{
  if (!std::isfinite(value))
  {
    std::ostringstream os;
    os << name << "[" << index << "] is " << value << "; keyframe values must be finite numbers";
    error = os.str();
    return false;
  }
  return true;
}
} // namespace

bool RigidMotionTrack::Set(const std::vector<double>& times, const std::vector<Vec2>& offsets,
  const std::vector<double>& angles, const std::vector<double>& scales, Vec2 center,
  MotionInterpolation interpolation, std::string& error)
{
  const std::size_t n = times.size();
  if (!CheckList("KeyframeOffsets", offsets.size(), n, error) ||
    !CheckList("KeyframeAngles", angles.size(), n, error) ||
    !CheckList("KeyframeScales", scales.size(), n, error))
  {
    return false;
  }
  if (!std::isfinite(center.x) || !std::isfinite(center.y))
  {
    error = "the Center of rotation and scale must be finite";
    return false;
  }
  for (std::size_t k = 0; k < n; ++k)
  {
    if (!CheckFinite("KeyframeTimes", k, times[k], error) ||
      (!offsets.empty() &&
        (!CheckFinite("KeyframeOffsets", k, offsets[k].x, error) ||
          !CheckFinite("KeyframeOffsets", k, offsets[k].y, error))) ||
      (!angles.empty() && !CheckFinite("KeyframeAngles", k, angles[k], error)) ||
      (!scales.empty() && !CheckFinite("KeyframeScales", k, scales[k], error)))
    {
      return false;
    }
    if (k > 0 && !(times[k] > times[k - 1]))
    {
      std::ostringstream os;
      os << "KeyframeTimes must increase strictly: KeyframeTimes[" << k << "] = " << times[k]
         << " follows " << times[k - 1] << "; sort the keyframes by time";
      error = os.str();
      return false;
    }
    if (!scales.empty() && !(scales[k] > 0.0))
    {
      std::ostringstream os;
      os << "KeyframeScales[" << k << "] is " << scales[k] << "; scales must be positive";
      error = os.str();
      return false;
    }
  }
  this->KeyTimes = times;
  for (int c = 0; c < 4; ++c)
  {
    this->Channels[c].Values.assign(n, c == 3 ? 1.0 : 0.0);
  }
  for (std::size_t k = 0; k < n; ++k)
  {
    if (!offsets.empty())
    {
      this->Channels[0].Values[k] = offsets[k].x;
      this->Channels[1].Values[k] = offsets[k].y;
    }
    if (!angles.empty())
    {
      this->Channels[2].Values[k] = angles[k];
    }
    if (!scales.empty())
    {
      this->Channels[3].Values[k] = scales[k];
    }
  }
  for (Channel& c : this->Channels)
  {
    ComputeSlopes(this->KeyTimes, c);
  }
  this->CenterPoint = center;
  this->Mode = interpolation;
  return true;
}

void RigidMotionTrack::ComputeSlopes(const std::vector<double>& times, Channel& c)
{
  const std::size_t n = times.size();
  c.Slopes.assign(n, 0.0); // zero at both ends: the holds join with C1
  for (std::size_t k = 1; k + 1 < n; ++k)
  {
    const double h0 = times[k] - times[k - 1];
    const double h1 = times[k + 1] - times[k];
    const double d0 = (c.Values[k] - c.Values[k - 1]) / h0;
    const double d1 = (c.Values[k + 1] - c.Values[k]) / h1;
    if (d0 * d1 > 0.0)
    {
      // Weighted harmonic mean of the secants (Fritsch-Butland weights): keeps
      // each segment monotone, so the spline never overshoots a keyframe.
      const double w0 = 2.0 * h1 + h0;
      const double w1 = h1 + 2.0 * h0;
      c.Slopes[k] = (w0 + w1) / (w0 / d0 + w1 / d1);
    }
  }
}

void RigidMotionTrack::Evaluate(double t, double* values, double* rates) const
{
  const std::size_t n = this->KeyTimes.size();
  const double identity[4] = { 0.0, 0.0, 0.0, 1.0 };
  if (n == 0 || !(t > this->KeyTimes.front()) || t >= this->KeyTimes.back())
  {
    // No keyframe, before the first, after the last (or NaN): the pose holds.
    const bool last = n > 0 && t >= this->KeyTimes.back();
    for (int c = 0; c < 4; ++c)
    {
      values[c] = n == 0 ? identity[c] : this->Channels[c].Values[last ? n - 1 : 0];
      rates[c] = 0.0;
    }
    return;
  }
  const std::size_t k =
    static_cast<std::size_t>(std::upper_bound(this->KeyTimes.begin(), this->KeyTimes.end(), t) -
      this->KeyTimes.begin()) - 1;
  const double h = this->KeyTimes[k + 1] - this->KeyTimes[k];
  const double s = (t - this->KeyTimes[k]) / h;
  for (int c = 0; c < 4; ++c)
  {
    const Channel& ch = this->Channels[c];
    const double v0 = ch.Values[k], v1 = ch.Values[k + 1];
    if (this->Mode == MotionInterpolation::Linear)
    {
      values[c] = v0 + s * (v1 - v0);
      rates[c] = (v1 - v0) / h;
      continue;
    }
    // Cubic Hermite basis on [0, 1] and its derivative.
    const double m0 = ch.Slopes[k] * h, m1 = ch.Slopes[k + 1] * h;
    const double s2 = s * s, s3 = s2 * s;
    values[c] = (2.0 * s3 - 3.0 * s2 + 1.0) * v0 + (s3 - 2.0 * s2 + s) * m0 +
      (-2.0 * s3 + 3.0 * s2) * v1 + (s3 - s2) * m1;
    rates[c] = ((6.0 * s2 - 6.0 * s) * v0 + (3.0 * s2 - 4.0 * s + 1.0) * m0 +
                 (6.0 * s - 6.0 * s2) * v1 + (3.0 * s2 - 2.0 * s) * m1) /
      h;
  }
}

Pose RigidMotionTrack::At(double t) const
{
  double v[4], r[4];
  this->Evaluate(t, v, r);
  return { { v[0], v[1] }, v[2], v[3] };
}

PoseRate RigidMotionTrack::RateAt(double t) const
{
  double v[4], r[4];
  this->Evaluate(t, v, r);
  return { { r[0], r[1] }, r[2], r[3] };
}

Vec2 RigidMotionTrack::Apply(const Pose& p, Vec2 y) const
{
  const double c = std::cos(p.Angle), s = std::sin(p.Angle);
  const Vec2 d = y - this->CenterPoint;
  return this->CenterPoint + p.Offset + p.Scale * Vec2{ c * d.x - s * d.y, s * d.x + c * d.y };
}

Vec2 RigidMotionTrack::Invert(const Pose& p, Vec2 x) const
{
  const double c = std::cos(p.Angle), s = std::sin(p.Angle);
  const Vec2 d = (1.0 / p.Scale) * (x - this->CenterPoint - p.Offset);
  return this->CenterPoint + Vec2{ c * d.x + s * d.y, -s * d.x + c * d.y };
}

Vec2 RigidMotionTrack::VelocityAt(double t, Vec2 x) const
{
  const Pose p = this->At(t);
  const PoseRate r = this->RateAt(t);
  const Vec2 d = x - (this->CenterPoint + p.Offset);
  const double dilation = r.Scale / p.Scale;
  return r.Offset + Vec2{ -r.Angle * d.y + dilation * d.x, r.Angle * d.x + dilation * d.y };
}

std::vector<Vec2> RigidMotionTrack::Offsets() const
{
  std::vector<Vec2> out(this->KeyTimes.size());
  for (std::size_t k = 0; k < out.size(); ++k)
  {
    out[k] = { this->Channels[0].Values[k], this->Channels[1].Values[k] };
  }
  return out;
}

} // namespace bubbleflow
