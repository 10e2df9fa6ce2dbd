/**
 * @file MeshFileCheck.cxx
 * @brief The mesh file check (see MeshFileCheck.h): one bounded pass over
 * the file per format, mirroring what VTK 9.2's STL, OBJ and PLY readers
 * will read, so that they only ever see files they read safely.
 *
 * Every read goes through a Cursor over a ByteSource (TargetImageHeaderParser.h),
 * which refuses reads past the end; nothing is allocated by a count taken
 * from the file (the loops over records are bounded by the bytes present).
 */
#include "MeshFileCheckInternal.h"

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <new>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace bubbleflow
{
namespace meshcheck
{

//------------------------------------------------------------------------------
bool Checker::Sniff(std::vector<std::uint8_t>& head, bool& binary)
{
  const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(SniffBytes, this->Src.Size()));
  head.assign(n, 0);
  if (n > 0 && !this->Src.Read(0, n, head.data()))
  {
    return this->Fail(MeshFileStatus::CannotOpen, "the file could not be read; check that it is not being written");
  }
  std::size_t text = 0;
  for (std::uint8_t c : head)
  {
    text += ((c >= 0x20 && c <= 0x7F) || c == '\n' || c == '\r' || c == '\t') ? 1 : 0;
  }
  binary = n > 0 && static_cast<double>(n - text) / static_cast<double>(n) >= SniffBinaryFraction;
  return true;
}

//------------------------------------------------------------------------------
MeshFileReport Checker::Run()
{
  const std::uint64_t size = this->Src.Size();
  const std::string ext = Extension(this->Name);
  bool ok = false;
  if (size == 0)
  {
    this->Fail(MeshFileStatus::Empty,
      "the file is empty (0 bytes); export the mesh again as STL, OBJ or PLY");
    return this->Report;
  }
  std::vector<std::uint8_t> head;
  bool binary = false;
  if (!this->Sniff(head, binary))
  {
    return this->Report;
  }
  const bool ply = head.size() >= 3 && std::memcmp(head.data(), "ply", 3) == 0 &&
    (head.size() == 3 || head[3] == '\n' || head[3] == '\r' || head[3] == ' ' || head[3] == '\t');
  if (ply)
  {
    ok = this->CheckPly();
  }
  else if (ext == ".ply")
  {
    this->Fail(MeshFileStatus::UnknownFormat,
      "the file does not start with the line 'ply': it is not a PLY file (or it is damaged); "
      "re-export the mesh");
  }
  else if (!binary)
  {
    // Text to VTK's STL reader: ASCII STL when the first word is "solid".
    std::size_t i = 0;
    while (i < head.size() && IsSpace(static_cast<char>(head[i])))
    {
      ++i;
    }
    std::string first;
    while (i < head.size() && !IsSpace(static_cast<char>(head[i])) && first.size() < 6)
    {
      first += static_cast<char>(std::tolower(head[i++]));
    }
    std::uint32_t count = 0;
    if (size >= StlHeaderBytes)
    {
      std::uint8_t c[4] = { 0, 0, 0, 0 };
      this->Src.Read(80, 4, c);
      count = std::uint32_t(c[0]) | (std::uint32_t(c[1]) << 8) | (std::uint32_t(c[2]) << 16) |
        (std::uint32_t(c[3]) << 24);
    }
    const bool binaryStlShape =
      count > 0 && size == StlHeaderBytes + StlTriangleBytes * static_cast<std::uint64_t>(count);
    if (first == "solid")
    {
      ok = this->CheckStlAscii();
      if (!ok && binaryStlShape)
      {
        this->Report.Message += " (if it is a binary STL: its first 256 bytes look like text, so "
                                "VTK's STL reader reads it as ASCII; re-export it)";
      }
    }
    else if (binaryStlShape)
    {
      this->Report.Format = MeshFileFormat::StlBinary;
      this->Fail(MeshFileStatus::Corrupt,
        "the file has the size of a binary STL of " + N(count) +
          " triangles but its first 256 bytes look like text, so VTK's STL reader would read it "
          "as an ASCII STL and fail; re-export it");
    }
    else
    {
      bool notText = false;
      ok = this->CheckObj(notText);
      if (!ok && ext == ".stl")
      {
        // Named STL: say what is wrong with it as a binary STL (an ASCII
        // one would start with "solid").
        this->Report = MeshFileReport();
        ok = this->CheckStlBinary();
      }
    }
  }
  else if (size >= StlHeaderBytes || ext == ".stl")
  {
    // Binary to VTK's STL reader.
    std::uint8_t c[4] = { 0, 0, 0, 0 };
    const bool haveCount = size >= StlHeaderBytes && this->Src.Read(80, 4, c);
    const std::uint64_t count = std::uint64_t(c[0]) | (std::uint64_t(c[1]) << 8) |
      (std::uint64_t(c[2]) << 16) | (std::uint64_t(c[3]) << 24);
    if (ext == ".stl" || (haveCount && size == StlHeaderBytes + StlTriangleBytes * count))
    {
      ok = this->CheckStlBinary();
    }
  }
  if (!ok && this->Report.Message.empty())
  {
    if (ext == ".obj")
    {
      bool notText = false;
      ok = this->CheckObj(notText);
    }
    else
    {
      this->Fail(MeshFileStatus::UnknownFormat,
        "the content is not a mesh in a supported format: not a PLY (no 'ply' first line), not "
        "text (so neither an ASCII STL nor an OBJ), and not a binary STL (the size does not "
        "match the triangle count in its header); re-export the mesh as STL, OBJ or PLY");
    }
  }
  if (ok)
  {
    this->Report.Status = MeshFileStatus::Ok;
    this->Report.Message.clear();
  }
  return this->Report;
}

template <typename Fn>
MeshFileReport Guarded(Fn&& fn, const std::string& name)
{
  MeshFileReport report;
  try
  {
    return fn();
  }
  catch (const std::bad_alloc&)
  {
    report.Message = name + ": not enough memory to check the mesh file";
  }
  catch (const std::exception& e)
  {
    report.Message = name + ": the mesh file could not be checked (" + e.what() + ")";
  }
  catch (...)
  {
    report.Message = name + ": the mesh file could not be checked (unknown error)";
  }
  report.Status = MeshFileStatus::Corrupt;
  return report;
}

} // namespace meshcheck

using meshcheck::Checker;
using meshcheck::Guarded;
using meshcheck::BufferSource;
using meshcheck::FileSource;


//------------------------------------------------------------------------------
const char* MeshFileFormatName(MeshFileFormat format)
{
  switch (format)
  {
    case MeshFileFormat::StlBinary:
      return "binary STL";
    case MeshFileFormat::StlAscii:
      return "ASCII STL";
    case MeshFileFormat::Obj:
      return "OBJ";
    case MeshFileFormat::PlyAscii:
      return "ASCII PLY";
    case MeshFileFormat::PlyBinaryLittleEndian:
      return "binary PLY (little-endian)";
    case MeshFileFormat::PlyBinaryBigEndian:
      return "binary PLY (big-endian)";
    case MeshFileFormat::Unknown:
      break;
  }
  return "unknown";
}

MeshFileReport CheckMeshBuffer(const std::uint8_t* data, std::size_t size,
  const MeshFileCheckOptions& options, const std::string& name)
{
  return Guarded(
    [&]() {
      if (data == nullptr && size > 0)
      {
        MeshFileReport report;
        report.Message = name + ": no data was given to the mesh check";
        return report;
      }
      BufferSource src(data, size);
      Checker checker(src, options, name);
      return checker.Run();
    },
    name);
}

MeshFileReport CheckMeshFile(const std::string& fileName, const MeshFileCheckOptions& options)
{
  return Guarded(
    [&]() {
      MeshFileReport report;
      report.Status = MeshFileStatus::CannotOpen;
      if (fileName.empty())
      {
        report.Message = "no file name was given; set FileName to an STL, OBJ or PLY file";
        return report;
      }
      struct stat st;
      if (::stat(fileName.c_str(), &st) != 0)
      {
        report.Message = fileName + ": the file does not exist or cannot be accessed; check the path";
        return report;
      }
      if (!S_ISREG(st.st_mode))
      {
        report.Message = fileName + ": not a regular file (a directory?); choose a mesh file";
        return report;
      }
      std::ifstream stream(fileName, std::ios::binary);
      if (!stream)
      {
        report.Message = fileName + ": the file cannot be opened for reading; check its permissions";
        return report;
      }
      FileSource src(stream, static_cast<std::uint64_t>(st.st_size));
      Checker checker(src, options, fileName);
      return checker.Run();
    },
    fileName);
}

} // namespace bubbleflow
