// Shape control with the plugin's defaults on a subset of the target suite:
// the same pipeline as ./scripts/demo and ./scripts/bench-quality
// (reader -> field -> seed placed on the target -> flow -> metrics).
// Thresholds are a little looser than the goals of the shape-control issue
// (IoU >= 0.97, Hausdorff <= 3 px, area error <= 1e-3, jitter <= 0.01 px per
// time unit, convex corners within 2 px), so that a harmless change of a
// few tenths of a pixel does not fail, while a method that rounds corners,
// skips a concavity or jitters does.
#include "vtkBubbleFlowFilter.h"
#include "vtkBubbleSeedSource.h"
#include "vtkBubbleShapeMetrics.h"
#include "vtkImageToDriverField.h"
#include "vtkTargetImageReader.h"

#include "vtkAbstractArray.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkTable.h"
#include "vtkVariant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace
{
constexpr double MinIoU = 0.96;
constexpr double MaxHausdorffPx = 3.5;
constexpr double MaxAreaError = 2e-3;
constexpr double MaxCornerGapPx = 2.5;
constexpr double MaxJitterPxPerTime = 0.02;

double Column(vtkTable* t, const char* name)
{
  vtkAbstractArray* a = t->GetColumnByName(name);
  return a ? a->GetVariantValue(0).ToDouble() : std::nan("");
}

void Centroid(vtkPolyData* pd, double c[2])
{
  const vtkIdType n = pd->GetNumberOfPoints();
  double a = 0, cx = 0, cy = 0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    double p[3], q[3];
    pd->GetPoint(i, p);
    pd->GetPoint((i + 1) % n, q);
    const double k = p[0] * q[1] - p[1] * q[0];
    a += k;
    cx += (p[0] + q[0]) * k;
    cy += (p[1] + q[1]) * k;
  }
  c[0] = cx / (3 * a);
  c[1] = cy / (3 * a);
}
} // namespace

class ShapeControl : public ::testing::TestWithParam<std::string>
{
};

TEST_P(ShapeControl, DefaultsTakeTheShape)
{
  const std::string file = std::string(BUBBLEFLOW_DATA_DIR) + "/Targets/" + GetParam() + ".png";
  vtkNew<vtkTargetImageReader> reader;
  reader->SetFileName(file.c_str());
  vtkNew<vtkImageToDriverField> field;
  field->SetInputConnection(reader->GetOutputPort());
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetInputConnection(field->GetOutputPort());
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(0, seed->GetOutputPort());
  flow->SetInputConnection(1, field->GetOutputPort());
  vtkNew<vtkBubbleShapeMetrics> metrics;
  metrics->SetInputConnection(0, flow->GetOutputPort());
  metrics->SetInputConnection(1, field->GetOutputPort());

  const int frames = flow->GetNumberOfFrames();
  const double frameDt = flow->GetTimeStep() * flow->GetStepsPerFrame();
  const int first = static_cast<int>(std::floor(0.8 * (frames + 1)));
  double prev[2] = { 0, 0 }, sum2 = 0;
  int count = 0;
  for (int k = first; k <= frames; ++k)
  {
    flow->UpdateTimeStep(k * frameDt);
    vtkPolyData* out = flow->GetOutput();
    ASSERT_GT(out->GetNumberOfPoints(), 0) << "the simulation stopped at frame " << k;
    double c[2];
    Centroid(out, c);
    if (k > first)
    {
      const double v = std::hypot(c[0] - prev[0], c[1] - prev[1]) / frameDt;
      sum2 += v * v;
      ++count;
    }
    prev[0] = c[0];
    prev[1] = c[1];
  }
  metrics->UpdateTimeStep(frames * frameDt);
  vtkTable* t = metrics->GetOutput();
  const double jitter = std::sqrt(sum2 / count);
  std::printf("%s: IoU %.4f Hausdorff %.2f px area error %.1e corner gap %.2f px (%g corners) jitter %.1e\n",
    GetParam().c_str(), Column(t, "IoU"), Column(t, "HausdorffDistance"), Column(t, "AreaError"),
    Column(t, "MaxCornerGap"), Column(t, "CornerCount"), jitter);
  EXPECT_GE(Column(t, "IoU"), MinIoU);
  EXPECT_LE(Column(t, "HausdorffDistance"), MaxHausdorffPx);
  EXPECT_LE(Column(t, "AreaError"), MaxAreaError);
  if (Column(t, "CornerCount") > 0)
  {
    EXPECT_LE(Column(t, "MaxCornerGap"), MaxCornerGapPx);
  }
  EXPECT_LE(jitter, MaxJitterPxPerTime);
}

// Sharp convex tips, a deep concavity, concave right angles, a curved
// letter; and the elongated and branching shapes one circle seed could not
// take (the default Target Inset seed starts with their branches).
INSTANTIATE_TEST_SUITE_P(Suite, ShapeControl,
  ::testing::Values("star", "crescent", "plus", "letter_S", "letter_L", "comb", "spiral", "bar", "hand"),
  [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });
