// vtkSurfaceToTargetVolume in a pipeline: a sphere source, a cube through
// STL, OBJ and PLY files, the grid properties, and the refusals of open,
// non-manifold, empty and over-cap input.
#include "vtkSurfaceToTargetVolume.h"

#include "PipelineTestUtilities.h"
#include "vtkImageToDriverField.h"

#include "vtkCellArray.h"
#include "vtkCubeSource.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkMassProperties.h"
#include "vtkNew.h"
#include "vtkOBJReader.h"
#include "vtkPLYReader.h"
#include "vtkPLYWriter.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSTLReader.h"
#include "vtkSTLWriter.h"
#include "vtkSphereSource.h"
#include "vtkTriangleFilter.h"
#include "vtkUnsignedCharArray.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

using bubbleflow_test::MessageCatcher;

namespace
{
const double Pi = std::acos(-1.0);

std::size_t InsideCount(vtkImageData* image)
{
  vtkDataArray* mask = image->GetPointData()->GetArray("TargetMask");
  std::size_t n = 0;
  for (vtkIdType i = 0; mask && i < mask->GetNumberOfTuples(); ++i)
  {
    n += mask->GetComponent(i, 0) > 0.5 ? 1 : 0;
  }
  return n;
}

/// Inside voxels with an outside face neighbour (the discretisation's reach).
std::size_t SurfaceVoxels(vtkImageData* image)
{
  int d[3];
  image->GetDimensions(d);
  vtkDataArray* mask = image->GetPointData()->GetArray("TargetMask");
  auto at = [&](int i, int j, int k) {
    return i >= 0 && j >= 0 && k >= 0 && i < d[0] && j < d[1] && k < d[2] &&
      mask->GetComponent((static_cast<vtkIdType>(k) * d[1] + j) * d[0] + i, 0) > 0.5;
  };
  std::size_t s = 0;
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i)
      {
        s += at(i, j, k) && !(at(i - 1, j, k) && at(i + 1, j, k) && at(i, j - 1, k) && at(i, j + 1, k) &&
                               at(i, j, k - 1) && at(i, j, k + 1))
          ? 1
          : 0;
      }
  return s;
}

std::string TempPath(const char* name)
{
  return std::string(BUBBLEFLOW_TEST_TEMP_DIR) + "/" + name;
}
} // namespace

// A fine sphere: the voxel volume within the discretisation's reach
// (2 sqrt(S) voxels for S surface voxels, see TestSurfaceVoxels) of the
// mesh's own volume and of the ball's; the grid as documented.
TEST(SurfaceToTargetVolume, SphereSourceGivesTheBall)
{
  const double r = 10.0;
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(r);
  sphere->SetCenter(1.0, -2.0, 3.0);
  sphere->SetThetaResolution(180);
  sphere->SetPhiResolution(180);
  vtkNew<vtkSurfaceToTargetVolume> volume;
  volume->SetInputConnection(sphere->GetOutputPort());
  MessageCatcher messages(volume);
  volume->Update();
  ASSERT_TRUE(messages.Errors.empty()) << messages.All();
  vtkImageData* image = volume->GetOutput();
  int dims[3];
  image->GetDimensions(dims);
  EXPECT_EQ(dims[0], 96);
  EXPECT_EQ(dims[1], 96);
  EXPECT_EQ(dims[2], 96);
  double h[3];
  image->GetSpacing(h);
  EXPECT_DOUBLE_EQ(h[0], h[1]);
  EXPECT_DOUBLE_EQ(h[0], h[2]);
  EXPECT_NEAR(h[0], 2 * r / (96 - 1 - 8), 1e-3); // the bounds are the sphere's to float precision
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  ASSERT_NE(scalars, nullptr);
  EXPECT_STREQ(scalars->GetName(), "TargetMask");
  EXPECT_EQ(scalars->GetDataType(), VTK_UNSIGNED_CHAR);
  vtkDataArray* genus = image->GetFieldData()->GetArray("TargetGenus");
  ASSERT_NE(genus, nullptr);
  EXPECT_EQ(genus->GetComponent(0, 0), 0.0);

  vtkNew<vtkMassProperties> mass;
  mass->SetInputConnection(sphere->GetOutputPort());
  mass->Update();
  const double voxel = h[0] * h[1] * h[2];
  const double counted = static_cast<double>(InsideCount(image));
  const double S = static_cast<double>(SurfaceVoxels(image));
  const double ball = 4.0 / 3.0 * Pi * r * r * r / voxel;
  const double meshVolume = mass->GetVolume() / voxel;
  std::printf("sphere: %.0f voxels, mesh %.1f, ball %.1f, surface voxels %.0f\n", counted, meshVolume, ball, S);
  EXPECT_LE(std::abs(counted - meshVolume), 2.0 * std::sqrt(S));
  EXPECT_LE(std::abs(counted - ball), 2.0 * std::sqrt(S) + std::abs(ball - meshVolume));
  EXPECT_NEAR(image->GetFieldData()->GetArray("MeshVolume")->GetComponent(0, 0), mass->GetVolume(),
    1e-9 * mass->GetVolume());

  // Through a PLY file: the same points, the same voxels.
  vtkNew<vtkPLYWriter> ply;
  ply->SetInputConnection(sphere->GetOutputPort());
  ply->SetFileName(TempPath("SurfaceToTargetVolume.ply").c_str());
  ASSERT_EQ(ply->Write(), 1);
  vtkNew<vtkPLYReader> plyReader;
  plyReader->SetFileName(TempPath("SurfaceToTargetVolume.ply").c_str());
  vtkNew<vtkSurfaceToTargetVolume> fromPly;
  fromPly->SetInputConnection(plyReader->GetOutputPort());
  fromPly->Update();
  EXPECT_EQ(InsideCount(fromPly->GetOutput()), InsideCount(image));

  // It feeds Image To Driver Field as a 3D target.
  vtkNew<vtkImageToDriverField> field;
  field->SetInputConnection(volume->GetOutputPort());
  MessageCatcher fieldMessages(field);
  field->Update();
  EXPECT_TRUE(fieldMessages.Errors.empty()) << fieldMessages.All();
  vtkDataArray* target = field->GetOutput()->GetFieldData()->GetArray("TargetVolume");
  ASSERT_NE(target, nullptr);
  EXPECT_NEAR(target->GetComponent(0, 0), counted * voxel, 1e-6 * counted * voxel);
}

// A cube of side 10 on voxel-centre planes, Spacing 1: the half-open inside
// rule gives exactly 10^3 voxels, straight from the source's quads (24
// points: merged) and through an STL file (triangles, points per triangle).
TEST(SurfaceToTargetVolume, CubeThroughStlIsExact)
{
  vtkNew<vtkCubeSource> cube;
  cube->SetXLength(10.0);
  cube->SetYLength(10.0);
  cube->SetZLength(10.0);
  vtkNew<vtkSurfaceToTargetVolume> direct;
  direct->SetInputConnection(cube->GetOutputPort());
  direct->SetSpacing(1.0);
  direct->SetPadding(2);
  MessageCatcher messages(direct);
  direct->Update();
  ASSERT_TRUE(messages.Errors.empty()) << messages.All();
  int dims[3];
  direct->GetOutput()->GetDimensions(dims);
  EXPECT_EQ(dims[0], 15);
  EXPECT_EQ(InsideCount(direct->GetOutput()), 1000u);

  vtkNew<vtkTriangleFilter> triangles;
  triangles->SetInputConnection(cube->GetOutputPort());
  vtkNew<vtkSTLWriter> writer;
  writer->SetInputConnection(triangles->GetOutputPort());
  writer->SetFileName(TempPath("SurfaceToTargetVolume.stl").c_str());
  writer->SetFileTypeToBinary();
  ASSERT_EQ(writer->Write(), 1);
  vtkNew<vtkSTLReader> reader;
  reader->SetFileName(TempPath("SurfaceToTargetVolume.stl").c_str());
  reader->MergingOff(); // every point per triangle, as in the file
  vtkNew<vtkSurfaceToTargetVolume> fromStl;
  fromStl->SetInputConnection(reader->GetOutputPort());
  fromStl->SetSpacing(1.0);
  fromStl->SetPadding(2);
  MessageCatcher stlMessages(fromStl);
  fromStl->Update();
  ASSERT_TRUE(stlMessages.Errors.empty()) << stlMessages.All();
  EXPECT_EQ(reader->GetOutput()->GetNumberOfPoints(), 36);
  EXPECT_EQ(InsideCount(fromStl->GetOutput()), 1000u);
}

// An OBJ octahedron |x| + |y| + |z| <= 6 written by hand, read by vtkOBJReader.
TEST(SurfaceToTargetVolume, ObjOctahedron)
{
  const std::string path = TempPath("SurfaceToTargetVolume.obj");
  {
    std::ofstream obj(path);
    obj << "v 6 0 0\nv -6 0 0\nv 0 6 0\nv 0 -6 0\nv 0 0 6\nv 0 0 -6\n"
           "f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n";
  }
  vtkNew<vtkOBJReader> reader;
  reader->SetFileName(path.c_str());
  vtkNew<vtkSurfaceToTargetVolume> volume;
  volume->SetInputConnection(reader->GetOutputPort());
  volume->SetDimensions(64);
  MessageCatcher messages(volume);
  volume->Update();
  ASSERT_TRUE(messages.Errors.empty()) << messages.All();
  double h[3];
  volume->GetOutput()->GetSpacing(h);
  const double counted = static_cast<double>(InsideCount(volume->GetOutput()));
  const double exact = 4.0 / 3.0 * 216.0 / (h[0] * h[0] * h[0]);
  const double S = static_cast<double>(SurfaceVoxels(volume->GetOutput()));
  EXPECT_LE(std::abs(counted - exact), 2.0 * std::sqrt(S)) << counted << " vs " << exact;
}

TEST(SurfaceToTargetVolume, RefusesOpenNonManifoldEmptyAndOverCap)
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(24);
  sphere->SetPhiResolution(24);
  sphere->Update();
  vtkPolyData* closed = sphere->GetOutput();

  // Open: two cells removed.
  vtkNew<vtkPolyData> open;
  open->SetPoints(closed->GetPoints());
  vtkNew<vtkCellArray> kept;
  vtkIdType npts = 0;
  const vtkIdType* pts = nullptr;
  vtkIdType id = 0;
  for (closed->GetPolys()->InitTraversal(); closed->GetPolys()->GetNextCell(npts, pts); ++id)
  {
    if (id != 100 && id != 300)
    {
      kept->InsertNextCell(npts, pts);
    }
  }
  open->SetPolys(kept);
  vtkNew<vtkSurfaceToTargetVolume> volume;
  volume->SetInputData(open);
  {
    MessageCatcher messages(volume);
    volume->Update();
    EXPECT_TRUE(messages.ErrorContains("6 boundary edges")) << messages.All();
    EXPECT_TRUE(messages.ErrorContains("Fill Holes")) << messages.All();
  }

  // Non-manifold: a fin on an edge of the closed sphere.
  vtkNew<vtkPolyData> fin;
  fin->DeepCopy(closed);
  const vtkIdType extra = fin->GetPoints()->InsertNextPoint(3.0, 3.0, 3.0);
  fin->GetPolys()->GetCellAtId(5, npts, pts);
  const vtkIdType a = pts[0], b = pts[1];
  const vtkIdType finCell[3] = { b, a, extra };
  fin->GetPolys()->InsertNextCell(3, finCell);
  volume->SetInputData(fin);
  {
    MessageCatcher messages(volume);
    volume->Update();
    EXPECT_TRUE(messages.ErrorContains("non-manifold")) << messages.All();
  }

  // Empty.
  vtkNew<vtkPolyData> empty;
  volume->SetInputData(empty);
  {
    MessageCatcher messages(volume);
    volume->Update();
    EXPECT_TRUE(messages.ErrorContains("no polygons")) << messages.All();
  }

  // Over the cap: refused in RequestInformation, before the volume exists.
  volume->SetInputData(closed);
  volume->SetMaximumVoxels(1000);
  {
    MessageCatcher messages(volume);
    volume->Update();
    EXPECT_TRUE(messages.ErrorContains("MaximumVoxels")) << messages.All();
    EXPECT_EQ(volume->GetOutput()->GetNumberOfPoints(), 0);
  }
  // And a good input afterwards works again.
  volume->SetMaximumVoxels(1 << 26);
  {
    MessageCatcher messages(volume);
    volume->Update();
    EXPECT_TRUE(messages.Errors.empty()) << messages.All();
    EXPECT_GT(InsideCount(volume->GetOutput()), 0u);
  }
}
