/**
 * @file TestMaskTopology.cxx
 * @brief Topology of voxel masks against the theory: chi = 2 - 2g per closed
 * surface (ball, solid torus, two-holed slab, two balls, hollow shell), the
 * chosen (26 inside, 6 outside) connectivity at diagonal contacts, the
 * octant-table Euler characteristic against a brute-force count of the
 * cubical complex, and the bad inputs.
 */
#include "MaskTopology.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

using namespace bubbleflow;

namespace
{

Grid3D MakeGrid(int nx, int ny, int nz)
{
  Grid3D g;
  g.nx = nx;
  g.ny = ny;
  g.nz = nz;
  return g;
}

std::vector<std::uint8_t> Fill(const Grid3D& g, const std::function<bool(double, double, double)>& in)
{
  std::vector<std::uint8_t> mask(g.Size(), 0);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        mask[(static_cast<std::size_t>(k) * g.ny + j) * g.nx + i] = in(i, j, k) ? 1 : 0;
  return mask;
}

MaskTopology Topology(const Grid3D& g, const std::vector<std::uint8_t>& mask)
{
  MaskTopology t;
  std::string error;
  EXPECT_TRUE(ComputeMaskTopology(g, mask.data(), t, error)) << error;
  return t;
}

/// chi of the solid by listing every vertex, edge, face and cube of the
/// union of closed voxel cubes (sets of lattice cells in doubled coordinates).
long long BruteForceSolidEuler(const Grid3D& g, const std::vector<std::uint8_t>& mask)
{
  std::set<std::tuple<int, int, int>> cells[4]; // by dimension
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
      {
        if (!mask[(static_cast<std::size_t>(k) * g.ny + j) * g.nx + i])
          continue;
        // A cell of the cube's closure: doubled coordinates 2i + {0,1,2};
        // its dimension is the number of odd coordinates.
        for (int c = 0; c < 3; ++c)
          for (int b = 0; b < 3; ++b)
            for (int a = 0; a < 3; ++a)
            {
              const int dim = (a == 1) + (b == 1) + (c == 1);
              cells[dim].insert({ 2 * i + a, 2 * j + b, 2 * k + c });
            }
      }
  return static_cast<long long>(cells[0].size()) - static_cast<long long>(cells[1].size()) +
    static_cast<long long>(cells[2].size()) - static_cast<long long>(cells[3].size());
}

/// 26-connected inside and 6-connected outside components by breadth-first
/// search over voxels, the region beyond the volume counted as one outside
/// component joined to every outside voxel on the volume's boundary.
std::pair<long long, long long> BruteForceComponents(const Grid3D& g,
  const std::vector<std::uint8_t>& mask)
{
  std::vector<int> seen(mask.size(), 0);
  auto at = [&g](int i, int j, int k) {
    return (static_cast<std::size_t>(k) * g.ny + j) * g.nx + i;
  };
  long long inside = 0, outside = 1; // the exterior
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
      {
        if (seen[at(i, j, k)])
          continue;
        const bool in = mask[at(i, j, k)] != 0;
        bool touchesBoundary = false;
        std::vector<std::tuple<int, int, int>> stack{ { i, j, k } };
        seen[at(i, j, k)] = 1;
        while (!stack.empty())
        {
          auto [x, y, z] = stack.back();
          stack.pop_back();
          if (x == 0 || y == 0 || z == 0 || x == g.nx - 1 || y == g.ny - 1 || z == g.nz - 1)
            touchesBoundary = true;
          for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx)
              {
                const int steps = (dx != 0) + (dy != 0) + (dz != 0);
                if (steps == 0 || (!in && steps > 1))
                  continue;
                const int a = x + dx, b = y + dy, c = z + dz;
                if (a < 0 || b < 0 || c < 0 || a >= g.nx || b >= g.ny || c >= g.nz)
                  continue;
                const std::size_t w = at(a, b, c);
                if (!seen[w] && (mask[w] != 0) == in)
                {
                  seen[w] = 1;
                  stack.push_back({ a, b, c });
                }
              }
        }
        if (in)
          ++inside;
        else if (!touchesBoundary)
          ++outside; // a cavity; boundary regions are the exterior
      }
  return { inside, outside };
}

} // namespace

TEST(MaskTopology, BallIsOneSphere)
{
  const Grid3D g = MakeGrid(32, 32, 32);
  const auto mask = Fill(g, [](double x, double y, double z) {
    return (x - 15.5) * (x - 15.5) + (y - 15.5) * (y - 15.5) + (z - 15.5) * (z - 15.5) <= 100.0;
  });
  const MaskTopology t = Topology(g, mask);
  EXPECT_EQ(t.EulerCharacteristic, 2);
  EXPECT_EQ(t.InsideComponents, 1);
  EXPECT_EQ(t.OutsideComponents, 1);
  EXPECT_EQ(t.Surfaces, 1);
  EXPECT_EQ(t.Genus, 0);
}

TEST(MaskTopology, SolidTorusHasGenusOne)
{
  // Ring radius 12, tube radius 4, axis z.
  const Grid3D g = MakeGrid(40, 40, 16);
  const auto mask = Fill(g, [](double x, double y, double z) {
    const double rho = std::hypot(x - 19.5, y - 19.5) - 12.0;
    return rho * rho + (z - 7.5) * (z - 7.5) <= 16.0;
  });
  const MaskTopology t = Topology(g, mask);
  EXPECT_EQ(t.EulerCharacteristic, 0);
  EXPECT_EQ(t.Surfaces, 1);
  EXPECT_EQ(t.Genus, 1);
}

TEST(MaskTopology, SlabWithTwoHolesHasGenusTwo)
{
  const Grid3D g = MakeGrid(40, 24, 12);
  const auto mask = Fill(g, [](double x, double y, double z) {
    const bool slab = x >= 4 && x <= 35 && y >= 4 && y <= 19 && z >= 3 && z <= 8;
    const bool hole1 = x >= 9 && x <= 15 && y >= 9 && y <= 14;
    const bool hole2 = x >= 24 && x <= 30 && y >= 9 && y <= 14;
    return slab && !hole1 && !hole2;
  });
  const MaskTopology t = Topology(g, mask);
  EXPECT_EQ(t.EulerCharacteristic, -2);
  EXPECT_EQ(t.Surfaces, 1);
  EXPECT_EQ(t.Genus, 2);
}

TEST(MaskTopology, TwoSeparateBallsAreTwoSpheres)
{
  const Grid3D g = MakeGrid(48, 24, 24);
  const auto mask = Fill(g, [](double x, double y, double z) {
    const double dy = y - 11.5, dz = z - 11.5;
    return (x - 11.5) * (x - 11.5) + dy * dy + dz * dz <= 64.0 ||
      (x - 35.5) * (x - 35.5) + dy * dy + dz * dz <= 64.0;
  });
  const MaskTopology t = Topology(g, mask);
  EXPECT_EQ(t.EulerCharacteristic, 4);
  EXPECT_EQ(t.InsideComponents, 2);
  EXPECT_EQ(t.Surfaces, 2);
  EXPECT_EQ(t.Genus, 0);
}

TEST(MaskTopology, HollowShellHasTwoSurfaces)
{
  const Grid3D g = MakeGrid(32, 32, 32);
  const auto mask = Fill(g, [](double x, double y, double z) {
    const double r2 = (x - 15.5) * (x - 15.5) + (y - 15.5) * (y - 15.5) + (z - 15.5) * (z - 15.5);
    return r2 <= 144.0 && r2 > 36.0;
  });
  const MaskTopology t = Topology(g, mask);
  EXPECT_EQ(t.EulerCharacteristic, 4);
  EXPECT_EQ(t.InsideComponents, 1);
  EXPECT_EQ(t.OutsideComponents, 2); // the exterior and the cavity
  EXPECT_EQ(t.Surfaces, 2);
  EXPECT_EQ(t.Genus, 0);
}

TEST(MaskTopology, VolumeFacesCloseTheShape)
{
  // All inside: the box's surface, one sphere. A ball cut by a face of the
  // volume is closed along it: still one sphere.
  const Grid3D g = MakeGrid(10, 12, 14);
  const MaskTopology all = Topology(g, std::vector<std::uint8_t>(g.Size(), 1));
  EXPECT_EQ(all.EulerCharacteristic, 2);
  EXPECT_EQ(all.Genus, 0);
  const auto cut = Fill(g, [](double x, double y, double z) {
    return x * x + (y - 6) * (y - 6) + (z - 7) * (z - 7) <= 25.0;
  });
  const MaskTopology t = Topology(g, cut);
  EXPECT_EQ(t.EulerCharacteristic, 2);
  EXPECT_EQ(t.Genus, 0);
}

TEST(MaskTopology, DiagonalContactsFollowTheChosenConnectivity)
{
  // Two voxels sharing only an edge: one 26-connected part, one surface.
  {
    const Grid3D g = MakeGrid(4, 4, 3);
    std::vector<std::uint8_t> mask(g.Size(), 0);
    mask[(1 * 4 + 1) * 4 + 1] = 1;
    mask[(1 * 4 + 2) * 4 + 2] = 1;
    const MaskTopology t = Topology(g, mask);
    EXPECT_EQ(t.InsideComponents, 1);
    EXPECT_EQ(t.EulerCharacteristic, 2);
    EXPECT_EQ(t.Genus, 0);
  }
  // Four voxels around an empty column, touching only along edges: a ring
  // closed through edges, a handle under 26-connectivity.
  {
    const Grid3D g = MakeGrid(5, 5, 3);
    std::vector<std::uint8_t> mask(g.Size(), 0);
    for (auto [i, j] : { std::pair{ 2, 1 }, std::pair{ 1, 2 }, std::pair{ 3, 2 }, std::pair{ 2, 3 } })
      mask[(1 * 5 + j) * 5 + i] = 1;
    const MaskTopology t = Topology(g, mask);
    EXPECT_EQ(t.InsideComponents, 1);
    EXPECT_EQ(t.OutsideComponents, 1);
    EXPECT_EQ(t.Genus, 1);
  }
}

TEST(MaskTopology, EulerAndComponentsMatchBruteForceOnRandomMasks)
{
  std::mt19937 rng(13);
  for (int trial = 0; trial < 80; ++trial)
  {
    const Grid3D g = MakeGrid(1 + trial % 11, 2 + trial % 7, 1 + trial % 9);
    std::bernoulli_distribution inside(0.25 + 0.5 * (trial % 3) / 2.0);
    std::vector<std::uint8_t> mask(g.Size());
    for (auto& m : mask)
      m = inside(rng) ? 1 : 0;
    mask[0] = 1; // at least one inside voxel
    const MaskTopology t = Topology(g, mask);
    EXPECT_EQ(t.EulerCharacteristic, 2 * BruteForceSolidEuler(g, mask)) << "trial " << trial;
    const auto [parts, regions] = BruteForceComponents(g, mask);
    EXPECT_EQ(t.InsideComponents, parts) << "trial " << trial;
    EXPECT_EQ(t.OutsideComponents, regions) << "trial " << trial;
    EXPECT_GE(t.Genus, 0) << "trial " << trial;
    EXPECT_EQ(t.Surfaces, t.InsideComponents + t.OutsideComponents - 1);
  }
}

TEST(MaskTopology, BadInputsAreErrors)
{
  MaskTopology t;
  std::string error;
  const Grid3D empty = MakeGrid(0, 4, 4);
  std::vector<std::uint8_t> none(64, 0);
  EXPECT_FALSE(ComputeMaskTopology(empty, none.data(), t, error));
  EXPECT_NE(error.find("empty"), std::string::npos) << error;
  const Grid3D g = MakeGrid(4, 4, 4);
  EXPECT_FALSE(ComputeMaskTopology(g, none.data(), t, error));
  EXPECT_NE(error.find("no inside voxels"), std::string::npos) << error;
  EXPECT_FALSE(ComputeMaskTopology(g, nullptr, t, error));
  std::vector<std::uint8_t> one(64, 1);
  EXPECT_FALSE(ComputeMaskTopology(g, one.data(), t, error, 63));
  EXPECT_NE(error.find("cap"), std::string::npos) << error;
  EXPECT_TRUE(ComputeMaskTopology(g, one.data(), t, error, 64)) << error;
}
