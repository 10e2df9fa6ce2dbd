/**
 * @file MeshFileCheckPly.cxx
 * @brief The mesh file check of PLY files, ASCII and binary (see
 * MeshFileCheck.h and MeshFileCheckInternal.h).
 */
#include "MeshFileCheckInternal.h"

namespace bubbleflow
{
namespace meshcheck
{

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

} // namespace meshcheck
} // namespace bubbleflow
