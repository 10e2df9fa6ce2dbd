/**
 * @file FoamTopology.cxx
 * @brief Topology changes of a foam (FoamSolver.h step 0): T1 transitions.
 *
 * A film between junctions a and b, Left L and Right R, with the regions P
 * beyond a and Q beyond b, collapses into one four-fold vertex that splits
 * the other way: a' (on L's side, joining a's and b's films bounding L) and
 * b' (on R's side), with a new film a' -> b' between Q (left) and P (right),
 * perpendicular to the old one. The areas this changes are restored exactly
 * by the same step's correction.
 */
#include "FoamSolver.h"

#include <cmath>

namespace bubbleflow
{

namespace
{
/// Below this fraction of EdgeLength a film between two junctions is
/// swapped (HGF's T1 threshold).
constexpr double T1Threshold = 0.1;
/// Length of the new film, as a fraction of EdgeLength: well above the
/// threshold, so it does not swap back at once, and shorter than the
/// collapse limit of remeshing, which leaves a one-edge film alone.
constexpr double T1NewLength = 0.3;

/// A film end at a vertex: the film, and whether it starts there.
struct FilmEnd
{
  std::size_t Film;
  bool Start;
};

double FilmLength(const FoamNetwork& net, const FoamFilm& f)
{
  double l = 0.0;
  for (std::size_t k = 0; k + 1 < f.Points.size(); ++k)
  {
    const Vec2 e = net.X[f.Points[k + 1]] - net.X[f.Points[k]];
    l += std::sqrt(Dot(e, e));
  }
  return l;
}

/// The ends of films other than `skip` at vertex v (at most 3 are needed).
std::vector<FilmEnd> EndsAt(const FoamNetwork& net, std::size_t v, std::size_t skip)
{
  std::vector<FilmEnd> ends;
  for (std::size_t g = 0; g < net.Films.size(); ++g)
  {
    const FoamFilm& f = net.Films[g];
    if (g == skip || f.Closed())
    {
      continue;
    }
    if (f.Points.front() == v)
    {
      ends.push_back({ g, true });
    }
    if (f.Points.back() == v)
    {
      ends.push_back({ g, false });
    }
  }
  return ends;
}

inline bool Bounds(const FoamFilm& f, int r)
{
  return f.Left == r || f.Right == r;
}

inline int OtherSide(const FoamFilm& f, int r)
{
  return f.Left == r ? f.Right : f.Left;
}
} // namespace

int FoamSolver::PerformT1s()
{
  const double threshold = T1Threshold * this->EdgeLength;
  int count = 0;
  for (std::size_t f = 0; f < this->Net.Films.size(); ++f)
  {
    const FoamFilm& film = this->Net.Films[f];
    if (film.Closed() || film.Points.front() == film.Points.back())
    {
      continue;
    }
    // Cheap test first: the chord between the ends.
    const Vec2 d = this->Net.X[film.Points.back()] - this->Net.X[film.Points.front()];
    if (Dot(d, d) < threshold * threshold && FilmLength(this->Net, film) < threshold && this->T1(f))
    {
      ++count;
    }
  }
  this->T1s += count;
  return count;
}

bool FoamSolver::T1(std::size_t fi)
{
  FoamNetwork& net = this->Net;
  FoamFilm& f = net.Films[fi];
  const std::size_t a = f.Points.front(), b = f.Points.back();
  const int L = f.Left, R = f.Right;
  const std::vector<FilmEnd> atA = EndsAt(net, a, fi), atB = EndsAt(net, b, fi);
  if (atA.size() != 2 || atB.size() != 2)
  {
    return false; // only three-fold junctions at both ends
  }
  // Which film at each end bounds L (the other bounds R).
  auto split = [&](const std::vector<FilmEnd>& ends, FilmEnd& withL, FilmEnd& withR, int& beyond) {
    const FoamFilm& g0 = net.Films[ends[0].Film];
    const FoamFilm& g1 = net.Films[ends[1].Film];
    const int k = Bounds(g0, L) ? 0 : 1;
    withL = ends[k];
    withR = ends[1 - k];
    const FoamFilm& gl = net.Films[withL.Film];
    const FoamFilm& gr = net.Films[withR.Film];
    beyond = OtherSide(gl, L);
    return ends[0].Film != ends[1].Film && Bounds(gl, L) && Bounds(gr, R) && OtherSide(gr, R) == beyond &&
      beyond != L && beyond != R && (Bounds(g0, L) != Bounds(g1, L));
  };
  FilmEnd aL{}, aR{}, bL{}, bR{};
  int P = OutsideRegion, Q = OutsideRegion;
  if (!split(atA, aL, aR, P) || !split(atB, bL, bR, Q) || P == Q)
  {
    return false; // P == Q: the swap would put one region on both sides of the new film
  }
  if (aL.Film == bL.Film || aR.Film == bR.Film || aL.Film == bR.Film || aR.Film == bL.Film)
  {
    return false; // a film joining a and b besides f: a two-sided cell, left alone
  }
  const Vec2 xa = net.X[a], xb = net.X[b];
  const Vec2 c = 0.5 * (xa + xb);
  Vec2 d = xb - xa;
  double len = std::sqrt(Dot(d, d));
  if (!(len > 0.0))
  {
    d = { 1.0, 0.0 };
    len = 1.0;
  }
  const Vec2 nL = (1.0 / len) * Vec2{ -d.y, d.x }; // towards L
  const double half = 0.5 * T1NewLength * this->EdgeLength;
  const Vec2 vm = 0.5 * (net.V[a] + net.V[b]);
  net.X[a] = c + half * nL;
  net.X[b] = c - half * nL;
  net.V[a] = vm;
  net.V[b] = vm;
  // a keeps the L-side films, b the R-side ones.
  auto retarget = [&](const FilmEnd& e, std::size_t to) {
    FoamFilm& g = net.Films[e.Film];
    (e.Start ? g.Points.front() : g.Points.back()) = to;
  };
  retarget(bL, a);
  retarget(aR, b);
  FoamFilm& nf = net.Films[fi];
  if (nf.Points.size() > 2)
  {
    this->Orphans = true; // its interior vertices are dropped at the next renumbering
  }
  nf.Points = { a, b };
  nf.Left = Q;
  nf.Right = P;
  return true;
}

} // namespace bubbleflow
