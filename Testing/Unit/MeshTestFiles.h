/**
 * @file MeshTestFiles.h
 * @brief Small mesh files as bytes (std only) for the mesh check tests:
 * a closed tetrahedron in every format MeshFileCheck accepts, and the
 * bad files of issue 21 (random bytes, truncated, huge counts). Shared by
 * Testing/Unit/TestMeshFileCheck.cxx and Testing/Cxx/TestTargetMeshReader.cxx.
 */
#ifndef bubbleflow_MeshTestFiles_h
#define bubbleflow_MeshTestFiles_h

#include <cstdint>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace bubbleflow_test
{
using MeshBytes = std::vector<std::uint8_t>;

/// The unit tetrahedron, faces outward.
inline const double (&TetraPoints())[4][3]
{
  static const double p[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  return p;
}
inline const int (&TetraFaces())[4][3]
{
  static const int f[4][3] = { { 0, 2, 1 }, { 0, 1, 3 }, { 0, 3, 2 }, { 1, 2, 3 } };
  return f;
}

inline MeshBytes ToBytes(const std::string& s)
{
  return MeshBytes(s.begin(), s.end());
}

inline void PutLE32(MeshBytes& b, std::uint32_t v)
{
  for (int i = 0; i < 4; ++i)
  {
    b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
}

inline void PutFloat(MeshBytes& b, float f, bool bigEndian = false)
{
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof(u));
  for (int i = 0; i < 4; ++i)
  {
    const int shift = bigEndian ? 8 * (3 - i) : 8 * i;
    b.push_back(static_cast<std::uint8_t>(u >> shift));
  }
}

inline void PutInt32(MeshBytes& b, std::int32_t v, bool bigEndian = false)
{
  const std::uint32_t u = static_cast<std::uint32_t>(v);
  for (int i = 0; i < 4; ++i)
  {
    const int shift = bigEndian ? 8 * (3 - i) : 8 * i;
    b.push_back(static_cast<std::uint8_t>(u >> shift));
  }
}

/// Binary STL of the tetrahedron (4 triangles, 284 bytes); the header's
/// count can be overridden.
inline MeshBytes TetraStlBinary(std::int64_t claimedCount = -1)
{
  MeshBytes b;
  const std::string header = "binary STL tetrahedron written by MeshTestFiles.h";
  b.insert(b.end(), header.begin(), header.end());
  b.resize(80, ' ');
  PutLE32(b, claimedCount < 0 ? 4u : static_cast<std::uint32_t>(claimedCount));
  for (const auto& f : TetraFaces())
  {
    for (int k = 0; k < 3; ++k)
    {
      PutFloat(b, 0.0f);
    }
    for (int v : f)
    {
      for (int k = 0; k < 3; ++k)
      {
        PutFloat(b, static_cast<float>(TetraPoints()[v][k]));
      }
    }
    b.push_back(0);
    b.push_back(0);
  }
  return b;
}

inline MeshBytes TetraStlAscii()
{
  std::ostringstream s;
  s << "solid tetra\n";
  for (const auto& f : TetraFaces())
  {
    s << "  facet normal 0 0 0\n    outer loop\n";
    for (int v : f)
    {
      s << "      vertex " << TetraPoints()[v][0] << " " << TetraPoints()[v][1] << " "
        << TetraPoints()[v][2] << "\n";
    }
    s << "    endloop\n  endfacet\n";
  }
  s << "endsolid tetra\n";
  return ToBytes(s.str());
}

/// OBJ of the tetrahedron; exercises v//n, negative (relative) indices and
/// the lines VTK ignores.
inline MeshBytes TetraObj()
{
  return ToBytes("# tetrahedron\n"
                 "mtllib none.mtl\n"
                 "o tetra\n"
                 "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                 "vn 0 0 1\n"
                 "usemtl gray\n"
                 "s off\n"
                 "f 1//1 3//1 2//1\n"
                 "f 1//1 2//1 4//1\n"
                 "f -4//1 -1//1 -2//1\n"
                 "f 2//-1 3//-1 4//-1\n");
}

/// The same as plain faces, one of them a quad split in two triangles by
/// the reader (a square pyramid: 5 vertices, 4 triangles + 1 quad = 6 triangles).
inline MeshBytes PyramidObj()
{
  return ToBytes("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1\n"
                 "f 1 4 3 2\n"
                 "f 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\n");
}

inline std::string PlyHeader(const std::string& format, const std::string& vertexCount,
  const std::string& faceCount, const std::string& listCountType = "uchar",
  const std::string& indexType = "int")
{
  return "ply\nformat " + format + " 1.0\ncomment tetrahedron\nelement vertex " + vertexCount +
    "\nproperty float x\nproperty float y\nproperty float z\nelement face " + faceCount +
    "\nproperty list " + listCountType + " " + indexType + " vertex_indices\nend_header\n";
}

inline MeshBytes TetraPlyAscii()
{
  std::ostringstream s;
  s << PlyHeader("ascii", "4", "4");
  for (const auto& p : TetraPoints())
  {
    s << p[0] << " " << p[1] << " " << p[2] << "\n";
  }
  for (const auto& f : TetraFaces())
  {
    s << "3 " << f[0] << " " << f[1] << " " << f[2] << "\n";
  }
  return ToBytes(s.str());
}

inline MeshBytes TetraPlyBinary(bool bigEndian, const std::string& vertexCount = "4",
  const std::string& faceCount = "4")
{
  MeshBytes b = ToBytes(PlyHeader(bigEndian ? "binary_big_endian" : "binary_little_endian",
    vertexCount, faceCount));
  for (const auto& p : TetraPoints())
  {
    for (int k = 0; k < 3; ++k)
    {
      PutFloat(b, static_cast<float>(p[k]), bigEndian);
    }
  }
  for (const auto& f : TetraFaces())
  {
    b.push_back(3);
    for (int v : f)
    {
      PutInt32(b, v, bigEndian);
    }
  }
  return b;
}

/// Reproducible garbage.
inline MeshBytes RandomBytes(std::size_t n, unsigned seed)
{
  std::mt19937 rng(seed);
  MeshBytes b(n);
  for (auto& c : b)
  {
    c = static_cast<std::uint8_t>(rng() & 0xFF);
  }
  return b;
}

inline bool WriteMeshFile(const std::string& path, const MeshBytes& bytes)
{
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return out.good();
}
} // namespace bubbleflow_test

#endif
