/**
 * @file TestTargetMeshReader.cxx
 * @brief GoogleTest of vtkTargetMeshReader in a pipeline (issue 21): good
 * STL, OBJ and PLY files give their triangles; random bytes, truncated and
 * huge-count files give an error and an empty output (before, VTK's binary
 * STL reader aborted the process); Target Mesh Reader -> Surface To Target
 * Volume reports the error downstream instead of crashing.
 */
#include "vtkTargetMeshReader.h"

#include "../Unit/MeshTestFiles.h"
#include "PipelineTestUtilities.h"
#include "vtkSurfaceToTargetVolume.h"

#include "vtkCellArray.h"
#include "vtkDataArray.h"
#include "vtkExecutive.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkOBJWriter.h"
#include "vtkPLYWriter.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkSTLWriter.h"
#include "vtkSphereSource.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

using bubbleflow_test::MessageCatcher;
using namespace bubbleflow_test;

namespace
{
std::string TempPath(const std::string& name)
{
  return std::string(BUBBLEFLOW_TEST_TEMP_DIR) + "/TargetMeshReader_" + name;
}

std::string Write(const std::string& name, const MeshBytes& bytes)
{
  const std::string path = TempPath(name);
  EXPECT_TRUE(WriteMeshFile(path, bytes)) << path;
  return path;
}

bool AllTriangles(vtkPolyData* poly)
{
  vtkCellArray* polys = poly->GetPolys();
  return polys->GetNumberOfCells() > 0 && polys->GetMaxCellSize() == 3 &&
    polys->GetNumberOfConnectivityIds() == 3 * polys->GetNumberOfCells() &&
    poly->GetNumberOfVerts() == 0 && poly->GetNumberOfLines() == 0 &&
    poly->GetNumberOfStrips() == 0;
}

struct Good
{
  const char* Name;
  MeshBytes Bytes;
  vtkIdType Points;
  vtkIdType Triangles;
};
} // namespace

//------------------------------------------------------------------------------
TEST(TargetMeshReader, GoodFilesGiveTheirTriangles)
{
  const Good cases[] = {
    { "tetra_binary.stl", TetraStlBinary(), 4, 4 },
    { "tetra_ascii.stl", TetraStlAscii(), 4, 4 },
    { "tetra.obj", TetraObj(), 4, 4 },
    { "pyramid.obj", PyramidObj(), 5, 6 },
    { "tetra_ascii.ply", TetraPlyAscii(), 4, 4 },
    { "tetra_le.ply", TetraPlyBinary(false), 4, 4 },
    { "tetra_be.ply", TetraPlyBinary(true), 4, 4 },
  };
  for (const Good& c : cases)
  {
    vtkNew<vtkTargetMeshReader> reader;
    reader->SetFileName(Write(c.Name, c.Bytes).c_str());
    MessageCatcher messages(reader);
    EXPECT_EQ(reader->GetExecutive()->Update(), 1) << c.Name;
    EXPECT_TRUE(messages.Errors.empty()) << c.Name << ": " << messages.All();
    EXPECT_TRUE(messages.Warnings.empty()) << c.Name;
    EXPECT_STREQ(reader->GetFileCheckMessage(), "") << c.Name;
    vtkPolyData* out = reader->GetOutput();
    EXPECT_EQ(out->GetNumberOfPoints(), c.Points) << c.Name << " (coincident points merged)";
    EXPECT_EQ(out->GetNumberOfPolys(), c.Triangles) << c.Name;
    EXPECT_TRUE(AllTriangles(out)) << c.Name;
    EXPECT_EQ(out->GetPointData()->GetNumberOfArrays(), 0) << c.Name;
  }
}

TEST(TargetMeshReader, FilesWrittenByVtkReadBack)
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(5.0);
  sphere->SetThetaResolution(24);
  sphere->SetPhiResolution(18);
  sphere->Update();
  const vtkIdType triangles = sphere->GetOutput()->GetNumberOfPolys();
  const vtkIdType points = sphere->GetOutput()->GetNumberOfPoints();

  vtkNew<vtkSTLWriter> stl;
  stl->SetInputConnection(sphere->GetOutputPort());
  stl->SetFileName(TempPath("sphere_binary.stl").c_str());
  stl->SetFileTypeToBinary();
  ASSERT_EQ(stl->Write(), 1);
  vtkNew<vtkSTLWriter> stlAscii;
  stlAscii->SetInputConnection(sphere->GetOutputPort());
  stlAscii->SetFileName(TempPath("sphere_ascii.stl").c_str());
  stlAscii->SetFileTypeToASCII();
  ASSERT_EQ(stlAscii->Write(), 1);
  vtkNew<vtkPLYWriter> ply;
  ply->SetInputConnection(sphere->GetOutputPort());
  ply->SetFileName(TempPath("sphere.ply").c_str());
  ply->SetFileTypeToBinary();
  ASSERT_EQ(ply->Write(), 1);
  vtkNew<vtkOBJWriter> obj;
  obj->SetInputConnection(sphere->GetOutputPort());
  obj->SetFileName(TempPath("sphere.obj").c_str());
  ASSERT_EQ(obj->Write(), 1);

  for (const char* name : { "sphere_binary.stl", "sphere_ascii.stl", "sphere.ply", "sphere.obj" })
  {
    vtkNew<vtkTargetMeshReader> reader;
    reader->SetFileName(TempPath(name).c_str());
    MessageCatcher messages(reader);
    reader->Update();
    EXPECT_TRUE(messages.Errors.empty()) << name << ": " << messages.All();
    EXPECT_EQ(reader->GetOutput()->GetNumberOfPolys(), triangles) << name;
    EXPECT_EQ(reader->GetOutput()->GetNumberOfPoints(), points) << name;

    // and the closed sphere voxelises
    vtkNew<vtkSurfaceToTargetVolume> volume;
    volume->SetInputConnection(reader->GetOutputPort());
    volume->SetDimensions(24);
    MessageCatcher volumeMessages(volume);
    volume->Update();
    EXPECT_TRUE(volumeMessages.Errors.empty()) << name << ": " << volumeMessages.All();
    EXPECT_GT(volume->GetOutput()->GetNumberOfPoints(), 0) << name;
  }
}

TEST(TargetMeshReader, BadFilesGiveAnErrorAndAnEmptyOutput)
{
  MeshBytes truncated = TetraStlBinary();
  truncated.resize(200);
  MeshBytes hugeStl = TetraStlBinary(1894381);
  hugeStl.resize(812, 0);
  struct Bad
  {
    const char* Name;
    MeshBytes Bytes;
    const char* Words;
  };
  const Bad cases[] = {
    { "random.stl", RandomBytes(812, 1), "binary STL header claims" },
    { "random.obj", RandomBytes(812, 2), "not text" },
    { "random.ply", RandomBytes(812, 3), "does not start with the line 'ply'" },
    { "truncated.stl", truncated, "claims 4 triangles (284 bytes) but the file has 200 bytes" },
    { "huge_count.stl", hugeStl,
      "binary STL header claims 1894381 triangles (94719134 bytes) but the file has 812 bytes" },
    { "huge_count.ply", TetraPlyBinary(false, "2000000000", "4"), "claims 2000000000 vertices" },
    { "huge_faces.ply", TetraPlyBinary(false, "4", "1000000000"), "1000000000 faces" },
    { "float_count.ply",
      ToBytes(PlyHeader("ascii", "4", "4", "float", "int") +
        "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"),
      "not an integer type" },
    { "out_of_range.obj", ToBytes("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"), "refers to vertex 9" },
    { "empty.stl", {}, "empty (0 bytes)" },
  };
  for (const Bad& c : cases)
  {
    const std::string path = Write(c.Name, c.Bytes);
    vtkNew<vtkTargetMeshReader> reader;
    reader->SetFileName(path.c_str());
    MessageCatcher messages(reader);
    EXPECT_EQ(reader->GetExecutive()->Update(), 0) << c.Name;
    ASSERT_EQ(messages.Errors.size(), 1u) << c.Name << ": " << messages.All();
    EXPECT_TRUE(messages.ErrorContains(path + ": ")) << messages.All();
    EXPECT_TRUE(messages.ErrorContains(c.Words)) << c.Name << ": " << messages.All();
    EXPECT_NE(std::string(reader->GetFileCheckMessage()).find(c.Words), std::string::npos)
      << reader->GetFileCheckMessage();
    EXPECT_EQ(reader->GetOutput()->GetNumberOfPoints(), 0) << c.Name;
    EXPECT_EQ(reader->GetOutput()->GetNumberOfCells(), 0) << c.Name;
  }
  // A missing file and no file name.
  vtkNew<vtkTargetMeshReader> reader;
  reader->SetFileName(TempPath("missing.stl").c_str());
  {
    MessageCatcher messages(reader);
    reader->Update();
    EXPECT_TRUE(messages.ErrorContains("does not exist")) << messages.All();
  }
  reader->SetFileName(nullptr);
  {
    MessageCatcher messages(reader);
    reader->Update();
    EXPECT_TRUE(messages.ErrorContains("No FileName")) << messages.All();
  }
  // The same reader reads a good file afterwards, and forgets the message.
  reader->SetFileName(Write("after_bad.stl", TetraStlBinary()).c_str());
  {
    MessageCatcher messages(reader);
    reader->Update();
    EXPECT_TRUE(messages.Errors.empty()) << messages.All();
    EXPECT_EQ(reader->GetOutput()->GetNumberOfPolys(), 4);
    EXPECT_STREQ(reader->GetFileCheckMessage(), "");
  }
}

TEST(TargetMeshReader, ObjFacesVtkDropsAreReported)
{
  // One face with normals, three without: VTK's OBJ reader keeps only the
  // first (a warning says so); with a 'vn' line, texture coordinates on one
  // face and normals on none, it keeps none (an error).
  vtkNew<vtkTargetMeshReader> reader;
  reader->SetFileName(Write("mixed.obj",
    ToBytes("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\nf 1//1 3//1 2//1\n"
            "f 1 2 4\nf 1 4 3\nf 2 3 4\n")).c_str());
  {
    MessageCatcher messages(reader);
    reader->Update();
    EXPECT_TRUE(messages.Errors.empty()) << messages.All();
    ASSERT_EQ(messages.Warnings.size(), 1u);
    EXPECT_NE(messages.Warnings[0].find("kept 1 of 4 triangles"), std::string::npos)
      << messages.Warnings[0];
    EXPECT_EQ(reader->GetOutput()->GetNumberOfPolys(), 1);
  }
  reader->SetFileName(Write("all_dropped.obj",
    ToBytes("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n"
            "f 1/1 2/2 4/3\nf 2 3 4\n")).c_str());
  {
    MessageCatcher messages(reader);
    reader->Update();
    EXPECT_TRUE(messages.ErrorContains("kept none of its 2 triangles")) << messages.All();
    EXPECT_EQ(reader->GetOutput()->GetNumberOfPoints(), 0);
  }
}

TEST(TargetMeshReader, MaximumTrianglesRefusesBeforeReading)
{
  vtkNew<vtkTargetMeshReader> reader;
  reader->SetFileName(Write("capped.ply", TetraPlyBinary(false)).c_str());
  reader->SetMaximumTriangles(3);
  MessageCatcher messages(reader);
  reader->Update();
  EXPECT_TRUE(messages.ErrorContains("more than 3 ")) << messages.All();
  EXPECT_TRUE(messages.ErrorContains("MaximumTriangles")) << messages.All();
  EXPECT_EQ(reader->GetOutput()->GetNumberOfPoints(), 0);
  reader->SetMaximumTriangles(4);
  messages.Errors.clear();
  reader->Update();
  EXPECT_TRUE(messages.Errors.empty()) << messages.All();
  EXPECT_EQ(reader->GetOutput()->GetNumberOfPolys(), 4);
}

TEST(TargetMeshReader, OtherPiecesAreEmptyNotErrors)
{
  vtkNew<vtkTargetMeshReader> reader;
  reader->SetFileName(Write("pieces.stl", TetraStlBinary()).c_str());
  MessageCatcher messages(reader);
  EXPECT_EQ(reader->UpdatePiece(1, 2, 0), 1);
  EXPECT_TRUE(messages.Errors.empty()) << messages.All();
  EXPECT_EQ(reader->GetOutput()->GetNumberOfPoints(), 0);
  EXPECT_EQ(reader->UpdatePiece(0, 2, 0), 1);
  EXPECT_EQ(reader->GetOutput()->GetNumberOfPolys(), 4);
}

TEST(TargetMeshReader, BadMeshIntoSurfaceToTargetVolumeIsAnErrorNotAnAbort)
{
  MeshBytes hugeStl = TetraStlBinary(1894381);
  hugeStl.resize(812, 0);
  for (const auto& c : { std::make_pair("pipeline_random.stl", RandomBytes(812, 7)),
         std::make_pair("pipeline_huge.stl", hugeStl),
         std::make_pair("pipeline_huge.ply", TetraPlyBinary(true, "2000000000", "4")) })
  {
    vtkNew<vtkTargetMeshReader> reader;
    reader->SetFileName(Write(c.first, c.second).c_str());
    vtkNew<vtkSurfaceToTargetVolume> volume;
    volume->SetInputConnection(reader->GetOutputPort());
    MessageCatcher readerMessages(reader);
    MessageCatcher volumeMessages(volume);
    EXPECT_EQ(volume->GetExecutive()->Update(), 0) << c.first;
    EXPECT_EQ(readerMessages.Errors.size(), 1u) << c.first << ": " << readerMessages.All();
    EXPECT_EQ(volume->GetOutput()->GetNumberOfPoints(), 0) << c.first;
  }
  // The good tetrahedron goes through.
  vtkNew<vtkTargetMeshReader> reader;
  reader->SetFileName(Write("pipeline_good.stl", TetraStlBinary()).c_str());
  vtkNew<vtkSurfaceToTargetVolume> volume;
  volume->SetInputConnection(reader->GetOutputPort());
  volume->SetDimensions(24);
  MessageCatcher volumeMessages(volume);
  volume->Update();
  EXPECT_TRUE(volumeMessages.Errors.empty()) << volumeMessages.All();
  vtkDataArray* mask = volume->GetOutput()->GetPointData()->GetArray("TargetMask");
  ASSERT_NE(mask, nullptr);
  double range[2];
  mask->GetRange(range);
  EXPECT_EQ(range[1], 1.0);
}
