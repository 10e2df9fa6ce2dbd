/**
 * @file MeshFileCheckStl.cxx
 * @brief The mesh file check of binary and ASCII STL files (see
 * MeshFileCheck.h and MeshFileCheckInternal.h).
 */
#include "MeshFileCheckInternal.h"

namespace bubbleflow
{
namespace meshcheck
{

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

} // namespace meshcheck
} // namespace bubbleflow
