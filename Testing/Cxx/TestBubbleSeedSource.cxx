// vtkBubbleSeedSource placed on targets: the seed shapes (Target Inset,
// Circle), one bubble per connected part with its part's area, the
// defaults on an elongated target, and what the flow makes of several seeds.
#include "PipelineTestUtilities.h"

#include "vtkBubbleFlowFilter.h"
#include "vtkBubbleSeedSource.h"
#include "vtkImageToDriverField.h"
#include "vtkTargetImageReader.h"
#include "vtkTextTargetSource.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkIdList.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace
{
using bubbleflow_test::MessageCatcher;
using bubbleflow_test::TargetImage;

// The C++ tests run without Xvfb (the Text Target renders off-screen).
const bool kNoDisplay = (unsetenv("DISPLAY"), true);

struct Loop
{
  std::vector<std::array<double, 2>> Points;
  double SignedArea = 0.0;
};

std::vector<Loop> LoopsOf(vtkPolyData* pd)
{
  std::vector<Loop> loops;
  vtkCellArray* cells = pd->GetNumberOfPolys() > 0 ? pd->GetPolys() : pd->GetLines();
  vtkNew<vtkIdList> ids;
  for (cells->InitTraversal(); cells->GetNextCell(ids);)
  {
    Loop l;
    vtkIdType n = ids->GetNumberOfIds();
    if (n > 1 && ids->GetId(0) == ids->GetId(n - 1))
    {
      --n; // a closed polyline repeats its first point
    }
    for (vtkIdType k = 0; k < n; ++k)
    {
      double p[3];
      pd->GetPoint(ids->GetId(k), p);
      l.Points.push_back({ p[0], p[1] });
    }
    for (std::size_t k = 0; k < l.Points.size(); ++k)
    {
      const auto& p = l.Points[k];
      const auto& q = l.Points[(k + 1) % l.Points.size()];
      l.SignedArea += 0.5 * (p[0] * q[1] - q[0] * p[1]);
    }
    loops.push_back(l);
  }
  return loops;
}

/// Two separate parts on a 128 px image, pixel (i, j) at world (i, j): a
/// 30 x 60 box on the left (1800 px) and a disk of radius 25 on the right.
bool LeftBox(double i, double j)
{
  return i >= 10 && i < 40 && j >= 30 && j < 90;
}
bool RightDisk(double i, double j)
{
  return std::hypot(i - 90.0, j - 64.0) <= 25.0;
}
double DiskPixels()
{
  double n = 0;
  for (int j = 0; j < 128; ++j)
  {
    for (int i = 0; i < 128; ++i)
    {
      n += RightDisk(i, j);
    }
  }
  return n;
}

/// Every point of the loop lies in the part: one of the four pixel centres
/// around it belongs to the part (the point is in a square of the part's
/// pixels, closed), none to the other part.
void ExpectInside(const Loop& l, bool (*part)(double, double), bool (*other)(double, double), const char* what)
{
  for (const auto& p : l.Points)
  {
    const double i0 = std::floor(p[0]), j0 = std::floor(p[1]);
    bool inPart = false, inOther = false;
    for (double i : { i0, i0 + 1 })
    {
      for (double j : { j0, j0 + 1 })
      {
        inPart = inPart || part(i, j);
        inOther = inOther || other(i, j);
      }
    }
    EXPECT_TRUE(inPart) << what << ": point (" << p[0] << ", " << p[1] << ") outside its part";
    EXPECT_FALSE(inOther) << what << ": point (" << p[0] << ", " << p[1] << ") in the other part";
  }
}

class SeedShapes : public testing::TestWithParam<int>
{
};

TEST_P(SeedShapes, TwoPartsGiveTwoLoopsEachInsideItsPartWithItsArea)
{
  auto target = TargetImage(128, [](double i, double j) { return LeftBox(i, j) || RightDisk(i, j); });
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetInputData(target);
  seed->SetSeedShape(GetParam());
  MessageCatcher log(seed);
  seed->Update();
  ASSERT_TRUE(log.Errors.empty()) << log.All();
  vtkPolyData* out = seed->GetOutput();
  const std::vector<Loop> loops = LoopsOf(out);
  ASSERT_EQ(loops.size(), 2u);
  vtkDataArray* area = out->GetCellData()->GetArray("TargetArea");
  ASSERT_NE(area, nullptr);
  ASSERT_EQ(area->GetNumberOfTuples(), 2);
  // Left to right: the box first. Areas are the parts' pixel counts exactly.
  EXPECT_DOUBLE_EQ(area->GetComponent(0, 0), 1800.0);
  EXPECT_DOUBLE_EQ(area->GetComponent(1, 0), DiskPixels());
  ExpectInside(loops[0], LeftBox, RightDisk, "box loop");
  ExpectInside(loops[1], RightDisk, LeftBox, "disk loop");
  for (std::size_t k = 0; k < 2; ++k)
  {
    EXPECT_GT(loops[k].SignedArea, 0.0) << "counter-clockwise";
    EXPECT_LT(loops[k].SignedArea, area->GetComponent(static_cast<vtkIdType>(k), 0));
  }
  if (GetParam() == vtkBubbleSeedSource::TARGET_INSET)
  {
    // The outline 2 px in. The box's pixels 10..39 x 30..89 have their
    // outline at 9.5 .. 39.5 x 29.5 .. 89.5: the inset is a 26 x 56
    // rectangle whose corners are rounded with radius 2.5 (distances are to
    // the outside pixel centres), (4 - pi) 2.5^2 = 5.4 px^2 less.
    EXPECT_NEAR(loops[0].SignedArea, 26.0 * 56.0 - 5.4, 0.01 * 26.0 * 56.0);
    // The disk of pixel centres within 25: its outside centres lie between
    // 25 and 26 from the centre, the level set 2.5 px inside them.
    EXPECT_GT(loops[1].SignedArea, M_PI * 22.5 * 22.5);
    EXPECT_LT(loops[1].SignedArea, M_PI * 23.5 * 23.5);
  }
  else
  {
    // The circle of the part's area where it fits, limited to the distance
    // to the outline: for the disk (area radius 24.98) that is 24.5 to 25,
    // for the box the largest circle inside it (radius 15 - 0.5).
    EXPECT_GT(loops[1].SignedArea, 0.995 * M_PI * 24.5 * 24.5);
    EXPECT_LT(loops[1].SignedArea, M_PI * 25.0 * 25.0);
    EXPECT_NEAR(loops[0].SignedArea, M_PI * 14.5 * 14.5, 0.01 * M_PI * 14.5 * 14.5);
  }
}

TEST_P(SeedShapes, OnePartOnlyWhenAskedGetsTheWholeArea)
{
  auto target = TargetImage(128, [](double i, double j) { return LeftBox(i, j) || RightDisk(i, j); });
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetInputData(target);
  seed->SetSeedShape(GetParam());
  seed->OneBubblePerComponentOff();
  seed->Update();
  const std::vector<Loop> loops = LoopsOf(seed->GetOutput());
  ASSERT_EQ(loops.size(), 1u);
  // The largest part (the disk, 1961 px against 1800) carries all the area.
  ExpectInside(loops[0], RightDisk, LeftBox, "the one loop");
  EXPECT_DOUBLE_EQ(seed->GetOutput()->GetCellData()->GetArray("TargetArea")->GetComponent(0, 0),
    1800.0 + DiskPixels());
}

INSTANTIATE_TEST_SUITE_P(Both, SeedShapes,
  testing::Values(static_cast<int>(vtkBubbleSeedSource::CIRCLE), static_cast<int>(vtkBubbleSeedSource::TARGET_INSET)),
  [](const testing::TestParamInfo<int>& info) { return std::string(info.param == 0 ? "Circle" : "TargetInset"); });

TEST(BubbleSeedSource, SpecksGetNoBubbleAndAWarning)
{
  auto target = TargetImage(128, [](double i, double j) { return RightDisk(i, j) || (i == 5 && j == 5); });
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetInputData(target);
  MessageCatcher log(seed);
  seed->Update();
  EXPECT_EQ(LoopsOf(seed->GetOutput()).size(), 1u);
  ASSERT_EQ(log.Warnings.size(), 1u);
  EXPECT_NE(log.Warnings[0].find("1 connected part"), std::string::npos) << log.Warnings[0];
}

TEST(BubbleSeedSource, WordGivesOneBubblePerLetterAddingUpToTheTarget)
{
  vtkNew<vtkTextTargetSource> text;
  text->SetText("Hi");
  text->SetFontSize(100);
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetInputConnection(text->GetOutputPort());
  MessageCatcher log(seed);
  seed->Update();
  ASSERT_TRUE(log.Errors.empty()) << log.All();
  vtkImageData* img = text->GetOutput();
  const int parts = static_cast<int>(img->GetFieldData()->GetArray("ComponentCount")->GetComponent(0, 0));
  ASSERT_EQ(parts, 3) << "H, the stem of i and its dot";
  vtkDataArray* area = seed->GetOutput()->GetCellData()->GetArray("TargetArea");
  ASSERT_EQ(static_cast<int>(LoopsOf(seed->GetOutput()).size()), parts);
  double sum = 0.0;
  for (vtkIdType k = 0; k < area->GetNumberOfTuples(); ++k)
  {
    sum += area->GetComponent(k, 0);
  }
  EXPECT_DOUBLE_EQ(sum, img->GetFieldData()->GetArray("TargetArea")->GetComponent(0, 0));
}

TEST(BubbleSeedSource, WithoutATargetOneCircleWithItsOwnArea)
{
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetCenter(10, 20, 0);
  seed->SetRadius(7);
  seed->SetResolution(64);
  seed->Update();
  const std::vector<Loop> loops = LoopsOf(seed->GetOutput());
  ASSERT_EQ(loops.size(), 1u);
  ASSERT_EQ(loops[0].Points.size(), 64u);
  EXPECT_NEAR(loops[0].Points[0][0], 17.0, 1e-12);
  EXPECT_NEAR(loops[0].Points[0][1], 20.0, 1e-12);
  EXPECT_DOUBLE_EQ(seed->GetOutput()->GetCellData()->GetArray("TargetArea")->GetComponent(0, 0), M_PI * 49.0);
}

TEST(BubbleSeedSource, DefaultSeedOnTheCombHasItsTeeth)
{
  vtkNew<vtkTargetImageReader> reader;
  reader->SetFileName((std::string(BUBBLEFLOW_DATA_DIR) + "/Targets/comb.png").c_str());
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetInputConnection(reader->GetOutputPort());
  seed->Update();
  const std::vector<Loop> loops = LoopsOf(seed->GetOutput());
  ASSERT_EQ(loops.size(), 1u);
  // The comb (13200 px) with its outline 2 px in, perimeter about 1980 px:
  // about 13200 - 2.5 x 1980 left; a circle would have under 30 x 30.
  EXPECT_GT(loops[0].SignedArea, 0.55 * 13200.0);
  EXPECT_LT(loops[0].SignedArea, 13200.0);
  // It reaches the teeth's tips (picture rows up to 208, world y = 255 - 208).
  double ymin = 1e9;
  for (const auto& p : loops[0].Points)
  {
    ymin = std::min(ymin, p[1]);
  }
  EXPECT_LT(ymin, 255.0 - 208.0 + 3.5);
}

// The flow takes each part's area from the seed's TargetArea (shares of the
// field's TargetArea): the inset loops' own areas are not in proportion to
// their parts' (a thin part loses more to the 2 px band), the circles' even
// less, so each bubble reaches its own part's area only through that array.
TEST(BubbleSeedSource, FlowKeepsEachPartsArea)
{
  auto target = TargetImage(128, [](double i, double j) { return LeftBox(i, j) || RightDisk(i, j); });
  vtkNew<vtkImageToDriverField> field;
  field->SetInputData(target);
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetInputConnection(field->GetOutputPort());
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(0, seed->GetOutputPort());
  flow->SetInputConnection(1, field->GetOutputPort());
  flow->SetNumberOfFrames(30);
  flow->UpdateTimeStep(1e30);
  vtkDataArray* area = flow->GetOutput()->GetCellData()->GetArray("Area");
  ASSERT_NE(area, nullptr);
  ASSERT_EQ(area->GetNumberOfTuples(), 2);
  EXPECT_NEAR(area->GetComponent(0, 0), 1800.0, 1e-6 * 1800.0);
  EXPECT_NEAR(area->GetComponent(1, 0), DiskPixels(), 1e-6 * DiskPixels());
}

} // namespace

// One bubble cannot keep a hole: on a part with holes Bubble Seed warns,
// with either seed shape, says the holes get covered and names Foam Seed
// On Target with SeedScale 0.9; on the same letter with its counter filled
// (Text Target's FillHoles) it does not.
TEST(BubbleSeedSource, PartsWithHolesAreWarnedAboutAndFoamSeedNamed)
{
  auto ring = TargetImage(160, [](double i, double j) {
    const double r = std::hypot(i - 80.0, j - 80.0);
    return r >= 30.0 && r <= 60.0;
  });
  for (int shape : { vtkBubbleSeedSource::TARGET_INSET, vtkBubbleSeedSource::CIRCLE })
  {
    vtkNew<vtkBubbleSeedSource> seed;
    seed->SetInputData(ring);
    seed->SetSeedShape(shape);
    MessageCatcher log(seed);
    seed->Update();
    EXPECT_TRUE(log.Errors.empty()) << log.All();
    EXPECT_EQ(LoopsOf(seed->GetOutput()).size(), 1u) << "still a valid seed";
    ASSERT_EQ(log.Warnings.size(), 1u) << "seed shape " << shape;
    const std::string& w = log.Warnings[0];
    EXPECT_NE(w.find("1 part(s) of the target have holes (1 in all"), std::string::npos) << w;
    EXPECT_NE(w.find("One bubble cannot keep a hole open"), std::string::npos) << w;
    EXPECT_NE(w.find("Foam Seed On Target with SeedScale 0.9"), std::string::npos) << w;
  }

  vtkNew<vtkTextTargetSource> text;
  text->SetText("BO");
  text->SetFontSize(100);
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetInputConnection(text->GetOutputPort());
  MessageCatcher log(seed);
  seed->Update();
  ASSERT_EQ(log.Warnings.size(), 1u);
  EXPECT_NE(log.Warnings[0].find("2 part(s) of the target have holes (3 in all"), std::string::npos)
    << log.Warnings[0];
  text->FillHolesOn();
  seed->Update();
  EXPECT_EQ(log.Warnings.size(), 1u) << "no warning once the counters are filled";
  EXPECT_EQ(LoopsOf(seed->GetOutput()).size(), 2u);
}
