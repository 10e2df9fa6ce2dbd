/**
 * @file FoamPinch.cxx
 * @brief Pinch-off of foam films (FoamSolver.h step 0), the front tracking of
 * BubbleSolver's step 5 on every film of a network.
 *
 * Films driven along their normals fold where a concave stretch moves
 * outward (a swallowtail: two edges of one film cross and enclose an
 * inverted lobe that the region force would inflate), and tension alone,
 * weak next to the drive by design, does not undo the fold. Here an open
 * film (between junctions) that crosses itself loses the loop between its
 * two crossing edges, which are joined at the crossing point; its junctions
 * and the rest of the film stay. A closed film (a lone bubble) is cut at its
 * crossings as BubbleSolver does (SplitAtSelfCrossings) and keeps its piece
 * of largest positive area. Two films that leave one junction and cross
 * (ZipJunctions) lose the sliver between the junction and their crossing,
 * and the junction moves to the crossing. The areas this changes are
 * restored exactly by the same step's correction.
 */
#include "FoamSolver.h"
#include "LoopChecks.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>

namespace bubbleflow
{

namespace
{
/// Cuts per film per check: a fold crosses itself once or twice; a tangled
/// film (fuzzed input) could cross thousands of times, and each cut costs a
/// crossing search of the film, so the rest waits for the next check.
constexpr int MaxCutsPerFilm = 8;

inline double Orient(Vec2 a, Vec2 b, Vec2 c)
{
  return Cross(b - a, c - a);
}

/// True if segments ab and cd cross at one interior point of both; `t` and
/// `u` receive the crossing's parameters along each.
bool Crossing(Vec2 a, Vec2 b, Vec2 c, Vec2 d, double& t, double& u)
{
  const double o1 = Orient(a, b, c), o2 = Orient(a, b, d);
  const double o3 = Orient(c, d, a), o4 = Orient(c, d, b);
  if (!((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0)) || !((o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0)))
  {
    return false;
  }
  t = o3 / (o3 - o4);
  u = o1 / (o1 - o2);
  return true;
}

/// The first crossing (in edge order) of two non-adjacent edges of the open
/// polyline x: edges i < j (edge k joins x[k] and x[k+1]). Edges are hashed
/// by their bounding boxes into cells of `cell`, so the search is about
/// linear in the film's length.
bool FirstSelfCrossing(const std::vector<Vec2>& x, double cell, std::size_t& ei, std::size_t& ej, double& t, double& u)
{
  const std::size_t edges = x.size() < 2 ? 0 : x.size() - 1;
  if (edges < 3)
  {
    return false;
  }
  double minX = HUGE_VAL, minY = HUGE_VAL;
  for (const Vec2& p : x)
  {
    minX = std::min(minX, p.x);
    minY = std::min(minY, p.y);
  }
  // (cell key, edge) pairs; an edge visits the cells of its bounding box.
  std::vector<std::pair<std::uint64_t, std::size_t>> keys;
  keys.reserve(2 * edges);
  constexpr std::uint64_t Span = 1u << 31;
  for (std::size_t k = 0; k < edges; ++k)
  {
    const Vec2 a = x[k], b = x[k + 1];
    const auto cx0 = static_cast<std::uint64_t>((std::min(a.x, b.x) - minX) / cell);
    const auto cx1 = static_cast<std::uint64_t>((std::max(a.x, b.x) - minX) / cell);
    const auto cy0 = static_cast<std::uint64_t>((std::min(a.y, b.y) - minY) / cell);
    const auto cy1 = static_cast<std::uint64_t>((std::max(a.y, b.y) - minY) / cell);
    if (cx1 - cx0 > 64 || cy1 - cy0 > 64)
    {
      // An edge far longer than the cells (remeshing keeps them short; only
      // degenerate input gets here): the plain quadratic test.
      for (std::size_t i = 0; i < edges; ++i)
      {
        for (std::size_t j = i + 2; j < edges; ++j)
        {
          if (Crossing(x[i], x[i + 1], x[j], x[j + 1], t, u))
          {
            ei = i;
            ej = j;
            return true;
          }
        }
      }
      return false;
    }
    for (std::uint64_t cy = cy0; cy <= cy1; ++cy)
    {
      for (std::uint64_t cx = cx0; cx <= cx1; ++cx)
      {
        keys.push_back({ cy * Span + cx, k });
      }
    }
  }
  std::sort(keys.begin(), keys.end());
  bool found = false;
  for (std::size_t s = 0; s < keys.size();)
  {
    std::size_t e = s;
    while (e < keys.size() && keys[e].first == keys[s].first)
    {
      ++e;
    }
    for (std::size_t p = s; p < e; ++p)
    {
      for (std::size_t q = p + 1; q < e; ++q)
      {
        const std::size_t i = keys[p].second, j = keys[q].second; // i < j: sorted by edge within a cell
        double ti = 0.0, uj = 0.0;
        if (j >= i + 2 && (!found || i < ei || (i == ei && j < ej)) &&
          Crossing(x[i], x[i + 1], x[j], x[j + 1], ti, uj))
        {
          found = true;
          ei = i;
          ej = j;
          t = ti;
          u = uj;
        }
      }
    }
    s = e;
  }
  return found;
}
/// Edges of each film, from a junction, searched for a crossing with
/// another film that ends there.
constexpr std::size_t ZipEdges = 64;

/// True if each of `regions` (the outside skipped) still has a closed
/// boundary of positive area.
bool RegionsClose(const FoamNetwork& net, std::initializer_list<int> regions)
{
  const std::vector<std::vector<std::size_t>> loops = RegionLoopIds(net);
  for (int r : regions)
  {
    if (r >= 0 && (loops[static_cast<std::size_t>(r)].empty() || !(RegionArea(net, r) > 0.0)))
    {
      return false;
    }
  }
  return true;
}

/// Even-odd inside test of p in the closed polygon y.
bool Inside(const std::vector<Vec2>& y, Vec2 p)
{
  bool in = false;
  for (std::size_t a = 0, b = y.size() - 1; a < y.size(); b = a++)
  {
    if ((y[a].y > p.y) != (y[b].y > p.y) && p.x < y[b].x + (p.y - y[b].y) * (y[a].x - y[b].x) / (y[a].y - y[b].y))
    {
      in = !in;
    }
  }
  return in;
}
} // namespace

int FoamSolver::ZipJunctions()
{
  // Two films that leave a junction J and cross at P enclose, between J and
  // P, a sliver of the region between them (the outside in a narrowing gap,
  // or a fold left behind by a junction that lagged): the sliver is cut
  // off and J moves to P, where the two films now meet; the other films at
  // J follow it there.
  FoamNetwork& net = this->Net;
  const double cell = 2.0 * this->EdgeLength;
  std::vector<std::vector<std::pair<std::size_t, bool>>> ends(net.X.size()); // vertex -> (film, starts there)
  for (std::size_t f = 0; f < net.Films.size(); ++f)
  {
    const FoamFilm& film = net.Films[f];
    if (!film.Closed() && film.Points.front() != film.Points.back())
    {
      ends[film.Points.front()].push_back({ f, true });
      ends[film.Points.back()].push_back({ f, false });
    }
  }
  std::vector<char> touched(net.Films.size(), 0);
  int zips = 0;
  std::vector<Vec2> y, loop;
  std::vector<std::size_t> ids;
  for (std::size_t j = 0; j < ends.size(); ++j)
  {
    const auto& e = ends[j];
    bool done = false;
    for (std::size_t a = 0; a < e.size() && !done; ++a)
    {
      for (std::size_t b = a + 1; b < e.size() && !done; ++b)
      {
        const std::size_t fa = e[a].first, fb = e[b].first;
        if (fa == fb || touched[fa] || touched[fb])
        {
          continue;
        }
        // The polyline A_K .. A_1, J, B_1 .. B_K through the junction.
        auto along = [&](std::size_t f, bool start, std::size_t k) {
          const std::vector<std::size_t>& p = net.Films[f].Points;
          return start ? p[k] : p[p.size() - 1 - k];
        };
        const std::size_t ka = std::min(ZipEdges, net.Films[fa].Points.size() - 1);
        const std::size_t kb = std::min(ZipEdges, net.Films[fb].Points.size() - 1);
        ids.clear();
        for (std::size_t k = ka; k >= 1; --k)
        {
          ids.push_back(along(fa, e[a].second, k));
        }
        ids.push_back(j);
        for (std::size_t k = 1; k <= kb; ++k)
        {
          ids.push_back(along(fb, e[b].second, k));
        }
        y.resize(ids.size());
        for (std::size_t k = 0; k < ids.size(); ++k)
        {
          y[k] = net.X[ids[k]];
        }
        std::size_t ei = 0, ej = 0;
        double t = 0.0, u = 0.0;
        if (!FirstSelfCrossing(y, cell, ei, ej, t, u) || ei >= ka || ej < ka)
        {
          continue; // no crossing, or one of a film with itself (pinch-off's)
        }
        const Vec2 p = y[ei] + t * (y[ei + 1] - y[ei]);
        // The sliver J .. P; the other films at J must leave J outside it.
        loop.assign(y.begin() + static_cast<std::ptrdiff_t>(ei + 1), y.begin() + static_cast<std::ptrdiff_t>(ej + 1));
        loop.push_back(p);
        bool othersOutside = true;
        for (const auto& other : e)
        {
          if (other.first != fa && other.first != fb)
          {
            othersOutside = othersOutside && !Inside(loop, net.X[along(other.first, other.second, 1)]);
          }
        }
        if (!othersOutside)
        {
          continue;
        }
        // A keeps its vertices beyond edge ei (counted from its far end), B
        // those beyond edge ej; both start again at J, moved to P.
        const std::size_t dropA = ka - ei - 1; // A's vertices between J and P
        const std::size_t dropB = ej - ka;
        auto cut = [&](std::size_t f, bool start, std::size_t drop) {
          std::vector<std::size_t>& pts = net.Films[f].Points;
          if (start)
          {
            pts.erase(pts.begin() + 1, pts.begin() + 1 + static_cast<std::ptrdiff_t>(drop));
          }
          else
          {
            pts.erase(pts.end() - 1 - static_cast<std::ptrdiff_t>(drop), pts.end() - 1);
          }
        };
        if (net.Films[fa].Points.size() - dropA < 2 || net.Films[fb].Points.size() - dropB < 2)
        {
          continue;
        }
        const FoamFilm keepA = net.Films[fa], keepB = net.Films[fb];
        const Vec2 keepJ = net.X[j];
        cut(fa, e[a].second, dropA);
        cut(fb, e[b].second, dropB);
        net.X[j] = p;
        if (!RegionsClose(net, { keepA.Left, keepA.Right, keepB.Left, keepB.Right }))
        {
          // Films that crossed more than a sliver's worth (they swap sides
          // beyond P): left to the other checks.
          net.Films[fa] = keepA;
          net.Films[fb] = keepB;
          net.X[j] = keepJ;
          continue;
        }
        touched[fa] = touched[fb] = 1;
        this->Orphans = true;
        ++zips;
        done = true;
      }
    }
  }
  this->Zips += zips;
  return zips;
}

int FoamSolver::PinchOffFilms()
{
  FoamNetwork& net = this->Net;
  const double cell = 2.0 * this->EdgeLength;
  int cuts = 0;
  std::vector<Vec2> x, v;
  for (FoamFilm& f : net.Films)
  {
    const std::size_t n = f.Points.size();
    if (f.Closed())
    {
      // A lone bubble: BubbleSolver's pinch-off on its loop, in CCW order.
      x.resize(n - 1);
      v.resize(n - 1);
      for (std::size_t k = 0; k + 1 < n; ++k)
      {
        x[k] = net.X[f.Points[k]];
        v[k] = net.V[f.Points[k]];
      }
      const bool reversed = f.Left == OutsideRegion;
      if (reversed)
      {
        std::reverse(x.begin(), x.end());
        std::reverse(v.begin(), v.end());
      }
      if (!LoopCrossesItselfFast(x))
      {
        continue;
      }
      std::vector<LoopPiece> pieces = SplitAtSelfCrossings(x, v, MaxCutsPerFilm);
      std::size_t best = pieces.size();
      for (std::size_t i = 0; i < pieces.size(); ++i)
      {
        if (pieces[i].Area > 0.0 && pieces[i].X.size() >= 3 &&
          (best == pieces.size() || pieces[i].Area > pieces[best].Area))
        {
          best = i;
        }
      }
      if (best == pieces.size())
      {
        continue;
      }
      LoopPiece& piece = pieces[best];
      if (piece.V.size() != piece.X.size())
      {
        piece.V.assign(piece.X.size(), Vec2{});
      }
      if (reversed)
      {
        std::reverse(piece.X.begin(), piece.X.end());
        std::reverse(piece.V.begin(), piece.V.end());
      }
      f.Points.clear();
      for (std::size_t k = 0; k < piece.X.size(); ++k)
      {
        f.Points.push_back(net.X.size());
        net.X.push_back(piece.X[k]);
        net.V.push_back(piece.V[k]);
      }
      f.Points.push_back(f.Points.front());
      this->Orphans = true;
      ++cuts;
      continue;
    }
    // An open film: cut out the loop between its crossing edges.
    bool changed = false;
    for (int c = 0; c < MaxCutsPerFilm; ++c)
    {
      const std::size_t m = f.Points.size();
      x.resize(m);
      for (std::size_t k = 0; k < m; ++k)
      {
        x[k] = net.X[f.Points[k]];
      }
      std::size_t i = 0, j = 0;
      double t = 0.0, u = 0.0;
      if (!FirstSelfCrossing(x, cell, i, j, t, u))
      {
        break;
      }
      const std::size_t a = f.Points[i], b = f.Points[i + 1], c0 = f.Points[j], d = f.Points[j + 1];
      const Vec2 p = net.X[a] + t * (net.X[b] - net.X[a]);
      // The loop P, x_{i+1} .. x_j: counter-clockwise, it is a lobe of the
      // region on the film's left; clockwise, of the one on its right. A
      // lobe of a bubble into the outside is part of that bubble pinched off
      // (kept: cutting it would drop the bubble's area there, it is
      // BubbleSolver's largest piece); a lobe of the outside is a fold.
      double lobe = 0.0;
      for (std::size_t k = i + 1; k <= j; ++k)
      {
        lobe += Cross(net.X[f.Points[k]] - p, net.X[f.Points[k + 1 <= j ? k + 1 : k]] - p);
      }
      const int lobeRegion = lobe > 0.0 ? f.Left : f.Right;
      if (lobeRegion != OutsideRegion && (f.Left == OutsideRegion || f.Right == OutsideRegion) &&
        std::abs(0.5 * lobe) > 0.5 * RegionArea(net, lobeRegion))
      {
        break; // most of the bubble: not a lobe to cut
      }
      const Vec2 vp = 0.5 * ((net.V[a] + t * (net.V[b] - net.V[a])) + (net.V[c0] + u * (net.V[d] - net.V[c0])));
      std::vector<std::size_t> kept(f.Points.begin(), f.Points.begin() + static_cast<std::ptrdiff_t>(i + 1));
      kept.push_back(net.X.size());
      net.X.push_back(p);
      net.V.push_back(vp);
      kept.insert(kept.end(), f.Points.begin() + static_cast<std::ptrdiff_t>(j + 1), f.Points.end());
      f.Points.swap(kept);
      changed = true;
      ++cuts;
    }
    if (changed)
    {
      this->Orphans = true;
    }
  }
  this->PinchOffs += cuts;
  return cuts;
}

} // namespace bubbleflow
