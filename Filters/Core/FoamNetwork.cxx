/**
 * @file FoamNetwork.cxx
 * @brief Areas, junction degrees, validation and loop conversions of a foam
 * network (FoamNetwork.h). VTK-free.
 */
#include "FoamNetwork.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <utility>

namespace bubbleflow
{

namespace
{
inline bool Finite(Vec2 a)
{
  return std::isfinite(a.x) && std::isfinite(a.y);
}

/// Twice the signed area swept by a film relative to o: sum of a x b over its
/// edges. A region's area is half the sum over its boundary films, with a
/// minus sign where the region lies on the film's right.
double FilmCross(const FoamNetwork& net, const FoamFilm& f, Vec2 o)
{
  double s = 0.0;
  for (std::size_t k = 0; k + 1 < f.Points.size(); ++k)
  {
    s += Cross(net.X[f.Points[k]] - o, net.X[f.Points[k + 1]] - o);
  }
  return s;
}

std::string FilmName(std::size_t f)
{
  return "film " + std::to_string(f);
}

/// Orientation of c relative to the line a -> b (exact sign up to rounding).
inline double Orient(Vec2 a, Vec2 b, Vec2 c)
{
  return Cross(b - a, c - a);
}

/// True if segments pq and rs touch or cross.
bool SegmentsTouch(Vec2 p, Vec2 q, Vec2 r, Vec2 s)
{
  const double d1 = Orient(r, s, p), d2 = Orient(r, s, q);
  const double d3 = Orient(p, q, r), d4 = Orient(p, q, s);
  if (((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0)))
  {
    return true;
  }
  auto onSegment = [](Vec2 a, Vec2 b, Vec2 c) {
    return std::min(a.x, b.x) <= c.x && c.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= c.y &&
      c.y <= std::max(a.y, b.y);
  };
  return (d1 == 0.0 && onSegment(r, s, p)) || (d2 == 0.0 && onSegment(r, s, q)) ||
    (d3 == 0.0 && onSegment(p, q, r)) || (d4 == 0.0 && onSegment(p, q, s));
}

bool CheckFilms(const FoamNetwork& net, std::string& error)
{
  const std::size_t nv = net.X.size();
  const long long regions = static_cast<long long>(net.RegionCount());
  for (std::size_t f = 0; f < net.Films.size(); ++f)
  {
    const FoamFilm& film = net.Films[f];
    const bool closed = film.Closed();
    if (film.Points.size() < (closed ? 4u : 2u))
    {
      error = FilmName(f) + " has " + std::to_string(film.Points.size()) +
        " point ids: an open film needs at least 2, a closed film at least 3 distinct points "
        "(its first id repeated at the end)";
      return false;
    }
    for (std::size_t id : film.Points)
    {
      if (id >= nv)
      {
        error = FilmName(f) + " refers to vertex " + std::to_string(id) + " but the network has only " +
          std::to_string(nv) + " vertices";
        return false;
      }
    }
    for (std::size_t k = 0; k + 1 < film.Points.size(); ++k)
    {
      const Vec2 e = net.X[film.Points[k + 1]] - net.X[film.Points[k]];
      if (!(Dot(e, e) > 0.0))
      {
        error = FilmName(f) + " has two consecutive points at the same position (vertex " +
          std::to_string(film.Points[k]) + "): remove the duplicate";
        return false;
      }
    }
    if (film.Left == film.Right)
    {
      error = FilmName(f) + " has the same region " + std::to_string(film.Left) +
        " on both sides (Left == Right): a film must separate two different regions";
      return false;
    }
    for (int r : { film.Left, film.Right })
    {
      if (r < OutsideRegion || r >= regions)
      {
        error = FilmName(f) + " names region " + std::to_string(r) + ", outside [-1, " +
          std::to_string(regions) + "): -1 is the outside and each bubble needs a TargetArea entry";
        return false;
      }
    }
  }
  return true;
}

/// Film end points must be junctions (degree >= 3), and a vertex may belong
/// to several films only as their shared end point.
bool CheckJunctions(const FoamNetwork& net, std::string& error)
{
  const std::vector<int> degree = JunctionDegrees(net);
  std::vector<long long> owner(net.X.size(), -1); // film whose interior holds the vertex
  for (std::size_t f = 0; f < net.Films.size(); ++f)
  {
    const FoamFilm& film = net.Films[f];
    const bool closed = film.Closed();
    const std::size_t n = film.Points.size();
    for (std::size_t k = 0; k < n; ++k)
    {
      const bool end = !closed && (k == 0 || k + 1 == n);
      if (closed && k + 1 == n)
      {
        continue;
      }
      const std::size_t id = film.Points[k];
      if (end)
      {
        if (degree[id] < 3)
        {
          error = FilmName(f) + " ends at vertex " + std::to_string(id) + ", where only " +
            std::to_string(degree[id]) +
            " film end(s) meet: an open film must end at a junction shared by at least 3 films (give "
            "the films meeting there the same point id), or be closed";
          return false;
        }
        continue;
      }
      if (owner[id] >= 0 || degree[id] != 2)
      {
        error = "vertex " + std::to_string(id) + " lies inside " + FilmName(f) +
          " and is also used elsewhere (by " +
          (owner[id] >= 0 ? FilmName(static_cast<std::size_t>(owner[id])) : std::string("another film's end")) +
          "): films may share only their end points";
        return false;
      }
      owner[id] = static_cast<long long>(f);
    }
  }
  return true;
}

/// Each region's boundary, its films directed so the region lies on the
/// left, must close up: as many film ends arrive at every vertex as leave.
bool CheckRegionsClose(const FoamNetwork& net, std::string& error)
{
  const std::size_t regions = net.RegionCount();
  std::vector<std::vector<std::pair<std::size_t, int>>> ends(regions); // (vertex, +1 leaves / -1 arrives)
  std::vector<int> films(regions, 0);
  for (const FoamFilm& film : net.Films)
  {
    if (film.Closed())
    {
      for (int r : { film.Left, film.Right })
      {
        if (r >= 0)
        {
          ++films[r];
        }
      }
      continue;
    }
    const std::size_t a = film.Points.front(), b = film.Points.back();
    if (film.Left >= 0)
    {
      ++films[film.Left];
      ends[film.Left].push_back({ a, 1 });
      ends[film.Left].push_back({ b, -1 });
    }
    if (film.Right >= 0)
    {
      ++films[film.Right];
      ends[film.Right].push_back({ b, 1 });
      ends[film.Right].push_back({ a, -1 });
    }
  }
  for (std::size_t r = 0; r < regions; ++r)
  {
    if (films[r] == 0)
    {
      error = "region " + std::to_string(r) +
        " has no boundary: no film names it as Left or Right (remove its TargetArea entry or add its films)";
      return false;
    }
    std::vector<std::pair<std::size_t, int>>& e = ends[r];
    std::sort(e.begin(), e.end());
    for (std::size_t i = 0; i < e.size();)
    {
      int balance = 0;
      std::size_t j = i;
      for (; j < e.size() && e[j].first == e[i].first; ++j)
      {
        balance += e[j].second;
      }
      if (balance != 0)
      {
        error = "the boundary of region " + std::to_string(r) + " does not close up at vertex " +
          std::to_string(e[i].first) +
          ": with the region on each film's left, as many of its films must arrive at a vertex as "
          "leave it (check the films' Regions)";
        return false;
      }
      i = j;
    }
  }
  return true;
}

struct NetworkEdge
{
  std::size_t A, B, Film;
};

/// (cell, edge) pairs of a uniform grid of about the mean edge length, for
/// every cell an edge's bounding box overlaps.
std::vector<std::pair<long long, std::size_t>> BucketEdges(const FoamNetwork& net, std::vector<NetworkEdge>& edges)
{
  double total = 0.0;
  double minX = HUGE_VAL, minY = HUGE_VAL, maxX = -HUGE_VAL, maxY = -HUGE_VAL;
  for (std::size_t f = 0; f < net.Films.size(); ++f)
  {
    const std::vector<std::size_t>& p = net.Films[f].Points;
    for (std::size_t k = 0; k + 1 < p.size(); ++k)
    {
      edges.push_back({ p[k], p[k + 1], f });
      const Vec2 d = net.X[p[k + 1]] - net.X[p[k]];
      total += std::sqrt(Dot(d, d));
    }
  }
  for (const Vec2& x : net.X)
  {
    minX = std::min(minX, x.x);
    minY = std::min(minY, x.y);
    maxX = std::max(maxX, x.x);
    maxY = std::max(maxY, x.y);
  }
  std::vector<std::pair<long long, std::size_t>> entries;
  if (edges.empty())
  {
    return entries;
  }
  const double extent = std::max(maxX - minX, maxY - minY);
  // The cell is about an edge long, but never so small that the grid
  // exceeds 1024 cells a side (one long edge would visit too many cells).
  const double cell = std::max({ total / static_cast<double>(edges.size()), extent / 1024.0, 1e-300 });
  const long long nxCells = static_cast<long long>((maxX - minX) / cell) + 1;
  entries.reserve(2 * edges.size());
  for (std::size_t e = 0; e < edges.size(); ++e)
  {
    const Vec2 p = net.X[edges[e].A], q = net.X[edges[e].B];
    const long long i0 = static_cast<long long>((std::min(p.x, q.x) - minX) / cell);
    const long long i1 = static_cast<long long>((std::max(p.x, q.x) - minX) / cell);
    const long long j0 = static_cast<long long>((std::min(p.y, q.y) - minY) / cell);
    const long long j1 = static_cast<long long>((std::max(p.y, q.y) - minY) / cell);
    for (long long j = j0; j <= j1; ++j)
    {
      for (long long i = i0; i <= i1; ++i)
      {
        entries.push_back({ j * nxCells + i, e });
      }
    }
  }
  return entries;
}

/// No two edges of the network touch except at a shared vertex: edges are
/// hashed into a uniform grid of about the mean edge length.
bool CheckCrossings(const FoamNetwork& net, std::string& error)
{
  std::vector<NetworkEdge> edges;
  std::vector<std::pair<long long, std::size_t>> entries = BucketEdges(net, edges);
  std::sort(entries.begin(), entries.end());
  for (std::size_t s = 0; s < entries.size();)
  {
    std::size_t t = s;
    while (t < entries.size() && entries[t].first == entries[s].first)
    {
      ++t;
    }
    for (std::size_t u = s; u < t; ++u)
    {
      for (std::size_t w = u + 1; w < t; ++w)
      {
        const NetworkEdge& e1 = edges[entries[u].second];
        const NetworkEdge& e2 = edges[entries[w].second];
        if (e1.A == e2.A || e1.A == e2.B || e1.B == e2.A || e1.B == e2.B)
        {
          continue; // neighbours share a vertex
        }
        const Vec2 p = net.X[e1.A], q = net.X[e1.B];
        if (SegmentsTouch(p, q, net.X[e2.A], net.X[e2.B]))
        {
          std::ostringstream os;
          os << (e1.Film == e2.Film ? FilmName(e1.Film) + " crosses itself"
                                    : FilmName(e1.Film) + " and " + FilmName(e2.Film) + " cross")
             << " near (" << p.x << ", " << p.y
             << "): films may meet only at shared junction vertices (fix the geometry or split the "
                "films at a shared point)";
          error = os.str();
          return false;
        }
      }
    }
    s = t;
  }
  return true;
}
} // namespace

double RegionArea(const FoamNetwork& net, int r)
{
  double s = 0.0;
  bool haveOrigin = false;
  Vec2 o;
  for (const FoamFilm& f : net.Films)
  {
    if ((f.Left != r && f.Right != r) || f.Points.empty())
    {
      continue;
    }
    if (!haveOrigin)
    {
      // Relative to a point of the boundary: far from the world origin,
      // absolute products would bury the area in rounding.
      o = net.X[f.Points.front()];
      haveOrigin = true;
    }
    const double c = FilmCross(net, f, o);
    s += (f.Left == r ? c : 0.0) - (f.Right == r ? c : 0.0);
  }
  return 0.5 * s;
}

std::vector<double> RegionAreas(const FoamNetwork& net)
{
  const std::size_t n = net.RegionCount();
  std::vector<double> area(n, 0.0);
  std::vector<Vec2> origin(n);
  std::vector<char> haveOrigin(n, 0);
  for (const FoamFilm& f : net.Films)
  {
    if (f.Points.empty())
    {
      continue;
    }
    for (int r : { f.Left, f.Right })
    {
      if (r >= 0 && static_cast<std::size_t>(r) < n && !haveOrigin[r])
      {
        origin[r] = net.X[f.Points.front()];
        haveOrigin[r] = 1;
      }
    }
  }
  for (const FoamFilm& f : net.Films)
  {
    if (f.Points.empty())
    {
      continue;
    }
    if (f.Left >= 0 && static_cast<std::size_t>(f.Left) < n)
    {
      area[f.Left] += 0.5 * FilmCross(net, f, origin[f.Left]);
    }
    if (f.Right >= 0 && static_cast<std::size_t>(f.Right) < n)
    {
      area[f.Right] -= 0.5 * FilmCross(net, f, origin[f.Right]);
    }
  }
  return area;
}

std::vector<int> JunctionDegrees(const FoamNetwork& net)
{
  std::vector<int> degree(net.X.size(), 0);
  for (const FoamFilm& f : net.Films)
  {
    const std::size_t n = f.Points.size();
    const bool closed = f.Closed();
    for (std::size_t k = 0; k < n; ++k)
    {
      if (f.Points[k] >= degree.size() || (closed && k + 1 == n))
      {
        continue;
      }
      degree[f.Points[k]] += (closed || (k > 0 && k + 1 < n)) ? 2 : 1;
    }
  }
  return degree;
}

bool ValidateNetwork(const FoamNetwork& net, std::string& error)
{
  if (net.Films.empty())
  {
    error = "the network has no films";
    return false;
  }
  for (std::size_t i = 0; i < net.X.size(); ++i)
  {
    if (!Finite(net.X[i]) || (i < net.V.size() && !Finite(net.V[i])))
    {
      error = "vertex " + std::to_string(i) + " has a NaN or infinite position or velocity";
      return false;
    }
  }
  if (!net.V.empty() && net.V.size() != net.X.size())
  {
    error = "the network has " + std::to_string(net.V.size()) + " velocities for " +
      std::to_string(net.X.size()) + " vertices (give one per vertex, or none: at rest)";
    return false;
  }
  for (std::size_t r = 0; r < net.TargetArea.size(); ++r)
  {
    if (!std::isfinite(net.TargetArea[r]) || !(net.TargetArea[r] > 0.0))
    {
      error = "region " + std::to_string(r) + " has TargetArea " + std::to_string(net.TargetArea[r]) +
        ": every bubble needs a positive finite target area";
      return false;
    }
  }
  if (!CheckFilms(net, error) || !CheckJunctions(net, error) || !CheckRegionsClose(net, error) ||
    !CheckCrossings(net, error))
  {
    return false;
  }
  const std::vector<double> area = RegionAreas(net);
  for (std::size_t r = 0; r < area.size(); ++r)
  {
    if (!(area[r] > 0.0))
    {
      error = "region " + std::to_string(r) + " encloses the area " + std::to_string(area[r]) +
        ": with the region on each boundary film's left (Left when walking along Points) its boundary "
        "must run counter-clockwise; Left and Right are probably swapped";
      return false;
    }
  }
  return true;
}

FoamNetwork NetworkFromLoops(const std::vector<std::vector<Vec2>>& loops, const std::vector<double>& targetAreas)
{
  FoamNetwork net;
  for (std::size_t k = 0; k < loops.size(); ++k)
  {
    FoamFilm film;
    film.Left = static_cast<int>(k);
    film.Right = OutsideRegion;
    const std::size_t first = net.X.size();
    for (std::size_t i = 0; i < loops[k].size(); ++i)
    {
      net.X.push_back(loops[k][i]);
      film.Points.push_back(first + i);
    }
    if (!loops[k].empty())
    {
      film.Points.push_back(first);
    }
    net.Films.push_back(std::move(film));
    double a = 0.0;
    const std::vector<Vec2>& x = loops[k];
    for (std::size_t i = 1; i + 1 < x.size(); ++i)
    {
      a += 0.5 * Cross(x[i] - x[0], x[i + 1] - x[0]);
    }
    net.TargetArea.push_back(k < targetAreas.size() && targetAreas[k] > 0.0 ? targetAreas[k] : a);
  }
  net.V.assign(net.X.size(), Vec2{});
  return net;
}

std::vector<std::vector<Vec2>> RegionLoops(const FoamNetwork& net)
{
  std::vector<std::vector<std::size_t>> ids = RegionLoopIds(net);
  std::vector<std::vector<Vec2>> loops(ids.size());
  for (std::size_t r = 0; r < ids.size(); ++r)
  {
    loops[r].reserve(ids[r].size());
    for (std::size_t id : ids[r])
    {
      loops[r].push_back(net.X[id]);
    }
  }
  return loops;
}

std::vector<std::vector<std::size_t>> RegionLoopIds(const FoamNetwork& net)
{
  const std::size_t regions = net.RegionCount();
  std::vector<std::vector<std::size_t>> loops(regions);
  // Directed pieces per region: (film, forward), the region on their left.
  std::vector<std::vector<std::pair<std::size_t, bool>>> pieces(regions);
  for (std::size_t f = 0; f < net.Films.size(); ++f)
  {
    const FoamFilm& film = net.Films[f];
    if (film.Points.size() < 2)
    {
      continue;
    }
    if (film.Left >= 0 && static_cast<std::size_t>(film.Left) < regions)
    {
      pieces[film.Left].push_back({ f, true });
    }
    if (film.Right >= 0 && static_cast<std::size_t>(film.Right) < regions)
    {
      pieces[film.Right].push_back({ f, false });
    }
  }
  for (std::size_t r = 0; r < regions; ++r)
  {
    // Chain the pieces into cycles; keep the cycle of largest area (the
    // outer boundary when the region surrounds other bubbles).
    std::vector<char> used(pieces[r].size(), 0);
    double bestArea = 0.0;
    for (std::size_t s = 0; s < pieces[r].size(); ++s)
    {
      if (used[s])
      {
        continue;
      }
      std::vector<std::size_t> ids;
      std::size_t cur = s;
      bool closed = false;
      for (std::size_t guard = 0; guard <= pieces[r].size(); ++guard)
      {
        used[cur] = 1;
        const FoamFilm& film = net.Films[pieces[r][cur].first];
        std::vector<std::size_t> p = film.Points;
        if (!pieces[r][cur].second)
        {
          std::reverse(p.begin(), p.end());
        }
        ids.insert(ids.end(), p.begin(), p.end() - 1); // the end is the next piece's start
        const std::size_t start = net.Films[pieces[r][s].first].Points[pieces[r][s].second ? 0 : net.Films[pieces[r][s].first].Points.size() - 1];
        if (p.back() == start)
        {
          closed = true;
          break;
        }
        std::size_t next = pieces[r].size();
        for (std::size_t q = 0; q < pieces[r].size(); ++q)
        {
          const FoamFilm& g = net.Films[pieces[r][q].first];
          const std::size_t gStart = pieces[r][q].second ? g.Points.front() : g.Points.back();
          if (!used[q] && gStart == p.back())
          {
            next = q;
            break;
          }
        }
        if (next == pieces[r].size())
        {
          break;
        }
        cur = next;
      }
      if (!closed || ids.size() < 3)
      {
        continue;
      }
      std::vector<Vec2> loop;
      loop.reserve(ids.size());
      for (std::size_t id : ids)
      {
        loop.push_back(net.X[id]);
      }
      double a = 0.0;
      for (std::size_t i = 1; i + 1 < loop.size(); ++i)
      {
        a += 0.5 * Cross(loop[i] - loop[0], loop[i + 1] - loop[0]);
      }
      if (a > bestArea)
      {
        bestArea = a;
        loops[r].swap(ids);
      }
    }
  }
  return loops;
}

} // namespace bubbleflow
