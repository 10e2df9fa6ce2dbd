// Foams keep holes open (issue 20 section 1, METHOD.md section 9): Foam
// Seed On Target at SeedScale 0.9 (its other properties at their defaults,
// 12 bubbles) grows back into a target with holes under Bubble Flow's
// defaults, with every hole still open. The targets: a ring, a square
// frame, a figure eight (drawn here) and the letters with counters from
// Text Target with FillHoles off (FontSize 120: a capital is ~88 px tall).
//
// Goals, against the true mask (counters open):
//  - the union of the bubbles: IoU >= 0.97, Hausdorff <= 3 px (Bubble
//    Shape Metrics, which measures a foam by its outer films, the films
//    around the holes included);
//  - each hole (a 4-connected background part not reaching the border)
//    covered by bubbles on at most 2 % of its pixels (pixel centres);
//  - every bubble's area exact: |Area - TargetArea| <= 1e-9 TargetArea
//    (the flow's pressure solve restores each area to round-off; 1e-9 is
//    the tolerance of the other foam tests).
#include "vtkBubbleFlowFilter.h"
#include "vtkBubbleShapeMetrics.h"
#include "vtkFoamSeedSource.h"
#include "vtkImageToDriverField.h"
#include "vtkTextTargetSource.h"

#include "PipelineTestUtilities.h"
#include "ShapeMetrics.h"
#include "TextMask.h"
#include "vtkBubbleFlowConversion.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkTable.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace
{
constexpr double MinIoU = 0.97;
constexpr double MaxHausdorffPx = 3.0;
constexpr double MaxHoleCover = 0.02;
constexpr double MaxBubbleAreaError = 1e-9;
constexpr double FoamSeedScale = 0.9;
constexpr int LetterFontSize = 120;

using bubbleflow_test::MessageCatcher;

double Column(vtkTable* t, const char* name)
{
  vtkAbstractArray* a = t->GetColumnByName(name);
  return a ? a->GetVariantValue(0).ToDouble() : std::nan("");
}

/// The image's TargetMask as a CV_8UC1 0/1 matrix, row j = image row j.
cv::Mat MaskOf(vtkImageData* img)
{
  int d[3];
  img->GetDimensions(d);
  cv::Mat m(d[1], d[0], CV_8UC1, cv::Scalar(0));
  vtkDataArray* a = img->GetPointData()->GetArray("TargetMask");
  for (int j = 0; a && j < d[1]; ++j)
  {
    for (int i = 0; i < d[0]; ++i)
    {
      m.at<unsigned char>(j, i) = a->GetTuple1(static_cast<vtkIdType>(j) * d[0] + i) > 0.5 ? 1 : 0;
    }
  }
  return m;
}

/// Fraction of each hole of `mask` that `covered` (1 inside a bubble) covers.
std::vector<double> HoleCover(const cv::Mat& mask, const cv::Mat& covered)
{
  cv::Mat filled = mask.clone(), holes, labels;
  bubbleflow::FillHoles(filled, &holes);
  const int n = cv::connectedComponents(holes, labels, 4, CV_32S) - 1;
  std::vector<double> in(static_cast<std::size_t>(n), 0.0), all(static_cast<std::size_t>(n), 0.0);
  for (int j = 0; j < mask.rows; ++j)
  {
    for (int i = 0; i < mask.cols; ++i)
    {
      const int h = labels.at<int>(j, i) - 1;
      if (h >= 0)
      {
        all[h] += 1.0;
        in[h] += covered.at<unsigned char>(j, i) ? 1.0 : 0.0;
      }
    }
  }
  for (int h = 0; h < n; ++h)
  {
    in[h] /= all[h];
  }
  return in;
}

/// Foam Seed On Target (SeedScale 0.9) and Bubble Flow at their defaults on
/// `target`, judged by the goals above; `holes` is how many it must have.
void FoamKeepsHoles(vtkImageData* target, int holes, const std::string& name)
{
  vtkNew<vtkImageToDriverField> field;
  field->SetInputData(target);
  vtkNew<vtkFoamSeedSource> seed;
  seed->SetInputConnection(field->GetOutputPort());
  seed->SetSeedScale(FoamSeedScale);
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(0, seed->GetOutputPort());
  flow->SetInputConnection(1, field->GetOutputPort());
  flow->SetOutputMode(vtkBubbleFlowFilter::BUBBLES);
  vtkNew<vtkBubbleShapeMetrics> metrics;
  metrics->SetInputConnection(0, flow->GetOutputPort());
  metrics->SetInputConnection(1, field->GetOutputPort());
  MessageCatcher seedMessages(seed), flowMessages(flow);
  const double end = flow->GetNumberOfFrames() * flow->GetTimeStep() * flow->GetStepsPerFrame();
  metrics->UpdateTimeStep(end);
  ASSERT_TRUE(seedMessages.Errors.empty()) << name << ": " << seedMessages.All();
  ASSERT_TRUE(flowMessages.Errors.empty()) << name << ": " << flowMessages.All();
  vtkPolyData* bubbles = flow->GetOutput();
  vtkTable* t = metrics->GetOutput();

  const cv::Mat mask = MaskOf(target);
  ASSERT_EQ(bubbleflow::CountHoles(mask), holes) << name << ": the target as drawn";
  std::vector<std::vector<bubbleflow::Vec2>> loops;
  std::vector<std::string> warnings;
  std::string error;
  ASSERT_TRUE(bubbleflow::LoopsFromPolyData(bubbles, loops, error, warnings)) << error;
  bubbleflow::Grid2D grid;
  grid.nx = mask.cols;
  grid.ny = mask.rows;
  double spacing[3];
  target->GetSpacing(spacing);
  grid.spacing[0] = spacing[0];
  grid.spacing[1] = spacing[1];
  const std::vector<std::uint8_t> raster = bubbleflow::RasterizeLoops(grid, loops);
  const cv::Mat covered(mask.rows, mask.cols, CV_8UC1, const_cast<std::uint8_t*>(raster.data()));
  const std::vector<double> cover = HoleCover(mask, covered);

  vtkDataArray* area = bubbles->GetCellData()->GetArray("Area");
  vtkDataArray* targetArea = bubbles->GetCellData()->GetArray("TargetArea");
  ASSERT_NE(area, nullptr);
  ASSERT_NE(targetArea, nullptr);
  double worstArea = 0.0;
  for (vtkIdType k = 0; k < area->GetNumberOfTuples(); ++k)
  {
    const double a = area->GetTuple1(k), ta = targetArea->GetTuple1(k);
    worstArea = std::max(worstArea, std::abs(a - ta) / ta);
  }
  const double worstCover = cover.empty() ? 0.0 : *std::max_element(cover.begin(), cover.end());
  std::printf("%s: %lld bubbles, IoU %.4f, Hausdorff %.2f px, %zu holes, worst hole covered "
              "%.4f %%, worst bubble area error %.1e\n",
    name.c_str(), static_cast<long long>(area->GetNumberOfTuples()), Column(t, "IoU"),
    Column(t, "HausdorffDistance"), cover.size(), 100.0 * worstCover, worstArea);
  EXPECT_GE(Column(t, "IoU"), MinIoU) << name;
  EXPECT_LE(Column(t, "HausdorffDistance"), MaxHausdorffPx) << name;
  EXPECT_EQ(static_cast<int>(cover.size()), holes) << name;
  for (std::size_t h = 0; h < cover.size(); ++h)
  {
    EXPECT_LE(cover[h], MaxHoleCover) << name << ": hole " << h;
  }
  EXPECT_LE(worstArea, MaxBubbleAreaError) << name;
}

bool InAnnulus(double i, double j, double cx, double cy, double r0, double r1)
{
  const double r = std::hypot(i - cx, j - cy);
  return r >= r0 && r <= r1;
}
} // namespace

TEST(FoamHoles, RingKeepsItsHole)
{
  // The ring on which one bubble ends at IoU 0.37 (docs/validation.md).
  FoamKeepsHoles(bubbleflow_test::TargetImage(256, [](double i, double j)
                   { return InAnnulus(i, j, 128.0, 128.0, 45.0, 80.0); }),
    1, "ring");
}

TEST(FoamHoles, SquareFrameKeepsItsHole)
{
  // Sharp corners inside and out: a 180 px square with a 100 px square hole.
  FoamKeepsHoles(bubbleflow_test::TargetImage(256, [](double i, double j)
                   {
                     const double d = std::max(std::abs(i - 128.0), std::abs(j - 128.0));
                     return d <= 90.0 && d > 50.0;
                   }),
    1, "square frame");
}

TEST(FoamHoles, FigureEightKeepsBothHoles)
{
  // Two rings overlapping in a waist: one part, two holes.
  FoamKeepsHoles(bubbleflow_test::TargetImage(256, [](double i, double j)
                   {
                     return InAnnulus(i, j, 128.0, 84.0, 20.0, 46.0) ||
                       InAnnulus(i, j, 128.0, 172.0, 20.0, 46.0);
                   }),
    2, "figure eight");
}

class FoamHolesLetter : public ::testing::TestWithParam<std::pair<std::string, int>>
{
};

TEST_P(FoamHolesLetter, CountersStayOpen)
{
  vtkNew<vtkTextTargetSource> text;
  text->SetText(GetParam().first.c_str());
  text->SetFontSize(LetterFontSize);
  text->SetFillHoles(0);
  text->Update();
  vtkNew<vtkImageData> target;
  target->DeepCopy(text->GetOutput());
  FoamKeepsHoles(target, GetParam().second, "letter " + GetParam().first);
}

// The letters with counters and how many each has in DejaVu Sans Bold.
INSTANTIATE_TEST_SUITE_P(FoamHoles, FoamHolesLetter,
  ::testing::Values(std::make_pair("A", 1), std::make_pair("B", 2), std::make_pair("D", 1),
    std::make_pair("O", 1), std::make_pair("P", 1), std::make_pair("Q", 1), std::make_pair("R", 1),
    std::make_pair("a", 1), std::make_pair("b", 1), std::make_pair("d", 1), std::make_pair("e", 1),
    std::make_pair("g", 1), std::make_pair("o", 1), std::make_pair("p", 1), std::make_pair("q", 1)),
  [](const ::testing::TestParamInfo<std::pair<std::string, int>>& info)
  { return (std::isupper(static_cast<unsigned char>(info.param.first[0])) ? "Capital_" : "Small_") + info.param.first; });
