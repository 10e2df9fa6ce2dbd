/**
 * @file FoamTestNetworks.h
 * @brief Builders of small foam networks for the foam tests and benchmark:
 * cells bounded by circular-arc edges between shared corners, sampled at a
 * given spacing, turned into films that meet only at junctions.
 */
#ifndef bubbleflow_FoamTestNetworks_h
#define bubbleflow_FoamTestNetworks_h

#include "FoamNetwork.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

namespace bubbleflow
{
namespace foamtest
{

constexpr double Pi = 3.14159265358979323846;

/// An edge between two corners: a circular arc bulging to the right of
/// A -> B by Sagitta (0: straight; more than half the chord: more than a
/// semicircle).
struct ArcEdge
{
  std::size_t A, B;
  double Sagitta{ 0.0 };
};

/// Cells as CCW cycles of edges: +(e + 1) runs edge e forward, -(e + 1) backward.
struct CellComplex
{
  std::vector<Vec2> Corners;
  std::vector<ArcEdge> Edges;
  std::vector<std::vector<int>> Cells;
};

/// The points strictly inside the arc from p to q (spacing about h).
inline std::vector<Vec2> ArcInterior(Vec2 p, Vec2 q, double sagitta, double h)
{
  std::vector<Vec2> out;
  const Vec2 chord = q - p;
  const double c = std::sqrt(Dot(chord, chord));
  if (std::abs(sagitta) < 1e-12 * c)
  {
    const int n = std::max(1, static_cast<int>(std::ceil(c / h)));
    for (int k = 1; k < n; ++k)
    {
      out.push_back(p + (static_cast<double>(k) / n) * chord);
    }
    return out;
  }
  const Vec2 right = (1.0 / c) * Vec2{ chord.y, -chord.x };
  const Vec2 mid = 0.5 * (p + q);
  const double r = (0.25 * c * c + sagitta * sagitta) / (2.0 * sagitta); // signed
  const Vec2 center = mid + (sagitta - r) * right;
  const Vec2 bulge = mid + sagitta * right;
  const Vec2 u = p - center, w = bulge - center;
  const double half = std::atan2(Cross(u, w), Dot(u, w)); // signed angle p -> bulge
  const double sweep = 2.0 * half;
  const double radius = std::abs(r);
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(sweep) * radius / h)));
  const double a0 = std::atan2(u.y, u.x);
  for (int k = 1; k < n; ++k)
  {
    const double a = a0 + sweep * k / n;
    out.push_back(center + radius * Vec2{ std::cos(a), std::sin(a) });
  }
  return out;
}

/**
 * The network of a cell complex: cell k is region k, with TargetArea its own
 * area. Fine edges shared by two cells are walls; chains of fine edges
 * through vertices of degree 2 become one film, so films end at junctions.
 */
inline FoamNetwork NetworkFromCells(const CellComplex& cx, double h)
{
  FoamNetwork net;
  net.X = cx.Corners;
  std::vector<std::vector<std::size_t>> chain(cx.Edges.size());
  for (std::size_t e = 0; e < cx.Edges.size(); ++e)
  {
    const ArcEdge& ed = cx.Edges[e];
    chain[e].push_back(ed.A);
    for (const Vec2& p : ArcInterior(cx.Corners[ed.A], cx.Corners[ed.B], ed.Sagitta, h))
    {
      chain[e].push_back(net.X.size());
      net.X.push_back(p);
    }
    chain[e].push_back(ed.B);
  }
  // Directed fine edges -> the cell on their left.
  std::map<std::pair<std::size_t, std::size_t>, int> leftOf;
  for (std::size_t k = 0; k < cx.Cells.size(); ++k)
  {
    for (int ref : cx.Cells[k])
    {
      std::vector<std::size_t> c = chain[std::abs(ref) - 1];
      if (ref < 0)
      {
        std::reverse(c.begin(), c.end());
      }
      for (std::size_t i = 0; i + 1 < c.size(); ++i)
      {
        leftOf[{ c[i], c[i + 1] }] = static_cast<int>(k);
      }
    }
  }
  std::vector<std::vector<std::size_t>> nbr(net.X.size());
  for (const auto& kv : leftOf)
  {
    const std::size_t a = kv.first.first, b = kv.first.second;
    if (std::find(nbr[a].begin(), nbr[a].end(), b) == nbr[a].end())
    {
      nbr[a].push_back(b);
      nbr[b].push_back(a);
    }
  }
  auto regionLeft = [&](std::size_t a, std::size_t b) {
    const auto it = leftOf.find({ a, b });
    return it == leftOf.end() ? OutsideRegion : it->second;
  };
  std::map<std::pair<std::size_t, std::size_t>, char> used;
  auto walk = [&](std::size_t start, std::size_t second) {
    FoamFilm f;
    f.Points = { start, second };
    f.Left = regionLeft(start, second);
    f.Right = regionLeft(second, start);
    used[{ std::min(start, second), std::max(start, second) }] = 1;
    std::size_t prev = start, cur = second;
    while (nbr[cur].size() == 2 && cur != start)
    {
      const std::size_t nx = nbr[cur][0] == prev ? nbr[cur][1] : nbr[cur][0];
      used[{ std::min(cur, nx), std::max(cur, nx) }] = 1;
      f.Points.push_back(nx);
      prev = cur;
      cur = nx;
    }
    net.Films.push_back(f);
  };
  for (std::size_t v = 0; v < net.X.size(); ++v)
  {
    if (nbr[v].size() >= 3)
    {
      for (std::size_t w : nbr[v])
      {
        if (!used.count({ std::min(v, w), std::max(v, w) }))
        {
          walk(v, w);
        }
      }
    }
  }
  for (std::size_t v = 0; v < net.X.size(); ++v) // lone loops: closed films
  {
    if (nbr[v].size() == 2 && !used.count({ std::min(v, nbr[v][0]), std::max(v, nbr[v][0]) }))
    {
      walk(v, nbr[v][0]);
    }
  }
  net.V.assign(net.X.size(), Vec2{});
  net.TargetArea.assign(cx.Cells.size(), 1.0);
  net.TargetArea = RegionAreas(net);
  return net;
}

/// Two disks of radii r1 (centre left) and r2 (right) whose circles cross
/// on the y axis at (0, +-c): cell 0 the left, cell 1 the right bubble, the
/// wall straight between the junctions.
inline FoamNetwork DoubleBubble(double r1, double r2, double c, double h)
{
  CellComplex cx;
  cx.Corners = { { 0.0, c }, { 0.0, -c } };
  const double d1 = std::sqrt(r1 * r1 - c * c), d2 = std::sqrt(r2 * r2 - c * c);
  cx.Edges = { { 0, 1, r1 + d1 }, { 1, 0, 0.0 }, { 1, 0, r2 + d2 } };
  cx.Cells = { { 1, 2 }, { 3, -2 } };
  return NetworkFromCells(cx, h);
}

/// Three bubbles around a centre junction at o: walls to outer junctions at
/// radius rho and angles wallAngles (radians, CCW), outer arcs of sagitta s.
inline FoamNetwork TripleBubble(const double wallAngles[3], double rho, double s, double h)
{
  CellComplex cx;
  cx.Corners.push_back({ 0.0, 0.0 });
  for (int k = 0; k < 3; ++k)
  {
    cx.Corners.push_back({ rho * std::cos(wallAngles[k]), rho * std::sin(wallAngles[k]) });
  }
  for (std::size_t k = 0; k < 3; ++k)
  {
    cx.Edges.push_back({ 0, k + 1, 0.0 }); // walls 0..2
  }
  for (std::size_t k = 0; k < 3; ++k)
  {
    cx.Edges.push_back({ k + 1, (k + 1) % 3 + 1, s }); // arcs 3..5
  }
  for (int k = 0; k < 3; ++k)
  {
    cx.Cells.push_back({ k + 1, k + 4, -((k + 1) % 3 + 1) });
  }
  return NetworkFromCells(cx, h);
}

/// A patch of hexagons (side `side`, pointy-topped) in rows x cols, or the
/// hexagonal patch of radius `rings` when cols == 0 (1 + 3 rings (rings + 1)
/// cells); corners moved by up to jitter x side (deterministic).
inline FoamNetwork Honeycomb(int rows, int cols, double side, double jitter, double h, unsigned seed = 1u)
{
  std::vector<Vec2> centres;
  const double w = std::sqrt(3.0) * side;
  if (cols == 0)
  {
    const int n = rows;
    for (int q = -n; q <= n; ++q)
    {
      for (int r = std::max(-n, -q - n); r <= std::min(n, -q + n); ++r)
      {
        centres.push_back({ w * (q + 0.5 * r), 1.5 * side * r });
      }
    }
  }
  else
  {
    for (int r = 0; r < rows; ++r)
    {
      for (int q = 0; q < cols; ++q)
      {
        centres.push_back({ w * (q + 0.5 * (r % 2)), 1.5 * side * r });
      }
    }
  }
  CellComplex cx;
  std::map<std::pair<long long, long long>, std::size_t> cornerId;
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> edgeId;
  for (const Vec2& c : centres)
  {
    std::size_t ids[6];
    for (int j = 0; j < 6; ++j)
    {
      const double a = Pi / 6.0 + Pi / 3.0 * j;
      const Vec2 p = c + side * Vec2{ std::cos(a), std::sin(a) };
      const std::pair<long long, long long> key{ std::llround(p.x * 1e6 / side), std::llround(p.y * 1e6 / side) };
      const auto it = cornerId.find(key);
      if (it == cornerId.end())
      {
        ids[j] = cx.Corners.size();
        cornerId[key] = ids[j];
        cx.Corners.push_back(p);
      }
      else
      {
        ids[j] = it->second;
      }
    }
    std::vector<int> cell;
    for (int j = 0; j < 6; ++j)
    {
      const std::size_t a = ids[j], b = ids[(j + 1) % 6];
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = edgeId.find(key);
      if (it == edgeId.end())
      {
        it = edgeId.emplace(key, cx.Edges.size()).first;
        cx.Edges.push_back({ key.first, key.second, 0.0 });
      }
      const int e = static_cast<int>(it->second) + 1;
      cell.push_back(a < b ? e : -e);
    }
    cx.Cells.push_back(cell);
  }
  unsigned state = seed * 2654435761u + 12345u;
  auto rnd = [&]() {
    state = state * 1664525u + 1013904223u;
    return (state >> 8) / static_cast<double>(1u << 24) - 0.5;
  };
  for (Vec2& p : cx.Corners)
  {
    p = p + (2.0 * jitter * side) * Vec2{ rnd(), rnd() };
  }
  return NetworkFromCells(cx, h);
}

/// Four bubbles around a short horizontal film a -> b (length 2e) between
/// top (0) and bottom (2): left (1) and right (3) are the large cells that
/// should meet after a T1. Spokes run to a circle of radius rho at 100, 80,
/// 260 and 280 degrees.
inline FoamNetwork FourBubbleT1(double e, double rho, double h)
{
  CellComplex cx;
  auto on = [&](double deg) {
    const double a = deg * Pi / 180.0;
    return Vec2{ rho * std::cos(a), rho * std::sin(a) };
  };
  // 0 a, 1 b, 2 Ua(100), 3 Ub(80), 4 Da(260), 5 Db(280)
  cx.Corners = { { -e, 0.0 }, { e, 0.0 }, on(100), on(80), on(260), on(280) };
  auto sag = [&](double deg) { return rho * (1.0 - std::cos(0.5 * deg * Pi / 180.0)); };
  cx.Edges = {
    { 0, 1, 0.0 },       // 0 m: a -> b
    { 0, 2, 0.0 },       // 1 a -> Ua
    { 1, 3, 0.0 },       // 2 b -> Ub
    { 0, 4, 0.0 },       // 3 a -> Da
    { 1, 5, 0.0 },       // 4 b -> Db
    { 3, 2, sag(20) },   // 5 Ub -> Ua
    { 2, 4, sag(160) },  // 6 Ua -> Da
    { 4, 5, sag(20) },   // 7 Da -> Db
    { 5, 3, sag(160) },  // 8 Db -> Ub
  };
  cx.Cells = {
    { 3, 6, -2, 1 },  // top: b Ub Ua a
    { 2, 7, -4 },     // left: a Ua Da
    { 4, 8, -5, -1 }, // bottom: a Da Db b
    { 5, 9, -3 },     // right: b Db Ub
  };
  return NetworkFromCells(cx, h);
}

} // namespace foamtest
} // namespace bubbleflow

#endif
