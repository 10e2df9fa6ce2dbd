// BubbleFlow: starting spheres in a 3D target mask. See SeedPlacement3D.h.
#include "SeedPlacement3D.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace bubbleflow
{

namespace
{
constexpr double kPi = 3.14159265358979323846;

struct Part
{
  std::size_t Voxels{ 0 };
  std::size_t Deepest{ 0 };
};

/// 26-connected parts of the mask by a breadth-first flood (an explicit
/// queue: a recursive fill would overflow the stack on a large part).
std::vector<Part> FloodParts(const Grid3D& g, const std::uint8_t* mask, const float* phi)
{
  const std::size_t n = g.Size();
  const std::size_t nx = static_cast<std::size_t>(g.nx), nxy = nx * static_cast<std::size_t>(g.ny);
  std::vector<std::uint8_t> seen(n, 0);
  std::vector<std::size_t> queue;
  std::vector<Part> parts;
  for (std::size_t start = 0; start < n; ++start)
  {
    if (!mask[start] || seen[start])
    {
      continue;
    }
    Part part;
    part.Deepest = start;
    queue.clear();
    queue.push_back(start);
    seen[start] = 1;
    for (std::size_t head = 0; head < queue.size(); ++head)
    {
      const std::size_t v = queue[head];
      ++part.Voxels;
      part.Deepest = phi[v] < phi[part.Deepest] || (phi[v] == phi[part.Deepest] && v < part.Deepest)
        ? v
        : part.Deepest;
      const int i = static_cast<int>(v % nx), j = static_cast<int>((v / nx) % g.ny),
                k = static_cast<int>(v / nxy);
      for (int dk = -1; dk <= 1; ++dk)
      {
        for (int dj = -1; dj <= 1; ++dj)
        {
          for (int di = -1; di <= 1; ++di)
          {
            const int a = i + di, b = j + dj, c = k + dk;
            if (a < 0 || b < 0 || c < 0 || a >= g.nx || b >= g.ny || c >= g.nz)
            {
              continue;
            }
            const std::size_t w = (static_cast<std::size_t>(c) * g.ny + b) * nx + a;
            if (mask[w] && !seen[w])
            {
              seen[w] = 1;
              queue.push_back(w);
            }
          }
        }
      }
    }
    parts.push_back(part);
  }
  return parts;
}
} // namespace

bool PlaceSpheres(const Grid3D& grid, const std::uint8_t* mask, const float* signedDistance,
  const SphereSeedOptions& options, SphereSeeds& out, std::string& error)
{
  out = SphereSeeds();
  if (grid.Size() == 0 || !mask || !signedDistance)
  {
    error = "the target volume is empty";
    return false;
  }
  std::vector<Part> parts = FloodParts(grid, mask, signedDistance);
  out.Components = parts.size();
  if (parts.empty())
  {
    error = "the target mask has no inside voxels; check the mask array and its threshold";
    return false;
  }
  std::size_t total = 0, largest = 0;
  for (std::size_t p = 0; p < parts.size(); ++p)
  {
    total += parts[p].Voxels;
    largest = parts[p].Voxels > parts[largest].Voxels ? p : largest;
  }
  std::vector<Part> chosen;
  if (options.OnePerComponent)
  {
    const double speck = options.SpeckFraction * static_cast<double>(parts[largest].Voxels);
    for (const Part& p : parts)
    {
      if (static_cast<double>(p.Voxels) >= speck)
      {
        chosen.push_back(p);
      }
      else
      {
        ++out.Specks;
      }
    }
  }
  else
  {
    chosen.push_back(parts[largest]);
    chosen.back().Voxels = total; // the whole target's volume
  }
  const std::size_t nx = static_cast<std::size_t>(grid.nx), nxy = nx * static_cast<std::size_t>(grid.ny);
  for (const Part& p : chosen)
  {
    SphereSeed s;
    const std::size_t v = p.Deepest;
    s.Center = { grid.origin[0] + static_cast<double>(v % nx) * grid.spacing[0],
      grid.origin[1] + static_cast<double>((v / nx) % static_cast<std::size_t>(grid.ny)) * grid.spacing[1],
      grid.origin[2] + static_cast<double>(v / nxy) * grid.spacing[2] };
    s.Depth = -static_cast<double>(signedDistance[v]);
    s.Voxels = p.Voxels;
    s.TargetVolume = static_cast<double>(p.Voxels) * grid.VoxelVolume();
    const double equivalent = std::cbrt(3.0 * s.TargetVolume / (4.0 * kPi));
    s.Radius = std::min(options.DepthFraction * s.Depth, equivalent);
    if (!(s.Radius > 0.0) || !std::isfinite(s.Radius))
    {
      error = "a part of the target has no room inside (it is thinner than a voxel); use a finer "
              "volume";
      out.Seeds.clear();
      return false;
    }
    out.Seeds.push_back(s);
  }
  std::sort(out.Seeds.begin(), out.Seeds.end(), [](const SphereSeed& a, const SphereSeed& b) {
    if (a.Center.x != b.Center.x)
    {
      return a.Center.x < b.Center.x;
    }
    return a.Center.y != b.Center.y ? a.Center.y < b.Center.y : a.Center.z < b.Center.z;
  });
  return true;
}

} // namespace bubbleflow
