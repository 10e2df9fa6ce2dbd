/**
 * @file TestMorphTarget3D.cxx
 * @brief 3D targets that change (issue 20 section 3): a series of target
 * volumes (cube -> octahedron -> jack) -> Image To Driver Field -> Bubble
 * Flow, with Bubble Seed (Dimension 3) on the first. Held (Hold) and blended
 * (Linear, a morph of the signed distances) the bubble meets the 3D goals at
 * the end of each hold (IoU >= 0.95, Hausdorff <= 2 voxels) with its volume
 * following the target's exactly; a series whose volumes change size is
 * refused with a message.
 */
#include "PipelineTestUtilities.h"

#include "vtkBubbleFlowFilter.h"
#include "vtkBubbleSeedSource.h"
#include "vtkBubbleShapeMetrics.h"
#include "vtkImageAlgorithm.h"
#include "vtkImageToDriverField.h"

#include "vtkAbstractArray.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTable.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVariant.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

using bubbleflow_test::MessageCatcher;

namespace
{
constexpr int N = 48;
constexpr double C = 23.5;

bool Inside(int shape, double x, double y, double z)
{
  double a[3] = { std::abs(x - C), std::abs(y - C), std::abs(z - C) };
  switch (shape)
  {
    case 0: // cube, side 24
      return a[0] < 12 && a[1] < 12 && a[2] < 12;
    case 1: // octahedron, vertices 18 from the centre
      return a[0] + a[1] + a[2] < 18;
    default: // jack, arms 9 wide and 36 long
      std::sort(a, a + 3);
      return a[1] < 4.5 && a[2] < 18;
  }
}

/// A series of target volumes: TIME_STEPS Times, the shape Shapes[k] from
/// Times[k] on; Size[k] (points per side) lets one volume differ.
class SeriesSource : public vtkImageAlgorithm
{
public:
  static SeriesSource* New();
  vtkTypeMacro(SeriesSource, vtkImageAlgorithm);
  std::vector<double> Times;
  std::vector<int> Shapes, Sizes;

protected:
  SeriesSource() { this->SetNumberOfInputPorts(0); }
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector* out) override
  {
    vtkInformation* info = out->GetInformationObject(0);
    const int whole[6] = { 0, N - 1, 0, N - 1, 0, N - 1 };
    info->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole, 6);
    info->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), this->Times.data(), int(this->Times.size()));
    const double range[2] = { this->Times.front(), this->Times.back() };
    info->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
    vtkDataObject::SetPointDataActiveScalarInfo(info, VTK_UNSIGNED_CHAR, 1);
    return 1;
  }
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector* out) override
  {
    vtkInformation* info = out->GetInformationObject(0);
    const double t = info->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP())
      ? info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP())
      : this->Times.front();
    std::size_t k = 0;
    while (k + 1 < this->Times.size() && this->Times[k + 1] <= t + 1e-9)
      ++k;
    const int n = this->Sizes.empty() ? N : this->Sizes[k];
    vtkImageData* image = vtkImageData::GetData(out, 0);
    image->SetExtent(0, n - 1, 0, n - 1, 0, n - 1);
    vtkNew<vtkUnsignedCharArray> mask;
    mask->SetName("TargetMask");
    mask->SetNumberOfTuples(vtkIdType(n) * n * n);
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
          mask->SetValue((vtkIdType(z) * n + y) * n + x, Inside(this->Shapes[k], x, y, z) ? 1 : 0);
    image->GetPointData()->SetScalars(mask);
    image->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), t);
    return 1;
  }
};
vtkStandardNewMacro(SeriesSource);

double Column(vtkTable* t, const char* name)
{
  vtkAbstractArray* a = t->GetColumnByName(name);
  return a ? a->GetVariantValue(0).ToDouble() : std::nan("");
}

double ShapeVolume(int shape)
{
  int n = 0;
  for (int z = 0; z < N; ++z)
    for (int y = 0; y < N; ++y)
      for (int x = 0; x < N; ++x)
        n += Inside(shape, x, y, z);
  return n;
}

/// Runs the series and judges the bubble at each time of `judge` against
/// the shape `shapes[i]`.
void RunMorph(const std::vector<double>& times, const std::vector<int>& series, int interpolation,
  const std::vector<double>& judge, const std::vector<int>& shapes, const char* label)
{
  vtkNew<SeriesSource> source, mask;
  for (SeriesSource* s : { source.Get(), mask.Get() })
  {
    s->Times = times;
    s->Shapes = series;
  }
  vtkNew<vtkImageToDriverField> field;
  field->SetInputConnection(source->GetOutputPort());
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetDimension(3);
  seed->SetInputConnection(source->GetOutputPort());
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(0, seed->GetOutputPort());
  flow->SetInputConnection(1, field->GetOutputPort());
  flow->SetTargetInterpolation(interpolation);
  flow->SetNumberOfFrames(static_cast<int>(judge.back() / (flow->GetStepsPerFrame() * flow->GetTimeStep())) + 1);
  vtkNew<vtkBubbleShapeMetrics> metrics;
  metrics->SetInputConnection(0, flow->GetOutputPort());
  metrics->SetInputConnection(1, mask->GetOutputPort());
  MessageCatcher messages(flow);
  for (std::size_t i = 0; i < judge.size(); ++i)
  {
    metrics->UpdateTimeStep(judge[i]);
    ASSERT_TRUE(messages.Errors.empty()) << messages.All();
    vtkTable* row = metrics->GetOutput();
    vtkPolyData* bubble = flow->GetOutput();
    const double volume = bubble->GetFieldData()->GetArray("Volume")->GetComponent(0, 0);
    const double target = bubble->GetFieldData()->GetArray("TargetVolume")->GetComponent(0, 0);
    std::printf("%s t = %g (shape %d): IoU %.4f, Hausdorff %.3f voxels, volume %.2f of target %.2f (mask %.0f)\n",
      label, judge[i], shapes[i], Column(row, "IoU"), Column(row, "HausdorffDistance"), volume, target,
      ShapeVolume(shapes[i]));
    EXPECT_GE(Column(row, "IoU"), 0.95) << label << " t = " << judge[i];
    EXPECT_LE(Column(row, "HausdorffDistance"), 2.0) << label << " t = " << judge[i];
    EXPECT_NEAR(volume / target, 1.0, 1e-9) << label << " t = " << judge[i];
    EXPECT_NEAR(target / ShapeVolume(shapes[i]), 1.0, 1e-6) << "the target follows the shape's volume";
  }
}
} // namespace

TEST(MorphTarget3D, HeldSeriesMeetsTheGoalsAtTheEndOfEachHold)
{
  RunMorph({ 0, 40, 80 }, { 0, 1, 2 }, vtkBubbleFlowFilter::HOLD, { 39, 79, 120 }, { 0, 1, 2 }, "hold");
}

TEST(MorphTarget3D, LinearMorphMeetsTheGoalsAtTheEndOfEachHold)
{
  RunMorph({ 0, 40, 50, 90, 100 }, { 0, 0, 1, 1, 2 }, vtkBubbleFlowFilter::LINEAR, { 40, 90, 130 }, { 0, 1, 2 },
    "linear");
}

TEST(MorphTarget3D, ASeriesOfVolumesOfDifferentSizesIsRefused)
{
  vtkNew<SeriesSource> source;
  source->Times = { 0, 5 };
  source->Shapes = { 0, 1 };
  source->Sizes = { N, N - 8 };
  vtkNew<vtkImageToDriverField> field;
  field->SetInputConnection(source->GetOutputPort());
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetDimension(3);
  seed->SetInputConnection(source->GetOutputPort());
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(0, seed->GetOutputPort());
  flow->SetInputConnection(1, field->GetOutputPort());
  MessageCatcher messages(flow);
  flow->UpdateTimeStep(10.0);
  EXPECT_TRUE(messages.ErrorContains("every volume of a 3D target series must have the same size")) << messages.All();
  EXPECT_TRUE(messages.ErrorContains("40 x 40 x 40")) << messages.All();
}
