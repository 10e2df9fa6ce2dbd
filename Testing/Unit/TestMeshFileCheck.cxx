/**
 * @file TestMeshFileCheck.cxx
 * @brief GoogleTest of bubbleflow::CheckMeshFile / CheckMeshBuffer (issue 21):
 * valid STL, OBJ and PLY files pass with their triangle counts; random
 * bytes, truncated files, huge counts, bad list types and out-of-range
 * indices are refused with a message naming the file, the numbers and what
 * to do. Files are made at run time (MeshTestFiles.h) into
 * BUBBLEFLOW_TEST_TEMP_DIR.
 */
#include "MeshFileCheck.h"
#include "MeshTestFiles.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace
{
using bubbleflow::CheckMeshBuffer;
using bubbleflow::CheckMeshFile;
using bubbleflow::MeshFileCheckOptions;
using bubbleflow::MeshFileFormat;
using bubbleflow::MeshFileReport;
using bubbleflow::MeshFileStatus;
using namespace bubbleflow_test;

std::string TempPath(const std::string& name)
{
  return std::string(BUBBLEFLOW_TEST_TEMP_DIR) + "/MeshFileCheck_" + name;
}

/// Checks the bytes both in memory and as a file named `name`; the two must agree.
MeshFileReport Check(const std::string& name, const MeshBytes& bytes,
  const MeshFileCheckOptions& options = MeshFileCheckOptions())
{
  const std::string path = TempPath(name);
  EXPECT_TRUE(WriteMeshFile(path, bytes)) << path;
  const MeshFileReport fromFile = CheckMeshFile(path, options);
  const MeshFileReport fromBuffer = CheckMeshBuffer(bytes.data(), bytes.size(), options, path);
  EXPECT_EQ(static_cast<int>(fromFile.Status), static_cast<int>(fromBuffer.Status)) << name;
  EXPECT_EQ(fromFile.Message, fromBuffer.Message) << name;
  EXPECT_EQ(fromFile.Triangles, fromBuffer.Triangles) << name;
  return fromFile;
}

void ExpectRefused(const MeshFileReport& r, const std::string& name, const std::string& words)
{
  EXPECT_FALSE(r.Ok()) << name;
  EXPECT_NE(r.Message.find(TempPath(name) + ": "), std::string::npos)
    << "the message names the file: " << r.Message;
  EXPECT_NE(r.Message.find(words), std::string::npos) << "expected '" << words << "' in: " << r.Message;
}

MeshBytes Cut(const MeshBytes& b, std::size_t n)
{
  return MeshBytes(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(std::min(n, b.size())));
}
} // namespace

//------------------------------------------------------------------------------
TEST(MeshFileCheck, ValidFilesOfEachFormatPass)
{
  struct Case
  {
    const char* Name;
    MeshBytes Bytes;
    MeshFileFormat Format;
    std::uint64_t Triangles;
    std::uint64_t Vertices;
  };
  const Case cases[] = {
    { "tetra_binary.stl", TetraStlBinary(), MeshFileFormat::StlBinary, 4, 12 },
    { "tetra_ascii.stl", TetraStlAscii(), MeshFileFormat::StlAscii, 4, 12 },
    { "tetra.obj", TetraObj(), MeshFileFormat::Obj, 4, 4 },
    { "pyramid.obj", PyramidObj(), MeshFileFormat::Obj, 6, 5 },
    { "tetra_ascii.ply", TetraPlyAscii(), MeshFileFormat::PlyAscii, 4, 4 },
    { "tetra_le.ply", TetraPlyBinary(false), MeshFileFormat::PlyBinaryLittleEndian, 4, 4 },
    { "tetra_be.ply", TetraPlyBinary(true), MeshFileFormat::PlyBinaryBigEndian, 4, 4 },
  };
  for (const Case& c : cases)
  {
    const MeshFileReport r = Check(c.Name, c.Bytes);
    EXPECT_TRUE(r.Ok()) << c.Name << ": " << r.Message;
    EXPECT_TRUE(r.Message.empty()) << c.Name;
    EXPECT_TRUE(r.Warning.empty()) << c.Name << ": " << r.Warning;
    EXPECT_EQ(static_cast<int>(r.Format), static_cast<int>(c.Format)) << c.Name;
    EXPECT_EQ(r.Triangles, c.Triangles) << c.Name;
    EXPECT_EQ(r.Vertices, c.Vertices) << c.Name;
  }
}

TEST(MeshFileCheck, FormatIsRecognisedByContentNotExtension)
{
  // A binary STL named .obj, a PLY named .stl, an OBJ with no extension.
  MeshFileReport r = Check("stl_named.obj", TetraStlBinary());
  EXPECT_TRUE(r.Ok()) << r.Message;
  EXPECT_EQ(static_cast<int>(r.Format), static_cast<int>(MeshFileFormat::StlBinary));
  r = Check("ply_named.stl", TetraPlyAscii());
  EXPECT_TRUE(r.Ok()) << r.Message;
  EXPECT_EQ(static_cast<int>(r.Format), static_cast<int>(MeshFileFormat::PlyAscii));
  r = Check("obj_without_extension", TetraObj());
  EXPECT_TRUE(r.Ok()) << r.Message;
  EXPECT_EQ(static_cast<int>(r.Format), static_cast<int>(MeshFileFormat::Obj));
  // A binary STL whose 80-byte header starts with "solid" (many exporters)
  // is still binary, as VTK's STL reader sees it.
  MeshBytes solid = TetraStlBinary();
  std::memcpy(solid.data(), "solid exported", 14);
  r = Check("solid_header_binary.stl", solid);
  EXPECT_TRUE(r.Ok()) << r.Message;
  EXPECT_EQ(static_cast<int>(r.Format), static_cast<int>(MeshFileFormat::StlBinary));
}

TEST(MeshFileCheck, EmptyFile)
{
  for (const char* name : { "empty.stl", "empty.obj", "empty.ply" })
  {
    const MeshFileReport r = Check(name, {});
    EXPECT_EQ(static_cast<int>(r.Status), static_cast<int>(MeshFileStatus::Empty)) << name;
    ExpectRefused(r, name, "empty (0 bytes)");
  }
}

TEST(MeshFileCheck, MissingFileAndDirectory)
{
  MeshFileReport r = CheckMeshFile(TempPath("does_not_exist.stl"));
  EXPECT_EQ(static_cast<int>(r.Status), static_cast<int>(MeshFileStatus::CannotOpen));
  EXPECT_NE(r.Message.find("does not exist"), std::string::npos) << r.Message;
  r = CheckMeshFile(BUBBLEFLOW_TEST_TEMP_DIR);
  EXPECT_EQ(static_cast<int>(r.Status), static_cast<int>(MeshFileStatus::CannotOpen));
  EXPECT_NE(r.Message.find("not a regular file"), std::string::npos) << r.Message;
  r = CheckMeshFile("");
  EXPECT_FALSE(r.Ok());
  EXPECT_NE(r.Message.find("no file name"), std::string::npos) << r.Message;
}

TEST(MeshFileCheck, RandomBytesWithEachExtensionAreRefused)
{
  for (const char* ext : { ".stl", ".obj", ".ply", ".mesh", "" })
  {
    for (std::size_t size : { 1u, 83u, 84u, 812u, 4096u, 100000u })
    {
      const std::string name = std::string("random_") + std::to_string(size) + ext;
      const MeshFileReport r = Check(name, RandomBytes(size, static_cast<unsigned>(size)));
      ExpectRefused(r, name, "re-export");
      if (std::string(ext) == ".stl" && size >= 84)
      {
        EXPECT_NE(r.Message.find("binary STL header claims"), std::string::npos) << r.Message;
        EXPECT_NE(r.Message.find("but the file has " + std::to_string(size) + " bytes"),
          std::string::npos)
          << r.Message;
      }
      if (std::string(ext) == ".ply")
      {
        EXPECT_NE(r.Message.find("does not start with the line 'ply'"), std::string::npos) << r.Message;
      }
      if (std::string(ext) == ".obj" && size >= 84)
      {
        EXPECT_NE(r.Message.find("not text"), std::string::npos) << r.Message;
      }
    }
  }
}

TEST(MeshFileCheck, TruncatedBinaryStl)
{
  const MeshBytes good = TetraStlBinary();
  for (std::size_t n : { std::size_t(10), std::size_t(83), std::size_t(84), std::size_t(133),
         good.size() - 1 })
  {
    const std::string name = "truncated_" + std::to_string(n) + ".stl";
    const MeshFileReport r = Check(name, Cut(good, n));
    EXPECT_EQ(static_cast<int>(r.Status), static_cast<int>(MeshFileStatus::Truncated)) << name;
    ExpectRefused(r, name, "truncated");
    if (n >= 84)
    {
      EXPECT_NE(r.Message.find("claims 4 triangles (284 bytes) but the file has " + std::to_string(n) +
                  " bytes"),
        std::string::npos)
        << r.Message;
    }
  }
  // One byte too many is not a binary STL either.
  MeshBytes longer = good;
  longer.push_back(0);
  ExpectRefused(Check("one_byte_more.stl", longer), "one_byte_more.stl", "count is wrong");
}

TEST(MeshFileCheck, HugeCountInStl)
{
  // The example: a header claiming 1894381 triangles in 812 bytes.
  MeshBytes b = TetraStlBinary(1894381);
  b.resize(812, 0);
  const MeshFileReport r = Check("huge_count.stl", b);
  EXPECT_EQ(static_cast<int>(r.Status), static_cast<int>(MeshFileStatus::Truncated));
  ExpectRefused(r, "huge_count.stl",
    "binary STL header claims 1894381 triangles (94719134 bytes) but the file has 812 bytes: the "
    "file is truncated or not an STL; re-export it");
  // The largest count a header can hold.
  const MeshFileReport max = Check("max_count.stl", TetraStlBinary(0xFFFFFFFFll));
  ExpectRefused(max, "max_count.stl", "claims 4294967295 triangles (214748364834 bytes)");
  // No triangles at all.
  MeshBytes none = TetraStlBinary(0);
  none.resize(84);
  ExpectRefused(Check("no_triangles.stl", none), "no_triangles.stl", "no triangles");
}

TEST(MeshFileCheck, HugeCountInPly)
{
  // Binary: a vertex count far beyond the bytes present.
  MeshFileReport r = Check("huge_vertices.ply", TetraPlyBinary(false, "2000000000", "4"));
  EXPECT_EQ(static_cast<int>(r.Status), static_cast<int>(MeshFileStatus::Truncated));
  ExpectRefused(r, "huge_vertices.ply", "claims 2000000000 vertices and 4 faces");
  EXPECT_NE(r.Message.find("bytes follow the header"), std::string::npos) << r.Message;
  // Binary: a face count beyond the bytes.
  r = Check("huge_faces.ply", TetraPlyBinary(true, "4", "123456789"));
  ExpectRefused(r, "huge_faces.ply", "claims 4 vertices and 123456789 faces");
  // ASCII: more records than lines.
  MeshBytes ascii = TetraPlyAscii();
  std::string text(ascii.begin(), ascii.end());
  text.replace(text.find("element face 4"), 14, "element face 99999999");
  r = Check("huge_faces_ascii.ply", ToBytes(text));
  ExpectRefused(r, "huge_faces_ascii.ply", "99999999 faces");
  // Beyond what VTK's int counters hold.
  r = Check("beyond_int.ply", TetraPlyBinary(false, "99999999999", "4"));
  EXPECT_EQ(static_cast<int>(r.Status), static_cast<int>(MeshFileStatus::TooLarge));
  ExpectRefused(r, "beyond_int.ply", "99999999999");
}

TEST(MeshFileCheck, TruncatedPly)
{
  const MeshBytes binary = TetraPlyBinary(false);
  const MeshBytes ascii = TetraPlyAscii();
  ExpectRefused(Check("cut_binary.ply", Cut(binary, binary.size() - 3)), "cut_binary.ply", "truncated");
  ExpectRefused(Check("cut_header.ply", Cut(binary, 40)), "cut_header.ply", "end_header");
  // ASCII cut after the second face line: 2 of 4 faces.
  std::string text(ascii.begin(), ascii.end());
  std::size_t pos = text.find("end_header\n") + 11;
  for (int line = 0; line < 6; ++line)
  {
    pos = text.find('\n', pos) + 1;
  }
  const MeshFileReport r = Check("cut_ascii.ply", ToBytes(text.substr(0, pos)));
  ExpectRefused(r, "cut_ascii.ply", "claims 4 faces but the file ends after 2 of them");
  // No newline after the last face: VTK's PLY reader takes that line for
  // the end of the file (and aborts on an assertion).
  ExpectRefused(Check("no_final_newline.ply", Cut(ascii, ascii.size() - 1)), "no_final_newline.ply",
    "does not end with a newline");
  // A face line with fewer indices than its count.
  std::string shortLine = text;
  shortLine.replace(shortLine.rfind("3 1 2 3"), 7, "3 1 2");
  ExpectRefused(Check("short_line.ply", ToBytes(shortLine)), "short_line.ply", "claims 3 items but the line has 2");
}

TEST(MeshFileCheck, PlyListCountTypeMustBeAnInteger)
{
  const MeshBytes b = ToBytes(PlyHeader("ascii", "4", "4", "float", "int") +
    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  const MeshFileReport r = Check("float_count.ply", b);
  EXPECT_EQ(static_cast<int>(r.Status), static_cast<int>(MeshFileStatus::Corrupt));
  ExpectRefused(r, "float_count.ply", "with the type float, which is not an integer type");
  // Float indices are refused too.
  const MeshBytes f = ToBytes(PlyHeader("ascii", "4", "4", "uchar", "float") +
    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  ExpectRefused(Check("float_indices.ply", f), "float_indices.ply", "not integers");
}

TEST(MeshFileCheck, PlyHeaderAndIndexErrors)
{
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  // Out-of-range index (binary and ASCII) and negative one.
  MeshBytes b = TetraPlyBinary(false);
  b[b.size() - 4] = 4; // last index of the last face: vertex 4 of 0..3
  ExpectRefused(Check("index_out_of_range.ply", b), "index_out_of_range.ply",
    "refers to vertex 4 but the file has 4 vertices (0 to 3)");
  std::string text = PlyHeader("ascii", "4", "4") + body;
  text.replace(text.rfind("3 1 2 3"), 7, "3 1 2 -1");
  ExpectRefused(Check("negative_index.ply", ToBytes(text)), "negative_index.ply", "refers to vertex -1");
  // A face of two vertices.
  text = PlyHeader("ascii", "4", "4") + body;
  text.replace(text.rfind("3 1 2 3"), 7, "2 1 2");
  ExpectRefused(Check("two_vertex_face.ply", ToBytes(text)), "two_vertex_face.ply", "3 to 255 vertices");
  // Faces before vertices, no faces, unknown types, a blank header line,
  // no format, a property before any element.
  ExpectRefused(Check("faces_first.ply",
                  ToBytes("ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int "
                          "vertex_indices\nelement vertex 3\nproperty float x\nproperty float y\n"
                          "property float z\nend_header\n3 0 1 2\n0 0 0\n1 0 0\n0 1 0\n")),
    "faces_first.ply", "not 'vertex'");
  ExpectRefused(Check("no_faces.ply",
                  ToBytes("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty "
                          "float y\nproperty float z\nend_header\n0 0 0\n")),
    "no_faces.ply", "no 'face' element");
  text = PlyHeader("ascii", "4", "4") + body;
  text.replace(text.find("property float x"), 16, "property real x");
  ExpectRefused(Check("unknown_type.ply", ToBytes(text)), "unknown_type.ply", "unknown property type 'real'");
  text = PlyHeader("ascii", "4", "4") + body;
  text.replace(text.find("comment tetrahedron"), 19, "");
  ExpectRefused(Check("blank_header_line.ply", ToBytes(text)), "blank_header_line.ply", "is empty");
  ExpectRefused(Check("no_format.ply",
                  ToBytes("ply\nelement vertex 1\nproperty float x\nend_header\n0\n")),
    "no_format.ply", "no 'format' line");
  ExpectRefused(Check("property_first.ply", ToBytes("ply\nformat ascii 1.0\nproperty float x\nend_header\n")),
    "property_first.ply", "before any element");
  // "vertex_index" is read as VTK reads it: vertex_indices.
  text = PlyHeader("ascii", "4", "4") + body;
  text.replace(text.find("vertex_indices"), 14, "vertex_index");
  const MeshFileReport alias = Check("vertex_index.ply", ToBytes(text));
  EXPECT_TRUE(alias.Ok()) << alias.Message;
  EXPECT_EQ(alias.Triangles, 4u);
  // A list VTK does not read: its ASCII reader crashes on it, its binary
  // reader skips it.
  text = PlyHeader("ascii", "4", "4") + body;
  text.replace(text.find("property float z\n"), 17, "property float z\nproperty list uchar float extra\n");
  text.replace(text.find("0 0 0\n1 0 0"), 6, "0 0 0 1 5\n");
  ExpectRefused(Check("ascii_unused_list.ply", ToBytes(text)), "ascii_unused_list.ply",
    "'extra' is a list that VTK's PLY reader does not use");
  // NaN coordinate.
  text = PlyHeader("ascii", "4", "4") + body;
  text.replace(text.find("1 0 0"), 5, "nan 0 0");
  ExpectRefused(Check("nan.ply", ToBytes(text)), "nan.ply", "not a finite number");
}

TEST(MeshFileCheck, ObjOutOfRangeFaceIndex)
{
  MeshFileReport r = Check("out_of_range.obj", ToBytes("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"));
  EXPECT_EQ(static_cast<int>(r.Status), static_cast<int>(MeshFileStatus::Corrupt));
  ExpectRefused(r, "out_of_range.obj", "line 4 refers to vertex 9 but the file has only 3 ('v' lines)");
  // Relative indices are fine as long as they point back to a vertex.
  r = Check("relative.obj", ToBytes("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n"));
  EXPECT_TRUE(r.Ok()) << r.Message;
  r = Check("relative_too_far.obj", ToBytes("v 0 0 0\nv 1 0 0\nf -3 -2 -1\nv 0 1 0\n"));
  ExpectRefused(r, "relative_too_far.obj", "3 back, but only 2");
  // Index 0, a texture index beyond the vt lines, a normal index without vn.
  ExpectRefused(Check("index_zero.obj", ToBytes("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n")),
    "index_zero.obj", "index 0");
  ExpectRefused(Check("texture_out_of_range.obj",
                  ToBytes("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n")),
    "texture_out_of_range.obj", "refers to texture coordinate 2 but the file has only 1");
  ExpectRefused(Check("normal_missing.obj", ToBytes("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2//1 3//1\n")),
    "normal_missing.obj", "refers to normal 1 but the file has only 0");
}

TEST(MeshFileCheck, ObjOtherErrors)
{
  ExpectRefused(Check("nul.obj", ToBytes(std::string("v 0 0 0\nv 1 0\0 0\n", 17))), "nul.obj",
    "0x00 (not text)");
  ExpectRefused(Check("bad_vertex.obj", ToBytes("v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")),
    "bad_vertex.obj", "without three finite numbers");
  ExpectRefused(Check("bad_face.obj", ToBytes("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n")),
    "bad_face.obj", "is not an index");
  ExpectRefused(Check("two_vertex_face.obj", ToBytes("v 0 0 0\nv 1 0 0\nf 1 2\n")),
    "two_vertex_face.obj", "fewer than 3");
  ExpectRefused(Check("no_faces.obj", ToBytes("v 0 0 0\nv 1 0 0\nv 0 1 0\n")), "no_faces.obj",
    "no faces");
  ExpectRefused(Check("text.obj", ToBytes("hello, this is not a mesh\n")), "text.obj", "no vertex lines");
  ExpectRefused(Check("long_material.obj",
                  ToBytes("v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl " + std::string(150, 'm') + "\nf 1 2 3\n")),
    "long_material.obj", "1 to 99 characters");
  // Faces without normals beside faces with them are accepted (VTK's OBJ
  // reader drops them; vtkTargetMeshReader warns with the count it kept).
  const MeshFileReport mixed =
    Check("mixed.obj", ToBytes("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\nf 1//1 3//1 2//1\n"
                               "f 1 2 4\nf 1 4 3\nf 2 3 4\n"));
  EXPECT_TRUE(mixed.Ok()) << mixed.Message;
  EXPECT_EQ(mixed.Triangles, 4u);
}

TEST(MeshFileCheck, AsciiStlErrors)
{
  MeshBytes ascii = TetraStlAscii();
  std::string text(ascii.begin(), ascii.end());
  ExpectRefused(Check("cut_ascii.stl", ToBytes(text.substr(0, text.size() / 2))), "cut_ascii.stl",
    "truncated");
  std::string bad = text;
  bad.replace(bad.find("outer loop"), 10, "outer poop");
  EXPECT_TRUE(Check("outer_poop.stl", ToBytes(bad)).Ok()) << "VTK checks only the first word";
  bad = text;
  bad.replace(bad.find("endloop"), 7, "endlop");
  ExpectRefused(Check("endlop.stl", ToBytes(bad)), "endlop.stl", "expects 'endloop'");
  bad = text;
  bad.replace(bad.find("vertex 0 0 0"), 12, "vertex 0 x 0");
  ExpectRefused(Check("bad_number.stl", ToBytes(bad)), "bad_number.stl", "three finite numbers");
  ExpectRefused(Check("only_solid.stl", ToBytes("solid nothing\nendsolid nothing\n")), "only_solid.stl",
    "no facets");
  ExpectRefused(Check("long_line.stl", ToBytes("solid x\n" + std::string(300, ' ') + "facet\n")),
    "long_line.stl", "longer than 254 characters");
}

TEST(MeshFileCheck, MaximumTrianglesCapsEveryFormat)
{
  MeshFileCheckOptions options;
  options.MaxTriangles = 3;
  options.MaxVertices = 3;
  for (const auto& c : { std::make_pair("cap.stl", TetraStlBinary()),
         std::make_pair("cap_ascii.stl", TetraStlAscii()), std::make_pair("cap.obj", TetraObj()),
         std::make_pair("cap.ply", TetraPlyBinary(false)) })
  {
    const MeshFileReport r = Check(c.first, c.second, options);
    EXPECT_EQ(static_cast<int>(r.Status), static_cast<int>(MeshFileStatus::TooLarge)) << c.first;
    ExpectRefused(r, c.first, "more than 3 ");
    EXPECT_NE(r.Message.find("MaximumTriangles"), std::string::npos) << r.Message;
  }
  options.MaxTriangles = 4;
  options.MaxVertices = 4;
  EXPECT_TRUE(Check("cap_exact.ply", TetraPlyBinary(false), options).Ok());
}

TEST(MeshFileCheck, NonFiniteBinaryStlVertex)
{
  MeshBytes b = TetraStlBinary();
  // Triangle 2, first vertex x: 0x7fc00000 (NaN), little-endian.
  const std::size_t at = 84 + 50 + 12;
  b[at] = 0x00;
  b[at + 1] = 0x00;
  b[at + 2] = 0xC0;
  b[at + 3] = 0x7F;
  ExpectRefused(Check("nan.stl", b), "nan.stl", "triangle 2 of 4 has a vertex coordinate that is not a finite number");
}

TEST(MeshFileCheck, RandomMutationsNeverCrash)
{
  // Flips, cuts and splices of the valid files: every result is a clean
  // Ok or a message (ASan/UBSan builds check the reads).
  std::mt19937 rng(21);
  const MeshBytes seeds[] = { TetraStlBinary(), TetraStlAscii(), TetraObj(), PyramidObj(),
    TetraPlyAscii(), TetraPlyBinary(false), TetraPlyBinary(true) };
  for (int round = 0; round < 3000; ++round)
  {
    MeshBytes b = seeds[rng() % 7];
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits && !b.empty(); ++e)
    {
      const std::size_t at = rng() % b.size();
      switch (rng() % 4)
      {
        case 0:
          b[at] = static_cast<std::uint8_t>(rng());
          break;
        case 1:
          b.resize(at);
          break;
        case 2:
          b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), static_cast<std::uint8_t>("0123456789 \n-/"[rng() % 14]));
          break;
        default:
          b.erase(b.begin() + static_cast<std::ptrdiff_t>(at));
          break;
      }
    }
    const MeshFileReport r = CheckMeshBuffer(b.data(), b.size(), MeshFileCheckOptions(), "mutated.mesh");
    EXPECT_TRUE(r.Ok() || !r.Message.empty());
  }
}
