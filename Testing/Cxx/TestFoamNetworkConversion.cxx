// Film networks <-> vtkPolyData (vtkFoamNetworkConversion): a double bubble
// round-trips through FilmsToPolyData, the XML writer and reader (binary) and
// NetworkFromPolyData unchanged; the Bubbles format survives the writer with
// today's arrays; polygons, duplicated junction points and double Regions are
// read; every bad input is refused with a clear error.
#include "FoamSeed.h"
#include "vtkFoamNetworkConversion.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkXMLPolyDataReader.h"
#include "vtkXMLPolyDataWriter.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace
{
using bubbleflow::FoamNetwork;

FoamNetwork DoubleBubble()
{
  FoamNetwork net;
  std::string error;
  EXPECT_TRUE(bubbleflow::FoamFromDisks({ { 100, 128 }, { 156, 128 } }, { 40, 40 }, { 0.0, 3000.0 }, 1.5, net, error)) << error;
  return net;
}

vtkSmartPointer<vtkPolyData> ThroughXml(vtkPolyData* in, const std::string& name)
{
  const std::string file = std::string(BUBBLEFLOW_TEST_TEMP_DIR) + "/FoamNetworkConversion_" + name + ".vtp";
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(in);
  writer->SetFileName(file.c_str());
  writer->SetDataModeToBinary(); // Debian's expat trips on ascii/appended
  EXPECT_EQ(writer->Write(), 1);
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(file.c_str());
  reader->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->ShallowCopy(reader->GetOutput());
  return out;
}

/// Polylines with their own points (no shared ids) and a Regions array.
vtkSmartPointer<vtkPolyData> Films(const std::vector<std::vector<std::array<double, 2>>>& films,
  const std::vector<std::array<double, 2>>& regions, bool doubles = false)
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> lines;
  vtkSmartPointer<vtkDataArray> reg;
  if (doubles)
  {
    reg = vtkSmartPointer<vtkDoubleArray>::New();
  }
  else
  {
    reg = vtkSmartPointer<vtkIntArray>::New();
  }
  reg->SetName("Regions");
  reg->SetNumberOfComponents(2);
  for (std::size_t f = 0; f < films.size(); ++f)
  {
    lines->InsertNextCell(static_cast<vtkIdType>(films[f].size()));
    for (const auto& p : films[f])
    {
      lines->InsertCellPoint(points->InsertNextPoint(p[0], p[1], 0.0));
    }
    reg->InsertNextTuple2(regions[f][0], regions[f][1]);
  }
  pd->SetPoints(points);
  pd->SetLines(lines);
  pd->GetCellData()->AddArray(reg);
  return pd;
}

/// Three films from (0, 0) to (10, 0): a lens of two bubbles, every film
/// with its own copy of the end points (duplicated junctions).
std::vector<std::vector<std::array<double, 2>>> LensFilms()
{
  return { { { 0, 0 }, { 5, -4 }, { 10, 0 } }, { { 0, 0 }, { 5, 0 }, { 10, 0 } },
    { { 0, 0 }, { 5, 4 }, { 10, 0 } } };
}
} // namespace

TEST(FoamNetworkConversion, FilmsRoundTripThroughTheXmlWriter)
{
  const FoamNetwork net = DoubleBubble();
  vtkNew<vtkPolyData> pd;
  bubbleflow::FilmsToPolyData(net, pd);
  ASSERT_EQ(pd->GetNumberOfCells(), static_cast<vtkIdType>(net.Films.size()));
  vtkDataArray* degree = pd->GetPointData()->GetArray("JunctionDegree");
  ASSERT_NE(degree, nullptr);
  int threes = 0;
  for (vtkIdType i = 0; i < degree->GetNumberOfTuples(); ++i)
  {
    const double d = degree->GetComponent(i, 0);
    EXPECT_TRUE(d == 2 || d == 3);
    threes += d == 3 ? 1 : 0;
  }
  EXPECT_EQ(threes, 2);

  vtkSmartPointer<vtkPolyData> back = ThroughXml(pd, "films");
  ASSERT_NE(back->GetCellData()->GetArray("Regions"), nullptr);
  EXPECT_TRUE(back->GetCellData()->GetArray("Regions")->IsA("vtkIntArray"));
  FoamNetwork read;
  std::string error;
  ASSERT_TRUE(bubbleflow::NetworkFromPolyData(back, read, error)) << error;
  ASSERT_EQ(read.Films.size(), net.Films.size());
  ASSERT_EQ(read.X.size(), net.X.size()); // every point is used: nothing added, nothing dropped
  ASSERT_EQ(read.TargetArea.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k)
  {
    EXPECT_EQ(read.TargetArea[k], net.TargetArea[k]);
  }
  EXPECT_EQ(read.TargetArea[1], 3000.0);
  for (std::size_t f = 0; f < net.Films.size(); ++f)
  {
    EXPECT_EQ(read.Films[f].Left, net.Films[f].Left);
    EXPECT_EQ(read.Films[f].Right, net.Films[f].Right);
    ASSERT_EQ(read.Films[f].Points.size(), net.Films[f].Points.size());
    for (std::size_t k = 0; k < net.Films[f].Points.size(); ++k)
    {
      const bubbleflow::Vec2 a = read.X[read.Films[f].Points[k]], b = net.X[net.Films[f].Points[k]];
      EXPECT_EQ(a.x, b.x); // binary doubles: bit for bit
      EXPECT_EQ(a.y, b.y);
    }
  }
  const std::vector<double> areas = bubbleflow::RegionAreas(read), original = bubbleflow::RegionAreas(net);
  EXPECT_NEAR(areas[0], original[0], 1e-9 * original[0]);
}

TEST(FoamNetworkConversion, BubblesFormatMatchesTodaysLoops)
{
  const FoamNetwork net = DoubleBubble();
  vtkNew<vtkPolyData> pd;
  bubbleflow::BubblesToPolyData(net, pd);
  vtkSmartPointer<vtkPolyData> back = ThroughXml(pd, "bubbles");
  ASSERT_EQ(back->GetNumberOfCells(), 2);
  vtkDataArray* id = back->GetCellData()->GetArray("BubbleId");
  vtkDataArray* area = back->GetCellData()->GetArray("Area");
  vtkDataArray* target = back->GetCellData()->GetArray("TargetArea");
  ASSERT_TRUE(id && area && target);
  const std::vector<double> exact = bubbleflow::RegionAreas(net);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < 2; ++c)
  {
    EXPECT_EQ(id->GetComponent(c, 0), c);
    EXPECT_NEAR(area->GetComponent(c, 0), exact[c], 1e-9 * exact[c]);
    EXPECT_EQ(target->GetComponent(c, 0), net.TargetArea[c]);
    back->GetCellPoints(c, ids);
    EXPECT_EQ(ids->GetId(0), ids->GetId(ids->GetNumberOfIds() - 1)); // closed polyline
  }
  // The shared wall appears in both loops: more points than the network.
  EXPECT_GT(back->GetNumberOfPoints(), static_cast<vtkIdType>(net.X.size()));
}

TEST(FoamNetworkConversion, DuplicatedJunctionPointsAndDoubleRegionsAreAccepted)
{
  vtkSmartPointer<vtkPolyData> pd = Films(LensFilms(), { { { 0, -1 } }, { { 1, 0 } }, { { -1, 1 } } }, true);
  FoamNetwork net;
  std::string error;
  ASSERT_TRUE(bubbleflow::NetworkFromPolyData(pd, net, error)) << error;
  EXPECT_EQ(net.X.size(), 5u); // 9 points, the 6 end copies merged into 2
  ASSERT_EQ(net.TargetArea.size(), 2u);
  EXPECT_NEAR(net.TargetArea[0], 20.0, 1e-12); // the initial areas: triangles of 10 x 4 / 2
  EXPECT_NEAR(net.TargetArea[1], 20.0, 1e-12);
}

TEST(FoamNetworkConversion, PolygonsAreClosedFilms)
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> polys;
  polys->InsertNextCell(4);
  for (int k = 0; k < 4; ++k)
  {
    polys->InsertCellPoint(points->InsertNextPoint(k == 1 || k == 2 ? 4 : 0, k >= 2 ? 3 : 0, 0));
  }
  pd->SetPoints(points);
  pd->SetPolys(polys);
  vtkNew<vtkIntArray> reg;
  reg->SetName("Regions");
  reg->SetNumberOfComponents(2);
  reg->InsertNextTuple2(0, -1);
  pd->GetCellData()->AddArray(reg);
  vtkNew<vtkDoubleArray> target;
  target->SetName("TargetArea");
  target->InsertNextValue(15.0);
  pd->GetFieldData()->AddArray(target);
  FoamNetwork net;
  std::string error;
  ASSERT_TRUE(bubbleflow::NetworkFromPolyData(pd, net, error)) << error;
  ASSERT_EQ(net.Films.size(), 1u);
  EXPECT_TRUE(net.Films[0].Closed());
  EXPECT_EQ(net.TargetArea[0], 15.0);
  EXPECT_NEAR(bubbleflow::RegionArea(net, 0), 12.0, 1e-12);
}

TEST(FoamNetworkConversion, BadInputsGiveClearErrors)
{
  FoamNetwork net;
  std::string error;
  auto refuse = [&](vtkPolyData* pd, const std::string& words) {
    error.clear();
    EXPECT_FALSE(bubbleflow::NetworkFromPolyData(pd, net, error));
    EXPECT_NE(error.find(words), std::string::npos) << "got: " << error;
    std::cout << "  [error] " << error << "\n";
    EXPECT_TRUE(net.Films.empty());
  };
  refuse(nullptr, "empty");
  vtkNew<vtkPolyData> empty;
  refuse(empty, "empty");

  vtkSmartPointer<vtkPolyData> noRegions = Films(LensFilms(), { { { 0, -1 } }, { { 1, 0 } }, { { -1, 1 } } });
  noRegions->GetCellData()->RemoveArray("Regions");
  refuse(noRegions, "no cell array 'Regions'");

  vtkSmartPointer<vtkPolyData> oneComponent = Films(LensFilms(), { { { 0, -1 } }, { { 1, 0 } }, { { -1, 1 } } });
  vtkNew<vtkIntArray> single;
  single->SetName("Regions");
  single->SetNumberOfTuples(3);
  single->FillValue(0);
  oneComponent->GetCellData()->AddArray(single);
  refuse(oneComponent, "2 components");

  refuse(Films(LensFilms(), { { { 0, -1 } }, { { 1, 0 } }, { { -3, 1 } } }), "whole numbers");
  refuse(Films(LensFilms(), { { { 0, -1 } }, { { 1.5, 0 } }, { { -1, 1 } } }, true), "whole numbers");
  vtkSmartPointer<vtkPolyData> outOfRange = Films(LensFilms(), { { { 0, -1 } }, { { 5, 0 } }, { { -1, 5 } } });
  vtkNew<vtkDoubleArray> two;
  two->SetName("TargetArea");
  two->InsertNextValue(1.0);
  two->InsertNextValue(1.0);
  outOfRange->GetFieldData()->AddArray(two);
  refuse(outOfRange, "names region 5");
  refuse(Films({ { { 0, 0 } } }, { { { 0, -1 } } }), "at least 2");
  // Films whose ends do not meet: the end is no junction.
  refuse(Films({ { { 0, 0 }, { 5, -4 }, { 10, 0 } }, { { 0, 0 }, { 5, 4 }, { 10, 0.5 } } },
           { { { 0, -1 } }, { { -1, 0 } } }),
    "junction");
  // Regions inconsistent with the geometry: bubble 1 on the left of two films.
  refuse(Films(LensFilms(), { { { 0, -1 } }, { { 1, 0 } }, { { 1, -1 } } }), "not valid");
  // Crossing films.
  refuse(Films({ { { 0, 0 }, { 10, 10 }, { 0, 10 }, { 10, 0 }, { 0, 0 } } }, { { { 0, -1 } } }), "not valid");
  // A vertex cell.
  vtkSmartPointer<vtkPolyData> withVertex = Films(LensFilms(), { { { 0, -1 } }, { { 1, 0 } }, { { -1, 1 } } });
  vtkNew<vtkCellArray> verts;
  verts->InsertNextCell(1);
  verts->InsertCellPoint(0);
  withVertex->SetVerts(verts);
  withVertex->GetCellData()->GetArray("Regions")->InsertNextTuple2(0, -1);
  refuse(withVertex, "not a polyline or a polygon");
  vtkSmartPointer<vtkPolyData> badTarget = Films(LensFilms(), { { { 0, -1 } }, { { 1, 0 } }, { { -1, 1 } } });
  vtkNew<vtkDoubleArray> negative;
  negative->SetName("TargetArea");
  negative->InsertNextValue(-1.0);
  negative->InsertNextValue(1.0);
  badTarget->GetFieldData()->AddArray(negative);
  refuse(badTarget, "TargetArea of bubble 0");
}
