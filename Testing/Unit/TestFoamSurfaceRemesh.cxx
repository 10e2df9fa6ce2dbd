/**
 * @file TestFoamSurfaceRemesh.cxx
 * @brief RemeshFoamSurface's invariants (issue 18): on blocks of unit-cube
 * bubbles (walls, Plateau borders along the cube edges, corners; flat faces,
 * so every volume and every film's area must be kept to rounding), on the
 * same blocks with their vertices moved inside their faces or off them, on
 * a smoothly bent block (curved borders), and on one sphere (no border:
 * RemeshSurface's invariants).
 *
 * The measured numbers (fractions of edges in [0.5 L, 1.5 L], angles, the
 * drift of volumes and borders, the time of one pass) are recorded as test
 * properties and printed.
 */
#include "FoamSurfaceRemesh.h"
#include "SurfaceSolver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <vector>

using namespace bubbleflow;

namespace
{
constexpr double Pi = 3.14159265358979323846;

std::string Sci(double v)
{
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", v);
  return buf;
}

/**
 * A block of nx x ny x nz unit cubes, cube (i, j, k) bubble i + nx (j + ny k),
 * every unit face on an n x n grid of squares cut along one diagonal. A face
 * between two cubes is one wall; a face normal +axis between cells c0 below
 * and c1 above has Regions {c0, c1} (-1 outside). Vertices sit on the
 * lattice of spacing 1 / n.
 */
FoamSurface CubeBlock(int nx, int ny, int nz, int n)
{
  const std::array<int, 3> cells{ nx, ny, nz };
  std::map<std::array<int, 3>, std::size_t> ids;
  FoamSurface foam;
  const auto vertex = [&](std::array<int, 3> p) {
    const auto found = ids.find(p);
    if (found != ids.end())
    {
      return found->second;
    }
    const std::size_t id = foam.X.size();
    ids.emplace(p, id);
    foam.X.push_back({ double(p[0]) / n, double(p[1]) / n, double(p[2]) / n });
    return id;
  };
  const auto cell = [&](std::array<int, 3> c) {
    for (int d = 0; d < 3; ++d)
    {
      if (c[d] < 0 || c[d] >= cells[d])
      {
        return -1;
      }
    }
    return c[0] + nx * (c[1] + ny * c[2]);
  };
  for (int d = 0; d < 3; ++d)
  {
    const int u = (d + 1) % 3, w = (d + 2) % 3; // e_u x e_w = e_d
    for (int s = 0; s <= cells[d]; ++s)
    {
      for (int a = 0; a < cells[u]; ++a)
      {
        for (int b = 0; b < cells[w]; ++b)
        {
          std::array<int, 3> lower{}, upper{};
          lower[d] = s - 1;
          upper[d] = s;
          lower[u] = upper[u] = a;
          lower[w] = upper[w] = b;
          const int c0 = cell(lower), c1 = cell(upper);
          if (c0 < 0 && c1 < 0)
          {
            continue;
          }
          for (int i = 0; i < n; ++i)
          {
            for (int j = 0; j < n; ++j)
            {
              const auto at = [&](int di, int dj) {
                std::array<int, 3> p{};
                p[d] = s * n;
                p[u] = a * n + i + di;
                p[w] = b * n + j + dj;
                return vertex(p);
              };
              const std::size_t p00 = at(0, 0), p10 = at(1, 0), p11 = at(1, 1), p01 = at(0, 1);
              foam.Triangles.push_back({ p00, p10, p11 });
              foam.Triangles.push_back({ p00, p11, p01 });
              foam.Regions.push_back({ c0, c1 });
              foam.Regions.push_back({ c0, c1 });
            }
          }
        }
      }
    }
  }
  return foam;
}

bool IsInteger(double v, double tol = 1e-12)
{
  return std::abs(v - std::round(v)) <= tol;
}

int IntegerCoordinates(Vec3 p, double tol = 1e-12)
{
  return int(IsInteger(p.x, tol)) + int(IsInteger(p.y, tol)) + int(IsInteger(p.z, tol));
}

double Coordinate(Vec3 p, int d)
{
  return d == 0 ? p.x : d == 1 ? p.y : p.z;
}

/// Moves each lattice vertex of a cube block inside everything it lies on:
/// along its line on a cube edge, inside its face; cube corners stay. Up to
/// `amplitude` per free coordinate (a fraction of the spacing small enough
/// that no triangle turns over).
void PerturbInPlace(FoamSurface& foam, double amplitude, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  for (Vec3& p : foam.X)
  {
    double c[3] = { p.x, p.y, p.z };
    for (double& v : c)
    {
      const double shift = u(rng);
      v += IsInteger(v) ? 0.0 : shift;
    }
    p = { c[0], c[1], c[2] };
  }
}

/// Moves every vertex but the cube corners in a random 3D direction.
void PerturbOffFaces(FoamSurface& foam, double amplitude, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  for (Vec3& p : foam.X)
  {
    const Vec3 shift{ u(rng), u(rng), u(rng) };
    p = IntegerCoordinates(p) == 3 ? p : p + shift;
  }
}

/// A smooth, invertible bend of the whole block (Jacobian within 0.3 of
/// the identity): curved films, curved borders, creases still near 90 deg.
Vec3 Bend(Vec3 p)
{
  return { p.x + 0.1 * std::sin(2.0 * p.y + p.z), p.y + 0.1 * std::sin(p.x + 2.0 * p.z),
    p.z + 0.1 * std::sin(2.0 * p.x + p.y) };
}

/// What remeshing must not change about a foam's structure.
struct Structure
{
  std::set<std::pair<int, int>> Pairs; ///< region pairs present (as written)
  std::map<std::pair<int, int>, double> PairArea;
  int Films{ 0 };
  std::size_t Corners{ 0 };
  std::vector<std::array<double, 3>> CornerPositions; ///< sorted
  std::size_t BorderCurves{ 0 };   ///< border chains between corners, and loops
  std::size_t BorderLoops{ 0 };    ///< border components without a corner
  std::size_t BorderEdges{ 0 };
  double BorderLength{ 0.0 };
  std::vector<double> Volumes;
  double Area{ 0.0 };
};

int Find(std::vector<int>& parent, int i)
{
  while (parent[i] != i)
  {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

Structure Describe(const FoamSurface& foam)
{
  FoamConnectivity c;
  BuildFoamConnectivity(foam, c);
  Structure s;
  for (std::size_t t = 0; t < foam.Triangles.size(); ++t)
  {
    const std::pair<int, int> key{ foam.Regions[t][0], foam.Regions[t][1] };
    s.Pairs.insert(key);
    const Triangle& tri = foam.Triangles[t];
    s.PairArea[key] += 0.5 * Norm(Cross(foam.X[tri[1]] - foam.X[tri[0]], foam.X[tri[2]] - foam.X[tri[0]]));
  }
  s.Films = c.FilmCount;
  for (std::size_t v = 0; v < foam.X.size(); ++v)
  {
    if (c.IsCorner(v))
    {
      ++s.Corners;
      s.CornerPositions.push_back({ foam.X[v].x, foam.X[v].y, foam.X[v].z });
    }
  }
  std::sort(s.CornerPositions.begin(), s.CornerPositions.end());
  // Border edges joined at non-corner vertices: one set per chain or loop;
  // joined at every vertex: one set per component (a loop has no corner).
  const std::size_t ne = c.Edges.size();
  std::vector<int> chain(ne), component(ne);
  std::iota(chain.begin(), chain.end(), 0);
  std::iota(component.begin(), component.end(), 0);
  std::vector<int> firstAt(foam.X.size(), -1), firstChainAt(foam.X.size(), -1);
  for (std::size_t e = 0; e < ne; ++e)
  {
    if (!c.BorderEdge[e])
    {
      continue;
    }
    ++s.BorderEdges;
    s.BorderLength += Norm(foam.X[c.Edges[e][1]] - foam.X[c.Edges[e][0]]);
    for (std::size_t v : c.Edges[e])
    {
      if (firstAt[v] < 0)
      {
        firstAt[v] = int(e);
      }
      component[Find(component, int(e))] = Find(component, firstAt[v]);
      if (!c.IsCorner(v))
      {
        if (firstChainAt[v] < 0)
        {
          firstChainAt[v] = int(e);
        }
        chain[Find(chain, int(e))] = Find(chain, firstChainAt[v]);
      }
    }
  }
  std::set<int> chains, components, withCorner;
  for (std::size_t e = 0; e < ne; ++e)
  {
    if (c.BorderEdge[e])
    {
      chains.insert(Find(chain, int(e)));
      components.insert(Find(component, int(e)));
      if (c.IsCorner(c.Edges[e][0]) || c.IsCorner(c.Edges[e][1]))
      {
        withCorner.insert(Find(component, int(e)));
      }
    }
  }
  s.BorderCurves = chains.size();
  s.BorderLoops = components.size() - withCorner.size();
  s.Volumes = FoamVolumes(foam);
  s.Area = FoamArea(foam);
  return s;
}

/// Structure that must be kept exactly; volumes and areas checked apart.
void ExpectSameStructure(const Structure& before, const Structure& after)
{
  EXPECT_EQ(before.Pairs, after.Pairs);
  EXPECT_EQ(before.Films, after.Films);
  EXPECT_EQ(before.Corners, after.Corners);
  EXPECT_EQ(before.CornerPositions, after.CornerPositions); // bit for bit
  EXPECT_EQ(before.BorderCurves, after.BorderCurves);
  EXPECT_EQ(before.BorderLoops, after.BorderLoops);
  ASSERT_EQ(before.Volumes.size(), after.Volumes.size());
}

double WorstVolumeChange(const Structure& before, const Structure& after)
{
  double worst = 0.0;
  for (std::size_t b = 0; b < before.Volumes.size() && b < after.Volumes.size(); ++b)
  {
    worst = std::max(worst, std::abs(after.Volumes[b] / before.Volumes[b] - 1.0));
  }
  return worst;
}

struct EdgeStats
{
  double InRange{ 0.0 }; ///< fraction of edges in [0.5 L, 1.5 L]
  double Shortest{ 0.0 }, Longest{ 0.0 }, Mean{ 0.0 };
  double MinAngle{ 180.0 }, MaxAngle{ 0.0 };
};

EdgeStats MeasureEdges(const FoamSurface& foam, double L)
{
  FoamConnectivity c;
  BuildFoamConnectivity(foam, c);
  EdgeStats s;
  s.Shortest = 1e300;
  std::size_t in = 0;
  for (const auto& e : c.Edges)
  {
    const double l = Norm(foam.X[e[1]] - foam.X[e[0]]);
    in += (l >= 0.5 * L && l <= 1.5 * L) ? 1 : 0;
    s.Shortest = std::min(s.Shortest, l);
    s.Longest = std::max(s.Longest, l);
    s.Mean += l;
  }
  s.InRange = double(in) / double(c.Edges.size());
  s.Mean /= double(c.Edges.size());
  for (const Triangle& t : foam.Triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      const Vec3 u = foam.X[t[(k + 1) % 3]] - foam.X[t[k]], w = foam.X[t[(k + 2) % 3]] - foam.X[t[k]];
      const double angle = std::acos(std::clamp(Dot(u, w) / (Norm(u) * Norm(w)), -1.0, 1.0)) * 180.0 / Pi;
      s.MinAngle = std::min(s.MinAngle, angle);
      s.MaxAngle = std::max(s.MaxAngle, angle);
    }
  }
  return s;
}

/**
 * The border of a cube block as unit segments of lattice lines: (axis, the
 * two fixed integer coordinates, the unit cell along the axis). Fails the
 * test if a border edge is not on one of them to 1e-12.
 */
std::map<std::array<int, 4>, double> BorderSegments(const FoamSurface& foam)
{
  FoamConnectivity c;
  BuildFoamConnectivity(foam, c);
  std::map<std::array<int, 4>, double> length;
  for (std::size_t e = 0; e < c.Edges.size(); ++e)
  {
    if (!c.BorderEdge[e])
    {
      continue;
    }
    const Vec3 a = foam.X[c.Edges[e][0]], b = foam.X[c.Edges[e][1]];
    const Vec3 m = 0.5 * (a + b);
    int axis = -1;
    for (int d = 0; d < 3; ++d)
    {
      axis = IsInteger(Coordinate(a, d)) && IsInteger(Coordinate(b, d)) ? axis : d;
    }
    EXPECT_GE(IntegerCoordinates(a), 2) << "border vertex off its cube edge";
    EXPECT_GE(IntegerCoordinates(b), 2) << "border vertex off its cube edge";
    if (axis < 0)
    {
      ADD_FAILURE() << "border edge of zero length";
      continue;
    }
    std::array<int, 4> key{ axis, int(std::lround(Coordinate(m, (axis + 1) % 3))),
      int(std::lround(Coordinate(m, (axis + 2) % 3))), int(std::floor(Coordinate(m, axis))) };
    length[key] += Norm(b - a);
  }
  return length;
}

void ExpectValid(const FoamSurface& foam)
{
  std::string error;
  EXPECT_TRUE(ValidateFoam(foam, error)) << error;
}

/// Runs `passes` passes at L, checking ValidateFoam after each.
FoamRemeshStats Passes(FoamSurface& foam, double L, int passes, std::vector<double>* carried = nullptr,
  bool relax = true)
{
  FoamRemeshStats total;
  for (int i = 0; i < passes; ++i)
  {
    const FoamRemeshStats s = RemeshFoamSurface(foam, L, carried, relax);
    total.Splits += s.Splits;
    total.Collapses += s.Collapses;
    total.Flips += s.Flips;
    std::string error;
    EXPECT_TRUE(ValidateFoam(foam, error)) << "after pass " << i << ": " << error;
  }
  return total;
}

/// The whole check of a flat cube block remeshed at L: structure,
/// volumes and areas to rounding, borders on their cube edges, cube corners
/// in place, every vertex still on a face plane.
void CheckFlatBlock(const char* name, FoamSurface foam, double L, int passes, double minInRange)
{
  ExpectValid(foam);
  const Structure before = Describe(foam);
  const std::map<std::array<int, 4>, double> segments = BorderSegments(foam);
  std::size_t cubeCorners = 0;
  std::set<std::array<double, 3>> corners;
  for (const Vec3& p : foam.X)
  {
    if (IntegerCoordinates(p, 0.0) == 3)
    {
      corners.insert({ p.x, p.y, p.z });
      ++cubeCorners;
    }
  }
  const FoamRemeshStats total = Passes(foam, L, passes);
  const Structure after = Describe(foam);
  ExpectSameStructure(before, after);
  const double volume = WorstVolumeChange(before, after);
  EXPECT_LT(volume, 1e-12);
  EXPECT_NEAR(after.Area, before.Area, 1e-12 * before.Area);
  for (const auto& item : before.PairArea)
  {
    EXPECT_NEAR(after.PairArea.at(item.first), item.second, 1e-12 * item.second);
  }
  // Borders: the same unit segments, each still covered end to end (nothing
  // was collapsed or flipped across a border, no border vertex left it).
  const std::map<std::array<int, 4>, double> segmentsAfter = BorderSegments(foam);
  ASSERT_EQ(segments.size(), segmentsAfter.size());
  for (const auto& item : segments)
  {
    ASSERT_TRUE(segmentsAfter.count(item.first));
    EXPECT_NEAR(segmentsAfter.at(item.first), item.second, 1e-12);
  }
  std::size_t cornersAfter = 0;
  for (const Vec3& p : foam.X)
  {
    EXPECT_GE(IntegerCoordinates(p), 1) << "vertex off every face plane";
    if (corners.count({ p.x, p.y, p.z }))
    {
      ++cornersAfter;
    }
  }
  EXPECT_EQ(cornersAfter, cubeCorners); // every cube corner exactly where it was
  const EdgeStats e = MeasureEdges(foam, L);
  EXPECT_GE(e.InRange, minInRange);
  EXPECT_GE(e.MinAngle, 3.0);
  EXPECT_LE(e.MaxAngle, 177.0);
  std::printf("%s: L %.4g, %zu triangles, splits %zu collapses %zu flips %zu; edges in [0.5L,1.5L] %.4f "
              "(shortest %.3f L, longest %.3f L, mean %.3f L), angles %.2f..%.2f deg, volume change %.1e, "
              "films %d, corners %zu, border curves %zu\n",
    name, L, foam.Triangles.size(), total.Splits, total.Collapses, total.Flips, e.InRange, e.Shortest / L,
    e.Longest / L, e.Mean / L, e.MinAngle, e.MaxAngle, volume, after.Films, after.Corners, after.BorderCurves);
  ::testing::Test::RecordProperty("in_range", std::to_string(e.InRange));
  ::testing::Test::RecordProperty("min_angle", std::to_string(e.MinAngle));
  ::testing::Test::RecordProperty("max_angle", std::to_string(e.MaxAngle));
  ::testing::Test::RecordProperty("volume_change", Sci(volume));
}

/// Distance from p to the polyline made of the segments.
double DistanceToSegments(Vec3 p, const std::vector<std::array<Vec3, 2>>& segments)
{
  double best = 1e300;
  for (const auto& s : segments)
  {
    const Vec3 d = s[1] - s[0];
    const double t = std::clamp(Dot(p - s[0], d) / Dot(d, d), 0.0, 1.0);
    best = std::min(best, Norm(p - (s[0] + t * d)));
  }
  return best;
}

std::vector<std::array<Vec3, 2>> BorderPolyline(const FoamSurface& foam)
{
  FoamConnectivity c;
  BuildFoamConnectivity(foam, c);
  std::vector<std::array<Vec3, 2>> out;
  for (std::size_t e = 0; e < c.Edges.size(); ++e)
  {
    if (c.BorderEdge[e])
    {
      out.push_back({ foam.X[c.Edges[e][0]], foam.X[c.Edges[e][1]] });
    }
  }
  return out;
}

double WorstBorderDistance(const FoamSurface& foam, const std::vector<std::array<Vec3, 2>>& original)
{
  FoamConnectivity c;
  BuildFoamConnectivity(foam, c);
  double worst = 0.0;
  for (std::size_t v = 0; v < foam.X.size(); ++v)
  {
    if (c.BorderDegree[v] > 0)
    {
      worst = std::max(worst, DistanceToSegments(foam.X[v], original));
    }
  }
  return worst;
}

double Linear(Vec3 p)
{
  return 1.0 + 2.0 * p.x - 3.0 * p.y + 0.5 * p.z;
}

Vec3 LinearVelocity(Vec3 p)
{
  return { Linear(p), -p.x + 4.0 * p.z, 0.25 * p.y };
}
} // namespace

TEST(FoamSurfaceRemesh, CubeBlockIsAValidFoamWithBordersAndCorners)
{
  // The test foams themselves: 2x1x1 has one wall whose square rim is one
  // border loop (no corner in FoamSurface's sense: the rim's vertices meet
  // two border edges); 2x2x2 has 12 walls meeting along borders with corners.
  const FoamSurface pair = CubeBlock(2, 1, 1, 4);
  const FoamSurface block = CubeBlock(2, 2, 2, 4);
  ExpectValid(pair);
  ExpectValid(block);
  const Structure p = Describe(pair), b = Describe(block);
  EXPECT_EQ(p.Films, 3);
  EXPECT_EQ(p.Corners, 0u);
  EXPECT_EQ(p.BorderLoops, 1u);
  EXPECT_NEAR(p.BorderLength, 4.0, 1e-12);
  EXPECT_EQ(b.Films, 8 + 12);
  EXPECT_GT(b.Corners, 0u);
  for (double v : b.Volumes)
  {
    EXPECT_NEAR(v, 1.0, 1e-12);
  }
  std::printf("2x2x2: %d films, %zu corners, %zu border curves, border length %.1f\n", b.Films, b.Corners,
    b.BorderCurves, b.BorderLength);
}

TEST(FoamSurfaceRemesh, RefiningAFlatBlockKeepsItsFacesBordersAndVolumes)
{
  CheckFlatBlock("2x1x1 refine", CubeBlock(2, 1, 1, 4), 0.1, 8, 0.95);
  CheckFlatBlock("2x2x2 refine", CubeBlock(2, 2, 2, 3), 0.12, 8, 0.95);
}

TEST(FoamSurfaceRemesh, CoarseningAFlatBlockKeepsItsFacesBordersAndVolumes)
{
  CheckFlatBlock("2x1x1 coarsen", CubeBlock(2, 1, 1, 16), 0.2, 10, 0.95);
  CheckFlatBlock("2x2x2 coarsen", CubeBlock(2, 2, 2, 12), 0.25, 10, 0.95);
}

TEST(FoamSurfaceRemesh, IrregularFlatBlockKeepsItsFacesBordersAndVolumes)
{
  // Vertices moved inside their faces and along their edges by up to 0.3 of
  // the spacing: a mesh of every shape, the same flat foam.
  for (const double L : { 0.06, 0.125, 0.2 })
  {
    FoamSurface foam = CubeBlock(2, 2, 2, 8);
    PerturbInPlace(foam, 0.3 / 8, 7);
    char name[64];
    std::snprintf(name, sizeof name, "2x2x2 irregular, L %.3g", L);
    CheckFlatBlock(name, foam, L, 10, 0.95);
  }
}

TEST(FoamSurfaceRemesh, BlockMovedOffItsFacesKeepsItsStructure)
{
  // Every vertex but the cube corners moved in 3D by up to 0.15 of the
  // spacing: films no longer flat, borders zigzag. Structure exactly, the
  // volumes within what relaxation on bent faces moves.
  const int n = 8;
  FoamSurface foam = CubeBlock(2, 2, 2, n);
  PerturbOffFaces(foam, 0.15 / n, 11);
  ExpectValid(foam);
  const Structure before = Describe(foam);
  const std::vector<std::array<Vec3, 2>> border = BorderPolyline(foam);
  for (const double L : { 0.08, 0.2 })
  {
    Passes(foam, L, 12);
    const Structure after = Describe(foam);
    ExpectSameStructure(before, after);
    const double volume = WorstVolumeChange(before, after);
    const double drift = WorstBorderDistance(foam, border);
    const EdgeStats e = MeasureEdges(foam, L);
    std::printf("2x2x2 off faces, L %.3g: %zu triangles, edges in range %.4f, angles %.2f..%.2f, volume "
                "change %.2e, border drift %.3f L\n",
      L, foam.Triangles.size(), e.InRange, e.MinAngle, e.MaxAngle, volume, drift / L);
    EXPECT_LT(volume, 1e-2);
    EXPECT_LT(drift, 0.1 * L);
    EXPECT_GE(e.InRange, 0.98);
    EXPECT_GE(e.MinAngle, 3.0);
    EXPECT_LE(e.MaxAngle, 177.0);
    RecordProperty("volume_change_L" + std::to_string(L), Sci(volume));
    RecordProperty("border_drift_over_L" + std::to_string(L), Sci(drift / L));
  }
}

TEST(FoamSurfaceRemesh, BentBlockKeepsBordersOnTheirCurves)
{
  // Smoothly bent: curved films and borders. Border vertices must stay on
  // the original (fine) border curves to within the chord error of L.
  const int n = 24;
  FoamSurface foam = CubeBlock(2, 2, 1, n);
  for (Vec3& p : foam.X)
  {
    p = Bend(p);
  }
  ExpectValid(foam);
  const std::size_t start = foam.Triangles.size();
  const Structure before = Describe(foam);
  const std::vector<std::array<Vec3, 2>> border = BorderPolyline(foam);
  const double L = 0.15;
  const FoamRemeshStats total = Passes(foam, L, 14);
  const Structure after = Describe(foam);
  ExpectSameStructure(before, after);
  const double volume = WorstVolumeChange(before, after);
  const double drift = WorstBorderDistance(foam, border);
  const EdgeStats e = MeasureEdges(foam, L);
  std::printf("2x2x1 bent, L %.3g: %zu -> %zu triangles (collapses %zu), edges in range %.4f, angles "
              "%.2f..%.2f, volume change %.2e, border drift %.2e L\n",
    L, start, foam.Triangles.size(), total.Collapses, e.InRange, e.MinAngle, e.MaxAngle,
    volume, drift / L);
  EXPECT_GT(total.Collapses, 0u);
  EXPECT_LT(volume, 1e-2);
  EXPECT_LT(drift, 0.02 * L);
  EXPECT_GE(e.InRange, 0.98);
  EXPECT_GE(e.MinAngle, 3.0);
  EXPECT_LE(e.MaxAngle, 177.0);
  RecordProperty("volume_change", Sci(volume));
  RecordProperty("border_drift_over_L", Sci(drift / L));
}

TEST(FoamSurfaceRemesh, CoarseningFarBelowTheBubblesKeepsTheStructure)
{
  // L of one and three cube sides: every film shrinks to the few triangles
  // its borders allow, the link conditions and the border rules do all the
  // work. Valid, the same structure, flat faces still exact.
  for (const double L : { 1.0, 3.0 })
  {
    for (int variant = 0; variant < 3; ++variant)
    {
      FoamSurface foam = CubeBlock(2, 2, 2, 8);
      if (variant == 1)
      {
        PerturbInPlace(foam, 0.3 / 8, 9);
      }
      else if (variant == 2)
      {
        PerturbOffFaces(foam, 0.15 / 8, 9);
      }
      const Structure before = Describe(foam);
      const FoamRemeshStats total = Passes(foam, L, 25);
      const Structure after = Describe(foam);
      ExpectSameStructure(before, after);
      EXPECT_GT(total.Collapses, 2000u);
      EXPECT_LT(WorstVolumeChange(before, after), variant == 2 ? 2e-2 : 1e-12);
      const EdgeStats e = MeasureEdges(foam, L);
      EXPECT_GE(e.MinAngle, 3.0);
      EXPECT_LE(e.MaxAngle, 177.0);
      std::printf("L %.0f, variant %d: %zu triangles left, angles %.2f..%.2f\n", L, variant, foam.Triangles.size(),
        e.MinAngle, e.MaxAngle);
    }
  }
}

TEST(FoamSurfaceRemesh, LinearFieldsStayLinearThroughSplitsAndCollapses)
{
  // Without relaxation every vertex the pass makes or moves is a midpoint
  // (mean of the two values) or stays put (its own value): a linear field
  // carried along must equal the field at the vertex, to rounding.
  FoamSurface foam = CubeBlock(2, 2, 2, 6);
  PerturbInPlace(foam, 0.3 / 6, 3);
  std::vector<double> carried(foam.X.size());
  foam.V.resize(foam.X.size());
  for (std::size_t v = 0; v < foam.X.size(); ++v)
  {
    carried[v] = Linear(foam.X[v]);
    foam.V[v] = LinearVelocity(foam.X[v]);
  }
  FoamRemeshStats total = Passes(foam, 0.09, 3, &carried, false);
  // Then coarser until a pass neither splits nor collapses.
  for (int pass = 0; pass < 30; ++pass)
  {
    const FoamRemeshStats coarse = Passes(foam, 0.3, 1, &carried, false);
    total.Splits += coarse.Splits;
    total.Collapses += coarse.Collapses;
    if (coarse.Splits + coarse.Collapses == 0)
    {
      break;
    }
  }
  EXPECT_GT(total.Splits, 100u);
  EXPECT_GT(total.Collapses, 100u);
  ASSERT_EQ(carried.size(), foam.X.size());
  ASSERT_EQ(foam.V.size(), foam.X.size());
  double worst = 0.0;
  for (std::size_t v = 0; v < foam.X.size(); ++v)
  {
    worst = std::max(worst, std::abs(carried[v] - Linear(foam.X[v])));
    worst = std::max(worst, Norm(foam.V[v] - LinearVelocity(foam.X[v])));
  }
  EXPECT_LT(worst, 1e-12);
  // Relaxation moves the vertices and keeps their values: on a mesh the pass
  // no longer splits or collapses, every value is still the field at where
  // its vertex was.
  const std::vector<Vec3> x0 = foam.X;
  const FoamRemeshStats one = RemeshFoamSurface(foam, 0.3, &carried);
  EXPECT_EQ(one.Splits + one.Collapses, 0u);
  double moved = 0.0, off = 0.0;
  for (std::size_t v = 0; v < foam.X.size() && foam.X.size() == x0.size(); ++v)
  {
    moved = std::max(moved, Norm(foam.X[v] - x0[v]));
    off = std::max(off, std::abs(carried[v] - Linear(x0[v])));
  }
  EXPECT_LT(off, 1e-12);
  EXPECT_GT(moved, 0.0);
  std::printf("linear fields: splits %zu collapses %zu, worst deviation %.1e; relaxation moved up to %.3f L\n",
    total.Splits, total.Collapses, worst, moved / 0.3);
}

TEST(FoamSurfaceRemesh, EmptyVelocitiesStayEmptyAndAMismatchedScalarIsIgnored)
{
  FoamSurface foam = CubeBlock(2, 1, 1, 3);
  std::vector<double> wrong(5, 1.0);
  const FoamRemeshStats s = RemeshFoamSurface(foam, 0.1, &wrong);
  EXPECT_GT(s.Splits, 0u);
  EXPECT_TRUE(foam.V.empty());
  EXPECT_EQ(wrong, std::vector<double>(5, 1.0));
  ExpectValid(foam);
  const std::size_t nt = foam.Triangles.size();
  EXPECT_EQ(RemeshFoamSurface(foam, 0.0).Splits, 0u);
  EXPECT_EQ(RemeshFoamSurface(foam, std::nan("")).Splits, 0u);
  EXPECT_EQ(foam.Triangles.size(), nt);
}

TEST(FoamSurfaceRemesh, SphereFoamBehavesLikeTheSurfaceRemesher)
{
  // One bubble from FoamFromSurface: no border, one film; the same coarse
  // ellipsoid RemeshSurface is tested on (TestSurfaceMesh), remeshed by both.
  SurfaceMesh m = MakeIcosphere({}, 1.0, 6);
  for (Vec3& p : m.X)
  {
    p = { 1.6 * p.x, p.y, 0.7 * p.z };
  }
  FoamSurface foam = FoamFromSurface(m);
  const double v0 = FoamVolumes(foam)[0];
  const FoamRemeshStats total = Passes(foam, 0.12, 30);
  HalfedgeTopology t;
  std::string error;
  ASSERT_TRUE(BuildHalfedgeTopology(m, t, error)) << error;
  for (int pass = 0; pass < 30; ++pass)
  {
    RemeshSurface(m, t, 0.12);
  }
  FoamConnectivity c;
  BuildFoamConnectivity(foam, c);
  EXPECT_EQ(c.FilmCount, 1);
  EXPECT_EQ(std::count(c.BorderEdge.begin(), c.BorderEdge.end(), 1), 0);
  EXPECT_GT(total.Splits, 0u);
  EXPECT_GT(total.Flips, 0u);
  for (const RegionPair& r : foam.Regions)
  {
    EXPECT_EQ(r, (RegionPair{ 0, -1 }));
  }
  // A closed manifold surface still: the corner table builds.
  SurfaceMesh back;
  back.X = foam.X;
  back.Triangles = foam.Triangles;
  back.Component.assign(foam.Triangles.size(), 0);
  HalfedgeTopology check;
  EXPECT_TRUE(BuildHalfedgeTopology(back, check, error)) << error;
  const EdgeStats e = MeasureEdges(foam, 0.12);
  const double volume = FoamVolumes(foam)[0] / v0 - 1.0;
  const double surfaceVolume = ComponentVolumes(m)[0] / v0 - 1.0;
  EXPECT_GE(e.MinAngle, 3.0);
  EXPECT_LE(e.MaxAngle, 177.0);
  EXPECT_NEAR(e.Mean, 0.12, 0.3 * 0.12);
  EXPECT_GE(e.InRange, 0.95);
  EXPECT_NEAR(double(foam.Triangles.size()) / double(m.Triangles.size()), 1.0, 0.15);
  EXPECT_LT(std::abs(volume), 2e-2);
  std::printf("sphere foam: %zu triangles (RemeshSurface %zu), edges in range %.4f, mean %.3f L, angles "
              "%.2f..%.2f, volume change %.2e (RemeshSurface %.2e)\n",
    foam.Triangles.size(), m.Triangles.size(), e.InRange, e.Mean / 0.12, e.MinAngle, e.MaxAngle, volume,
    surfaceVolume);
  RecordProperty("in_range", std::to_string(e.InRange));
  RecordProperty("volume_change", Sci(volume));
}

TEST(FoamSurfaceRemesh, TimeOfOnePassAt20kTriangles)
{
  // Measured, not asserted (speed belongs in benchmarks): 2x2x2 cubes at
  // spacing h = 1/17, 20808 triangles, moved inside their faces. The first
  // pass at L does the most work; after ten, a pass is the steady state of
  // a step (few operations), next to one BuildFoamConnectivity of the same
  // foam (the best of five each).
  const int n = 17;
  const double h = 1.0 / n;
  const auto milliseconds = [](auto&& run) {
    double best = 1e300;
    for (int i = 0; i < 5; ++i)
    {
      const auto start = std::chrono::steady_clock::now();
      run();
      const std::chrono::duration<double, std::milli> took = std::chrono::steady_clock::now() - start;
      best = std::min(best, took.count());
    }
    return best;
  };
  for (const double ratio : { 1.0, 0.7, 1.5 })
  {
    FoamSurface foam = CubeBlock(2, 2, 2, n);
    PerturbInPlace(foam, 0.3 * h, 5);
    const std::size_t nt = foam.Triangles.size();
    FoamRemeshStats s;
    const auto start = std::chrono::steady_clock::now();
    s = RemeshFoamSurface(foam, ratio * h, nullptr);
    const double first =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    ExpectValid(foam);
    Passes(foam, ratio * h, 10);
    FoamRemeshStats last;
    const double steady = milliseconds([&] { last = RemeshFoamSurface(foam, ratio * h, nullptr); });
    FoamConnectivity c;
    const double build = milliseconds([&] { BuildFoamConnectivity(foam, c); });
    std::printf("L = %.1f h: first pass on %zu triangles %.1f ms (splits %zu, collapses %zu, flips %zu); steady "
                "pass on %zu triangles %.1f ms (%zu operations), BuildFoamConnectivity %.1f ms\n",
      ratio, nt, first, s.Splits, s.Collapses, s.Flips, foam.Triangles.size(), steady,
      last.Splits + last.Collapses + last.Flips, build);
    const std::string key = std::to_string(int(std::lround(10 * ratio)));
    RecordProperty("first_ms_L" + key, std::to_string(first));
    RecordProperty("steady_ms_L" + key, std::to_string(steady));
    RecordProperty("build_ms_L" + key, std::to_string(build));
  }
}
