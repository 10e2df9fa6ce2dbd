// BubbleFlow: 3D driver fields at a grid of times. See KeyframedSurfaceDrive.h.
#include "KeyframedSurfaceDrive.h"

#include <algorithm>
#include <cmath>

namespace bubbleflow
{
namespace
{
double Smoothstep(double s)
{
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}
} // namespace

KeyframedSurfaceDrive::KeyframedSurfaceDrive(TimeGrid times, bool linear, double regionWidth, bool followVolume)
  : Grid(std::move(times))
  , Linear(linear)
  , Width(regionWidth)
  , Follow(followVolume)
{
}

bool KeyframedSurfaceDrive::Insert(
  std::size_t index, std::shared_ptr<const FieldArrays3D> field, double time, std::string& error)
{
  if (!this->Fields.empty())
  {
    const Grid3D& a = this->Fields.begin()->second.Arrays->Grid;
    const Grid3D& b = field->Grid;
    bool same = a.nx == b.nx && a.ny == b.ny && a.nz == b.nz;
    for (int c = 0; c < 3; ++c)
    {
      same = same && a.origin[c] == b.origin[c] && a.spacing[c] == b.spacing[c];
    }
    if (!same)
    {
      error = "the 3D target at time " + std::to_string(time) + " is a volume of " + std::to_string(b.nx) +
        " x " + std::to_string(b.ny) + " x " + std::to_string(b.nz) + " points (spacing " +
        std::to_string(b.spacing[0]) + "), the first one " + std::to_string(a.nx) + " x " +
        std::to_string(a.ny) + " x " + std::to_string(a.nz) + " (spacing " + std::to_string(a.spacing[0]) +
        "); every volume of a 3D target series must have the same size, origin and spacing (pad or "
        "resample them to one lattice)";
      return false;
    }
  }
  Slot slot;
  slot.Arrays = std::move(field);
  if (!slot.Drive.SetField(slot.Arrays->Grid, slot.Arrays->SignedDistance.empty() ? nullptr
                                                                                   : slot.Arrays->SignedDistance.data(),
        this->Width, error))
  {
    return false;
  }
  this->Fields[index] = std::move(slot);
  return true;
}

void KeyframedSurfaceDrive::Bracket(double t, std::size_t& k0, std::size_t& k1, double& w) const
{
  k0 = this->Grid.Floor(t);
  k1 = k0;
  w = 0.0;
  if (this->Linear && k0 + 1 < this->Grid.Size())
  {
    const double t0 = this->Grid.At(k0), t1 = this->Grid.At(k0 + 1);
    if (t > t0 && t1 > t0)
    {
      k1 = k0 + 1;
      w = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
    }
  }
}

bool KeyframedSurfaceDrive::NeedsField(double t0, double t1, double rampTime, double& time) const
{
  if (this->Grid.Empty())
  {
    return false;
  }
  // The ramps look back rampTime: the volumes of keyframes from there on.
  std::size_t first = this->Grid.Floor(std::max(this->Grid.At(0), t0 - std::max(0.0, rampTime)));
  std::size_t a0, a1, b0, b1;
  double w;
  this->Bracket(t1, b0, b1, w);
  this->Bracket(t0, a0, a1, w);
  first = std::min(first, a0);
  const std::size_t last = std::max(b1, b0);
  for (std::size_t k = first; k <= last; ++k)
  {
    if (!this->HasField(k))
    {
      time = this->Grid.At(k);
      return true;
    }
  }
  return false;
}

double KeyframedSurfaceDrive::KeyVolume(std::size_t k) const
{
  auto it = this->Fields.find(k);
  return it == this->Fields.end() ? 0.0 : it->second.Arrays->TargetVolume;
}

double KeyframedSurfaceDrive::VolumeAt(double t) const
{
  std::size_t k0, k1;
  double w;
  this->Bracket(t, k0, k1, w);
  return (1.0 - w) * this->KeyVolume(k0) + w * this->KeyVolume(k1);
}

double KeyframedSurfaceDrive::RampedTargetVolume(double t, double startVolume, double rampTime) const
{
  const double T = rampTime;
  auto fade = [T](double s) { return T > 0.0 ? 1.0 - Smoothstep(s / T) : 0.0; };
  double v = this->VolumeAt(t) + (startVolume - this->VolumeAt(0.0)) * fade(t);
  if (!this->Linear)
  {
    // Every jump of a held volume is reached over its own ramp.
    for (std::size_t k = 1; k < this->Grid.Size() && this->Grid.At(k) <= t; ++k)
    {
      const double jump = this->KeyVolume(k) - this->KeyVolume(k - 1);
      v -= jump * fade(t - this->Grid.At(k));
    }
  }
  return v;
}

void KeyframedSurfaceDrive::Acceleration(const Vec3* x, const Vec3* n, std::size_t count, double t, Vec3* out) const
{
  std::size_t k0, k1;
  double w;
  this->Bracket(t, k0, k1, w);
  auto a = this->Fields.find(k0), b = this->Fields.find(k1);
  const double W = this->Width;
  for (std::size_t i = 0; i < count; ++i)
  {
    out[i] = {};
    double phi0 = 0.0, phi1 = 0.0;
    if (a == this->Fields.end() || !a->second.Drive.Sample(x[i], phi0))
    {
      continue;
    }
    if (w > 0.0 && (b == this->Fields.end() || !b->second.Drive.Sample(x[i], phi1)))
    {
      continue;
    }
    const double u = ((1.0 - w) * phi0 + w * phi1) / W;
    out[i] = (-W * u / std::sqrt(1.0 + u * u)) * n[i];
  }
}

} // namespace bubbleflow
