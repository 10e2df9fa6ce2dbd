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
namespace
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
std::string N(std::uint64_t v)
{
  return std::to_string(v);
}

std::string Lower(std::string s)
{
  for (char& c : s)
  {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return s;
}

std::string Extension(const std::string& name)
{
  const std::size_t slash = name.find_last_of("/\\");
  const std::size_t dot = name.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
  {
    return "";
  }
  return Lower(name.substr(dot));
}

bool IsSpace(char c)
{
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f' || c == '\n';
}

/// Splits on C-locale white space (STL, OBJ).
std::vector<std::string> SplitSpace(const std::string& line)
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
bool FindBadTextByte(const std::string& line, std::size_t& at, unsigned& byte, bool allowVtFf = true)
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

std::string Hex(unsigned byte)
{
  const char* digits = "0123456789abcdef";
  std::string s = "0x";
  s += digits[(byte >> 4) & 0xF];
  s += digits[byte & 0xF];
  return s;
}

/// Strict decimal integer: optional sign, digits, nothing else; |v| <= INT_MAX.
bool ParseInt(const std::string& token, long long& value)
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
bool ParseReal(const std::string& token, double& value)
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
bool IsFloatCoordinate(double v)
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
bool Checker::CheckStlBinary()
{
  this->Report.Format = MeshFileFormat::StlBinary;
  const std::uint64_t size = this->Src.Size();
  if (size < StlHeaderBytes)
  {
    return this->Fail(MeshFileStatus::Truncated,
      "the file has " + N(size) +
        " bytes, fewer than the 84-byte header of a binary STL (and it is not an ASCII STL, "
        "which starts with 'solid'): the file is truncated or not an STL; re-export it");
  }
  std::uint8_t c[4];
  if (!this->Src.Read(80, 4, c))
  {
    return this->Fail(MeshFileStatus::CannotOpen, "the file could not be read; check that it is not being written");
  }
  const std::uint64_t count = std::uint64_t(c[0]) | (std::uint64_t(c[1]) << 8) |
    (std::uint64_t(c[2]) << 16) | (std::uint64_t(c[3]) << 24);
  const std::uint64_t expected = StlHeaderBytes + StlTriangleBytes * count;
  if (expected != size)
  {
    return this->Fail(size < expected ? MeshFileStatus::Truncated : MeshFileStatus::Corrupt,
      "binary STL header claims " + N(count) + " triangles (" + N(expected) +
        " bytes) but the file has " + N(size) + " bytes: " +
        (size < expected ? "the file is truncated or not an STL; re-export it"
                         : "the header's count is wrong or the file is not an STL; re-export it"));
  }
  if (count == 0)
  {
    return this->Fail(MeshFileStatus::Corrupt,
      "the binary STL has no triangles (its header's count is 0); export the closed surface again");
  }
  if (count > this->Options.MaxTriangles)
  {
    return this->TooManyTriangles(count, "binary STL");
  }
  if (count > StlVtkMaxTriangles)
  {
    return this->Fail(MeshFileStatus::TooLarge,
      "the binary STL has " + N(count) + " triangles, more than VTK's STL reader can count (" +
        N(StlVtkMaxTriangles) + "); simplify the mesh");
  }
  Cursor cur(this->Src, StlHeaderBytes);
  std::uint8_t t[StlTriangleBytes];
  for (std::uint64_t i = 0; i < count; ++i)
  {
    if (!cur.Read(t, sizeof(t)))
    {
      return this->Fail(MeshFileStatus::Truncated,
        "the file could not be read to its end (triangle " + N(i + 1) +
          "); check that it is not being written");
    }
    // Skip the normal (3 floats): VTK 9.2 does not use it.
    for (int k = 3; k < 12; ++k)
    {
      const std::uint8_t* p = t + 4 * k;
      const std::uint32_t bits = std::uint32_t(p[0]) | (std::uint32_t(p[1]) << 8) |
        (std::uint32_t(p[2]) << 16) | (std::uint32_t(p[3]) << 24);
      float v;
      std::memcpy(&v, &bits, sizeof(v));
      if (!std::isfinite(v))
      {
        return this->Fail(MeshFileStatus::Corrupt,
          "triangle " + N(i + 1) + " of " + N(count) +
            " has a vertex coordinate that is not a finite number (NaN or infinity): the file is "
            "damaged; re-export it");
      }
    }
  }
  this->Report.Faces = count;
  this->Report.Triangles = count;
  this->Report.Vertices = 3 * count;
  return true;
}

//------------------------------------------------------------------------------
// VTK 9.2's ASCII STL grammar (vtkSTLReader::ReadASCIISTL, a state machine
// over lines, first word lowercased).
bool Checker::CheckStlAscii()
{
  this->Report.Format = MeshFileFormat::StlAscii;
  enum State
  {
    ScanSolid,
    ScanFacet,
    ScanLoop,
    ScanVerts,
    ScanEndLoop,
    ScanEndFacet
  };
  auto expected = [](State st) -> std::string {
    switch (st)
    {
      case ScanSolid:
        return "solid";
      case ScanFacet:
        return "facet' or 'endsolid";
      case ScanLoop:
        return "outer loop";
      case ScanVerts:
        return "vertex";
      case ScanEndLoop:
        return "endloop";
      case ScanEndFacet:
        return "endfacet";
    }
    return "";
  };
  State state = ScanSolid;
  int vertex = 0;
  int solids = 0;
  std::uint64_t facets = 0;
  std::uint64_t lineNo = 0;
  Cursor cur(this->Src);
  std::string line;
  bool newline = false;
  for (;;)
  {
    const Cursor::Line r = cur.ReadLine(line, StlLineMax, newline);
    if (r == Cursor::Line::End)
    {
      break;
    }
    ++lineNo;
    if (r == Cursor::Line::TooLong)
    {
      return this->Fail(MeshFileStatus::Corrupt,
        "line " + N(lineNo) + " of the ASCII STL is longer than " + N(StlLineMax) +
          " characters, more than VTK's STL reader reads in one line; " + ReExport);
    }
    std::size_t at = 0;
    unsigned byte = 0;
    if (FindBadTextByte(line, at, byte))
    {
      return this->Fail(MeshFileStatus::Corrupt,
        "line " + N(lineNo) + " of the ASCII STL holds the byte " + Hex(byte) +
          " (not text): the file is damaged or not an ASCII STL; " + ReExport);
    }
    const std::vector<std::string> words = SplitSpace(line);
    if (words.empty())
    {
      continue;
    }
    const std::string cmd = Lower(words[0]);
    const State before = state;
    bool ok = false;
    switch (state)
    {
      case ScanSolid:
        ok = cmd == "solid";
        if (ok)
        {
          ++solids;
          state = ScanFacet;
        }
        break;
      case ScanFacet:
        if (cmd == "color")
        {
          ok = true;
        }
        else if (cmd == "facet")
        {
          ok = true;
          state = ScanLoop;
        }
        else if (cmd == "endsolid")
        {
          ok = true;
          state = ScanSolid;
        }
        break;
      case ScanLoop:
        ok = cmd == "outer";
        state = ScanVerts;
        break;
      case ScanVerts:
        ok = cmd == "vertex";
        if (ok)
        {
          double v[3];
          for (int k = 0; k < 3; ++k)
          {
            if (words.size() < 4 || !ParseReal(words[1 + k], v[k]) || !IsFloatCoordinate(v[k]))
            {
              return this->Fail(MeshFileStatus::Corrupt,
                "line " + N(lineNo) +
                  " of the ASCII STL is a vertex without three finite numbers: the file is "
                  "damaged; " + ReExport);
            }
          }
          if (++vertex == 3)
          {
            vertex = 0;
            state = ScanEndLoop;
            if (++facets > this->Options.MaxTriangles)
            {
              return this->TooManyTriangles(facets, "ASCII STL");
            }
            if (facets > StlVtkMaxTriangles)
            {
              return this->Fail(MeshFileStatus::TooLarge,
                "the ASCII STL has more triangles than VTK's STL reader can count; simplify the mesh");
            }
          }
        }
        break;
      case ScanEndLoop:
        ok = cmd == "endloop";
        state = ScanEndFacet;
        break;
      case ScanEndFacet:
        ok = cmd == "endfacet";
        state = ScanFacet;
        break;
    }
    if (!ok)
    {
      return this->Fail(MeshFileStatus::Corrupt,
        "line " + N(lineNo) + " of the ASCII STL starts with '" + words[0].substr(0, 40) +
          "' where VTK's STL reader expects '" + expected(before) +
          "': the file is damaged or not an ASCII STL; " + ReExport);
    }
  }
  if (state != ScanSolid || solids == 0)
  {
    return this->Fail(MeshFileStatus::Truncated,
      "the ASCII STL ends after line " + N(lineNo) + " where '" +
        expected(state) +
        "' is expected: the file is truncated; " + ReExport);
  }
  if (facets == 0)
  {
    return this->Fail(MeshFileStatus::Corrupt,
      "the ASCII STL has no facets; export the closed surface again");
  }
  this->Report.Faces = facets;
  this->Report.Triangles = facets;
  this->Report.Vertices = 3 * facets;
  return true;
}

//------------------------------------------------------------------------------
// One index list of vtkOBJReader (v, vt or vn): 1-based, negative relative to
// the count read so far; a positive one may point forward (VTK resolves it
// after the whole file), so it is checked against the file's total at the end.
struct ObjIndex
{
  const char* What;         // "vertex", "texture coordinate", "normal"
  const char* Keyword;      // "v", "vt", "vn"
  std::uint64_t Count = 0;  // defined so far
  std::uint64_t MaxPositive = 0;
  std::uint64_t MaxLine = 0;
};

bool Checker::CheckObj(bool& notText)
{
  this->Report.Format = MeshFileFormat::Obj;
  notText = false;
  ObjIndex verts{ "vertex", "v" };
  ObjIndex tcoords{ "texture coordinate", "vt" };
  ObjIndex normals{ "normal", "vn" };
  std::uint64_t faces = 0;
  std::uint64_t triangles = 0;
  std::uint64_t lineNo = 0;
  Cursor cur(this->Src);
  std::string line;
  bool newline = false;

  auto resolve = [&](ObjIndex& list, long long index, const std::string& token) -> bool {
    if (index == 0)
    {
      return this->Fail(MeshFileStatus::Corrupt,
        "line " + N(lineNo) + ": '" + token + "' uses " + list.What +
          " index 0, but OBJ indices start at 1: the file is damaged; " + ReExport);
    }
    if (index < 0)
    {
      const std::uint64_t back = static_cast<std::uint64_t>(-index);
      if (back > list.Count)
      {
        return this->Fail(MeshFileStatus::Corrupt,
          "line " + N(lineNo) + ": '" + token + "' refers to the " + list.What + " " + N(back) +
            " back, but only " + N(list.Count) + " ('" + list.Keyword +
            "' lines) come before it: the file is damaged; " + ReExport);
      }
      return true;
    }
    if (static_cast<std::uint64_t>(index) > list.MaxPositive)
    {
      list.MaxPositive = static_cast<std::uint64_t>(index);
      list.MaxLine = lineNo;
    }
    return true;
  };

  for (;;)
  {
    const Cursor::Line r = cur.ReadLine(line, ObjLineMax, newline);
    if (r == Cursor::Line::End)
    {
      break;
    }
    ++lineNo;
    if (r == Cursor::Line::TooLong)
    {
      return this->Fail(MeshFileStatus::Corrupt,
        "line " + N(lineNo) + " is longer than " + N(ObjLineMax) +
          " characters, more than VTK's OBJ reader reads in one line; " + ReExport);
    }
    std::size_t at = 0;
    unsigned byte = 0;
    if (FindBadTextByte(line, at, byte))
    {
      notText = true;
      return this->Fail(MeshFileStatus::Corrupt,
        "line " + N(lineNo) + " holds the byte " + Hex(byte) +
          " (not text), but an OBJ file is text: the file is damaged or not an OBJ; " + ReExport);
    }
    std::vector<std::string> words = SplitSpace(line);
    if (words.empty())
    {
      continue;
    }
    const std::string& cmd = words[0];
    if (cmd == "v")
    {
      double x[3];
      for (int k = 0; k < 3; ++k)
      {
        if (words.size() < 4 || !ParseReal(words[1 + k], x[k]) || !IsFloatCoordinate(x[k]))
        {
          return this->Fail(MeshFileStatus::Corrupt,
            "line " + N(lineNo) + " is a vertex ('v') without three finite numbers: the file is "
                                  "damaged; " + ReExport);
        }
      }
      if (++verts.Count > this->Options.MaxVertices)
      {
        return this->TooManyVertices(verts.Count, "OBJ");
      }
      if (verts.Count > VtkIntMax)
      {
        return this->Fail(MeshFileStatus::TooLarge, "the OBJ has more vertices than VTK can count");
      }
    }
    else if (cmd == "vt")
    {
      ++tcoords.Count;
    }
    else if (cmd == "vn")
    {
      ++normals.Count;
    }
    else if (cmd == "usemtl")
    {
      if (words.size() < 2 || words[1].size() > ObjMaterialNameMax)
      {
        return this->Fail(MeshFileStatus::Corrupt,
          "line " + N(lineNo) + ": 'usemtl' needs a material name of 1 to " +
            N(ObjMaterialNameMax) + " characters (VTK's OBJ reader has no room for a longer one); "
            "shorten the material name or remove the line");
      }
    }
    else if (cmd == "f" || cmd == "l" || cmd == "p")
    {
      // The index words, joined over backslash-newline continuations as VTK does.
      std::vector<std::string> items(words.begin() + 1, words.end());
      while (!items.empty() && items.back() == "\\" && newline && !line.empty() && line.back() == '\\')
      {
        items.pop_back();
        const Cursor::Line rc = cur.ReadLine(line, ObjLineMax, newline);
        if (rc != Cursor::Line::Ok)
        {
          return this->Fail(rc == Cursor::Line::End ? MeshFileStatus::Truncated : MeshFileStatus::Corrupt,
            "line " + N(lineNo) + " ends with a backslash but no complete line follows; " + ReExport);
        }
        ++lineNo;
        if (FindBadTextByte(line, at, byte))
        {
          notText = true;
          return this->Fail(MeshFileStatus::Corrupt,
            "line " + N(lineNo) + " holds the byte " + Hex(byte) +
              " (not text), but an OBJ file is text: the file is damaged; " + ReExport);
        }
        const std::vector<std::string> more = SplitSpace(line);
        items.insert(items.end(), more.begin(), more.end());
      }
      std::uint64_t withT = 0;
      std::uint64_t withN = 0;
      for (const std::string& token : items)
      {
        // v, v/t, v//n, v/t/n
        std::vector<std::string> parts;
        std::size_t start = 0;
        for (;;)
        {
          const std::size_t slash = token.find('/', start);
          parts.push_back(token.substr(start, slash == std::string::npos ? std::string::npos : slash - start));
          if (slash == std::string::npos)
          {
            break;
          }
          start = slash + 1;
        }
        long long iv = 0;
        long long it = 0;
        long long in = 0;
        bool valid = parts.size() <= 3 && ParseInt(parts[0], iv);
        const bool hasT = valid && parts.size() >= 2 && !parts[1].empty();
        const bool hasN = valid && parts.size() == 3;
        if (cmd != "f")
        {
          // lines and points use the vertex index only
          valid = valid && parts.size() <= 2;
        }
        else
        {
          valid = valid && (parts.size() != 2 || hasT) && (!hasT || ParseInt(parts[1], it)) &&
            (!hasN || ParseInt(parts[2], in));
        }
        if (!valid)
        {
          return this->Fail(MeshFileStatus::Corrupt,
            "line " + N(lineNo) + ": '" + token.substr(0, 40) + "' in '" + cmd +
              "' is not an index (v, v/t, v//n or v/t/n with whole numbers): the file is damaged; " +
              ReExport);
        }
        if (!resolve(verts, iv, token))
        {
          return false;
        }
        if (cmd == "f")
        {
          if (hasT)
          {
            ++withT;
            if (!resolve(tcoords, it, token))
            {
              return false;
            }
          }
          if (hasN)
          {
            ++withN;
            if (!resolve(normals, in, token))
            {
              return false;
            }
          }
        }
      }
      const std::uint64_t n = items.size();
      const std::uint64_t least = cmd == "f" ? 3 : cmd == "l" ? 2 : 1;
      if (n < least)
      {
        return this->Fail(MeshFileStatus::Corrupt,
          "line " + N(lineNo) + ": '" + cmd + "' has " + N(n) + " vertices, fewer than " +
            N(least) + ": the file is damaged; " + ReExport);
      }
      if (cmd == "f")
      {
        if ((withT != 0 && withT != n) || (withN != 0 && withN != n))
        {
          return this->Fail(MeshFileStatus::Corrupt,
            "line " + N(lineNo) +
              ": the face gives texture coordinates or normals for some of its vertices only, "
              "which VTK's OBJ reader refuses; give them for all vertices or none");
        }
        ++faces;
        triangles += n - 2;
        if (triangles > this->Options.MaxTriangles)
        {
          return this->TooManyTriangles(triangles, "OBJ");
        }
        if (faces > VtkIntMax || triangles > VtkIntMax)
        {
          return this->Fail(MeshFileStatus::TooLarge, "the OBJ has more faces than VTK can count");
        }
      }
    }
    // Any other line (g, o, s, mtllib, comments, ...) is ignored, as VTK does.
  }
  for (const ObjIndex* list : { &verts, &tcoords, &normals })
  {
    if (list->MaxPositive > list->Count)
    {
      return this->Fail(MeshFileStatus::Corrupt,
        "line " + N(list->MaxLine) + " refers to " + list->What + " " + N(list->MaxPositive) +
          " but the file has only " + N(list->Count) + " ('" + list->Keyword +
          "' lines): the face index is out of range, the file is damaged or incomplete; " +
          ReExport);
    }
  }
  if (verts.Count == 0)
  {
    return this->Fail(MeshFileStatus::Corrupt,
      "the file has no vertex lines ('v x y z'): it is not an OBJ mesh; " + std::string(ReExport));
  }
  if (faces == 0)
  {
    return this->Fail(MeshFileStatus::Corrupt,
      "the OBJ has no faces ('f' lines), only points or lines; Surface To Target Volume needs a "
      "closed surface, export the faces too");
  }
  this->Report.Vertices = verts.Count;
  this->Report.Faces = faces;
  this->Report.Triangles = triangles;
  return true;
}

//------------------------------------------------------------------------------
// PLY
enum class PlyType
{
  None,
  Int8,
  UInt8,
  Int16,
  UInt16,
  Int32,
  UInt32,
  Float32,
  Float64
};

PlyType PlyTypeOf(const std::string& name)
{
  if (name == "char" || name == "int8")
    return PlyType::Int8;
  if (name == "uchar" || name == "uint8")
    return PlyType::UInt8;
  if (name == "short" || name == "int16")
    return PlyType::Int16;
  if (name == "ushort" || name == "uint16")
    return PlyType::UInt16;
  if (name == "int" || name == "int32")
    return PlyType::Int32;
  if (name == "uint" || name == "uint32")
    return PlyType::UInt32;
  if (name == "float" || name == "float32")
    return PlyType::Float32;
  if (name == "double" || name == "float64")
    return PlyType::Float64;
  return PlyType::None;
}

std::size_t PlySize(PlyType t)
{
  switch (t)
  {
    case PlyType::Int8:
    case PlyType::UInt8:
      return 1;
    case PlyType::Int16:
    case PlyType::UInt16:
      return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32:
      return 4;
    case PlyType::Float64:
      return 8;
    case PlyType::None:
      break;
  }
  return 0;
}

bool PlyIsInteger(PlyType t)
{
  return t != PlyType::None && t != PlyType::Float32 && t != PlyType::Float64;
}

struct PlyProp
{
  std::string Name;
  bool IsList = false;
  PlyType Type = PlyType::None;
  PlyType CountType = PlyType::None;
};

struct PlyElement
{
  std::string Name;
  std::uint64_t Count = 0;
  std::vector<PlyProp> Props;
  std::uint64_t Line = 0;
  const PlyProp* Find(const std::string& name) const
  {
    for (const PlyProp& p : this->Props)
    {
      if (p.Name == name)
      {
        return &p;
      }
    }
    return nullptr;
  }
};

/// One binary value; integers exact in asInt, every type in asReal.
bool ReadPlyBinary(Cursor& cur, PlyType t, bool bigEndian, long long& asInt, double& asReal)
{
  std::uint8_t b[8];
  const std::size_t n = PlySize(t);
  if (n == 0 || !cur.Read(b, n))
  {
    return false;
  }
  std::uint64_t u = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const std::size_t k = bigEndian ? i : n - 1 - i;
    u = (u << 8) | b[k];
  }
  switch (t)
  {
    case PlyType::Int8:
      asInt = static_cast<std::int8_t>(static_cast<std::uint8_t>(u));
      break;
    case PlyType::UInt8:
    case PlyType::UInt16:
    case PlyType::UInt32:
      asInt = static_cast<long long>(u);
      break;
    case PlyType::Int16:
      asInt = static_cast<std::int16_t>(static_cast<std::uint16_t>(u));
      break;
    case PlyType::Int32:
      asInt = static_cast<std::int32_t>(static_cast<std::uint32_t>(u));
      break;
    case PlyType::Float32:
    {
      const std::uint32_t bits = static_cast<std::uint32_t>(u);
      float f;
      std::memcpy(&f, &bits, sizeof(f));
      asReal = f;
      asInt = 0;
      return true;
    }
    case PlyType::Float64:
    {
      double d;
      std::memcpy(&d, &u, sizeof(d));
      asReal = d;
      asInt = 0;
      return true;
    }
    case PlyType::None:
      return false;
  }
  asReal = static_cast<double>(asInt);
  return true;
}

/// What vtkPLY's get_words does to every line before splitting it: the first
/// "vertex_index" and everything after it become "vertex_indices"; tabs and
/// carriage returns are spaces; words are split on spaces only.
std::vector<std::string> PlyWords(std::string line)
{
  const std::size_t pos = line.find("vertex_index");
  if (pos != std::string::npos)
  {
    line = line.substr(0, pos) + "vertex_indices";
  }
  for (char& c : line)
  {
    if (c == '\t' || c == '\r')
    {
      c = ' ';
    }
  }
  std::vector<std::string> words;
  std::size_t i = 0;
  while (i < line.size())
  {
    while (i < line.size() && line[i] == ' ')
    {
      ++i;
    }
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ')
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

bool Checker::CheckPly()
{
  Cursor cur(this->Src);
  std::string line;
  bool newline = false;
  std::uint64_t lineNo = 0;
  std::vector<PlyElement> elements;
  std::string format;
  const char* const formatAdvice = "the PLY header is malformed; re-export the mesh";

  // --- the header -------------------------------------------------------------
  for (;;)
  {
    const Cursor::Line r = cur.ReadLine(line, PlyLineMax, newline);
    if (r == Cursor::Line::End)
    {
      return this->Fail(MeshFileStatus::Truncated,
        "the PLY header ends without an 'end_header' line: the file is truncated or not a PLY; "
        "re-export the mesh");
    }
    ++lineNo;
    if (r == Cursor::Line::TooLong || lineNo > static_cast<std::uint64_t>(PlyHeaderMaxLines))
    {
      return this->Fail(MeshFileStatus::Corrupt,
        "line " + N(lineNo) + " of the PLY header is longer than " + N(PlyLineMax) +
          " characters (or the header has too many lines): " + formatAdvice);
    }
    std::size_t at = 0;
    unsigned byte = 0;
    if (FindBadTextByte(line, at, byte, false))
    {
      return this->Fail(MeshFileStatus::Corrupt,
        "line " + N(lineNo) + " of the PLY header holds the byte " + Hex(byte) +
          " (not text): the file is damaged; re-export the mesh");
    }
    if (!newline)
    {
      // vtkPLY's getline takes a last line without '\n' for the end of the file.
      return this->Fail(MeshFileStatus::Truncated,
        "the PLY header ends without an 'end_header' line and its newline: the file is truncated "
        "or not a PLY; re-export the mesh");
    }
    const std::vector<std::string> w = PlyWords(line);
    if (lineNo == 1)
    {
      if (w.empty() || w[0] != "ply")
      {
        return this->Fail(MeshFileStatus::UnknownFormat,
          "the file does not start with the line 'ply': it is not a PLY file; re-export the mesh");
      }
      continue;
    }
    if (w.empty())
    {
      return this->Fail(MeshFileStatus::Corrupt,
        "line " + N(lineNo) +
          " of the PLY header is empty, which VTK's PLY reader cannot skip: remove the blank line "
          "or re-export the mesh");
    }
    const std::string& key = w[0];
    if (key == "comment" || key == "obj_info")
    {
      continue;
    }
    if (key == "end_header")
    {
      break;
    }
    if (key == "format")
    {
      if (w.size() != 3 || !format.empty() ||
        (w[1] != "ascii" && w[1] != "binary_little_endian" && w[1] != "binary_big_endian"))
      {
        return this->Fail(MeshFileStatus::Corrupt,
          "line " + N(lineNo) + " of the PLY header must be one 'format ascii|binary_little_endian|"
          "binary_big_endian 1.0' line: " + formatAdvice);
      }
      format = w[1];
      continue;
    }
    if (key == "element")
    {
      long long count = -1;
      bool digits = w.size() == 3 && !w[2].empty() &&
        w[2].find_first_not_of("0123456789") == std::string::npos;
      if (digits && w[2].size() > 10)
      {
        digits = false;
        count = -2;
      }
      if (digits)
      {
        count = std::stoll(w[2]);
      }
      if (count > INT_MAX || count == -2)
      {
        return this->Fail(MeshFileStatus::TooLarge,
          "the PLY header claims " + w[2] + " '" + w[1] +
            "' elements, more than VTK's PLY reader can count (" + N(VtkIntMax) +
            "): the file is corrupt or far too large; simplify the mesh");
      }
      if (count < 0)
      {
        return this->Fail(MeshFileStatus::Corrupt,
          "line " + N(lineNo) + " of the PLY header must read 'element NAME COUNT' with a whole "
          "number COUNT: " + formatAdvice);
      }
      PlyElement e;
      e.Name = w[1];
      e.Count = static_cast<std::uint64_t>(count);
      e.Line = lineNo;
      elements.push_back(e);
      continue;
    }
    if (key == "property")
    {
      if (elements.empty())
      {
        return this->Fail(MeshFileStatus::Corrupt,
          "line " + N(lineNo) + " of the PLY header declares a property before any element: " +
            formatAdvice);
      }
      PlyProp p;
      if (w.size() == 5 && w[1] == "list")
      {
        p.IsList = true;
        p.CountType = PlyTypeOf(w[2]);
        p.Type = PlyTypeOf(w[3]);
        p.Name = w[4];
        if (p.CountType == PlyType::None || p.Type == PlyType::None)
        {
          return this->Fail(MeshFileStatus::Corrupt,
            "line " + N(lineNo) + " of the PLY header: unknown type in 'property list " + w[2] +
              " " + w[3] + "' (types: char uchar short ushort int uint float double, or int8 ... "
              "float64): " + formatAdvice);
        }
        if (!PlyIsInteger(p.CountType))
        {
          return this->Fail(MeshFileStatus::Corrupt,
            "line " + N(lineNo) + " of the PLY header: the list '" + p.Name +
              "' counts its items with the type " + w[2] +
              ", which is not an integer type (use uchar or int): the file is corrupt; re-export "
              "the mesh");
        }
      }
      else if (w.size() == 3 && w[1] != "list")
      {
        p.Type = PlyTypeOf(w[1]);
        p.Name = w[2];
        if (p.Type == PlyType::None)
        {
          return this->Fail(MeshFileStatus::Corrupt,
            "line " + N(lineNo) + " of the PLY header: unknown property type '" + w[1] +
              "' (types: char uchar short ushort int uint float double, or int8 ... float64): " +
              formatAdvice);
        }
      }
      else
      {
        return this->Fail(MeshFileStatus::Corrupt,
          "line " + N(lineNo) + " of the PLY header must read 'property TYPE NAME' or 'property "
          "list COUNTTYPE TYPE NAME': " + formatAdvice);
      }
      if (elements.back().Find(p.Name))
      {
        return this->Fail(MeshFileStatus::Corrupt,
          "line " + N(lineNo) + " of the PLY header declares the property '" + p.Name +
            "' of '" + elements.back().Name + "' twice: " + formatAdvice);
      }
      elements.back().Props.push_back(p);
      continue;
    }
    return this->Fail(MeshFileStatus::Corrupt,
      "line " + N(lineNo) + " of the PLY header starts with '" + key.substr(0, 40) +
        "', which is not format, element, property, comment, obj_info or end_header: " +
        formatAdvice);
  }
  const std::uint64_t dataStart = cur.Position();

  // --- what VTK's PLY reader needs of the header ------------------------------
  if (format.empty())
  {
    return this->Fail(MeshFileStatus::Corrupt,
      "the PLY header has no 'format' line: " + std::string(formatAdvice));
  }
  this->Report.Format = format == "ascii" ? MeshFileFormat::PlyAscii
    : format == "binary_little_endian"    ? MeshFileFormat::PlyBinaryLittleEndian
                                          : MeshFileFormat::PlyBinaryBigEndian;
  const PlyElement* vertex = nullptr;
  const PlyElement* face = nullptr;
  for (const PlyElement& e : elements)
  {
    if (e.Name == "vertex" || e.Name == "face")
    {
      const PlyElement*& slot = e.Name == "vertex" ? vertex : face;
      if (slot)
      {
        return this->Fail(MeshFileStatus::Corrupt,
          "the PLY header declares the element '" + e.Name + "' twice: " + formatAdvice);
      }
      slot = &e;
    }
  }
  if (!vertex)
  {
    return this->Fail(MeshFileStatus::Corrupt,
      "the PLY has no 'vertex' element: it holds no mesh; re-export the mesh");
  }
  if (&elements[0] != vertex)
  {
    return this->Fail(MeshFileStatus::Corrupt,
      "the PLY's first element is '" + elements[0].Name +
        "', not 'vertex': VTK's PLY reader reads the vertex element first and would misread the "
        "file; re-export it with the vertices first");
  }
  if (!face)
  {
    return this->Fail(MeshFileStatus::Corrupt,
      "the PLY has no 'face' element (a point cloud, not a surface); Surface To Target Volume "
      "needs a closed surface, export the faces too");
  }
  if (elements.size() < 2 || &elements[1] != face)
  {
    return this->Fail(MeshFileStatus::Corrupt,
      "the PLY declares the element '" + elements[1].Name +
        "' between 'vertex' and 'face': VTK's PLY reader would misread the faces; re-export the "
        "mesh with the faces right after the vertices");
  }
  for (const char* axis : { "x", "y", "z" })
  {
    const PlyProp* p = vertex->Find(axis);
    if (!p || p->IsList)
    {
      return this->Fail(MeshFileStatus::Corrupt,
        std::string("the PLY's vertex element has no scalar property '") + axis +
          "' (vertex positions are x, y, z): re-export the mesh");
    }
  }
  // Properties VTK reads into fixed slots must have the kind it expects.
  for (const char* name : { "u", "v", "texture_u", "texture_v", "nx", "ny", "nz", "red", "green",
         "blue", "alpha", "diffuse_red", "diffuse_green", "diffuse_blue" })
  {
    const PlyProp* p = vertex->Find(name);
    if (p && p->IsList)
    {
      return this->Fail(MeshFileStatus::Corrupt,
        std::string("the PLY's vertex property '") + name +
          "' is a list; VTK's PLY reader reads it as one number and would overwrite memory: "
          "re-export the mesh");
    }
  }
  for (const char* name : { "intensity", "red", "green", "blue", "alpha" })
  {
    const PlyProp* p = face->Find(name);
    if (p && p->IsList)
    {
      return this->Fail(MeshFileStatus::Corrupt,
        std::string("the PLY's face property '") + name +
          "' is a list; VTK's PLY reader reads it as one number and would overwrite memory: "
          "re-export the mesh");
    }
  }
  const PlyProp* texcoord = face->Find("texcoord");
  if (texcoord && !texcoord->IsList)
  {
    return this->Fail(MeshFileStatus::Corrupt,
      "the PLY's face property 'texcoord' is not a list; VTK's PLY reader reads it as one and "
      "would misread memory: re-export the mesh");
  }
  const PlyProp* indices = face->Find("vertex_indices");
  if (!indices || !indices->IsList)
  {
    return this->Fail(MeshFileStatus::Corrupt,
      "the PLY's face element has no list 'vertex_indices' (or 'vertex_index'), so its faces "
      "have no vertices: re-export the mesh");
  }
  if (!PlyIsInteger(indices->Type))
  {
    return this->Fail(MeshFileStatus::Corrupt,
      "the PLY's vertex_indices are not integers: the file is corrupt; re-export the mesh");
  }
  if (format == "ascii")
  {
    // VTK 9.2's ASCII element reader writes through a null pointer for a list
    // it was not asked to store (found by comparing with it under ASan);
    // its binary reader skips such lists safely.
    const bool pointTexture = (vertex->Find("u") && vertex->Find("v")) ||
      (vertex->Find("texture_u") && vertex->Find("texture_v"));
    for (const PlyElement* e : { vertex, face })
    {
      for (const PlyProp& p : e->Props)
      {
        const bool read = e == face &&
          (&p == indices || (p.Name == "texcoord" && !pointTexture));
        if (p.IsList && !read)
        {
          return this->Fail(MeshFileStatus::Corrupt,
            "the ASCII PLY's " + e->Name + " property '" + p.Name +
              "' is a list that VTK's PLY reader does not use, and its ASCII reader crashes on "
              "such lists: remove the property or save the PLY as binary");
        }
      }
    }
  }
  if (vertex->Count == 0)
  {
    return this->Fail(MeshFileStatus::Corrupt, "the PLY has no vertices (count 0); re-export the mesh");
  }
  if (face->Count == 0)
  {
    return this->Fail(MeshFileStatus::Corrupt,
      "the PLY has no faces (count 0); Surface To Target Volume needs a closed surface, export the "
      "faces too");
  }

  // --- counts against the bytes after the header ------------------------------
  const std::uint64_t remaining = this->Src.Size() - dataStart;
  const bool ascii = format == "ascii";
  const char* const formatName = MeshFileFormatName(this->Report.Format);
  if (ascii)
  {
    // One line per record: at least one character and its newline each.
    const std::uint64_t records = vertex->Count + face->Count;
    if (records > remaining / 2 + 1)
    {
      return this->Fail(MeshFileStatus::Truncated,
        "the PLY header claims " + N(vertex->Count) + " vertices and " + N(face->Count) +
          " faces, one line each, but only " + N(remaining) +
          " bytes follow the header: the file is truncated or its counts are wrong; re-export it");
    }
  }
  else
  {
    auto leastBytes = [](const PlyElement& e, const PlyProp* listWithThree) {
      std::uint64_t bytes = 0;
      for (const PlyProp& p : e.Props)
      {
        bytes += p.IsList ? PlySize(p.CountType) : PlySize(p.Type);
        if (&p == listWithThree)
        {
          bytes += 3 * PlySize(p.Type);
        }
      }
      return bytes;
    };
    const std::uint64_t vertexBytes = leastBytes(*vertex, nullptr);
    const std::uint64_t faceBytes = leastBytes(*face, indices);
    // Counts are below 2^31 and record sizes small: no overflow in 64 bits.
    const std::uint64_t least = vertex->Count * vertexBytes + face->Count * faceBytes;
    if (least > remaining)
    {
      return this->Fail(MeshFileStatus::Truncated,
        "the PLY header claims " + N(vertex->Count) + " vertices and " + N(face->Count) +
          " faces (at least " + N(least) + " bytes) but only " + N(remaining) +
          " bytes follow the header: the file is truncated or its counts are wrong; re-export it");
    }
  }
  if (vertex->Count > this->Options.MaxVertices)
  {
    return this->TooManyVertices(vertex->Count, formatName);
  }
  if (face->Count > this->Options.MaxTriangles)
  {
    return this->TooManyTriangles(face->Count, formatName);
  }

  // --- the records -----------------------------------------------------------
  const bool bigEndian = format == "binary_big_endian";
  std::uint64_t triangles = 0;
  for (const PlyElement* e : { vertex, face })
  {
    const bool isFace = e == face;
    const char* const what = isFace ? "face" : "vertex";
    for (std::uint64_t r = 0; r < e->Count; ++r)
    {
      std::vector<std::string> words;
      std::size_t next = 0;
      if (ascii)
      {
        const Cursor::Line lr = cur.ReadLine(line, PlyLineMax, newline);
        if (lr == Cursor::Line::End)
        {
          return this->Fail(MeshFileStatus::Truncated,
            "the PLY header claims " + N(e->Count) + " " + what + (isFace ? "s" : "ices") +
              " but the file ends after " + N(r) + " of them: the file is truncated or its counts "
              "are wrong; re-export it");
        }
        ++lineNo;
        std::size_t at = 0;
        unsigned byte = 0;
        if (lr == Cursor::Line::TooLong || FindBadTextByte(line, at, byte, false))
        {
          return this->Fail(MeshFileStatus::Corrupt,
            "line " + N(lineNo) + " (" + what + " " + N(r + 1) +
              ") is longer than " + N(PlyLineMax) + " characters or holds a byte that is not "
              "text: the file is damaged; re-export it");
        }
        if (!newline)
        {
          // vtkPLY's getline takes a last line without '\n' for the end of
          // the file, and its reader then aborts.
          return this->Fail(MeshFileStatus::Truncated,
            "the last line (" + std::string(what) + " " + N(r + 1) + " of " + N(e->Count) +
              ") does not end with a newline, so VTK's PLY reader takes it for the end of the "
              "file: the file is truncated; add the newline or re-export it");
        }
        words = PlyWords(line);
      }
      auto where = [&]() {
        return std::string(what) + " " + N(r + 1) + (ascii ? " (line " + N(lineNo) + ")" : "");
      };
      // One value of type t: false after reporting.
      auto value = [&](PlyType t, bool integer, long long& asInt, double& asReal) -> bool {
        if (!ascii)
        {
          if (!ReadPlyBinary(cur, t, bigEndian, asInt, asReal))
          {
            return this->Fail(MeshFileStatus::Truncated,
              "the file ends inside " + where() + " of " + N(e->Count) +
                ": the file is truncated or its counts are wrong; re-export it");
          }
          return true;
        }
        if (next >= words.size())
        {
          return this->Fail(MeshFileStatus::Corrupt,
            where() + " has fewer values than its properties in the header (" + N(words.size()) +
              " words): VTK's PLY reader would read past the line; the file is damaged, re-export "
              "it");
        }
        const std::string& token = words[next++];
        if (integer ? !ParseInt(token, asInt) : !ParseReal(token, asReal))
        {
          return this->Fail(MeshFileStatus::Corrupt,
            where() + ": '" + token.substr(0, 40) + "' is not " +
              (integer ? "a whole number" : "a number") + ": the file is damaged; re-export it");
        }
        if (integer)
        {
          asReal = static_cast<double>(asInt);
        }
        return true;
      };
      for (const PlyProp& p : e->Props)
      {
        long long asInt = 0;
        double asReal = 0.0;
        if (!p.IsList)
        {
          if (!value(p.Type, false, asInt, asReal))
          {
            return false;
          }
          if (!isFace && (p.Name == "x" || p.Name == "y" || p.Name == "z") && !IsFloatCoordinate(asReal))
          {
            return this->Fail(MeshFileStatus::Corrupt,
              where() + " has a coordinate that is not a finite number (NaN, infinity or beyond "
                        "float range): the file is damaged; re-export it");
          }
          continue;
        }
        long long count = 0;
        if (!value(p.CountType, true, count, asReal))
        {
          return false;
        }
        const bool isIndices = &p == indices;
        if (count < 0 || (isIndices && (count < 3 || static_cast<std::uint64_t>(count) > PlyMaxFaceVertices)))
        {
          return this->Fail(MeshFileStatus::Corrupt,
            where() + ": the list '" + p.Name + "' has " + std::to_string(count) + " items" +
              (isIndices ? ", but a face needs 3 to 255 vertices" : "") +
              ": the file is damaged or its counts are wrong; re-export it");
        }
        const std::uint64_t items = static_cast<std::uint64_t>(count);
        if (!ascii && !isIndices)
        {
          // Bounded skip: the bytes must be there.
          if (items > cur.Remaining() / PlySize(p.Type) || !cur.Skip(items * PlySize(p.Type)))
          {
            return this->Fail(MeshFileStatus::Truncated,
              "the file ends inside " + where() + " (its list '" + p.Name + "' of " + N(items) +
                " items): the file is truncated or its counts are wrong; re-export it");
          }
          continue;
        }
        if (ascii && items > words.size() - next)
        {
          return this->Fail(MeshFileStatus::Corrupt,
            where() + ": the list '" + p.Name + "' claims " + N(items) + " items but the line has " +
              N(words.size() - next) + " words left: the file is damaged; re-export it");
        }
        for (std::uint64_t k = 0; k < items; ++k)
        {
          long long index = 0;
          if (!value(p.Type, PlyIsInteger(p.Type), index, asReal))
          {
            return false;
          }
          if (isIndices && (index < 0 || static_cast<std::uint64_t>(index) >= vertex->Count))
          {
            return this->Fail(MeshFileStatus::Corrupt,
              where() + " refers to vertex " + std::to_string(index) + " but the file has " +
                N(vertex->Count) + " vertices (0 to " + N(vertex->Count - 1) +
                "): the face index is out of range; the file is damaged, re-export it");
          }
        }
        if (isIndices)
        {
          triangles += items - 2;
          if (triangles > this->Options.MaxTriangles)
          {
            return this->TooManyTriangles(triangles, formatName);
          }
          if (triangles > VtkIntMax)
          {
            return this->Fail(MeshFileStatus::TooLarge, "the PLY has more triangles than VTK can count");
          }
        }
      }
    }
  }
  if (!ascii && elements.size() == 2 && cur.Remaining() > 0)
  {
    this->Report.Warning = this->Name + ": " + N(cur.Remaining()) +
      " bytes after the last face are ignored (the header's counts may be too small)";
  }
  this->Report.Vertices = vertex->Count;
  this->Report.Faces = face->Count;
  this->Report.Triangles = triangles;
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

} // namespace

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
