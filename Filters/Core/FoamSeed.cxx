/**
 * @file FoamSeed.cxx
 * @brief FoamFromDisks: the power diagram of a union of disks as a film
 * network (FoamFill.cxx holds FoamFillingMask).
 *
 * Each cell is built on its own (the disk cut by the half-planes of the disks
 * it overlaps, clipped in coordinates relative to its centre), then the cells
 * are stitched by their corners. A corner is computed from the pair or
 * triple of disks that define it, always in the same index order, so the
 * cells meeting there get the same bits; a tolerance merge catches what
 * rounding still separates (four disks through one point, a power vertex on a
 * circle).
 */
#include "FoamSeed.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <unordered_map>

namespace bubbleflow
{
namespace
{
constexpr double Pi = 3.14159265358979323846;
/// Arcs get at least one vertex per this angle, whatever the edge length, so
/// a small circle is still a polygon worth the name (16 per full turn).
constexpr double MaximumArcStep = Pi / 8.0;
/// Corner merge distance and overlap margin, relative to the disks' extent.
constexpr double RelativeTolerance = 1e-9;
/// Label of the clipping box's edges (never inside the disk).
constexpr int BoxEdge = -2;

struct Disks
{
  const std::vector<Vec2>& C;
  const std::vector<double>& R;
};

/// Circle-circle intersection of disks i < j nearest `near` (absolute coordinates).
Vec2 CircleCorner(const Disks& d, int i, int j, Vec2 near)
{
  if (i > j)
  {
    std::swap(i, j);
  }
  const Vec2 dc = d.C[j] - d.C[i];
  const double len = std::sqrt(Dot(dc, dc));
  const double a = (len * len + d.R[i] * d.R[i] - d.R[j] * d.R[j]) / (2.0 * len);
  const double h = std::sqrt(std::max(0.0, d.R[i] * d.R[i] - a * a));
  const Vec2 u = (1.0 / len) * dc;
  const Vec2 base = d.C[i] + a * u;
  const Vec2 p = base + h * Vec2{ -u.y, u.x };
  const Vec2 q = base - h * Vec2{ -u.y, u.x };
  return Dot(p - near, p - near) <= Dot(q - near, q - near) ? p : q;
}

/// Power-diagram vertex of disks i, j, k (equal power), or `fallback` when
/// their centres are collinear.
Vec2 PowerCorner(const Disks& d, int i, int j, int k, Vec2 fallback)
{
  std::array<int, 3> s{ i, j, k };
  std::sort(s.begin(), s.end());
  const Vec2 c0 = d.C[s[0]];
  const Vec2 a = d.C[s[1]] - c0, b = d.C[s[2]] - c0;
  const double r0 = d.R[s[0]] * d.R[s[0]];
  const double ea = Dot(a, a) - d.R[s[1]] * d.R[s[1]] + r0;
  const double eb = Dot(b, b) - d.R[s[2]] * d.R[s[2]] + r0;
  const double det = 2.0 * Cross(a, b);
  if (std::abs(det) <= 1e-14 * std::sqrt(Dot(a, a) * Dot(b, b)))
  {
    return fallback;
  }
  // 2 y . a = ea, 2 y . b = eb, solved by Cramer's rule.
  const Vec2 y{ (ea * b.y - eb * a.y) / det, (a.x * eb - b.x * ea) / det };
  return c0 + y;
}

/// One boundary piece of a cell: a straight wall with disk Label, or an arc
/// of the cell's own circle (Label -1), from A to B counter-clockwise.
struct Piece
{
  Vec2 A, B;
  int Label{ OutsideRegion };
};

enum class CellKind
{
  Empty, ///< covered by the other disks' cells
  Full,  ///< the whole disk: one closed film
  Cut    ///< arcs and walls
};

/// A convex polygon, vertices relative to the disk's centre; Label[k] names
/// the disk whose radical axis carries the edge from V[k] to V[k + 1].
struct PowerCell
{
  std::vector<Vec2> V;
  std::vector<int> Label;
};

/**
 * The power cell of disk i: a box around the disk clipped by the half-planes
 * power_i <= power_j of the overlapping disks (Sutherland-Hodgman, keeping
 * which line made each edge). False when nothing is left.
 */
bool ClipPowerCell(const Disks& d, int i, const std::vector<int>& nbrs, PowerCell& cell)
{
  const Vec2 ci = d.C[i];
  const double ri = d.R[i];
  const double box = 1.5 * ri;
  cell.V = { { -box, -box }, { box, -box }, { box, box }, { -box, box } };
  cell.Label.assign(4, BoxEdge);
  PowerCell next;
  for (int j : nbrs)
  {
    const Vec2 dj = d.C[j] - ci;
    const double e = Dot(dj, dj) - d.R[j] * d.R[j] + ri * ri;
    auto f = [&](Vec2 y) { return 2.0 * Dot(y, dj) - e; }; // <= 0 keeps power_i <= power_j
    next.V.clear();
    next.Label.clear();
    const std::size_t n = cell.V.size();
    for (std::size_t k = 0; k < n; ++k)
    {
      const Vec2 p = cell.V[k], q = cell.V[(k + 1) % n];
      const double fp = f(p), fq = f(q);
      if (fp <= 0.0)
      {
        next.V.push_back(p);
        next.Label.push_back(cell.Label[k]);
        if (fq > 0.0)
        {
          next.V.push_back(p + (fp / (fp - fq)) * (q - p));
          next.Label.push_back(j);
        }
      }
      else if (fq <= 0.0)
      {
        next.V.push_back(p + (fp / (fp - fq)) * (q - p));
        next.Label.push_back(cell.Label[k]);
      }
    }
    std::swap(cell, next);
    if (cell.V.size() < 3)
    {
      return false;
    }
  }
  return true;
}

/**
 * The cell of disk i as counter-clockwise pieces: each power-cell edge's
 * part inside the disk becomes a wall, and the gaps between walls along the
 * circle become arcs.
 */
CellKind CellPieces(const Disks& d, int i, const std::vector<int>& nbrs, std::vector<Piece>& out)
{
  out.clear();
  const Vec2 ci = d.C[i];
  const double ri = d.R[i];
  PowerCell cell;
  if (!ClipPowerCell(d, i, nbrs, cell))
  {
    return CellKind::Empty;
  }
  const std::vector<Vec2>& v = cell.V;
  const std::vector<int>& lab = cell.Label;
  struct Chord
  {
    Vec2 A, B;
    bool AOnCircle, BOnCircle;
    int Label;
  };
  std::vector<Chord> chords;
  const std::size_t n = v.size();
  for (std::size_t k = 0; k < n; ++k)
  {
    if (lab[k] < 0)
    {
      continue; // the box lies outside the disk
    }
    const Vec2 p = v[k], q = v[(k + 1) % n], dq = q - p;
    const double a = Dot(dq, dq), b = 2.0 * Dot(dq, p), c = Dot(p, p) - ri * ri;
    const double disc = b * b - 4.0 * a * c;
    if (a <= 0.0 || disc <= 0.0)
    {
      continue;
    }
    const double s = std::sqrt(disc);
    const double t0 = std::max(0.0, (-b - s) / (2.0 * a));
    const double t1 = std::min(1.0, (-b + s) / (2.0 * a));
    if (!(t0 < t1))
    {
      continue;
    }
    const int j = lab[k];
    const int before = lab[(k + n - 1) % n], after = lab[(k + 1) % n];
    Chord ch;
    ch.Label = j;
    ch.AOnCircle = t0 > 0.0;
    ch.BOnCircle = t1 < 1.0;
    // A corner inside the disk is where two radical axes meet (the box's
    // corners lie outside it; the guards only catch rounding).
    ch.A = ch.AOnCircle ? CircleCorner(d, i, j, ci + (p + t0 * dq))
                        : (before >= 0 ? PowerCorner(d, i, before, j, ci + p) : ci + p);
    ch.B = ch.BOnCircle ? CircleCorner(d, i, j, ci + (p + t1 * dq))
                        : (after >= 0 ? PowerCorner(d, i, j, after, ci + q) : ci + q);
    chords.push_back(ch);
  }
  if (chords.empty())
  {
    // The disk is all in or all out of the convex cell: test its centre.
    bool inside = true;
    for (std::size_t k = 0; k < n && inside; ++k)
    {
      inside = Cross(v[(k + 1) % n] - v[k], Vec2{} - v[k]) >= 0.0;
    }
    return inside ? CellKind::Full : CellKind::Empty;
  }
  for (std::size_t m = 0; m < chords.size(); ++m)
  {
    const Chord& ch = chords[m];
    out.push_back({ ch.A, ch.B, ch.Label });
    const Chord& next = chords[(m + 1) % chords.size()];
    if (ch.BOnCircle || next.AOnCircle)
    {
      out.push_back({ ch.B, next.A, OutsideRegion });
    }
  }
  return CellKind::Cut;
}

/// Merges points closer than `tol` into one vertex id (hash grid of cell tol).
class CornerIndex
{
public:
  CornerIndex(double tol, std::vector<Vec2>& x) : Tol(tol), X(x) {}
  std::size_t Id(Vec2 p)
  {
    const std::int64_t gx = static_cast<std::int64_t>(std::floor(p.x / this->Tol));
    const std::int64_t gy = static_cast<std::int64_t>(std::floor(p.y / this->Tol));
    for (std::int64_t ox = -1; ox <= 1; ++ox)
    {
      for (std::int64_t oy = -1; oy <= 1; ++oy)
      {
        auto range = this->Cells.equal_range(Key(gx + ox, gy + oy));
        for (auto it = range.first; it != range.second; ++it)
        {
          const Vec2 q = this->X[it->second];
          if (std::abs(q.x - p.x) <= this->Tol && std::abs(q.y - p.y) <= this->Tol)
          {
            return it->second;
          }
        }
      }
    }
    this->X.push_back(p);
    this->Cells.emplace(Key(gx, gy), this->X.size() - 1);
    return this->X.size() - 1;
  }

private:
  static std::uint64_t Key(std::int64_t a, std::int64_t b)
  {
    return (static_cast<std::uint64_t>(a) * 0x9E3779B97F4A7C15ull) ^ static_cast<std::uint64_t>(b);
  }
  double Tol;
  std::vector<Vec2>& X;
  std::unordered_multimap<std::uint64_t, std::size_t> Cells;
};

bool CheckDiskInputs(const std::vector<Vec2>& centers, const std::vector<double>& radii,
  const std::vector<double>& targetAreas, double edgeLength, std::string& error)
{
  std::ostringstream msg;
  if (centers.empty())
  {
    error = "no disks: give at least one centre and one radius";
    return false;
  }
  if (radii.size() != centers.size())
  {
    msg << "there are " << centers.size() << " centres but " << radii.size()
        << " radii; give one radius per centre";
  }
  else if (!targetAreas.empty() && targetAreas.size() != centers.size())
  {
    msg << "there are " << centers.size() << " disks but " << targetAreas.size()
        << " target areas; give one per disk (0 keeps the bubble's own area) or none";
  }
  else if (centers.size() > MaximumFoamDisks)
  {
    msg << centers.size() << " disks is more than the " << MaximumFoamDisks
        << " a foam seed accepts; use fewer, larger bubbles";
  }
  else if (!(edgeLength > 0.0) || !std::isfinite(edgeLength))
  {
    msg << "the edge length is " << edgeLength << "; it must be a positive number of world units";
  }
  for (std::size_t k = 0; k < centers.size() && msg.str().empty(); ++k)
  {
    if (!std::isfinite(centers[k].x) || !std::isfinite(centers[k].y))
    {
      msg << "the centre of disk " << k << " is not a finite point";
    }
    else if (!(radii[k] > 0.0) || !std::isfinite(radii[k]))
    {
      msg << "the radius of disk " << k << " is " << radii[k] << "; every radius must be a positive number";
    }
    else if (!targetAreas.empty() && (!(targetAreas[k] >= 0.0) || !std::isfinite(targetAreas[k])))
    {
      msg << "the target area of disk " << k << " is " << targetAreas[k]
          << "; give a positive area, or 0 to keep the bubble's own area";
    }
  }
  if (!msg.str().empty())
  {
    error = msg.str();
    return false;
  }
  return true;
}

/// Pairs of disks that overlap by more than `margin` (uniform grid of twice
/// the largest radius, so each disk looks at its 3 x 3 cells).
std::vector<std::vector<int>> Overlaps(const Disks& d, double margin, std::string& error)
{
  const std::size_t n = d.C.size();
  const double cell = 2.0 * *std::max_element(d.R.begin(), d.R.end());
  std::unordered_multimap<std::uint64_t, int> grid;
  auto key = [](std::int64_t a, std::int64_t b) {
    return (static_cast<std::uint64_t>(a) * 0x9E3779B97F4A7C15ull) ^ static_cast<std::uint64_t>(b);
  };
  for (std::size_t k = 0; k < n; ++k)
  {
    grid.emplace(key(static_cast<std::int64_t>(std::floor(d.C[k].x / cell)),
                   static_cast<std::int64_t>(std::floor(d.C[k].y / cell))),
      static_cast<int>(k));
  }
  std::vector<std::vector<int>> nbrs(n);
  for (std::size_t k = 0; k < n && error.empty(); ++k)
  {
    const std::int64_t gx = static_cast<std::int64_t>(std::floor(d.C[k].x / cell));
    const std::int64_t gy = static_cast<std::int64_t>(std::floor(d.C[k].y / cell));
    for (std::int64_t ox = -1; ox <= 1; ++ox)
    {
      for (std::int64_t oy = -1; oy <= 1; ++oy)
      {
        auto range = grid.equal_range(key(gx + ox, gy + oy));
        for (auto it = range.first; it != range.second; ++it)
        {
          const int j = it->second;
          if (j == static_cast<int>(k))
          {
            continue;
          }
          const Vec2 dc = d.C[j] - d.C[k];
          const double dist = std::sqrt(Dot(dc, dc));
          if (dist <= margin)
          {
            std::ostringstream msg;
            msg << "disks " << std::min<std::size_t>(k, j) << " and " << std::max<std::size_t>(k, j)
                << " have the same centre; move one of them";
            error = msg.str();
            return {};
          }
          if (dist < d.R[k] + d.R[j] - margin)
          {
            nbrs[k].push_back(j);
          }
        }
      }
    }
    std::sort(nbrs[k].begin(), nbrs[k].end()); // deterministic, whatever the hash order
  }
  return nbrs;
}

/// Appends the vertices strictly between a and b along the arc of circle
/// (c, r) counter-clockwise, or along the segment for a wall.
void SampleArc(Vec2 c, double r, Vec2 a, Vec2 b, bool full, double h, std::vector<Vec2>& out)
{
  const double ta = std::atan2(a.y - c.y, a.x - c.x);
  double span = std::atan2(b.y - c.y, b.x - c.x) - ta;
  while (span <= 0.0)
  {
    span += 2.0 * Pi;
  }
  if (full)
  {
    span = 2.0 * Pi;
  }
  const int n = std::max(1, static_cast<int>(std::ceil(std::max(r * span / h, span / MaximumArcStep))));
  for (int k = 1; k < n; ++k)
  {
    const double t = ta + span * k / n;
    out.push_back({ c.x + r * std::cos(t), c.y + r * std::sin(t) });
  }
}

void SampleWall(Vec2 a, Vec2 b, double h, std::vector<Vec2>& out)
{
  const double len = std::sqrt(Dot(b - a, b - a));
  const int n = std::max(1, static_cast<int>(std::ceil(len / h)));
  for (int k = 1; k < n; ++k)
  {
    out.push_back(a + (static_cast<double>(k) / n) * (b - a));
  }
}

/// The film of a disk that overlaps no other: its whole circle, closed.
void AddCircleFilm(const Disks& d, int i, double h, FoamNetwork& out)
{
  FoamFilm film;
  film.Left = i;
  const Vec2 start = d.C[i] + Vec2{ d.R[i], 0.0 };
  std::vector<Vec2> pts{ start };
  SampleArc(d.C[i], d.R[i], start, start, true, h, pts);
  for (const Vec2& p : pts)
  {
    out.X.push_back(p); // a lone bubble shares no vertex
    film.Points.push_back(out.X.size() - 1);
  }
  film.Points.push_back(film.Points.front());
  out.Films.push_back(film);
}

/// The films of cell i: its arcs, and its walls to higher ids (the lower
/// id makes each wall once, with itself on the left).
void AddCellFilms(const Disks& d, int i, const std::vector<Piece>& pieces, double h,
  CornerIndex& corners, FoamNetwork& out)
{
  for (const Piece& pc : pieces)
  {
    if (pc.Label >= 0 && pc.Label < i)
    {
      continue;
    }
    const std::size_t a = corners.Id(pc.A), b = corners.Id(pc.B);
    if (a == b)
    {
      continue; // shorter than the merge tolerance
    }
    FoamFilm film;
    film.Left = i;
    film.Right = pc.Label >= 0 ? pc.Label : OutsideRegion;
    std::vector<Vec2> inner;
    if (pc.Label == OutsideRegion)
    {
      SampleArc(d.C[i], d.R[i], out.X[a], out.X[b], false, h, inner);
    }
    else
    {
      SampleWall(out.X[a], out.X[b], h, inner);
    }
    film.Points.push_back(a);
    for (const Vec2& p : inner)
    {
      out.X.push_back(p);
      film.Points.push_back(out.X.size() - 1);
    }
    film.Points.push_back(b);
    out.Films.push_back(film);
  }
}

/// The disks' extent (for the tolerances) and, false with `error`, a vertex
/// estimate above the cap: arcs at most the perimeter, walls as much again.
bool DiskExtent(const Disks& d, double h, double& scale, std::string& error)
{
  double lo[2] = { d.C[0].x, d.C[0].y }, hi[2] = { lo[0], lo[1] };
  double estimate = 0.0;
  for (std::size_t k = 0; k < d.C.size(); ++k)
  {
    lo[0] = std::min(lo[0], d.C[k].x - d.R[k]);
    lo[1] = std::min(lo[1], d.C[k].y - d.R[k]);
    hi[0] = std::max(hi[0], d.C[k].x + d.R[k]);
    hi[1] = std::max(hi[1], d.C[k].y + d.R[k]);
    estimate += 2.0 * (2.0 * Pi * d.R[k] / h + 2.0 * Pi / MaximumArcStep);
  }
  scale = std::max({ hi[0] - lo[0], hi[1] - lo[1], std::abs(lo[0]), std::abs(lo[1]), std::abs(hi[0]),
    std::abs(hi[1]) });
  if (estimate > static_cast<double>(MaximumFoamVertices))
  {
    std::ostringstream msg;
    msg << "these disks would need about " << estimate << " vertices at edge length " << h
        << ", more than the " << MaximumFoamVertices
        << " a foam seed makes; raise the edge length or use fewer or smaller disks";
    error = msg.str();
    return false;
  }
  return true;
}
} // namespace

bool FoamFromDisks(const std::vector<Vec2>& centers, const std::vector<double>& radii,
  const std::vector<double>& targetAreas, double edgeLength, FoamNetwork& out, std::string& error)
{
  out = FoamNetwork{};
  error.clear();
  const Disks d{ centers, radii };
  double scale = 0.0;
  if (!CheckDiskInputs(centers, radii, targetAreas, edgeLength, error) ||
    !DiskExtent(d, edgeLength, scale, error))
  {
    return false;
  }
  const std::size_t n = centers.size();
  const double tol = RelativeTolerance * scale;
  const std::vector<std::vector<int>> nbrs = Overlaps(d, tol, error);
  if (!error.empty())
  {
    return false;
  }
  CornerIndex corners(tol, out.X);
  std::vector<Piece> pieces;
  for (std::size_t i = 0; i < n; ++i)
  {
    const int ii = static_cast<int>(i);
    const CellKind kind = CellPieces(d, ii, nbrs[i], pieces);
    if (kind == CellKind::Empty)
    {
      std::ostringstream msg;
      msg << "disk " << i << " (centre " << centers[i].x << ", " << centers[i].y << ", radius "
          << radii[i] << ") gives no bubble: the power cells of the disks around it cover it "
          << "(a disk inside a bigger one); enlarge it, move it out, or remove it";
      error = msg.str();
      out = FoamNetwork{};
      return false;
    }
    if (kind == CellKind::Full)
    {
      AddCircleFilm(d, ii, edgeLength, out);
    }
    else
    {
      AddCellFilms(d, ii, pieces, edgeLength, corners, out);
    }
  }
  out.TargetArea.assign(n, 0.0);
  const std::vector<double> areas = RegionAreas(out);
  for (std::size_t k = 0; k < n; ++k)
  {
    out.TargetArea[k] = !targetAreas.empty() && targetAreas[k] > 0.0 ? targetAreas[k] : areas[k];
    if (!(areas[k] > 0.0))
    {
      std::ostringstream msg;
      msg << "disk " << k << " gives a bubble of area " << areas[k]
          << " at edge length " << edgeLength << "; lower the edge length or enlarge the disk";
      error = msg.str();
      out = FoamNetwork{};
      return false;
    }
  }
  return true;
}

} // namespace bubbleflow
