/**
 * @file MeshFileCheckInternal.h
 * @brief The mesh file check's private parts, shared by its per-format
 * files (MeshFileCheckStl.cxx, MeshFileCheckObj.cxx, MeshFileCheckPly.cxx)
 * and the dispatch in MeshFileCheck.cxx: the limits VTK 9.2's readers
 * impose, the bounded Cursor, text helpers and the Checker. Not installed;
 * include MeshFileCheck.h instead.
 */
#ifndef bubbleflow_MeshFileCheckInternal_h
#define bubbleflow_MeshFileCheckInternal_h

#include "MeshFileCheck.h"

#include "TargetImageHeaderParser.h"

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


using detail::BufferSource;
using detail::ByteSource;
using detail::FileSource;

// Binary STL layout: 80-byte header, uint32 count, 50 bytes per triangle.
constexpr std::uint64_t StlHeaderBytes = 84;
constexpr std::uint64_t StlTriangleBytes = 50;
// VTK's STL reader counts triangles in an int and allocates 3 points each.
constexpr std::uint64_t StlVtkMaxTriangles = static_cast<std::uint64_t>(INT_MAX) / 3;
// VTK's PLY and OBJ readers count in ints.
constexpr std::uint64_t VtkIntMax = static_cast<std::uint64_t>(INT_MAX);
// Line buffers of VTK 9.2's readers: STL fgets(255), OBJ fgets(256 Ki),
// PLY getline(4096); ours stay below them.
constexpr std::size_t StlLineMax = 254;
constexpr std::size_t ObjLineMax = 256 * 1024 - 2;
constexpr std::size_t PlyLineMax = 4000;
constexpr int PlyHeaderMaxLines = 100000;
// vtkOBJReader's material name buffer is char[100].
constexpr std::size_t ObjMaterialNameMax = 99;
// vtkPLYReader keeps a face's vertex count in an unsigned char.
constexpr std::uint64_t PlyMaxFaceVertices = 255;
// kwsys DetectFileType, as vtkSTLReader calls it: the first 256 bytes are
// binary when 5 % or more of them are not text.
constexpr std::size_t SniffBytes = 256;
constexpr double SniffBinaryFraction = 0.05;

const char* const ReExport = "re-export the mesh (STL, OBJ or PLY)";

//------------------------------------------------------------------------------
// Sequential reads over a ByteSource through a 64 KiB window.
class Cursor
{
public:
  explicit Cursor(ByteSource& src, std::uint64_t pos = 0)
    : Src(src)
    , Pos(pos)
    , Buf(64 * 1024)
  {
  }
  std::uint64_t Position() const { return this->Pos; }
  std::uint64_t Remaining() const
  {
    return this->Pos < this->Src.Size() ? this->Src.Size() - this->Pos : 0;
  }
  bool AtEnd() const { return this->Pos >= this->Src.Size(); }

  /// Exactly n bytes, or false (nothing guaranteed about out).
  bool Read(std::uint8_t* out, std::size_t n)
  {
    if (n > this->Remaining())
    {
      return false;
    }
    while (n > 0)
    {
      if (!this->Ensure())
      {
        return false;
      }
      const std::size_t avail = static_cast<std::size_t>(this->BufStart + this->BufLen - this->Pos);
      const std::size_t k = std::min(avail, n);
      std::memcpy(out, this->Buf.data() + (this->Pos - this->BufStart), k);
      out += k;
      n -= k;
      this->Pos += k;
    }
    return true;
  }

  bool Skip(std::uint64_t n)
  {
    if (n > this->Remaining())
    {
      return false;
    }
    this->Pos += n;
    return true;
  }

  enum class Line
  {
    Ok,
    End,
    TooLong
  };
  /// The next line without its '\n' (consumed). End: no byte left. TooLong:
  /// more than maxLength bytes before the '\n'. newline tells whether the
  /// line ended with '\n' (false for a last line without one).
  Line ReadLine(std::string& line, std::size_t maxLength, bool& newline)
  {
    line.clear();
    newline = false;
    if (this->AtEnd())
    {
      return Line::End;
    }
    for (;;)
    {
      if (!this->Ensure())
      {
        return Line::Ok; // end of the file (or a read error: the line ends)
      }
      const std::uint8_t* b = this->Buf.data() + (this->Pos - this->BufStart);
      const std::size_t avail = static_cast<std::size_t>(this->BufStart + this->BufLen - this->Pos);
      const void* nl = std::memchr(b, '\n', avail);
      const std::size_t k = nl ? static_cast<std::size_t>(static_cast<const std::uint8_t*>(nl) - b) : avail;
      if (line.size() + k > maxLength)
      {
        return Line::TooLong;
      }
      line.append(reinterpret_cast<const char*>(b), k);
      this->Pos += k;
      if (nl)
      {
        this->Pos += 1;
        newline = true;
        return Line::Ok;
      }
    }
  }

private:
  bool Ensure()
  {
    if (this->Pos >= this->BufStart && this->Pos < this->BufStart + this->BufLen)
    {
      return true;
    }
    if (this->Pos >= this->Src.Size())
    {
      return false;
    }
    const std::size_t n =
      static_cast<std::size_t>(std::min<std::uint64_t>(this->Buf.size(), this->Src.Size() - this->Pos));
    if (!this->Src.Read(this->Pos, n, this->Buf.data()))
    {
      this->BufLen = 0;
      return false;
    }
    this->BufStart = this->Pos;
    this->BufLen = n;
    return true;
  }

  ByteSource& Src;
  std::uint64_t Pos;
  std::vector<std::uint8_t> Buf;
  std::uint64_t BufStart = 0;
  std::size_t BufLen = 0;
};

//------------------------------------------------------------------------------
inline std::string N(std::uint64_t v)
{
  return std::to_string(v);
}

inline std::string Lower(std::string s)
{
  for (char& c : s)
  {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return s;
}

inline std::string Extension(const std::string& name)
{
  const std::size_t slash = name.find_last_of("/\\");
  const std::size_t dot = name.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
  {
    return "";
  }
  return Lower(name.substr(dot));
}

inline bool IsSpace(char c)
{
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f' || c == '\n';
}

/// Splits on C-locale white space (STL, OBJ).
inline std::vector<std::string> SplitSpace(const std::string& line)
{
  std::vector<std::string> words;
  std::size_t i = 0;
  while (i < line.size())
  {
    while (i < line.size() && IsSpace(line[i]))
    {
      ++i;
    }
    const std::size_t start = i;
    while (i < line.size() && !IsSpace(line[i]))
    {
      ++i;
    }
    if (i > start)
    {
      words.push_back(line.substr(start, i - start));
    }
  }
  return words;
}

/// A text line must not hold NUL or control bytes other than tab, CR, VT, FF
/// (the readers stop at a NUL: the rest of the line would be misread).
inline bool FindBadTextByte(const std::string& line, std::size_t& at, unsigned& byte, bool allowVtFf = true)
{
  for (std::size_t i = 0; i < line.size(); ++i)
  {
    const unsigned char c = static_cast<unsigned char>(line[i]);
    if (c < 0x20 && c != '\t' && c != '\r' && !(allowVtFf && (c == '\v' || c == '\f')))
    {
      at = i;
      byte = c;
      return true;
    }
  }
  return false;
}

inline std::string Hex(unsigned byte)
{
  const char* digits = "0123456789abcdef";
  std::string s = "0x";
  s += digits[(byte >> 4) & 0xF];
  s += digits[byte & 0xF];
  return s;
}

/// Strict decimal integer: optional sign, digits, nothing else; |v| <= INT_MAX.
inline bool ParseInt(const std::string& token, long long& value)
{
  std::size_t i = 0;
  bool negative = false;
  if (i < token.size() && (token[i] == '+' || token[i] == '-'))
  {
    negative = token[i] == '-';
    ++i;
  }
  if (i == token.size())
  {
    return false;
  }
  long long v = 0;
  for (; i < token.size(); ++i)
  {
    const char c = token[i];
    if (c < '0' || c > '9')
    {
      return false;
    }
    v = v * 10 + (c - '0');
    if (v > static_cast<long long>(INT_MAX) + 1)
    {
      return false;
    }
  }
  v = negative ? -v : v;
  if (v > INT_MAX || v < INT_MIN)
  {
    return false;
  }
  value = v;
  return true;
}

/// A whole token as a real number (strtod syntax, nothing left over).
inline bool ParseReal(const std::string& token, double& value)
{
  if (token.empty() || token.size() > 512)
  {
    return false;
  }
  const char* begin = token.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin || *end != '\0')
  {
    return false;
  }
  value = v;
  return true;
}

/// Finite and representable as the float VTK stores.
inline bool IsFloatCoordinate(double v)
{
  return std::isfinite(v) && std::fabs(v) <= static_cast<double>(FLT_MAX);
}

//------------------------------------------------------------------------------
class Checker
{
public:
  Checker(ByteSource& src, const MeshFileCheckOptions& options, const std::string& name)
    : Src(src)
    , Options(options)
    , Name(name)
  {
  }

  MeshFileReport Run();

private:
  bool Fail(MeshFileStatus status, const std::string& what)
  {
    this->Report.Status = status;
    this->Report.Message = this->Name + ": " + what;
    return false;
  }
  bool TooManyTriangles(std::uint64_t triangles, const char* format)
  {
    return this->Fail(MeshFileStatus::TooLarge,
      std::string("the ") + format + " has more than " + N(this->Options.MaxTriangles) +
        " triangles (MaximumTriangles; it has at least " + N(triangles) +
        "); simplify the mesh (for example with ParaView's Decimate filter) or raise "
        "MaximumTriangles if the machine has the memory");
  }
  bool TooManyVertices(std::uint64_t vertices, const char* format)
  {
    return this->Fail(MeshFileStatus::TooLarge,
      std::string("the ") + format + " has more than " + N(this->Options.MaxVertices) +
        " vertices (the vertex cap, MaximumTriangles; it has at least " + N(vertices) +
        "); simplify the mesh (for example with ParaView's Decimate filter) or raise "
        "MaximumTriangles if the machine has the memory");
  }

  bool Sniff(std::vector<std::uint8_t>& head, bool& binary);
  bool CheckStlBinary();
  bool CheckStlAscii();
  bool CheckObj(bool& notText);
  bool CheckPly();

  ByteSource& Src;
  const MeshFileCheckOptions& Options;
  const std::string& Name;
  MeshFileReport Report;
};

} // namespace meshcheck
} // namespace bubbleflow

#endif
