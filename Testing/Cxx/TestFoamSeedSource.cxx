// vtkFoamSeedSource ("Foam Seed"): the default double bubble, a hexagonal
// cluster, a target filled with N bubbles (from a target image and from a
// driver field), SeedScale shrinking it, the Bubbles output mode, and bad
// inputs with their errors.
#include "vtkFoamSeedSource.h"
#include "vtkImageToDriverField.h"

#include "FoamNetwork.h"
#include "PipelineTestUtilities.h"
#include "vtkFoamNetworkConversion.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace
{
using bubbleflow_test::MessageCatcher;
using bubbleflow_test::TargetImage;

int CountDegree(vtkPolyData* pd, int degree)
{
  vtkDataArray* d = pd->GetPointData()->GetArray("JunctionDegree");
  int n = 0;
  for (vtkIdType i = 0; d && i < d->GetNumberOfTuples(); ++i)
  {
    n += d->GetComponent(i, 0) == degree ? 1 : 0;
  }
  return n;
}

double FieldValue(vtkPolyData* pd, const char* name, vtkIdType k = 0)
{
  vtkDataArray* a = pd->GetFieldData()->GetArray(name);
  return a && k < a->GetNumberOfTuples() ? a->GetComponent(k, 0) : NAN;
}
} // namespace

TEST(FoamSeedSource, DefaultIsADoubleBubble)
{
  vtkNew<vtkFoamSeedSource> seed;
  MessageCatcher m(seed);
  seed->Update();
  ASSERT_TRUE(m.Errors.empty()) << m.All();
  vtkPolyData* out = seed->GetOutput();
  EXPECT_EQ(CountDegree(out, 3), 2);
  EXPECT_EQ(out->GetFieldData()->GetArray("TargetArea")->GetNumberOfTuples(), 2);
  ASSERT_NE(out->GetCellData()->GetArray("Regions"), nullptr);
  EXPECT_EQ(out->GetNumberOfCells(), 3); // two outer arcs and the wall
  // The flow's reader of networks takes it as it is.
  bubbleflow::FoamNetwork net;
  std::string error;
  ASSERT_TRUE(bubbleflow::NetworkFromPolyData(out, net, error)) << error;
  EXPECT_EQ(net.RegionCount(), 2u);
  EXPECT_DOUBLE_EQ(seed->GetUsedEdgeLength(), 0.75);
}

TEST(FoamSeedSource, HexagonalClusterHasTripleJunctionsOnly)
{
  vtkNew<vtkFoamSeedSource> seed;
  seed->RemoveAllCenters();
  seed->RemoveAllRadii();
  const double d = 56.0;
  for (int q = -2; q <= 2; ++q)
  {
    for (int r = std::max(-2, -q - 2); r <= std::min(2, -q + 2); ++r)
    {
      seed->AddCenter(300 + d * (q + 0.5 * r), 300 + d * std::sqrt(3.0) / 2 * r);
      seed->AddRadius(35.0);
    }
  }
  seed->SetEdgeLength(1.5);
  MessageCatcher m(seed);
  seed->Update();
  ASSERT_TRUE(m.Errors.empty()) << m.All();
  vtkPolyData* out = seed->GetOutput();
  EXPECT_EQ(FieldValue(out, "TargetArea", 18) > 0, true);
  vtkDataArray* deg = out->GetPointData()->GetArray("JunctionDegree");
  int junctions = 0;
  for (vtkIdType i = 0; i < deg->GetNumberOfTuples(); ++i)
  {
    const double v = deg->GetComponent(i, 0);
    EXPECT_TRUE(v == 2 || v == 3) << "degree " << v;
    junctions += v == 3 ? 1 : 0;
  }
  // 24 inside the cluster (one per lattice triangle), 2 per outer neighbour
  // pair on the outline: 12 outer disks in a ring of 12 pairs, 1 each.
  EXPECT_EQ(junctions, 24 + 12);
}

TEST(FoamSeedSource, TargetIsFilledWithTheAskedNumberOfBubbles)
{
  vtkSmartPointer<vtkImageData> target =
    TargetImage(200, [](double i, double j) { return std::hypot(i - 100, j - 100) <= 70 || (i > 40 && i < 160 && j > 90 && j < 110); });
  const double targetArea = target->GetFieldData()->GetArray("TargetArea")->GetComponent(0, 0);
  for (int viaField = 0; viaField < 2; ++viaField)
  {
    vtkNew<vtkFoamSeedSource> seed;
    vtkNew<vtkImageToDriverField> field;
    if (viaField)
    {
      field->SetInputData(target);
      seed->SetInputConnection(field->GetOutputPort());
    }
    else
    {
      seed->SetInputData(target);
    }
    seed->SetNumberOfBubbles(10);
    MessageCatcher m(seed);
    seed->Update();
    ASSERT_TRUE(m.Errors.empty()) << m.All();
    bubbleflow::FoamNetwork net;
    std::string error;
    ASSERT_TRUE(bubbleflow::NetworkFromPolyData(seed->GetOutput(), net, error)) << error;
    ASSERT_EQ(net.RegionCount(), 10u);
    double targets = 0.0, union_ = 0.0;
    const std::vector<double> areas = bubbleflow::RegionAreas(net);
    for (std::size_t k = 0; k < 10; ++k)
    {
      targets += net.TargetArea[k];
      union_ += areas[k];
    }
    EXPECT_NEAR(targets, targetArea, 0.01 * targetArea);
    EXPECT_NEAR(union_, targetArea, 0.01 * targetArea);
    std::cout << "  [measured] " << (viaField ? "driver field" : "target image") << ": target area "
              << targetArea << ", union of the bubbles " << union_ << " ("
              << 100.0 * (union_ - targetArea) / targetArea << " %)\n";

    seed->SetOutputModeToBubbles();
    seed->Update();
    vtkPolyData* bubbles = seed->GetOutput();
    ASSERT_EQ(bubbles->GetNumberOfCells(), 10);
    double sum = 0.0;
    for (vtkIdType c = 0; c < 10; ++c)
    {
      EXPECT_EQ(bubbles->GetCellData()->GetArray("BubbleId")->GetComponent(c, 0), c);
      sum += bubbles->GetCellData()->GetArray("Area")->GetComponent(c, 0);
    }
    EXPECT_NEAR(sum, union_, 1e-6 * union_);
  }
}

TEST(FoamSeedSource, SeedScaleShrinksTheFoamButKeepsItsTargetAreas)
{
  // An off-centre target, so a shrink about the wrong point would show.
  vtkSmartPointer<vtkImageData> target = TargetImage(200, [](double i, double j)
    { return std::hypot(i - 80, j - 110) <= 50 || (i > 60 && i < 170 && j > 60 && j < 85); });
  const double scale = 0.6;
  const double edge = 0.75;
  auto run = [&](double s, double e, bubbleflow::FoamNetwork& net)
  {
    vtkNew<vtkFoamSeedSource> seed;
    seed->SetInputData(target);
    seed->SetNumberOfBubbles(9);
    seed->SetSeedScale(s);
    seed->SetEdgeLength(e);
    MessageCatcher m(seed);
    seed->Update();
    ASSERT_TRUE(m.Errors.empty()) << m.All();
    std::string error;
    ASSERT_TRUE(bubbleflow::NetworkFromPolyData(seed->GetOutput(), net, error)) << error;
  };
  // The shrunk foam is sampled at edge / scale before shrinking, so the
  // full-size foam at that spacing is the same polygon, scaled.
  bubbleflow::FoamNetwork full, shrunk;
  run(1.0, edge / scale, full);
  run(scale, edge, shrunk);
  ASSERT_EQ(full.RegionCount(), 9u);
  ASSERT_EQ(shrunk.RegionCount(), 9u);
  const std::vector<double> a = bubbleflow::RegionAreas(full);
  const std::vector<double> b = bubbleflow::RegionAreas(shrunk);
  double sumA = 0.0, sumB = 0.0;
  for (std::size_t k = 0; k < 9; ++k)
  {
    EXPECT_NEAR(b[k], scale * scale * a[k], 1e-9 * a[k]) << "bubble " << k;
    EXPECT_EQ(shrunk.TargetArea[k], full.TargetArea[k]) << "bubble " << k;
    sumA += a[k];
    sumB += b[k];
  }
  // Shrunk about the mask's area centroid: the vertices' mean moves towards it by the same factor.
  double ci = 0.0, cj = 0.0;
  int n = 0;
  for (int j = 0; j < 200; ++j)
  {
    for (int i = 0; i < 200; ++i)
    {
      if (target->GetPointData()->GetArray("TargetMask")->GetComponent(j * 200 + i, 0) > 0.5)
      {
        ci += i;
        cj += j;
        ++n;
      }
    }
  }
  ci /= n;
  cj /= n;
  ASSERT_EQ(full.X.size(), shrunk.X.size());
  for (std::size_t v = 0; v < full.X.size(); v += 97)
  {
    EXPECT_NEAR(shrunk.X[v].x, ci + scale * (full.X[v].x - ci), 1e-9);
    EXPECT_NEAR(shrunk.X[v].y, cj + scale * (full.X[v].y - cj), 1e-9);
  }
  std::cout << "  [measured] union " << sumA << " -> " << sumB << " (ratio " << sumB / sumA
            << ", scale^2 " << scale * scale << ")\n";
}

TEST(FoamSeedSource, BadInputsGiveErrorsAndNoOutput)
{
  struct Case
  {
    const char* Name;
    void (*Setup)(vtkFoamSeedSource*);
    const char* Words;
  };
  static vtkSmartPointer<vtkImageData> disk = TargetImage(64, [](double i, double j) { return std::hypot(i - 32, j - 32) <= 20; });
  static vtkSmartPointer<vtkImageData> blank = TargetImage(64, [](double, double) { return false; });
  const Case cases[] = {
    { "NegativeRadius", [](vtkFoamSeedSource* s) { s->RemoveAllRadii(); s->AddRadius(40); s->AddRadius(-5); }, "positive" },
    { "ZeroRadius", [](vtkFoamSeedSource* s) { s->RemoveAllRadii(); s->AddRadius(40); s->AddRadius(0); }, "positive" },
    { "SizeMismatch", [](vtkFoamSeedSource* s) { s->AddCenter(300, 300); }, "one radius per centre" },
    { "TargetAreasMismatch", [](vtkFoamSeedSource* s) { s->AddTargetArea(100); }, "target areas" },
    { "SameCentre", [](vtkFoamSeedSource* s) { s->AddCenter(100, 128); s->AddRadius(10); }, "same centre" },
    { "CoveredDisk", [](vtkFoamSeedSource* s) { s->AddCenter(101, 129); s->AddRadius(5); }, "gives no bubble" },
    { "NegativeEdgeLength", [](vtkFoamSeedSource* s) { s->SetEdgeLength(-1); }, "EdgeLength" },
    { "NoDisks", [](vtkFoamSeedSource* s) { s->RemoveAllCenters(); s->RemoveAllRadii(); }, "no disks" },
    { "TooManyBubbles", [](vtkFoamSeedSource* s) { s->SetInputData(disk); s->SetNumberOfBubbles(100000); }, "more than the" },
    { "ZeroBubbles", [](vtkFoamSeedSource* s) { s->SetInputData(disk); s->SetNumberOfBubbles(0); }, "at least 1" },
    { "EmptyMask", [](vtkFoamSeedSource* s) { s->SetInputData(blank); }, "no inside pixels" },
    { "NoMaskArray", [](vtkFoamSeedSource* s) {
        auto img = vtkSmartPointer<vtkImageData>::New();
        img->DeepCopy(disk);
        img->GetPointData()->RemoveArray("TargetMask");
        img->GetPointData()->SetScalars(nullptr);
        s->SetInputData(img); }, "no mask point array" },
    { "ZeroSeedScale", [](vtkFoamSeedSource* s) { s->SetInputData(disk); s->SetSeedScale(0); }, "SeedScale" },
    { "LargeSeedScale", [](vtkFoamSeedSource* s) { s->SetInputData(disk); s->SetSeedScale(1.5); }, "(0, 1]" },
    { "NaNSeedScale", [](vtkFoamSeedSource* s) { s->SetSeedScale(NAN); }, "SeedScale" },
    { "NegativeIterations", [](vtkFoamSeedSource* s) { s->SetInputData(disk); s->SetLloydIterations(-2); }, "iterations" },
  };
  for (const Case& c : cases)
  {
    SCOPED_TRACE(c.Name);
    vtkNew<vtkFoamSeedSource> seed;
    c.Setup(seed);
    MessageCatcher m(seed);
    seed->Update();
    EXPECT_TRUE(m.ErrorContains(c.Words)) << m.All();
    EXPECT_TRUE(m.ErrorContains("Foam Seed")) << m.All();
    EXPECT_EQ(seed->GetOutput()->GetNumberOfPoints(), 0);
    std::cout << "  [error] " << m.All() << "\n";
  }
}
