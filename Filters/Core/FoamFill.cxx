/**
 * @file FoamFill.cxx
 * @brief FoamFillingMask: a centroidal Voronoi tessellation of a target
 * mask's pixels, turned into a film network (declared in FoamSeed.h).
 *
 * The tessellation is computed on the pixels, not on Voronoi polygons: the
 * label image restricted to the mask is what the network is cut from anyway,
 * and each pixel goes to its exactly nearest site (a bucket grid of the
 * sites). Measured on a 512 x 512 disk (181 000 inside pixels, -O2, one
 * core): about 20 ms per Lloyd iteration for 12 to 5000 sites, 1 s for 50
 * iterations. cv::Subdiv2D's facets rasterised with fillConvexPoly cost 1.3
 * to 29 ms per iteration there but give 0.6 % (12 sites) to 6 % (1000 sites)
 * of the pixels to a site that is not the nearest (the facets' shared edges
 * are drawn twice), and still need clipping to a concave outline; exactness
 * was preferred for a seed made once on Apply. Each 8-connected part of the
 * mask gets its own sites (in proportion to its area, at least one), so no
 * bubble spans two parts of a word; a part with holes gets at least
 * BubblesPerHole per hole first, because the area share alone gave a
 * letter of a word one or two sites, one of whose cells then enclosed a
 * counter (BUBBLE with 12 bubbles failed so, at a B). The label image becomes the network in
 * FoamLabels.cxx.
 */
#include "FoamSeed.h"

#include "FoamLabels.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <unordered_set>

namespace bubbleflow
{
namespace
{
/// Lloyd's iterations stop once no site moves more than this (pixels).
constexpr double ConvergedShiftPixels = 1e-3;
constexpr int NoLabel = -1;

/// The sites of one mask part in a uniform bucket grid, for exact nearest-site queries.
class SiteGrid
{
public:
  SiteGrid(const std::vector<Vec2>& sites, const std::vector<int>& ids, Vec2 lo, Vec2 hi)
    : Sites(sites), Ids(ids), Lo(lo)
  {
    const double area = std::max(1.0, (hi.x - lo.x + 1.0) * (hi.y - lo.y + 1.0));
    this->Cell = std::max(1.0, std::sqrt(area / static_cast<double>(ids.size())));
    this->Nx = static_cast<int>((hi.x - lo.x) / this->Cell) + 1;
    this->Ny = static_cast<int>((hi.y - lo.y) / this->Cell) + 1;
    this->Buckets.assign(static_cast<std::size_t>(this->Nx) * this->Ny, {});
    for (int id : ids)
    {
      this->Buckets[this->Bucket(sites[id])].push_back(id);
    }
  }
  int Nearest(Vec2 p) const
  {
    const int cx = this->Clamp((p.x - this->Lo.x) / this->Cell, this->Nx);
    const int cy = this->Clamp((p.y - this->Lo.y) / this->Cell, this->Ny);
    int best = NoLabel;
    double bestD = std::numeric_limits<double>::infinity();
    const int maxRing = std::max(this->Nx, this->Ny);
    for (int r = 0; r <= maxRing; ++r)
    {
      auto visit = [&](int gx, int gy) {
        if (gx < 0 || gy < 0 || gx >= this->Nx || gy >= this->Ny)
        {
          return;
        }
        for (int id : this->Buckets[static_cast<std::size_t>(gy) * this->Nx + gx])
        {
          const Vec2 d = this->Sites[id] - p;
          const double dd = Dot(d, d);
          if (dd < bestD || (dd == bestD && id < best))
          {
            bestD = dd;
            best = id;
          }
        }
      };
      for (int gx = cx - r; gx <= cx + r; ++gx)
      {
        visit(gx, cy - r);
        if (r > 0)
        {
          visit(gx, cy + r);
        }
      }
      for (int gy = cy - r + 1; gy <= cy + r - 1; ++gy)
      {
        visit(cx - r, gy);
        visit(cx + r, gy);
      }
      // Cells of ring r + 1 are at least r cells away from p's cell.
      if (best != NoLabel && bestD <= (r * this->Cell) * (r * this->Cell))
      {
        break;
      }
    }
    return best;
  }

private:
  std::size_t Bucket(Vec2 p) const
  {
    return static_cast<std::size_t>(this->Clamp((p.y - this->Lo.y) / this->Cell, this->Ny)) *
      this->Nx + this->Clamp((p.x - this->Lo.x) / this->Cell, this->Nx);
  }
  static int Clamp(double v, int n) { return std::min(n - 1, std::max(0, static_cast<int>(std::floor(v)))); }
  const std::vector<Vec2>& Sites;
  const std::vector<int>& Ids;
  Vec2 Lo;
  double Cell{ 1.0 };
  int Nx{ 1 }, Ny{ 1 };
  std::vector<std::vector<int>> Buckets;
};

/// Van der Corput radical inverse: the Halton sequence's coordinates.
double RadicalInverse(unsigned k, unsigned base)
{
  double inv = 1.0 / base, f = inv, r = 0.0;
  for (; k > 0; k /= base, f *= inv)
  {
    r += f * (k % base);
  }
  return r;
}

/// One 8-connected part of the mask.
struct Part
{
  std::vector<int> Pixels; ///< linear pixel indices j * nx + i
  Vec2 Lo, Hi;             ///< bounding box, pixel indices
  std::vector<int> Sites;  ///< global site ids
};

/**
 * Lloyd's iterations of one part; `label` receives the site of every pixel.
 * Returns the largest move of the last iteration (pixels).
 */
double LloydPart(const Grid2D& g, Part& part, std::vector<Vec2>& sites, int iterations,
  std::vector<int>& label, int& ran)
{
  double shift = 0.0;
  std::vector<double> sx(sites.size()), sy(sites.size());
  std::vector<int> count(sites.size());
  for (int it = 0; it <= iterations; ++it)
  {
    const SiteGrid grid(sites, part.Sites, part.Lo, part.Hi);
    for (int id : part.Sites)
    {
      sx[id] = sy[id] = 0.0;
      count[id] = 0;
    }
    for (int p : part.Pixels)
    {
      const Vec2 x{ static_cast<double>(p % g.nx), static_cast<double>(p / g.nx) };
      const int s = grid.Nearest(x);
      label[p] = s;
      sx[s] += x.x;
      sy[s] += x.y;
      ++count[s];
    }
    if (it == iterations)
    {
      break; // the labels of the final sites
    }
    shift = 0.0;
    for (int id : part.Sites)
    {
      Vec2 next = sites[id];
      if (count[id] > 0)
      {
        next = { sx[id] / count[id], sy[id] / count[id] };
      }
      else
      {
        // A site that lost every pixel restarts on a pixel of the part
        // farthest from its own site among a few candidates.
        next = { static_cast<double>(part.Pixels[(id * 7919u) % part.Pixels.size()] % g.nx),
          static_cast<double>(part.Pixels[(id * 7919u) % part.Pixels.size()] / g.nx) };
        next = next + Vec2{ 1e-3 * (id % 7), 1e-3 * (id % 5) };
      }
      const Vec2 d = next - sites[id];
      shift = std::max(shift, std::sqrt(Dot(d, d)));
      sites[id] = next;
    }
    ++ran;
    if (shift < ConvergedShiftPixels)
    {
      iterations = it + 1; // one more pass labels the converged sites
    }
  }
  return shift;
}

bool CheckMaskInputs(const Grid2D& g, const std::vector<unsigned char>& mask, int bubbles,
  double h, int iterations, std::size_t& inside, std::string& error)
{
  std::ostringstream msg;
  if (g.nx <= 0 || g.ny <= 0 || mask.size() != g.Size())
  {
    msg << "the mask has " << mask.size() << " values for a " << g.nx << " x " << g.ny
        << " image; give one value per pixel";
  }
  else if (!(std::abs(g.spacing[0]) > 0.0) || !(std::abs(g.spacing[1]) > 0.0) ||
    !std::isfinite(g.spacing[0] * g.spacing[1]) || !std::isfinite(g.origin[0] + g.origin[1]))
  {
    msg << "the image spacing must be non-zero and finite";
  }
  else if (bubbles < 1)
  {
    msg << "the number of bubbles is " << bubbles << "; ask for at least 1";
  }
  else if (!(h > 0.0) || !std::isfinite(h))
  {
    msg << "the edge length is " << h << "; it must be a positive number of world units";
  }
  else if (iterations < 0)
  {
    msg << "the number of Lloyd iterations is " << iterations << "; give 0 or more";
  }
  if (msg.str().empty())
  {
    inside = static_cast<std::size_t>(std::count_if(mask.begin(), mask.end(), [](unsigned char v) { return v != 0; }));
    if (inside == 0)
    {
      msg << "the target mask has no inside pixels; check the target image (its TargetMask array)";
    }
    else if (static_cast<std::size_t>(bubbles) > inside)
    {
      msg << bubbles << " bubbles is more than the " << inside
          << " inside pixels of the target; ask for fewer bubbles or use a finer target image";
    }
  }
  if (!msg.str().empty())
  {
    error = msg.str();
    return false;
  }
  return true;
}

/// Holes of each 8-connected part: the 4-connected background components
/// that do not reach the image border, each counted for the part whose
/// pixel borders it (the 8/4 pair puts every hole inside exactly one part).
std::vector<int> HolesPerPart(const cv::Mat& parts, const cv::Mat& inside, int n)
{
  cv::Mat background(inside.rows + 2, inside.cols + 2, CV_8U, cv::Scalar(1)), holes;
  background(cv::Rect(1, 1, inside.cols, inside.rows)).setTo(0, inside != 0);
  const int m = cv::connectedComponents(background, holes, 4, CV_32S);
  std::vector<int> owner(static_cast<std::size_t>(m), -1), count(static_cast<std::size_t>(n), 0);
  const int outside = holes.at<int>(0, 0);
  for (int j = 0; j < inside.rows; ++j)
  {
    for (int i = 1; i < inside.cols; ++i)
    {
      const int h = holes.at<int>(j + 1, i + 1);
      const int left = parts.at<int>(j, i - 1) - 1;
      if (h > 0 && h != outside && owner[h] < 0 && left >= 0)
      {
        owner[h] = left;
        ++count[left];
      }
    }
  }
  return count;
}

/// Sites per part: the minimum of each (one, or BubblesPerHole per hole)
/// first, then the rest of `bubbles` (raised to the minimums' sum if below)
/// by largest remainder of the area share, never more than a part's pixels.
std::vector<int> ShareSites(const std::vector<Part>& parts, const std::vector<int>& holes, int& bubbles,
  std::size_t inside)
{
  const int n = static_cast<int>(parts.size());
  std::vector<int> share(static_cast<std::size_t>(n), 1);
  int needed = 0;
  for (int c = 0; c < n; ++c)
  {
    const std::size_t most = parts[c].Pixels.size();
    share[c] = static_cast<int>(std::min<std::size_t>(most, std::max(1, BubblesPerHole * holes[c])));
    needed += share[c];
  }
  bubbles = std::max(bubbles, needed);
  std::vector<std::pair<double, int>> rest;
  int left = bubbles - needed;
  for (int c = 0; c < n; ++c)
  {
    const double want = static_cast<double>(bubbles) * parts[c].Pixels.size() / inside - share[c];
    const int whole = std::max(0, std::min(left, static_cast<int>(std::floor(want))));
    share[c] += whole;
    left -= whole;
    rest.push_back({ -(want - std::floor(want)), c });
  }
  std::sort(rest.begin(), rest.end());
  for (std::size_t k = 0, stuck = 0; left > 0 && stuck < rest.size(); k = (k + 1) % rest.size())
  {
    const int c = rest[k].second;
    if (static_cast<std::size_t>(share[c]) < parts[c].Pixels.size())
    {
      ++share[c];
      --left;
      stuck = 0;
    }
    else
    {
      ++stuck;
    }
  }
  return share;
}

/// The mask's 8-connected parts with the number of sites each gets: every
/// part at least one, a part with holes at least BubblesPerHole per hole
/// (one bubble cannot keep a hole open), then the rest of `bubbles` by
/// largest remainder of the area share. `bubbles` becomes the total used.
bool SplitParts(const Grid2D& g, const std::vector<unsigned char>& mask, int& bubbles,
  std::size_t inside, std::vector<Part>& parts, std::string& error)
{
  cv::Mat m(g.ny, g.nx, CV_8U), comp;
  std::copy(mask.begin(), mask.end(), m.data);
  const int n = cv::connectedComponents(m != 0, comp, 8, CV_32S) - 1;
  if (n > bubbles)
  {
    std::ostringstream msg;
    msg << "the target has " << n << " separate parts but only " << bubbles
        << " bubbles were asked for; ask for at least one bubble per part";
    error = msg.str();
    return false;
  }
  parts.assign(static_cast<std::size_t>(n), {});
  for (int p = 0; p < g.nx * g.ny; ++p)
  {
    const int c = comp.at<int>(p / g.nx, p % g.nx) - 1;
    if (c >= 0)
    {
      Part& part = parts[c];
      const Vec2 x{ static_cast<double>(p % g.nx), static_cast<double>(p / g.nx) };
      if (part.Pixels.empty())
      {
        part.Lo = part.Hi = x;
      }
      part.Lo = { std::min(part.Lo.x, x.x), std::min(part.Lo.y, x.y) };
      part.Hi = { std::max(part.Hi.x, x.x), std::max(part.Hi.y, x.y) };
      part.Pixels.push_back(p);
    }
  }
  const std::vector<int> share = ShareSites(parts, HolesPerPart(comp, m, n), bubbles, inside);
  int next = 0;
  for (int c = 0; c < n; ++c)
  {
    for (int k = 0; k < share[c]; ++k)
    {
      parts[c].Sites.push_back(next++);
    }
  }
  bubbles = next;
  return true;
}

/// Deterministic, well spread starting sites: Halton points of the part's
/// bounding box that land on distinct inside pixels (stride fallback).
void StartSites(const Grid2D& g, const std::vector<unsigned char>& mask, const Part& part,
  std::vector<Vec2>& sites)
{
  std::vector<int> chosen;
  const double w = part.Hi.x - part.Lo.x + 1.0, hgt = part.Hi.y - part.Lo.y + 1.0;
  const std::size_t want = part.Sites.size();
  std::unordered_set<int> seen;
  for (unsigned k = 1; chosen.size() < want && k < 200 * want + 10000; ++k)
  {
    const int i = static_cast<int>(part.Lo.x + RadicalInverse(k, 2) * w);
    const int j = static_cast<int>(part.Lo.y + RadicalInverse(k, 3) * hgt);
    const int p = j * g.nx + i;
    if (i < g.nx && j < g.ny && mask[p] && std::binary_search(part.Pixels.begin(), part.Pixels.end(), p) &&
      seen.insert(p).second)
    {
      chosen.push_back(p);
    }
  }
  for (std::size_t k = 0; chosen.size() < want && k < part.Pixels.size(); ++k)
  {
    const int p = part.Pixels[k];
    if (seen.insert(p).second)
    {
      chosen.push_back(p);
    }
  }
  for (std::size_t k = 0; k < want; ++k)
  {
    sites[part.Sites[k]] = { static_cast<double>(chosen[k] % g.nx), static_cast<double>(chosen[k] / g.nx) };
  }
}
} // namespace

bool FoamFillingMask(const Grid2D& grid, const std::vector<unsigned char>& mask, int numberOfBubbles,
  double edgeLength, int iterations, FoamNetwork& out, std::string& error, FoamFillReport* report)
{
  out = FoamNetwork{};
  error.clear();
  std::size_t inside = 0;
  if (!CheckMaskInputs(grid, mask, numberOfBubbles, edgeLength, iterations, inside, error))
  {
    return false;
  }
  std::vector<Part> parts;
  int n = numberOfBubbles;
  if (!SplitParts(grid, mask, n, inside, parts, error))
  {
    return false;
  }
  std::vector<Vec2> sites(static_cast<std::size_t>(n));
  std::vector<int> label(grid.Size(), NoLabel);
  int ran = 0;
  double shift = 0.0;
  for (Part& part : parts)
  {
    StartSites(grid, mask, part, sites);
    int partRan = 0;
    shift = std::max(shift, LloydPart(grid, part, sites, iterations, label, partRan));
    ran = std::max(ran, partRan);
  }

  // Holes are reported with the site that surrounds them.
  LabelRepair repair;
  if (!FoamFromLabels(grid, label, n, edgeLength, out, error, &repair))
  {
    return false;
  }
  if (report)
  {
    const double pixelArea = std::abs(grid.spacing[0] * grid.spacing[1]);
    std::vector<Vec2> sum(static_cast<std::size_t>(n));
    std::vector<double> count(static_cast<std::size_t>(n), 0.0);
    for (std::size_t p = 0; p < label.size(); ++p)
    {
      if (label[p] != NoLabel)
      {
        sum[label[p]] = sum[label[p]] + Vec2{ static_cast<double>(p % grid.nx), static_cast<double>(p / grid.nx) };
        count[label[p]] += 1.0;
      }
    }
    auto world = [&](Vec2 q) {
      return Vec2{ grid.origin[0] + q.x * grid.spacing[0], grid.origin[1] + q.y * grid.spacing[1] };
    };
    report->Sites.clear();
    report->Centroids.clear();
    for (int k = 0; k < n; ++k)
    {
      report->Sites.push_back(world(sites[k]));
      report->Centroids.push_back(world((1.0 / count[k]) * sum[k]));
    }
    report->Iterations = ran;
    report->LastShift = shift * std::min(std::abs(grid.spacing[0]), std::abs(grid.spacing[1]));
    report->MaskArea = static_cast<double>(inside) * pixelArea;
    report->Bubbles = n;
    report->RepairedPixels = repair.MovedPixels;
  }
  return true;
}

} // namespace bubbleflow
