/**
 * @file TestFoamSurfaceContact.cxx
 * @brief Contact of 3D bubbles (FoamSurfaceContact.h): voxel labels against
 * the exact power diagram of the balls a foam was built from, contacts
 * between separate spheres at known distances (and none along a wall the
 * bubbles already share), the merge of two spheres that nearly touch into a
 * double bubble with one wall and one border circle, the velocities it
 * carries, its volume change, its cost, and the refusals.
 */
#include "FoamSurfaceBuild.h"
#include "FoamSurfaceContact.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace bubbleflow;

namespace
{
const double Pi = std::acos(-1.0);

/// A grid of spacing h covering [lo, hi]^3, its origin moved off the balls'
/// symmetry by `shift` voxels so no row runs through a centre or a pole.
Grid3D CubeGrid(double lo, double hi, double h, double shift)
{
  Grid3D g;
  const int n = int(std::ceil((hi - lo) / h)) + 1;
  g.nx = g.ny = g.nz = n;
  for (int a = 0; a < 3; ++a)
  {
    g.spacing[a] = h;
    g.origin[a] = lo + shift * h * (1.0 + 0.37 * a);
  }
  return g;
}

Vec3 VoxelCentre(const Grid3D& g, std::size_t v)
{
  const std::size_t i = v % std::size_t(g.nx), j = (v / std::size_t(g.nx)) % std::size_t(g.ny),
                    k = v / (std::size_t(g.nx) * std::size_t(g.ny));
  return { g.origin[0] + double(i) * g.spacing[0], g.origin[1] + double(j) * g.spacing[1],
    g.origin[2] + double(k) * g.spacing[2] };
}

double MaxEdgeLength(const FoamSurface& foam)
{
  double longest = 0.0;
  for (const Triangle& t : foam.Triangles)
    for (int k = 0; k < 3; ++k)
      longest = std::max(longest, Norm(foam.X[t[std::size_t(k)]] - foam.X[t[std::size_t((k + 1) % 3)]]));
  return longest;
}

/// How far a foam built from balls can be from their exact power diagram:
/// the largest distance of a vertex from the sphere or radical plane its
/// film lies on, plus the chord sag of a triangle inscribed in the smallest
/// sphere (a point sum w_i x_i of three points on a sphere of radius R with
/// edges <= l is at |x - c|^2 >= R^2 - l^2 / 3, so within l^2 / (6 R)).
double BallFoamMargin(const FoamSurface& foam, const std::vector<Vec3>& c, const std::vector<double>& r)
{
  double deviation = 0.0;
  for (std::size_t t = 0; t < foam.Triangles.size(); ++t)
  {
    const RegionPair& p = foam.Regions[t];
    for (const std::size_t v : foam.Triangles[t])
    {
      const Vec3 x = foam.X[v];
      if (p[0] == -1 || p[1] == -1)
      {
        const std::size_t k = std::size_t(std::max(p[0], p[1]));
        deviation = std::max(deviation, std::abs(Norm(x - c[k]) - r[k]));
        continue;
      }
      const std::size_t a = std::size_t(p[0]), b = std::size_t(p[1]);
      const double power = Dot(x - c[a], x - c[a]) - r[a] * r[a] - Dot(x - c[b], x - c[b]) + r[b] * r[b];
      deviation = std::max(deviation, std::abs(power) / (2.0 * Norm(c[b] - c[a])));
    }
  }
  const double l = MaxEdgeLength(foam);
  const double smallest = *std::min_element(r.begin(), r.end());
  return deviation + l * l / (6.0 * smallest) + 1e-9;
}

struct PowerCheck
{
  std::size_t Clear{ 0 };         ///< voxel centres farther than the margin from every interface
  std::size_t Wrong{ 0 };         ///< of those, labelled otherwise than the power diagram says
  std::size_t WrongOutside{ 0 };  ///< of the wrong ones, outside voxels labelled as a bubble or back
};

/// Every voxel centre clear of the spheres and radical planes by `margin`
/// against the label of the power diagram of the balls restricted to their
/// union (the outside has power 0).
PowerCheck CheckPowerCells(const Grid3D& g, const std::vector<int>& labels, const std::vector<Vec3>& c,
  const std::vector<double>& r, double margin)
{
  PowerCheck check;
  for (std::size_t v = 0; v < labels.size(); ++v)
  {
    const Vec3 x = VoxelCentre(g, v);
    bool clear = true;
    int exact = -1;
    double best = 0.0;
    for (std::size_t k = 0; k < c.size() && clear; ++k)
    {
      clear = std::abs(Norm(x - c[k]) - r[k]) > margin;
      const double power = Dot(x - c[k], x - c[k]) - r[k] * r[k];
      if (power < best)
      {
        best = power;
        exact = int(k);
      }
      for (std::size_t m = k + 1; m < c.size() && clear; ++m)
      {
        const double pm = Dot(x - c[m], x - c[m]) - r[m] * r[m];
        clear = std::abs(power - pm) / (2.0 * Norm(c[m] - c[k])) > margin;
      }
    }
    if (!clear)
      continue;
    ++check.Clear;
    if (labels[v] != exact)
    {
      ++check.Wrong;
      if (labels[v] == -1 || exact == -1)
        ++check.WrongOutside;
    }
  }
  return check;
}

/// Two icospheres of radius R, `separation` apart along x, edge about L:
/// bubbles 0 (left) and 1 (right), Regions {k, -1}.
FoamSurface TwoSpheres(double R, double separation, double L)
{
  const int frequency = IcosphereFrequencyForEdgeLength(R, L);
  SurfaceMesh mesh = MakeIcosphere({ -R - 0.5 * separation, 0.0, 0.0 }, R, frequency, 0);
  AppendSurface(mesh, MakeIcosphere({ R + 0.5 * separation, 0.0, 0.0 }, R, frequency, 0));
  return FoamFromSurface(mesh);
}

/// `b` appended to `a`, its bubble ids numbered after a's.
void AppendFoam(FoamSurface& a, const FoamSurface& b)
{
  const std::size_t offset = a.X.size();
  const int shift = FoamBubbleCount(a);
  a.X.insert(a.X.end(), b.X.begin(), b.X.end());
  for (std::size_t t = 0; t < b.Triangles.size(); ++t)
  {
    const Triangle& tri = b.Triangles[t];
    a.Triangles.push_back({ tri[0] + offset, tri[1] + offset, tri[2] + offset });
    const RegionPair& r = b.Regions[t];
    a.Regions.push_back({ r[0] < 0 ? -1 : r[0] + shift, r[1] < 0 ? -1 : r[1] + shift });
  }
}

/// The winding number of closed surface component `component` of `mesh` at
/// p: 1 inside, 0 outside (sum of the signed solid angles of its triangles
/// over 4 pi, van Oosterom and Strackee's formula).
double WindingNumber(const SurfaceMesh& mesh, int component, Vec3 p)
{
  double sum = 0.0;
  for (std::size_t t = 0; t < mesh.Triangles.size(); ++t)
  {
    if (mesh.Component[t] != component)
      continue;
    const Vec3 a = mesh.X[mesh.Triangles[t][0]] - p, b = mesh.X[mesh.Triangles[t][1]] - p,
               c = mesh.X[mesh.Triangles[t][2]] - p;
    const double la = Norm(a), lb = Norm(b), lc = Norm(c);
    const double numerator = Dot(a, Cross(b, c));
    const double denominator = la * lb * lc + Dot(a, b) * lc + Dot(a, c) * lb + Dot(b, c) * la;
    sum += 2.0 * std::atan2(numerator, denominator);
  }
  return sum / (4.0 * Pi);
}

/// The bubbles on the sides of each vertex's triangles.
std::vector<std::vector<int>> VertexBubbleSets(const FoamSurface& foam)
{
  std::vector<std::vector<int>> sets(foam.X.size());
  for (std::size_t t = 0; t < foam.Triangles.size(); ++t)
    for (const std::size_t v : foam.Triangles[t])
      for (const int b : foam.Regions[t])
        if (b >= 0 && std::find(sets[v].begin(), sets[v].end(), b) == sets[v].end())
          sets[v].push_back(b);
  for (auto& s : sets)
    std::sort(s.begin(), s.end());
  return sets;
}

/// Closed curves of border edges (connected components of the border graph).
int BorderLoops(const FoamConnectivity& c)
{
  std::vector<std::vector<std::size_t>> next(c.BorderDegree.size());
  for (std::size_t e = 0; e < c.Edges.size(); ++e)
    if (c.BorderEdge[e])
    {
      next[c.Edges[e][0]].push_back(c.Edges[e][1]);
      next[c.Edges[e][1]].push_back(c.Edges[e][0]);
    }
  std::vector<char> seen(next.size(), 0);
  int loops = 0;
  for (std::size_t s = 0; s < next.size(); ++s)
  {
    if (seen[s] || next[s].empty())
      continue;
    ++loops;
    std::vector<std::size_t> stack{ s };
    seen[s] = 1;
    while (!stack.empty())
    {
      const std::size_t v = stack.back();
      stack.pop_back();
      for (const std::size_t w : next[v])
        if (!seen[w])
        {
          seen[w] = 1;
          stack.push_back(w);
        }
    }
  }
  return loops;
}

} // namespace

// ---------------------------------------------------------------------------
// LabelFoamVoxels

// A voxel-sampled volume of a smooth body differs from its volume only
// through the voxels its surface cuts, whose signed errors mostly cancel:
// for a ball of radius R/h voxels the lattice-point discrepancy is of order
// (R/h)^(3/2) points, 0.2 % of the volume at R/h = 27. 0.5 % leaves room for
// that and is ten times smaller than the error of labelling half a voxel off
// (3 (h/2) / R = 5.6 %). The rigorous bound, centres inside the body shrunk
// or grown by half a voxel's diagonal d (Steiner: |dV| <= A d + 4 pi R d^2
// + 4/3 pi d^3 for a convex body of area A and circumradius R), is checked too.
constexpr double VoxelVolumeTolerance = 0.005;

TEST(FoamSurfaceContact, LabelsOneBallAsItsPowerCell)
{
  const std::vector<Vec3> c{ { 0.0, 0.0, 0.0 } };
  const std::vector<double> r{ 1.0 };
  FoamSurface foam;
  std::string error;
  ASSERT_TRUE(MakeBallFoam(c, r, 0.1, foam, error)) << error;
  const double h = 0.037;
  const Grid3D g = CubeGrid(-1.2, 1.2, h, 0.31);
  std::vector<int> labels;
  ASSERT_TRUE(LabelFoamVoxels(foam, g, labels, error)) << error;
  ASSERT_EQ(labels.size(), g.Size());

  const std::size_t inside = std::size_t(std::count(labels.begin(), labels.end(), 0));
  EXPECT_EQ(std::count_if(labels.begin(), labels.end(), [](int l) { return l != 0 && l != -1; }), 0);
  EXPECT_EQ(labels.front(), -1);
  EXPECT_EQ(labels.back(), -1);

  const double volume = FoamVolumes(foam)[0];
  const double voxelVolume = double(inside) * g.VoxelVolume();
  const double relative = std::abs(voxelVolume - volume) / volume;
  const double d = 0.5 * std::sqrt(3.0) * h;
  const double steiner = FoamArea(foam) * d + 4.0 * Pi * d * d + 4.0 / 3.0 * Pi * d * d * d;
  std::printf("[ one ball ] %zu voxels of %zu, voxel volume %.6f, foam volume %.6f, relative %.2e (steiner bound "
              "%.2e)\n",
    inside, labels.size(), voxelVolume, volume, relative, steiner / volume);
  EXPECT_LT(std::abs(voxelVolume - volume), steiner);
  EXPECT_LT(relative, VoxelVolumeTolerance);

  const double margin = BallFoamMargin(foam, c, r);
  const PowerCheck check = CheckPowerCells(g, labels, c, r, margin);
  std::printf("[ one ball ] margin %.2e: %zu clear voxels, %zu wrong\n", margin, check.Clear, check.Wrong);
  EXPECT_GT(check.Clear, labels.size() * 9 / 10);
  EXPECT_EQ(check.Wrong, 0u);
}

TEST(FoamSurfaceContact, LabelsADoubleBubbleAsItsPowerCells)
{
  const std::vector<Vec3> c{ { -0.6, 0.0, 0.0 }, { 0.6, 0.0, 0.0 } };
  const std::vector<double> r{ 1.0, 0.8 };
  FoamSurface foam;
  std::string error;
  ASSERT_TRUE(MakeBallFoam(c, r, 0.1, foam, error)) << error;
  const double h = 0.041;
  const Grid3D g = CubeGrid(-1.8, 1.6, h, 0.23);
  std::vector<int> labels;
  ASSERT_TRUE(LabelFoamVoxels(foam, g, labels, error)) << error;

  std::size_t count[3] = { 0, 0, 0 };
  for (const int l : labels)
  {
    ASSERT_GE(l, -1);
    ASSERT_LE(l, 1);
    ++count[l + 1];
  }
  // The wall is flat and normal to x, so its voxels come in whole layers:
  // the voxel boundary between the two bubbles is the mid-plane x_b between
  // the last voxel centre before the wall's plane x_w and the first after,
  // which moves (x_w - x_b) A_wall from bubble 0 to bubble 1 (up to half a
  // voxel times the wall's area, 1.5 % of bubble 1 here: not noise that
  // cancels). That layer is taken out before the comparison.
  const double ra = r[0], rb = r[1], d = Norm(c[1] - c[0]);
  const double xw = c[0].x + (d * d + ra * ra - rb * rb) / (2.0 * d);
  const double first = std::floor((xw - g.origin[0]) / h) + 1.0; // first voxel centre past the wall
  const double xb = g.origin[0] + (first - 0.5) * h;
  double wallArea = 0.0;
  for (std::size_t t = 0; t < foam.Triangles.size(); ++t)
    if (foam.Regions[t] == RegionPair{ 0, 1 })
    {
      const Triangle& tri = foam.Triangles[t];
      wallArea += 0.5 * Norm(Cross(foam.X[tri[1]] - foam.X[tri[0]], foam.X[tri[2]] - foam.X[tri[0]]));
    }
  const double layer = (xw - xb) * wallArea; // voxel volume bubble 1 gains from bubble 0
  const std::vector<double> volumes = FoamVolumes(foam);
  for (int k = 0; k < 2; ++k)
  {
    const double voxelVolume = double(count[k + 1]) * g.VoxelVolume();
    const double corrected = voxelVolume - (k == 1 ? layer : -layer);
    const double raw = std::abs(voxelVolume - volumes[std::size_t(k)]) / volumes[std::size_t(k)];
    const double relative = std::abs(corrected - volumes[std::size_t(k)]) / volumes[std::size_t(k)];
    std::printf("[ double ] bubble %d: %zu voxels, voxel volume %.6f, foam volume %.6f, relative %.2e, %.2e without "
                "the wall's layer (%.2e)\n",
      k, count[k + 1], voxelVolume, volumes[std::size_t(k)], raw, relative, layer / volumes[std::size_t(k)]);
    EXPECT_LT(relative, VoxelVolumeTolerance) << "bubble " << k;
  }

  const double margin = BallFoamMargin(foam, c, r);
  const PowerCheck check = CheckPowerCells(g, labels, c, r, margin);
  std::printf("[ double ] margin %.2e: %zu clear voxels, %zu wrong (%zu at the outside)\n", margin, check.Clear,
    check.Wrong, check.WrongOutside);
  EXPECT_GT(check.Clear, labels.size() * 9 / 10);
  EXPECT_EQ(check.Wrong, 0u);
}

TEST(FoamSurfaceContact, LabelsRaysThroughVerticesAndEdgesConsistently)
{
  // An octahedron of exactly representable vertices with voxel rows running
  // through its vertices and along the projections of its edges: a
  // perturbation that decided a shared edge twice (or not at all) would
  // leave a row labelled inside beyond the octahedron, or outside in it.
  FoamSurface foam;
  foam.X = { { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 }, { 0, 0, 1 }, { 0, 0, -1 } };
  foam.Triangles = { { 0, 2, 4 }, { 2, 1, 4 }, { 1, 3, 4 }, { 3, 0, 4 }, { 2, 0, 5 }, { 1, 2, 5 }, { 3, 1, 5 },
    { 0, 3, 5 } };
  foam.Regions.assign(foam.Triangles.size(), { 0, -1 });
  std::string error;
  ASSERT_TRUE(ValidateFoam(foam, error)) << error;
  Grid3D g;
  g.nx = g.ny = g.nz = 17;
  for (int a = 0; a < 3; ++a)
  {
    g.origin[a] = -2.0;
    g.spacing[a] = 0.25;
  }
  std::vector<int> labels;
  ASSERT_TRUE(LabelFoamVoxels(foam, g, labels, error)) << error;
  std::size_t wrong = 0, inside = 0;
  for (std::size_t v = 0; v < labels.size(); ++v)
  {
    const Vec3 x = VoxelCentre(g, v);
    const double l1 = std::abs(x.x) + std::abs(x.y) + std::abs(x.z);
    inside += labels[v] == 0;
    // On the surface (|x|_1 = 1) either answer is right.
    if (std::abs(l1 - 1.0) > 1e-12 && labels[v] != (l1 < 1.0 ? 0 : -1))
      ++wrong;
  }
  EXPECT_EQ(wrong, 0u);
  EXPECT_GT(inside, 0u);
}

// ---------------------------------------------------------------------------
// FindFoamContacts

// Two icospheres of radius 1 at edge L = 0.1. A vertex of one lies on its
// sphere and the other's triangles lie inside theirs, so no distance is
// below the separation s; the nearest vertex is within l / sqrt(3) of the
// line of centres (l the longest edge), where each sphere has curved away
// by at most l^2 / (6 R), plus the other's chord sag l^2 / (6 R): at most
// s + l^2 / (2 R).
TEST(FoamSurfaceContact, FindsTwoSpheresThatNearlyTouch)
{
  const double L = 0.1, R = 1.0, s = 0.3 * L;
  const FoamSurface foam = TwoSpheres(R, s, L);
  FoamConnectivity c;
  BuildFoamConnectivity(foam, c);
  const double l = MaxEdgeLength(foam);

  const std::vector<FoamContact> contacts = FindFoamContacts(foam, c, 0.5 * L);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].A, 0);
  EXPECT_EQ(contacts[0].B, 1);
  std::printf("[ contact ] separation %.4f: distance %.5f (bound %.5f), %zu vertices within 0.5 L\n", s,
    contacts[0].Distance, s + l * l / (2.0 * R), contacts[0].Vertices);
  EXPECT_GE(contacts[0].Distance, s * (1.0 - 1e-9));
  EXPECT_LE(contacts[0].Distance, s + l * l / (2.0 * R));
  EXPECT_GE(contacts[0].Vertices, 2u); // at least one vertex of each side

  // Below the separation nothing is within the gap.
  EXPECT_TRUE(FindFoamContacts(foam, c, 0.9 * s).empty());
  EXPECT_TRUE(FindFoamContacts(foam, c, 0.0).empty());
}

TEST(FoamSurfaceContact, FindsNothingBetweenSpheresFarApart)
{
  const double L = 0.1;
  const FoamSurface foam = TwoSpheres(1.0, 3.0 * L, L);
  FoamConnectivity c;
  BuildFoamConnectivity(foam, c);
  EXPECT_TRUE(FindFoamContacts(foam, c, 0.5 * L).empty());
  // The same pair is found once the gap reaches the separation.
  const std::vector<FoamContact> wide = FindFoamContacts(foam, c, 3.5 * L);
  ASSERT_EQ(wide.size(), 1u);
  EXPECT_GE(wide[0].Distance, 3.0 * L * (1.0 - 1e-9));
}

TEST(FoamSurfaceContact, IgnoresTheBorderADoubleBubbleAlreadyShares)
{
  // The outer films of a double bubble meet at its border, here at about
  // 106 degrees (balls of radius 1 whose centres are 1.2 apart): with the
  // exclusion off (kContactBorderRings 0) the vertices next to the border
  // come within 0.4 L of the other film and 38 of them are reported at a
  // gap of 0.5 L; with one ring, gaps from L on still report. A third sphere
  // 0.3 L from bubble 1 is a contact, and the only one.
  const double L = 0.1;
  FoamSurface foam;
  std::string error;
  ASSERT_TRUE(MakeBallFoam({ { -0.6, 0.0, 0.0 }, { 0.6, 0.0, 0.0 } }, { 1.0, 1.0 }, L, foam, error)) << error;
  FoamConnectivity c;
  BuildFoamConnectivity(foam, c);
  EXPECT_TRUE(FindFoamContacts(foam, c, 0.5 * L).empty());
  EXPECT_TRUE(FindFoamContacts(foam, c, 1.0 * L).empty());

  const double s = 0.3 * L;
  SurfaceMesh third = MakeIcosphere({ 0.6 + 1.0 + s + 0.5, 0.0, 0.0 }, 0.5, IcosphereFrequencyForEdgeLength(0.5, L));
  AppendFoam(foam, FoamFromSurface(third));
  ASSERT_TRUE(ValidateFoam(foam, error)) << error;
  BuildFoamConnectivity(foam, c);
  const std::vector<FoamContact> contacts = FindFoamContacts(foam, c, 0.5 * L);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].A, 1);
  EXPECT_EQ(contacts[0].B, 2);
  std::printf("[ contact ] double bubble + sphere %.4f away: distance %.5f\n", s, contacts[0].Distance);
  // MakeBallFoam's vertices lie on the unit sphere and the small sphere's
  // triangles inside its own: at least s, and the two curve away within a
  // couple of edges.
  EXPECT_GE(contacts[0].Distance, s * (1.0 - 1e-6));
  EXPECT_LE(contacts[0].Distance, s + L);
}

// ---------------------------------------------------------------------------
// MergeFoamContacts

namespace
{
/// Two spheres of radius R, s apart, merged at edge L with a gap of 0.3 L:
/// one double bubble with a wall and a border circle, velocities carried,
/// volumes within 3 %, no film of one inside the other, no contact left.
void CheckMergedSpheres(double R, double s, double L, FoamMergeStats& stats)
{
  FoamSurface foam = TwoSpheres(R, s, L);
  // Approaching each other: the wall should carry the mean, zero.
  foam.V.assign(foam.X.size(), Vec3{});
  for (std::size_t v = 0; v < foam.X.size(); ++v)
    foam.V[v] = foam.X[v].x < 0.0 ? Vec3{ 1.0, 0.0, 0.0 } : Vec3{ -1.0, 0.0, 0.0 };
  const std::vector<double> before = FoamVolumes(foam);
  const FoamSurface original = foam;

  std::string error;
  ASSERT_TRUE(MergeFoamContacts(foam, L, 0.3 * L, error, &stats)) << error;
  ASSERT_TRUE(ValidateFoam(foam, error)) << error;
  EXPECT_EQ(FoamBubbleCount(foam), 2);

  // One wall {0, 1}.
  const auto wall = std::count(foam.Regions.begin(), foam.Regions.end(), RegionPair{ 0, 1 });
  EXPECT_GT(wall, 0);
  double wallArea = 0.0;
  for (std::size_t t = 0; t < foam.Triangles.size(); ++t)
    if (foam.Regions[t] == RegionPair{ 0, 1 })
    {
      const Triangle& tri = foam.Triangles[t];
      wallArea += 0.5 * Norm(Cross(foam.X[tri[1]] - foam.X[tri[0]], foam.X[tri[2]] - foam.X[tri[0]]));
    }

  // One closed border: every border edge has the three films, every border
  // vertex two border edges (no corner), one connected curve.
  FoamConnectivity c;
  BuildFoamConnectivity(foam, c);
  std::size_t borderEdges = 0, badEdges = 0;
  for (std::size_t e = 0; e < c.Edges.size(); ++e)
  {
    if (!c.BorderEdge[e])
      continue;
    ++borderEdges;
    std::vector<RegionPair> pairs;
    for (std::size_t i = c.EdgeStart[e]; i < c.EdgeStart[e + 1]; ++i)
      pairs.push_back(foam.Regions[c.EdgeTriangles[i]]);
    std::sort(pairs.begin(), pairs.end());
    const std::vector<RegionPair> expected{ { 0, -1 }, { 0, 1 }, { 1, -1 } };
    if (pairs != expected)
      ++badEdges;
  }
  std::size_t corners = 0;
  for (std::size_t v = 0; v < foam.X.size(); ++v)
    corners += c.IsCorner(v);
  EXPECT_GT(borderEdges, 0u);
  EXPECT_EQ(badEdges, 0u);
  EXPECT_EQ(corners, 0u);
  EXPECT_EQ(BorderLoops(c), 1);

  const std::vector<double> after = FoamVolumes(foam);
  double worst = 0.0;
  for (int k = 0; k < 2; ++k)
    worst = std::max(worst, std::abs(after[std::size_t(k)] - before[std::size_t(k)]) / before[std::size_t(k)]);
  std::printf("[ merge ] R %.2f, s %.3f: grid %d x %d x %d, %zu gap voxels closed, %zu trapped; %zu -> %zu vertices, wall %ld "
              "triangles (area %.4f, a disk of radius %.3f), %zu border edges; volumes %.5f %.5f -> %.5f %.5f "
              "(worst relative change %.2e)\n",
    R, s, stats.Grid.nx, stats.Grid.ny, stats.Grid.nz, stats.ClosedVoxels, stats.PocketVoxels, original.X.size(),
    foam.X.size(), long(wall), wallArea, std::sqrt(wallArea / Pi), borderEdges, before[0], before[1], after[0],
    after[1], worst);
  // Voxels of L / 1.5 on a unit sphere: about a percent (the solver's
  // volume correction restores it).
  EXPECT_LT(worst, 0.03);

  // The films do not cross: no vertex of one bubble's outer film lies
  // inside the other (winding number of the other's closed surface; 0
  // without summing outside its bounding box, which holds its hull: with a
  // wall normal to x, a vertex off the wall is only in the other's box if
  // the films cross).
  const SurfaceMesh bubbles = FoamBubbles(foam);
  const auto sets = VertexBubbleSets(foam);
  Vec3 lo[2] = { { HUGE_VAL, HUGE_VAL, HUGE_VAL }, { HUGE_VAL, HUGE_VAL, HUGE_VAL } };
  Vec3 hi[2] = { -1.0 * lo[0], -1.0 * lo[1] };
  for (std::size_t t = 0; t < bubbles.Triangles.size(); ++t)
    for (const std::size_t v : bubbles.Triangles[t])
    {
      const int k = bubbles.Component[t];
      const Vec3 x = bubbles.X[v];
      lo[k] = { std::min(lo[k].x, x.x), std::min(lo[k].y, x.y), std::min(lo[k].z, x.z) };
      hi[k] = { std::max(hi[k].x, x.x), std::max(hi[k].y, x.y), std::max(hi[k].z, x.z) };
    }
  std::size_t crossing = 0, measured = 0;
  double deepest = 0.0;
  for (std::size_t v = 0; v < foam.X.size(); ++v)
  {
    if (sets[v].size() != 1)
      continue; // on the wall or the border: on both boundaries
    const int other = 1 - sets[v][0];
    const Vec3 x = foam.X[v];
    if (x.x < lo[other].x || x.y < lo[other].y || x.z < lo[other].z || x.x > hi[other].x || x.y > hi[other].y ||
      x.z > hi[other].z)
      continue;
    ++measured;
    const double w = WindingNumber(bubbles, other, x);
    deepest = std::max(deepest, w);
    crossing += w > 0.5;
  }
  std::printf("[ merge ] %zu outer-film vertices inside the other bubble's box, largest winding number %.2e\n",
    measured, deepest);
  EXPECT_EQ(crossing, 0u) << "largest winding number " << deepest << " of " << measured;

  // Velocities: a vertex of one bubble only moves as that sphere did, a
  // wall or border vertex with the mean of the two (zero).
  ASSERT_EQ(foam.V.size(), foam.X.size());
  std::size_t wrongVelocity = 0;
  for (std::size_t v = 0; v < foam.X.size(); ++v)
  {
    const Vec3 expected = sets[v].size() == 2 ? Vec3{} : Vec3{ sets[v][0] == 0 ? 1.0 : -1.0, 0.0, 0.0 };
    wrongVelocity += Norm(foam.V[v] - expected) > 1e-12;
  }
  EXPECT_EQ(wrongVelocity, 0u);

  // The contact is gone: what remains close lies at the new border.
  EXPECT_TRUE(FindFoamContacts(foam, c, 0.3 * L).empty());
}

} // namespace

TEST(FoamSurfaceContact, MergesTwoSpheresTouchingOnTheGrid)
{
  // Unit spheres 0.2 L apart: the merge grid is centred on the pair with an
  // even count of voxels along x, so its voxel centres sit half a voxel
  // either side of the gap and the two bubbles' voxels touch directly.
  FoamMergeStats stats;
  CheckMergedSpheres(1.0, 0.02, 0.1, stats);
  EXPECT_EQ(stats.ClosedVoxels, 0u);
}

TEST(FoamSurfaceContact, MergesTwoSpheresAcrossAClosedVoxelLayer)
{
  // Radius 1.02: an odd count of voxels along x puts a row of voxel centres
  // in the 0.02 gap itself; those outside voxels have the two bubbles one
  // voxel either side and are closed.
  FoamMergeStats stats;
  CheckMergedSpheres(1.02, 0.02, 0.1, stats);
  EXPECT_GT(stats.ClosedVoxels, 0u);
}

TEST(FoamSurfaceContact, FillsTheOutsideTheMergeTraps)
{
  // Two blocks of voxels (unsmoothed surface nets, so the films are the
  // voxel faces) one voxel apart, with a pit 2 voxels deep and 4 x 4 wide in
  // bubble 1's face. At edge length 1.5 the merge grid has the blocks'
  // voxel size, so the gap layer (12 x 12 voxels less the pit's 4 x 4) has a
  // bubble voxel on either side along x and is closed; the gap in front of
  // the pit is 3 voxels thick along x and stays open, and with the layer
  // around it closed it is cut off from the outside: 4 x 4 x 3 trapped
  // voxels, which must become bubble, not a bubble of outside.
  LabelVolume blocks;
  Grid3D& g = blocks.Grid;
  g.nx = 24;
  g.ny = g.nz = 16;
  blocks.Labels.assign(g.Size(), -1);
  auto at = [&](int i, int j, int k) -> int& { return blocks.Labels[std::size_t((k * g.ny + j) * g.nx + i)]; };
  const auto inPit = [](int j, int k) { return j >= 6 && j <= 9 && k >= 6 && k <= 9; };
  for (int k = 2; k <= 13; ++k)
    for (int j = 2; j <= 13; ++j)
    {
      for (int i = 2; i <= 9; ++i)
        at(i, j, k) = 0;
      for (int i = inPit(j, k) ? 13 : 11; i <= 20; ++i)
        at(i, j, k) = 1;
    }
  FoamSurface foam;
  std::string error;
  LabelSurfaceOptions exact;
  exact.SmoothingIterations = 0;
  ASSERT_TRUE(ExtractLabelSurface(blocks, foam, error, exact)) << error;

  FoamMergeStats stats;
  ASSERT_TRUE(MergeFoamContacts(foam, 1.5, 0.0, error, &stats)) << error;
  ASSERT_TRUE(ValidateFoam(foam, error)) << error;
  EXPECT_EQ(stats.ClosedVoxels, 12u * 12u - 16u);
  EXPECT_EQ(stats.PocketVoxels, 4u * 4u * 3u);
  EXPECT_GT(std::count(foam.Regions.begin(), foam.Regions.end(), RegionPair{ 0, 1 }), 0);

  // The trapped voxels' centres now lie in a bubble.
  Grid3D pit;
  pit.nx = 3;
  pit.ny = pit.nz = 4;
  pit.origin[0] = 10.0;
  pit.origin[1] = pit.origin[2] = 6.0;
  std::vector<int> labels;
  ASSERT_TRUE(LabelFoamVoxels(foam, pit, labels, error)) << error;
  EXPECT_EQ(std::count(labels.begin(), labels.end(), -1), 0);
  // The wall's rim is a border.
  FoamConnectivity c;
  BuildFoamConnectivity(foam, c);
  EXPECT_GE(BorderLoops(c), 1);
}

TEST(FoamSurfaceContact, LeavesSpheresApartSeparate)
{
  // 3 L apart with a gap of 0.3 L nothing is closed: still two separate
  // bubbles, no wall, no border.
  const double L = 0.1;
  FoamSurface foam = TwoSpheres(1.0, 3.0 * L, L);
  foam.V.clear(); // at rest: nothing to carry
  std::string error;
  FoamMergeStats stats;
  ASSERT_TRUE(MergeFoamContacts(foam, L, 0.3 * L, error, &stats)) << error;
  EXPECT_EQ(stats.ClosedVoxels, 0u);
  EXPECT_EQ(FoamBubbleCount(foam), 2);
  EXPECT_EQ(std::count(foam.Regions.begin(), foam.Regions.end(), RegionPair{ 0, 1 }), 0);
  FoamConnectivity c;
  BuildFoamConnectivity(foam, c);
  EXPECT_EQ(std::count(c.BorderEdge.begin(), c.BorderEdge.end(), 1), 0);
  EXPECT_TRUE(foam.V.empty());
}

TEST(FoamSurfaceContact, TimesLabellingAndMergingTwoUnitBalls)
{
  const double L = 0.1;
  FoamSurface foam = TwoSpheres(1.0, 0.2 * L, L);
  const std::size_t vertices = foam.X.size();
  std::string error;

  Grid3D g;
  const double h = L / kMergeVoxelsPerEdge;
  g.nx = int(std::ceil(4.02 / h)) + 5;
  g.ny = g.nz = int(std::ceil(2.0 / h)) + 5;
  for (int a = 0; a < 3; ++a)
  {
    g.spacing[a] = h;
    g.origin[a] = -0.5 * (a == 0 ? g.nx - 1 : g.ny - 1) * h;
  }
  std::vector<int> labels;
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(LabelFoamVoxels(foam, g, labels, error)) << error;
  const auto t1 = std::chrono::steady_clock::now();
  ASSERT_TRUE(MergeFoamContacts(foam, L, 0.3 * L, error)) << error;
  const auto t2 = std::chrono::steady_clock::now();
  const double label = std::chrono::duration<double>(t1 - t0).count();
  const double merge = std::chrono::duration<double>(t2 - t1).count();
  std::printf("[ timing ] two unit balls at L = %.2f (%zu vertices): LabelFoamVoxels %.1f ms on %d x %d x %d, "
              "MergeFoamContacts %.1f ms (%zu vertices after)\n",
    L, vertices, 1e3 * label, g.nx, g.ny, g.nz, 1e3 * merge, foam.X.size());
  EXPECT_EQ(FoamBubbleCount(foam), 2);
}

// ---------------------------------------------------------------------------
// Refusals

TEST(FoamSurfaceContact, RefusesBadInput)
{
  const double L = 0.1;
  FoamSurface foam = TwoSpheres(1.0, 0.2 * L, L);
  std::string error;
  std::vector<int> labels;

  Grid3D huge;
  huge.nx = huge.ny = huge.nz = 1 << 10; // 2^30 voxels, above the cap
  EXPECT_FALSE(LabelFoamVoxels(foam, huge, labels, error));
  EXPECT_NE(error.find("voxels"), std::string::npos) << error;

  Grid3D empty;
  EXPECT_FALSE(LabelFoamVoxels(foam, empty, labels, error));

  Grid3D small;
  small.nx = small.ny = small.nz = 4;
  small.spacing[1] = 0.0;
  EXPECT_FALSE(LabelFoamVoxels(foam, small, labels, error));
  EXPECT_NE(error.find("spacing"), std::string::npos) << error;

  FoamSurface open = foam;
  open.Triangles.pop_back();
  open.Regions.pop_back();
  small.spacing[1] = 1.0;
  EXPECT_FALSE(LabelFoamVoxels(open, small, labels, error));
  EXPECT_NE(error.find("cannot label"), std::string::npos) << error;

  const FoamSurface kept = foam;
  EXPECT_FALSE(MergeFoamContacts(foam, 0.0, 0.03, error));
  EXPECT_FALSE(MergeFoamContacts(foam, std::nan(""), 0.03, error));
  EXPECT_FALSE(MergeFoamContacts(foam, L, -1.0, error));
  EXPECT_FALSE(MergeFoamContacts(foam, 1e-4, 0.03, error)); // 2^26 voxels are not enough
  EXPECT_NE(error.find("larger edge length"), std::string::npos) << error;
  EXPECT_FALSE(MergeFoamContacts(open, L, 0.03, error));
  EXPECT_EQ(foam.X.size(), kept.X.size());
  EXPECT_EQ(foam.Triangles, kept.Triangles);
}
