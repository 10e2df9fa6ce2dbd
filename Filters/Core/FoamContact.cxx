/**
 * @file FoamContact.cxx
 * @brief Contact of separate bubbles (FoamSolver.h step 0): two outside
 * films of different bubbles that come closer than half an edge merge,
 * over the stretch where they press together, into one shared wall with a
 * new junction at each end.
 *
 * A stretch of film A (bubble a, outside) whose vertices all have a vertex
 * of film B (bubble b != a, outside) within ContactDistance becomes the wall
 * (a on its left, b on its right, at the midpoints of the facing vertices);
 * B's facing vertices are dropped; the rest of A and B end at the wall's two
 * end vertices, which become junctions of degree 3. The area change is
 * restored exactly by the same step's correction.
 */
#include "FoamSolver.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bubbleflow
{

namespace
{
/// Facing vertices closer than this fraction of EdgeLength are in contact.
constexpr double ContactDistance = 0.5;

constexpr std::size_t None = std::numeric_limits<std::size_t>::max();

inline bool OutsideFilm(const FoamFilm& f)
{
  return (f.Left == OutsideRegion) != (f.Right == OutsideRegion);
}

inline int Bubble(const FoamFilm& f)
{
  return f.Left == OutsideRegion ? f.Right : f.Left;
}

inline bool ShareJunction(const FoamFilm& f, const FoamFilm& g)
{
  if (f.Closed() || g.Closed())
  {
    return false;
  }
  const std::size_t a = f.Points.front(), b = f.Points.back();
  return a == g.Points.front() || a == g.Points.back() || b == g.Points.front() || b == g.Points.back();
}

/// Position of each vertex in its outside film: (film, index), for the
/// vertices strictly inside a film (junctions excluded).
struct Slot
{
  std::size_t Film{ None };
  std::size_t Index{ 0 };
};

/// Each interior vertex of an outside film: its nearest vertex within d on
/// an outside film of another bubble (None if there is none). False if no
/// vertex has a partner.
bool ContactPartners(const FoamNetwork& net, const std::vector<Slot>& slot, const std::vector<std::size_t>& ids,
  double d, std::vector<std::size_t>& partner)
{
  // Vertices hashed into cells of size d: a partner within d is in one of
  // the 9 cells around.
  double minX = HUGE_VAL, minY = HUGE_VAL;
  for (std::size_t i : ids)
  {
    minX = std::min(minX, net.X[i].x);
    minY = std::min(minY, net.X[i].y);
  }
  auto cellOf = [&](Vec2 p) {
    return std::make_pair(static_cast<long long>((p.x - minX) / d), static_cast<long long>((p.y - minY) / d));
  };
  std::vector<std::pair<std::pair<long long, long long>, std::size_t>> cells;
  cells.reserve(ids.size());
  for (std::size_t i : ids)
  {
    cells.push_back({ cellOf(net.X[i]), i });
  }
  std::sort(cells.begin(), cells.end());
  partner.assign(net.X.size(), None);
  bool any = false;
  for (std::size_t i : ids)
  {
    const auto c = cellOf(net.X[i]);
    const FoamFilm& mine = net.Films[slot[i].Film];
    const int bubble = Bubble(mine);
    double best = d * d;
    for (long long dy = -1; dy <= 1; ++dy)
    {
      for (long long dx = -1; dx <= 1; ++dx)
      {
        const std::pair<long long, long long> key{ c.first + dx, c.second + dy };
        auto it = std::lower_bound(cells.begin(), cells.end(), std::make_pair(key, std::size_t{ 0 }));
        for (; it != cells.end() && it->first == key; ++it)
        {
          const std::size_t j = it->second;
          const FoamFilm& other = net.Films[slot[j].Film];
          if (slot[j].Film == slot[i].Film || Bubble(other) == bubble || ShareJunction(mine, other))
          {
            continue; // films that meet at a junction are close beside it by construction
          }
          const Vec2 e = net.X[j] - net.X[i];
          if (Dot(e, e) < best)
          {
            best = Dot(e, e);
            partner[i] = j;
            any = true;
          }
        }
      }
    }
  }
  return any;
}

/// Where film A (outline direction: its bubble on the left) presses on
/// film B: the run i0..i1 of A around index k whose vertices all face
/// interior vertices of B, and B's indices kb0 (facing A[i0]) and kb1
/// (facing A[i1]). False unless the run has 2 or more vertices, B's facing
/// stretch runs opposite to it, and something of both films remains.
struct ContactRun
{
  std::size_t I0{ 0 }, I1{ 0 }, Length{ 0 }, Kb0{ 0 }, Kb1{ 0 };
};

bool FindRun(const FoamFilm& A, const FoamFilm& B, std::size_t k, const std::vector<std::size_t>& partner,
  ContactRun& run)
{
  const bool closedA = A.Closed(), closedB = B.Closed();
  const std::size_t na = closedA ? A.Points.size() - 1 : A.Points.size();
  const std::size_t nb = closedB ? B.Points.size() - 1 : B.Points.size();
  auto inB = [&](std::size_t v, std::size_t& index) {
    const std::size_t p = partner[v];
    if (p == None)
    {
      return false;
    }
    for (std::size_t q = 0; q < nb; ++q) // films in contact are short next to the whole network
    {
      if (B.Points[q] == p)
      {
        index = q;
        return closedB || (q > 0 && q + 1 < nb);
      }
    }
    return false;
  };
  auto step = [&](std::size_t i, int dir) {
    return closedA ? (i + na + static_cast<std::size_t>(dir)) % na : i + static_cast<std::size_t>(dir);
  };
  std::size_t scratch = 0;
  run.I0 = run.I1 = k;
  run.Length = 1;
  while (run.Length < na - 1)
  {
    const std::size_t prev = step(run.I0, -1);
    if ((!closedA && prev == 0) || !inB(A.Points[prev], scratch))
    {
      break;
    }
    run.I0 = prev;
    ++run.Length;
  }
  while (run.Length < na - 1)
  {
    const std::size_t next = step(run.I1, 1);
    if ((!closedA && next + 1 == na) || !inB(A.Points[next], scratch))
    {
      break;
    }
    run.I1 = next;
    ++run.Length;
  }
  if (run.Length < 2 || !inB(A.Points[run.I0], run.Kb0) || !inB(A.Points[run.I1], run.Kb1))
  {
    return false; // a single touching vertex: wait until they press together
  }
  // The facing films run in opposite directions: B meets A[i1] first, then A[i0].
  const std::size_t spanB = closedB ? (run.Kb0 + nb - run.Kb1) % nb : run.Kb0 - run.Kb1;
  if ((!closedB && run.Kb0 < run.Kb1) || spanB + 2 >= nb || run.Length + 1 >= na)
  {
    return false; // nothing of a film would remain
  }
  return spanB <= 2 * run.Length + 4; // otherwise not opposite A's run: a fold, not a contact
}

/// The part of `src` from index `from` to `to` (cyclic if closed), with
/// `head` / `tail` vertices added at the ends unless None.
FoamFilm Piece(const FoamFilm& src, std::size_t from, std::size_t to, std::size_t head, std::size_t tail)
{
  const bool closed = src.Closed();
  const std::size_t n = closed ? src.Points.size() - 1 : src.Points.size();
  FoamFilm p;
  p.Left = src.Left;
  p.Right = src.Right;
  if (head != None)
  {
    p.Points.push_back(head);
  }
  for (std::size_t i = from;; i = closed ? (i + 1) % n : i + 1)
  {
    p.Points.push_back(src.Points[i]);
    if (i == to)
    {
      break;
    }
  }
  if (tail != None)
  {
    p.Points.push_back(tail);
  }
  return p;
}
} // namespace

int FoamSolver::MergeContacts()
{
  FoamNetwork& net = this->Net;
  std::vector<Slot> slot(net.X.size());
  std::vector<std::size_t> ids;
  for (std::size_t f = 0; f < net.Films.size(); ++f)
  {
    const FoamFilm& film = net.Films[f];
    if (!OutsideFilm(film))
    {
      continue;
    }
    const bool closed = film.Closed();
    const std::size_t n = closed ? film.Points.size() - 1 : film.Points.size();
    for (std::size_t k = closed ? 0 : 1; k < (closed ? n : n - 1); ++k)
    {
      slot[film.Points[k]] = { f, k };
      ids.push_back(film.Points[k]);
    }
  }
  std::vector<std::size_t> partner;
  if (ids.empty() || !ContactPartners(net, slot, ids, ContactDistance * this->EdgeLength, partner))
  {
    return 0;
  }
  int merged = 0;
  // One merge per film per step: a merge renumbers the films' vertices.
  std::vector<char> touched(net.Films.size(), 0);
  const std::size_t filmCount = net.Films.size();
  for (std::size_t f = 0; f < filmCount; ++f)
  {
    if (touched[f] || !OutsideFilm(net.Films[f]))
    {
      continue;
    }
    const FoamFilm& film = net.Films[f];
    const bool closed = film.Closed();
    const std::size_t n = closed ? film.Points.size() - 1 : film.Points.size();
    for (std::size_t k = closed ? 0 : 1; k < (closed ? n : n - 1); ++k)
    {
      const std::size_t j = partner[film.Points[k]];
      if (j != None && !touched[slot[j].Film] && this->MergeAt(f, k, slot[j].Film, partner))
      {
        touched[f] = 1;
        touched[slot[j].Film] = 1;
        touched.resize(net.Films.size(), 1);
        ++merged;
        break;
      }
    }
  }
  this->Merges += merged;
  return merged;
}

bool FoamSolver::MergeAt(std::size_t fa, std::size_t k, std::size_t fb, const std::vector<std::size_t>& partner)
{
  FoamNetwork& net = this->Net;
  FoamFilm A = net.Films[fa];
  FoamFilm B = net.Films[fb];
  // Work in the outline direction (the bubble on the left) whatever the
  // films' stored direction.
  const std::size_t vk = A.Points[k];
  for (FoamFilm* f : { &A, &B })
  {
    if (f->Left == OutsideRegion)
    {
      std::reverse(f->Points.begin(), f->Points.end());
      std::swap(f->Left, f->Right);
    }
  }
  k = static_cast<std::size_t>(std::find(A.Points.begin(), A.Points.end() - (A.Closed() ? 1 : 0), vk) - A.Points.begin());
  ContactRun run;
  if (!FindRun(A, B, k, partner, run))
  {
    return false;
  }
  const std::size_t na = A.Closed() ? A.Points.size() - 1 : A.Points.size();
  const std::size_t nb = B.Closed() ? B.Points.size() - 1 : B.Points.size();
  // The wall: A's run, moved halfway towards B.
  FoamFilm wall;
  wall.Left = A.Left;
  wall.Right = B.Left;
  for (std::size_t i = run.I0;; i = A.Closed() ? (i + 1) % na : i + 1)
  {
    const std::size_t v = A.Points[i];
    const std::size_t p = partner[v];
    if (p != None)
    {
      net.X[v] = 0.5 * (net.X[v] + net.X[p]);
      net.V[v] = 0.5 * (net.V[v] + net.V[p]);
    }
    wall.Points.push_back(v);
    if (i == run.I1)
    {
      break;
    }
  }
  const std::size_t j0 = A.Points[run.I0], j1 = A.Points[run.I1];
  // The rest of A ends at the new junctions j1 and j0; the rest of B,
  // its facing vertices dropped, runs from j0 past kb0 round to kb1, on to j1.
  std::vector<FoamFilm> pieces;
  if (A.Closed())
  {
    pieces.push_back(Piece(A, run.I1, run.I0, None, None));
  }
  else
  {
    pieces.push_back(Piece(A, 0, run.I0, None, None));
    pieces.push_back(Piece(A, run.I1, na - 1, None, None));
  }
  if (B.Closed())
  {
    pieces.push_back(Piece(B, (run.Kb0 + 1) % nb, (run.Kb1 + nb - 1) % nb, j0, j1));
  }
  else
  {
    pieces.push_back(Piece(B, 0, run.Kb1 - 1, None, j1));
    pieces.push_back(Piece(B, run.Kb0 + 1, nb - 1, j0, None));
  }
  // A becomes the wall, B the first piece; the others are appended.
  net.Films[fa] = wall;
  net.Films[fb] = pieces.front();
  for (std::size_t q = 1; q < pieces.size(); ++q)
  {
    net.Films.push_back(pieces[q]);
  }
  this->Orphans = true; // B's facing vertices
  return true;
}

} // namespace bubbleflow
