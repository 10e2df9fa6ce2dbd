/**
 * @file MeshFileCheck.h
 * @brief Checks a surface mesh file (STL, OBJ, PLY) before any VTK reader
 * touches it (VTK-free).
 *
 * VTK 9.2's mesh readers trust their files: the binary STL reader allocates
 * by the header's triangle count (a short or garbage file aborts the
 * process), the PLY library allocates by the header's element counts, reads
 * list counts of any type and dereferences face indices unchecked, and the
 * OBJ reader indexes its texture and normal lists unchecked. This check
 * walks the file once with bounded reads (no allocation sized by a count
 * from the file) and refuses whatever those readers would crash on or
 * misread, with a message that says what is wrong and what to do.
 *
 * Policies (one home for each):
 * - The format is recognised by content, as VTK's readers will treat the
 *   file: "ply" on the first line is PLY; otherwise VTK's STL test (the
 *   first 256 bytes are text unless 5 % or more of them are not, kwsys
 *   DetectFileType) splits ASCII STL ("solid" first) or OBJ (other text)
 *   from binary STL. The extension only picks the wording when the content
 *   matches no format.
 * - Binary STL: size == 84 + 50 x count, count >= 1, every vertex finite.
 * - ASCII STL: VTK's grammar (solid, facet, outer loop, 3 vertex lines,
 *   endloop, endfacet, endsolid), lines of at most 254 characters (VTK's
 *   line buffer), finite coordinates.
 * - OBJ: text (no NUL or control bytes), v lines with 3 finite numbers,
 *   f lines of at least 3 vertices as v, v/t, v//n or v/t/n; indices 1-based
 *   up to the file's count of v (vt, vn), negative ones relative to the
 *   count so far; usemtl names of at most 99 characters (VTK's buffer).
 * - PLY: a well-formed header (ply, format, element, property with known
 *   types, end_header; "vertex_index" is read as VTK reads it, as
 *   "vertex_indices"); element "vertex" first with scalar x, y, z, then
 *   "face" with the list vertex_indices (integer count and index types,
 *   3 to 255 indices, each below the vertex count); every list count type
 *   an integer type; the counts consistent with the bytes (binary) or the
 *   lines (ASCII, one line per record) after the header.
 * - Caps: MaxTriangles (faces triangulated as fans: n - 2 triangles per
 *   n-gon) and MaxVertices, default 2^24 each, on top of the limits of
 *   VTK's int counters. The message names the number.
 */
#ifndef bubbleflow_MeshFileCheck_h
#define bubbleflow_MeshFileCheck_h

#include <cstddef>
#include <cstdint>
#include <string>

namespace bubbleflow
{

/// Default cap on the triangles (and vertices) of a mesh: 2^24 = 16 777 216.
constexpr std::uint64_t DefaultMaxMeshTriangles = 1ull << 24;

enum class MeshFileFormat
{
  Unknown,
  StlBinary,
  StlAscii,
  Obj,
  PlyAscii,
  PlyBinaryLittleEndian,
  PlyBinaryBigEndian
};

enum class MeshFileStatus
{
  Ok,
  CannotOpen,    ///< missing, a directory, unreadable
  Empty,         ///< 0 bytes
  UnknownFormat, ///< none of STL, OBJ, PLY
  Truncated,     ///< shorter than its header or counts say
  Corrupt,       ///< malformed or inconsistent content
  TooLarge       ///< over MaxTriangles / MaxVertices
};

struct MeshFileCheckOptions
{
  std::uint64_t MaxTriangles{ DefaultMaxMeshTriangles };
  std::uint64_t MaxVertices{ DefaultMaxMeshTriangles };
};

struct MeshFileReport
{
  MeshFileStatus Status{ MeshFileStatus::Corrupt };
  MeshFileFormat Format{ MeshFileFormat::Unknown };
  std::uint64_t Vertices{ 0 };  ///< as stored (STL: 3 per triangle, unmerged)
  std::uint64_t Faces{ 0 };     ///< polygons as stored
  std::uint64_t Triangles{ 0 }; ///< after fan triangulation (VTK's OBJ reader may drop
                                ///< faces that lack texture coordinates or normals others have)
  std::string Message;          ///< what is wrong and what to do; empty when Ok
  std::string Warning;          ///< harmless oddity worth telling (e.g. trailing bytes)
  bool Ok() const { return this->Status == MeshFileStatus::Ok; }
};

/// "binary STL", "ASCII STL", "OBJ", "ASCII PLY", ...
const char* MeshFileFormatName(MeshFileFormat format);

/// Checks the file; the messages start with fileName.
MeshFileReport CheckMeshFile(
  const std::string& fileName, const MeshFileCheckOptions& options = MeshFileCheckOptions());

/// Same on bytes in memory; name stands for the file in messages (its
/// extension, if any, picks the wording for unrecognised content).
MeshFileReport CheckMeshBuffer(const std::uint8_t* data, std::size_t size,
  const MeshFileCheckOptions& options = MeshFileCheckOptions(),
  const std::string& name = "the mesh");

} // namespace bubbleflow

#endif
