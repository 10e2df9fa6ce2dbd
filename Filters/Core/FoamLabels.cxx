/**
 * @file FoamLabels.cxx
 * @brief FoamFromLabels: label image -> film network (see FoamLabels.h).
 *
 * Works on a copy of the labels padded with a ring of outside pixels, so
 * every boundary, the image border included, is an edge between two pixels.
 * Positions stay in pixel index space until the network is assembled.
 */
#include "FoamLabels.h"

#include "FoamSeed.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

namespace bubbleflow
{
namespace
{
constexpr int NoLabel = -1;
/// Rounds of the label repairs (pieces, corner contacts) before giving up.
constexpr int MaximumRepairRounds = 20;

/// Padded label image.
struct Labels
{
  int W{ 0 }, H{ 0 };
  std::vector<int> L;
  int& At(int i, int j) { return this->L[static_cast<std::size_t>(j) * this->W + i]; }
  int At(int i, int j) const { return this->L[static_cast<std::size_t>(j) * this->W + i]; }
};

/// 4-connected pieces of equal labels: piece id per pixel (-1 outside),
/// and each piece's size and label.
struct Pieces
{
  std::vector<int> Of, Size, Label;
};

Pieces LabelPieces(const Labels& lab)
{
  Pieces pc;
  pc.Of.assign(lab.L.size(), -1);
  std::vector<int> stack;
  for (int j = 1; j < lab.H - 1; ++j)
  {
    for (int i = 1; i < lab.W - 1; ++i)
    {
      const int p = j * lab.W + i;
      if (lab.L[p] == NoLabel || pc.Of[p] >= 0)
      {
        continue;
      }
      const int id = static_cast<int>(pc.Size.size());
      pc.Size.push_back(0);
      pc.Label.push_back(lab.L[p]);
      stack.assign(1, p);
      pc.Of[p] = id;
      while (!stack.empty())
      {
        const int q = stack.back();
        stack.pop_back();
        ++pc.Size[id];
        for (int o : { 1, -1, lab.W, -lab.W })
        {
          if (lab.L[q + o] == lab.L[p] && pc.Of[q + o] < 0)
          {
            pc.Of[q + o] = id;
            stack.push_back(q + o);
          }
        }
      }
    }
  }
  return pc;
}

/// The label with the largest total weight among (label, weight) votes, or NoLabel.
int MostVoted(std::vector<std::pair<int, int>>& votes)
{
  std::sort(votes.begin(), votes.end());
  int best = NoLabel, bestScore = 0;
  for (std::size_t a = 0; a < votes.size();)
  {
    std::size_t b = a;
    int score = 0;
    for (; b < votes.size() && votes[b].first == votes[a].first; ++b)
    {
      score += votes[b].second;
    }
    if (score > bestScore)
    {
      bestScore = score;
      best = votes[a].first;
    }
    a = b;
  }
  return best;
}

/**
 * Every label one 4-connected piece: smaller pieces go to the label they
 * share the most pixel edges with (a side contact weighs ten corner
 * contacts, which only decide when there is no side contact); pieces next
 * to settled ones go first, the rest in later rounds. Returns the pixels moved.
 */
std::size_t JoinPieces(Labels& lab)
{
  const Pieces pc = LabelPieces(lab);
  const int maxLabel = pc.Label.empty() ? NoLabel : *std::max_element(pc.Label.begin(), pc.Label.end());
  std::vector<int> main(static_cast<std::size_t>(maxLabel + 1), -1); // largest piece per label
  for (std::size_t k = 0; k < pc.Size.size(); ++k)
  {
    int& m = main[pc.Label[k]];
    if (m < 0 || pc.Size[k] > pc.Size[m])
    {
      m = static_cast<int>(k);
    }
  }
  std::vector<char> orphan(pc.Size.size(), 0);
  for (std::size_t k = 0; k < pc.Size.size(); ++k)
  {
    orphan[k] = main[pc.Label[k]] != static_cast<int>(k);
  }
  const std::array<int, 4> side{ 1, -1, lab.W, -lab.W };
  const std::array<int, 4> diag{ lab.W + 1, lab.W - 1, -lab.W + 1, -lab.W - 1 };
  std::size_t moved = 0;
  for (int round = 0; round < MaximumRepairRounds; ++round)
  {
    std::vector<std::vector<std::pair<int, int>>> votes(pc.Size.size());
    bool any = false;
    for (std::size_t p = 0; p < lab.L.size(); ++p)
    {
      if (pc.Of[p] < 0 || !orphan[pc.Of[p]])
      {
        continue;
      }
      any = true;
      for (int pass = 0; pass < 2; ++pass)
      {
        for (int o : pass == 0 ? side : diag)
        {
          const int q = static_cast<int>(p) + o;
          if (pc.Of[q] >= 0 && !orphan[pc.Of[q]])
          {
            votes[pc.Of[p]].push_back({ lab.L[q], pass == 0 ? 10 : 1 });
          }
        }
      }
    }
    if (!any)
    {
      break;
    }
    std::vector<int> winner(pc.Size.size());
    for (std::size_t k = 0; k < votes.size(); ++k)
    {
      winner[k] = MostVoted(votes[k]);
    }
    for (std::size_t p = 0; p < lab.L.size(); ++p)
    {
      if (pc.Of[p] >= 0 && orphan[pc.Of[p]] && winner[pc.Of[p]] != NoLabel)
      {
        lab.L[p] = winner[pc.Of[p]];
        ++moved;
      }
    }
    for (std::size_t k = 0; k < pc.Size.size(); ++k)
    {
      orphan[k] = orphan[k] && winner[k] == NoLabel;
    }
  }
  return moved;
}

/**
 * Removes corner-only contacts (a 2 x 2 block whose diagonal pixels share a
 * label that neither other pixel has), where a region would pinch to a
 * point. A bubble takes one of the other two pixels, an outside one first
 * (growing the mask by a pixel rather than cutting another bubble); the
 * outside touching itself across two different bubbles gives one of its
 * pixels (not the padding ring) to a bubble. Returns the pixels changed.
 */
std::size_t FillCornerContacts(Labels& lab, std::size_t& grown)
{
  std::size_t changed = 0;
  auto padding = [&](int i, int j) { return i == 0 || j == 0 || i == lab.W - 1 || j == lab.H - 1; };
  for (int j = 0; j + 1 < lab.H; ++j)
  {
    for (int i = 0; i + 1 < lab.W; ++i)
    {
      // The block in cyclic order; pairs (0, 2) and (1, 3) are diagonals.
      const std::array<std::array<int, 2>, 4> at{ { { i, j }, { i + 1, j }, { i + 1, j + 1 }, { i, j + 1 } } };
      for (int turn = 0; turn < 2; ++turn)
      {
        int& p = lab.At(at[turn][0], at[turn][1]);
        int& q = lab.At(at[turn + 2][0], at[turn + 2][1]);
        int& s = lab.At(at[turn + 1][0], at[turn + 1][1]);
        int& t = lab.At(at[(turn + 3) % 4][0], at[(turn + 3) % 4][1]);
        if (p != q || s == p || t == p)
        {
          continue;
        }
        if (p != NoLabel)
        {
          // p and q are image pixels, so the whole block is: no padding here.
          int& take = s == NoLabel ? s : t;
          grown += take == NoLabel ? 1 : 0;
          take = p;
          ++changed;
        }
        else if (s != t)
        {
          const bool pPad = padding(at[turn][0], at[turn][1]);
          const bool qPad = padding(at[turn + 2][0], at[turn + 2][1]);
          if (pPad && qPad)
          {
            continue; // only at an image corner: the outside may pinch there
          }
          (pPad ? q : p) = s;
          ++grown;
          ++changed;
        }
      }
    }
  }
  return changed;
}

/// Holes of each label from its Euler number (pixels as closed squares,
/// which is 4-connectivity once corner contacts are gone): holes = 1 - (V - E + F).
std::vector<long> LabelHoles(const Labels& lab, int count)
{
  std::vector<long> euler(static_cast<std::size_t>(count), 0);
  for (int j = 1; j < lab.H - 1; ++j)
  {
    for (int i = 1; i < lab.W - 1; ++i)
    {
      const int l = lab.At(i, j);
      if (l == NoLabel)
      {
        continue;
      }
      euler[l] += 1; // face
      euler[l] -= 4; // its edges, with shared ones added back below
      euler[l] += lab.At(i + 1, j) == l ? 1 : 0;
      euler[l] += lab.At(i, j + 1) == l ? 1 : 0;
    }
  }
  for (int j = 0; j + 1 < lab.H; ++j)
  {
    for (int i = 0; i + 1 < lab.W; ++i)
    {
      std::array<int, 4> c{ lab.At(i, j), lab.At(i + 1, j), lab.At(i, j + 1), lab.At(i + 1, j + 1) };
      std::sort(c.begin(), c.end());
      for (int k = 0; k < 4; ++k)
      {
        if (c[k] != NoLabel && (k == 0 || c[k] != c[k - 1]))
        {
          euler[c[k]] += 1; // vertex
        }
      }
    }
  }
  std::vector<long> holes(euler.size());
  for (std::size_t k = 0; k < euler.size(); ++k)
  {
    holes[k] = 1 - euler[k];
  }
  return holes;
}

/// A film traced on the pixel-corner lattice (index space of the image).
struct TracedFilm
{
  std::vector<Vec2> P;
  int Left{ NoLabel }, Right{ NoLabel };
  bool Closed{ false };
  int StartCorner{ -1 }, EndCorner{ -1 };
};

/**
 * The boundaries between labels as films. Corner (ci, cj) sits between
 * padded pixels (ci..ci+1, cj..cj+1), at index position (ci - 0.5, cj - 0.5)
 * of the unpadded image; edge 2 c goes +x from corner c, edge 2 c + 1 goes
 * +y. A corner where three or more edges are boundaries is a junction; films
 * run from junction to junction, and what is left are closed loops.
 */
class BoundaryTracer
{
public:
  explicit BoundaryTracer(const Labels& lab)
    : Lab(lab), CW(lab.W - 1), CH(lab.H - 1)
  {
    this->Degree.assign(static_cast<std::size_t>(this->CW) * this->CH, 0);
    for (int c = 0; c < this->CW * this->CH; ++c)
    {
      this->Degree[c] = this->Incident(c, this->Inc);
    }
    this->Used.assign(static_cast<std::size_t>(2) * this->CW * this->CH, 0);
  }

  std::vector<TracedFilm> Run()
  {
    for (int c = 0; c < this->CW * this->CH; ++c)
    {
      if (this->Degree[c] < 3)
      {
        continue;
      }
      const int n = this->Incident(c, this->Inc);
      const auto local = this->Inc; // Walk reuses Inc
      for (int k = 0; k < n; ++k)
      {
        if (!this->Used[local[k].first])
        {
          this->Walk(c, local[k].first, local[k].second);
        }
      }
    }
    for (int c = 0; c < this->CW * this->CH; ++c)
    {
      if (this->Degree[c] == 2 && this->Incident(c, this->Inc) > 0 && !this->Used[this->Inc[0].first])
      {
        this->Walk(c, this->Inc[0].first, this->Inc[0].second);
      }
    }
    return std::move(this->Films);
  }

  const std::vector<int>& Degrees() const { return this->Degree; }

private:
  bool Boundary(int e) const
  {
    const int c = e / 2, ci = c % this->CW, cj = c / this->CW;
    if (e % 2 == 0)
    {
      return ci + 1 < this->CW && this->Lab.At(ci + 1, cj) != this->Lab.At(ci + 1, cj + 1);
    }
    return cj + 1 < this->CH && this->Lab.At(ci, cj + 1) != this->Lab.At(ci + 1, cj + 1);
  }

  /// Boundary edges at corner c as (edge, other corner); returns their count.
  int Incident(int c, std::array<std::pair<int, int>, 4>& out) const
  {
    const int ci = c % this->CW, cj = c / this->CW;
    int n = 0;
    if (this->Boundary(2 * c))
      out[n++] = { 2 * c, c + 1 };
    if (this->Boundary(2 * c + 1))
      out[n++] = { 2 * c + 1, c + this->CW };
    if (ci > 0 && this->Boundary(2 * (c - 1)))
      out[n++] = { 2 * (c - 1), c - 1 };
    if (cj > 0 && this->Boundary(2 * (c - this->CW) + 1))
      out[n++] = { 2 * (c - this->CW) + 1, c - this->CW };
    return n;
  }

  Vec2 Position(int c) const { return Vec2{ c % this->CW - 0.5, c / this->CW - 0.5 }; }

  /// Sides of a film from its first edge e0, walked from `start` to `next`.
  void Sides(int start, int e0, int next, TracedFilm& f) const
  {
    const int c = e0 / 2, ci = c % this->CW, cj = c / this->CW;
    const bool forward = next > start;
    // +x has the pixel above on its left; +y the pixel on the -x side.
    const int a = e0 % 2 == 0 ? this->Lab.At(ci + 1, cj + 1) : this->Lab.At(ci, cj + 1);
    const int b = e0 % 2 == 0 ? this->Lab.At(ci + 1, cj) : this->Lab.At(ci + 1, cj + 1);
    f.Left = forward ? a : b;
    f.Right = forward ? b : a;
  }

  void Walk(int start, int e0, int next)
  {
    TracedFilm f;
    f.StartCorner = start;
    this->Sides(start, e0, next, f);
    f.P.push_back(this->Position(start));
    int cur = next, e = e0;
    this->Used[e] = 1;
    while (true)
    {
      f.P.push_back(this->Position(cur));
      if (this->Degree[cur] != 2 || cur == start)
      {
        break;
      }
      const int n = this->Incident(cur, this->Inc);
      const int k = n > 1 && this->Inc[0].first == e ? 1 : 0;
      e = this->Inc[k].first;
      this->Used[e] = 1;
      cur = this->Inc[k].second;
    }
    f.EndCorner = cur;
    f.Closed = cur == start && this->Degree[start] == 2;
    this->Films.push_back(std::move(f));
  }

  const Labels& Lab;
  const int CW, CH;
  std::vector<int> Degree;
  std::vector<char> Used;
  std::array<std::pair<int, int>, 4> Inc;
  std::vector<TracedFilm> Films;
};

/// Cuts the staircase corners, smooths with the ends fixed (closed films:
/// all points) and resamples at about h (pixels).
std::vector<Vec2> SmoothFilm(const TracedFilm& f, double h)
{
  std::vector<Vec2> p;
  const std::size_t n = f.P.size();
  if (!f.Closed)
  {
    p.push_back(f.P.front());
  }
  for (std::size_t k = 0; k + 1 < n; ++k)
  {
    p.push_back(0.5 * (f.P[k] + f.P[k + 1]));
  }
  if (!f.Closed)
  {
    p.push_back(f.P.back());
  }
  const std::size_t m = p.size();
  for (int pass = 0; pass < 2; ++pass)
  {
    std::vector<Vec2> q = p;
    for (std::size_t k = 0; k < m; ++k)
    {
      if (!f.Closed && (k == 0 || k + 1 == m))
      {
        continue;
      }
      const Vec2 a = p[(k + m - 1) % m], b = p[(k + 1) % m];
      q[k] = 0.5 * p[k] + 0.25 * (a + b);
    }
    p.swap(q);
  }
  if (f.Closed)
  {
    p.push_back(p.front());
  }
  std::vector<double> s(p.size(), 0.0);
  for (std::size_t k = 1; k < p.size(); ++k)
  {
    s[k] = s[k - 1] + std::sqrt(Dot(p[k] - p[k - 1], p[k] - p[k - 1]));
  }
  const int segments = std::max(f.Closed ? 3 : 1, static_cast<int>(std::ceil(s.back() / h)));
  std::vector<Vec2> out{ p.front() };
  std::size_t k = 1;
  for (int t = 1; t < segments; ++t)
  {
    const double target = s.back() * t / segments;
    while (k + 1 < s.size() && s[k] < target)
    {
      ++k;
    }
    const double w = s[k] > s[k - 1] ? (target - s[k - 1]) / (s[k] - s[k - 1]) : 0.0;
    out.push_back(p[k - 1] + w * (p[k] - p[k - 1]));
  }
  if (!f.Closed)
  {
    out.push_back(p.back());
  }
  return out;
}


/// Repairs the padded labels; false with `error` when they do not settle
/// or a bubble is lost, empty or holed.
bool RepairLabels(Labels& lab, int bubbles, LabelRepair& repair, std::string& error)
{
  for (int round = 0;; ++round)
  {
    const std::size_t moved = JoinPieces(lab) + FillCornerContacts(lab, repair.GrownPixels);
    repair.MovedPixels += moved;
    if (moved == 0)
    {
      break;
    }
    if (round == MaximumRepairRounds)
    {
      error = "the cells could not be made into connected bubbles (the shape is too thin for so "
              "many bubbles); ask for fewer bubbles or use a finer target image";
      return false;
    }
  }
  std::vector<std::size_t> pixels(static_cast<std::size_t>(bubbles), 0);
  for (int l : lab.L)
  {
    if (l != NoLabel)
    {
      ++pixels[l];
    }
  }
  const std::vector<long> holes = LabelHoles(lab, bubbles);
  for (int k = 0; k < bubbles; ++k)
  {
    std::ostringstream msg;
    if (pixels[k] == 0)
    {
      msg << "bubble " << k << " has no pixel (the shape is too thin for so many bubbles); ask "
          << "for fewer bubbles or use a finer target image";
    }
    else if (holes[k] != 0)
    {
      int where = 0;
      while (lab.L[where] != k)
      {
        ++where;
      }
      msg << "bubble " << k << " (from pixel " << where % lab.W - 1 << ", " << where / lab.W - 1
          << ") would enclose a hole of the target; ask for more bubbles so the hole lies "
          << "between them, or fill the hole in the target";
    }
    if (!msg.str().empty())
    {
      error = msg.str();
      return false;
    }
  }
  return true;
}

/// The traced films, smoothed and resampled, as a network in world units.
void AssembleNetwork(const Grid2D& grid, const std::vector<TracedFilm>& traced, std::size_t corners,
  double hPixels, FoamNetwork& out)
{
  auto world = [&](Vec2 p) {
    return Vec2{ grid.origin[0] + p.x * grid.spacing[0], grid.origin[1] + p.y * grid.spacing[1] };
  };
  // A negative spacing mirrors the image: the sides swap.
  const bool flipped = grid.spacing[0] * grid.spacing[1] < 0.0;
  std::vector<std::size_t> cornerVertex(corners, static_cast<std::size_t>(-1));
  auto junction = [&](int c, Vec2 p) {
    if (cornerVertex[c] == static_cast<std::size_t>(-1))
    {
      out.X.push_back(world(p));
      cornerVertex[c] = out.X.size() - 1;
    }
    return cornerVertex[c];
  };
  for (const TracedFilm& f : traced)
  {
    const std::vector<Vec2> p = SmoothFilm(f, hPixels);
    FoamFilm film;
    film.Left = flipped ? f.Right : f.Left;
    film.Right = flipped ? f.Left : f.Right;
    film.Points.push_back(f.Closed ? out.X.size() : junction(f.StartCorner, f.P.front()));
    if (f.Closed)
    {
      out.X.push_back(world(p.front()));
    }
    for (std::size_t k = 1; k + 1 < p.size(); ++k)
    {
      out.X.push_back(world(p[k]));
      film.Points.push_back(out.X.size() - 1);
    }
    if (f.Closed)
    {
      out.X.push_back(world(p.back()));
      film.Points.push_back(out.X.size() - 1);
      film.Points.push_back(film.Points.front());
    }
    else
    {
      film.Points.push_back(junction(f.EndCorner, f.P.back()));
    }
    out.Films.push_back(std::move(film));
  }
}
} // namespace

bool FoamFromLabels(const Grid2D& grid, std::vector<int>& labels, int bubbles, double edgeLength,
  FoamNetwork& out, std::string& error, LabelRepair* repair)
{
  out = FoamNetwork{};
  error.clear();
  std::ostringstream msg;
  if (grid.nx <= 0 || grid.ny <= 0 || labels.size() != grid.Size())
  {
    msg << "the label image has " << labels.size() << " values for a " << grid.nx << " x "
        << grid.ny << " image; give one value per pixel";
  }
  else if (bubbles < 1)
  {
    msg << "the number of bubbles is " << bubbles << "; give at least 1";
  }
  else if (!(edgeLength > 0.0) || !std::isfinite(edgeLength))
  {
    msg << "the edge length is " << edgeLength << "; it must be a positive number of world units";
  }
  for (std::size_t p = 0; p < labels.size() && msg.str().empty(); ++p)
  {
    if (labels[p] < NoLabel || labels[p] >= bubbles)
    {
      msg << "pixel " << p % grid.nx << ", " << p / grid.nx << " has label " << labels[p]
          << "; labels are -1 (outside) or a bubble id from 0 to " << bubbles - 1;
    }
  }
  if (!msg.str().empty())
  {
    error = msg.str();
    return false;
  }
  Labels lab;
  lab.W = grid.nx + 2;
  lab.H = grid.ny + 2;
  lab.L.assign(static_cast<std::size_t>(lab.W) * lab.H, NoLabel);
  for (int j = 0; j < grid.ny; ++j)
  {
    std::copy_n(labels.begin() + static_cast<std::ptrdiff_t>(j) * grid.nx, grid.nx, lab.L.begin() + (j + 1) * lab.W + 1);
  }
  LabelRepair local;
  if (!RepairLabels(lab, bubbles, repair ? *repair : local, error))
  {
    return false;
  }
  for (int j = 0; j < grid.ny; ++j)
  {
    std::copy_n(lab.L.begin() + (j + 1) * lab.W + 1, grid.nx, labels.begin() + static_cast<std::ptrdiff_t>(j) * grid.nx);
  }

  BoundaryTracer tracer(lab);
  const std::vector<TracedFilm> traced = tracer.Run();
  const double hPixels = edgeLength / std::min(std::abs(grid.spacing[0]), std::abs(grid.spacing[1]));
  double estimate = 0.0;
  for (const TracedFilm& f : traced)
  {
    estimate += static_cast<double>(f.P.size()) / std::min(1.0, hPixels);
  }
  if (estimate > static_cast<double>(MaximumFoamVertices))
  {
    msg << "the foam would need about " << estimate << " vertices, more than the "
        << MaximumFoamVertices << " a foam seed makes; raise the edge length";
    error = msg.str();
    return false;
  }
  AssembleNetwork(grid, traced, tracer.Degrees().size(), hPixels, out);
  const double pixelArea = std::abs(grid.spacing[0] * grid.spacing[1]);
  out.TargetArea.assign(static_cast<std::size_t>(bubbles), 0.0);
  for (int l : labels)
  {
    if (l != NoLabel)
    {
      out.TargetArea[l] += pixelArea;
    }
  }
  return true;
}

} // namespace bubbleflow
