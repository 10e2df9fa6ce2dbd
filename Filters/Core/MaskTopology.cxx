/**
 * @file MaskTopology.cxx
 * @brief Euler characteristic, components and genus of a voxel mask's
 * boundary surface (definitions and conventions in MaskTopology.h).
 */
#include "MaskTopology.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <exception>
#include <new>
#include <sstream>
#include <vector>

namespace bubbleflow
{
namespace
{

/// Bit of voxel offset (a, b, c) in {0,1}^3 of a vertex's 2x2x2 neighbourhood
/// (voxel (i - 1 + a, j - 1 + b, k - 1 + c) around lattice vertex (i, j, k)).
constexpr int Bit(int a, int b, int c)
{
  return a | (b << 1) | (c << 2);
}

/// 8 x (the share of V - E + F - C) a lattice vertex carries for each of the
/// 256 neighbourhoods: the vertex itself, half of each incident edge, a
/// quarter of each incident face and an eighth of each incident cube. An
/// edge, face or cube of the complex is present when one of the closed voxel
/// cubes around it is inside.
std::array<int, 256> OctantTable()
{
  std::array<int, 256> table{};
  for (int config = 0; config < 256; ++config)
  {
    auto in = [config](int a, int b, int c) { return (config >> Bit(a, b, c)) & 1; };
    int edges = 0;
    int faces = 0;
    for (int s = 0; s < 2; ++s)
    {
      // The edge from the vertex towards -x (s = 0) or +x (s = 1) touches the
      // four voxels on that side, and likewise for y and z.
      int ex = 0, ey = 0, ez = 0;
      for (int u = 0; u < 2; ++u)
      {
        for (int v = 0; v < 2; ++v)
        {
          ex |= in(s, u, v);
          ey |= in(u, s, v);
          ez |= in(u, v, s);
        }
      }
      edges += ex + ey + ez;
    }
    for (int u = 0; u < 2; ++u)
    {
      for (int v = 0; v < 2; ++v)
      {
        // The face of quadrant (u, v) in the plane through the vertex normal
        // to x touches the two voxels on either side of it; same for y, z.
        faces += (in(0, u, v) | in(1, u, v)) + (in(u, 0, v) | in(u, 1, v)) +
          (in(u, v, 0) | in(u, v, 1));
      }
    }
    int cubes = 0;
    for (int b = 0; b < 8; ++b)
    {
      cubes += (config >> b) & 1;
    }
    table[config] = 8 * (config != 0 ? 1 : 0) - 4 * edges + 2 * faces - cubes;
  }
  return table;
}

/// 8 x chi of the solid, one pass over the (nx + 1)(ny + 1)(nz + 1) vertices.
long long EightTimesSolidEuler(const Grid3D& g, const std::uint8_t* mask)
{
  static const std::array<int, 256> table = OctantTable();
  const std::size_t nx = static_cast<std::size_t>(g.nx);
  long long sum = 0;
  for (int k = 0; k <= g.nz; ++k)
  {
    for (int j = 0; j <= g.ny; ++j)
    {
      // The four voxel rows around this line of vertices, null beyond the volume.
      const std::uint8_t* rows[2][2];
      for (int c = 0; c < 2; ++c)
      {
        for (int b = 0; b < 2; ++b)
        {
          const int jj = j - 1 + b;
          const int kk = k - 1 + c;
          rows[c][b] = (jj >= 0 && jj < g.ny && kk >= 0 && kk < g.nz)
            ? mask + (static_cast<std::size_t>(kk) * g.ny + jj) * nx
            : nullptr;
        }
      }
      auto column = [&rows, nx](std::size_t i) {
        // (b, c) bits of the voxels at x index i; i == nx is beyond the volume.
        int bits = 0;
        if (i < nx)
        {
          for (int c = 0; c < 2; ++c)
          {
            for (int b = 0; b < 2; ++b)
            {
              if (rows[c][b] && rows[c][b][i])
              {
                bits |= 1 << Bit(0, b, c);
              }
            }
          }
        }
        return bits;
      };
      int previous = 0; // voxels at x index -1: beyond the volume
      for (std::size_t i = 0; i <= nx; ++i)
      {
        const int current = column(i);
        sum += table[previous | (current << 1)];
        previous = current;
      }
    }
  }
  return sum;
}

std::uint32_t Find(std::vector<std::uint32_t>& parent, std::uint32_t x)
{
  std::uint32_t root = x;
  while (parent[root] != root)
  {
    root = parent[root];
  }
  while (parent[x] != root)
  {
    const std::uint32_t next = parent[x];
    parent[x] = root;
    x = next;
  }
  return root;
}

void Union(std::vector<std::uint32_t>& parent, std::uint32_t a, std::uint32_t b)
{
  a = Find(parent, a);
  b = Find(parent, b);
  if (a != b)
  {
    // The smaller index becomes the root: the exterior node (index 0) stays a root.
    if (a < b)
    {
      parent[b] = a;
    }
    else
    {
      parent[a] = b;
    }
  }
}

/// The mask as runs of equal voxels along x, row by row (row (j, k) is
/// k ny + j). Runs alternate in value within a row, so only their starts and
/// each row's first value are kept (4 bytes per run, one run per voxel at
/// worst, a few per row for a solid shape).
struct RowRuns
{
  std::vector<std::uint32_t> Start;  ///< x of each run's first voxel
  std::vector<std::size_t> RowBegin; ///< first run of each row; rows + 1 entries
  std::vector<std::uint8_t> First;   ///< value of each row's first run
  std::uint32_t nx{ 0 };

  std::uint32_t End(std::size_t run, std::size_t row) const
  {
    return run + 1 < this->RowBegin[row + 1] ? this->Start[run + 1] : this->nx;
  }
  bool Inside(std::size_t run, std::size_t row) const
  {
    return ((this->First[row] ^ ((run - this->RowBegin[row]) & 1)) & 1) != 0;
  }
};

RowRuns MakeRuns(const Grid3D& g, const std::uint8_t* mask)
{
  RowRuns runs;
  const std::size_t rows = static_cast<std::size_t>(g.ny) * g.nz;
  runs.nx = static_cast<std::uint32_t>(g.nx);
  runs.RowBegin.resize(rows + 1);
  runs.First.resize(rows);
  for (std::size_t r = 0; r < rows; ++r)
  {
    const std::uint8_t* row = mask + r * g.nx;
    runs.RowBegin[r] = runs.Start.size();
    runs.First[r] = row[0] != 0;
    runs.Start.push_back(0);
    for (int i = 1; i < g.nx; ++i)
    {
      if ((row[i] != 0) != (row[i - 1] != 0))
      {
        runs.Start.push_back(static_cast<std::uint32_t>(i));
      }
    }
  }
  runs.RowBegin[rows] = runs.Start.size();
  return runs;
}

/// Joins the runs of row a with those of an earlier row b they touch: outside
/// runs when they share an x (a face, 6-connectivity; only when bothClasses),
/// inside runs when their x ranges overlap or meet end to end (a face, edge
/// or corner, 26-connectivity). Both rows are partitions of [0, nx), so one
/// sweep visits each pair of touching runs once.
void JoinRows(const RowRuns& runs, std::size_t a, std::size_t b, bool bothClasses,
  std::vector<std::uint32_t>& parent)
{
  std::size_t p = runs.RowBegin[b];
  const std::size_t endB = runs.RowBegin[b + 1];
  for (std::size_t u = runs.RowBegin[a]; u < runs.RowBegin[a + 1]; ++u)
  {
    const std::uint32_t su = runs.Start[u];
    const std::uint32_t eu = runs.End(u, a);
    const bool inside = runs.Inside(u, a);
    if (!inside && !bothClasses)
    {
      continue;
    }
    while (p < endB && runs.End(p, b) < su)
    {
      ++p; // ends before u's extended range begins (su - 1 < end needed)
    }
    for (std::size_t q = p; q < endB && runs.Start[q] <= eu; ++q)
    {
      if (runs.Inside(q, b) != inside)
      {
        continue;
      }
      // For inside runs touching (end >= su, start <= eu) is enough; outside
      // runs must share a voxel column.
      if (inside || (runs.Start[q] < eu && runs.End(q, b) > su))
      {
        Union(parent, static_cast<std::uint32_t>(u + 1), static_cast<std::uint32_t>(q + 1));
      }
    }
  }
}

/// Counts 26-connected inside and 6-connected outside components (the
/// region beyond the volume being one outside component) by union-find over
/// the runs.
void CountComponents(const Grid3D& g, const std::uint8_t* mask, long long& inside,
  long long& outside)
{
  const RowRuns runs = MakeRuns(g, mask);
  const std::size_t count = runs.Start.size();
  // Node 0 is the exterior; run r is node r + 1.
  std::vector<std::uint32_t> parent(count + 1);
  for (std::size_t v = 0; v <= count; ++v)
  {
    parent[v] = static_cast<std::uint32_t>(v);
  }
  const std::size_t ny = g.ny;
  for (int k = 0; k < g.nz; ++k)
  {
    for (int j = 0; j < g.ny; ++j)
    {
      const std::size_t row = static_cast<std::size_t>(k) * ny + j;
      if (j > 0)
      {
        JoinRows(runs, row, row - 1, true, parent);
      }
      if (k > 0)
      {
        JoinRows(runs, row, row - ny, true, parent);
        if (j > 0)
        {
          JoinRows(runs, row, row - ny - 1, false, parent);
        }
        if (j + 1 < g.ny)
        {
          JoinRows(runs, row, row - ny + 1, false, parent);
        }
      }
      // Outside runs on the volume's boundary belong to the exterior.
      const bool boundaryRow = j == 0 || k == 0 || j + 1 == g.ny || k + 1 == g.nz;
      const std::size_t first = runs.RowBegin[row];
      const std::size_t last = runs.RowBegin[row + 1] - 1;
      for (std::size_t r = first; r <= last; ++r)
      {
        if (!runs.Inside(r, row) && (boundaryRow || r == first || r == last))
        {
          Union(parent, static_cast<std::uint32_t>(r + 1), 0);
        }
      }
    }
  }
  inside = 0;
  outside = 1; // the exterior
  const std::size_t rows = static_cast<std::size_t>(g.ny) * g.nz;
  for (std::size_t row = 0; row < rows; ++row)
  {
    for (std::size_t r = runs.RowBegin[row]; r < runs.RowBegin[row + 1]; ++r)
    {
      if (Find(parent, static_cast<std::uint32_t>(r + 1)) == r + 1)
      {
        (runs.Inside(r, row) ? inside : outside) += 1;
      }
    }
  }
}

} // namespace

bool ComputeMaskTopology(const Grid3D& grid, const std::uint8_t* mask, MaskTopology& topology,
  std::string& error, std::size_t maximumVoxels)
{
  topology = MaskTopology{};
  std::ostringstream os;
  if (grid.nx <= 0 || grid.ny <= 0 || grid.nz <= 0)
  {
    os << "the target volume is empty (" << grid.nx << " x " << grid.ny << " x " << grid.nz
       << " voxels)";
    error = os.str();
    return false;
  }
  const std::size_t size = grid.Size();
  // Node indices are 32-bit (one extra node for the exterior).
  const std::size_t cap = std::min<std::size_t>(maximumVoxels, 0xfffffffeu);
  if (size > cap)
  {
    os << "the target volume has " << size << " voxels (" << grid.nx << " x " << grid.ny << " x "
       << grid.nz << "), over the cap of " << cap
       << " for its topology; resample it to fewer voxels or raise the cap";
    error = os.str();
    return false;
  }
  if (!mask)
  {
    error = "no target mask values were given";
    return false;
  }
  bool any = false;
  for (std::size_t v = 0; v < size && !any; ++v)
  {
    any = mask[v] != 0;
  }
  if (!any)
  {
    error = "the target volume has no inside voxels; check Threshold/InvertMask";
    return false;
  }
  try
  {
    const long long eight = EightTimesSolidEuler(grid, mask);
    CountComponents(grid, mask, topology.InsideComponents, topology.OutsideComponents);
    // eight is 8 chi(solid) exactly; the surface has twice the solid's chi.
    topology.EulerCharacteristic = eight / 4;
    topology.Surfaces = topology.InsideComponents + topology.OutsideComponents - 1;
    topology.Genus = (2 * topology.Surfaces - topology.EulerCharacteristic) / 2;
    if (eight % 8 != 0 || topology.Genus < 0)
    {
      // Cannot happen for a cubical complex; guards a broken table.
      error = "internal error: inconsistent mask topology";
      return false;
    }
  }
  catch (const std::bad_alloc&)
  {
    os << "not enough memory for the topology of a " << grid.nx << " x " << grid.ny << " x "
       << grid.nz << " volume; resample it to fewer voxels";
    error = os.str();
    return false;
  }
  catch (const std::exception& e)
  {
    error = std::string("the mask topology failed: ") + e.what();
    return false;
  }
  return true;
}

} // namespace bubbleflow
