/**
 * @file MeshFileCheckObj.cxx
 * @brief The mesh file check of Wavefront OBJ files (see MeshFileCheck.h
 * and MeshFileCheckInternal.h).
 */
#include "MeshFileCheckInternal.h"

namespace bubbleflow
{
namespace meshcheck
{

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


} // namespace meshcheck
} // namespace bubbleflow
