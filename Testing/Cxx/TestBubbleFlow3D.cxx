/**
 * @file TestBubbleFlow3D.cxx
 * @brief 3D shape control through the user's pipeline (issue 13): a target
 * volume -> Image To Driver Field -> Bubble Seed (Dimension 3, on the
 * target) -> Bubble Flow, with the defaults. The bubble reaches the target's
 * volume exactly and its surface lies on the target's (the goals:
 * Hausdorff <= 2 voxels); 2D and 3D pieces mixed either way are refused with
 * messages that say what to connect.
 */
#include "PipelineTestUtilities.h"

#include "vtkBubbleFlowFilter.h"
#include "vtkBubbleSeedSource.h"
#include "vtkImageToDriverField.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageAlgorithm.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnsignedCharArray.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

using bubbleflow_test::MessageCatcher;

namespace
{
/// A cubic volume of n^3 voxels (spacing h, origin 0) with TargetMask = 1
/// where inside(x, y, z) holds at the voxel centre (world units).
vtkSmartPointer<vtkImageData> Volume(int n, double h, const std::function<bool(double, double, double)>& inside)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n, n, n);
  image->SetSpacing(h, h, h);
  vtkNew<vtkUnsignedCharArray> mask;
  mask->SetName("TargetMask");
  mask->SetNumberOfTuples(static_cast<vtkIdType>(n) * n * n);
  vtkIdType id = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        mask->SetValue(id++, inside(i * h, j * h, k * h) ? 1 : 0);
  image->GetPointData()->AddArray(mask);
  image->GetPointData()->SetActiveScalars("TargetMask");
  return image;
}

/// Trilinear SignedDistance of the field image at x (world units).
double SampleDistance(vtkImageData* field, const double x[3])
{
  vtkDataArray* phi = field->GetPointData()->GetArray("SignedDistance");
  int dims[3];
  field->GetDimensions(dims);
  const double h = field->GetSpacing()[0];
  int i0[3];
  double f[3];
  for (int c = 0; c < 3; ++c)
  {
    const double u = std::clamp((x[c] - field->GetOrigin()[c]) / h, 0.0, dims[c] - 1.000001);
    i0[c] = static_cast<int>(std::floor(u));
    f[c] = u - i0[c];
  }
  double value = 0.0;
  for (int corner = 0; corner < 8; ++corner)
  {
    double w = 1.0;
    int ijk[3];
    for (int c = 0; c < 3; ++c)
    {
      const int bit = (corner >> c) & 1;
      ijk[c] = i0[c] + bit;
      w *= bit ? f[c] : 1.0 - f[c];
    }
    value += w * phi->GetComponent((static_cast<vtkIdType>(ijk[2]) * dims[1] + ijk[1]) * dims[0] + ijk[0], 0);
  }
  return value;
}

struct Pipeline3D
{
  vtkNew<vtkImageToDriverField> Field;
  vtkNew<vtkBubbleSeedSource> Seed;
  vtkNew<vtkBubbleFlowFilter> Flow;
  explicit Pipeline3D(vtkImageData* target)
  {
    this->Field->SetInputData(target);
    this->Seed->SetDimension(3);
    this->Seed->SetInputData(target);
    this->Flow->SetInputConnection(0, this->Seed->GetOutputPort());
    this->Flow->SetInputConnection(1, this->Field->GetOutputPort());
  }
  vtkPolyData* At(double t)
  {
    this->Flow->UpdateTimeStep(t);
    return this->Flow->GetOutput();
  }
};

double FieldValue(vtkDataObject* d, const char* name)
{
  vtkDataArray* a = d->GetFieldData()->GetArray(name);
  return a && a->GetNumberOfTuples() > 0 ? a->GetComponent(0, 0) : NAN;
}
} // namespace

// A cube of side 24 voxels (at spacing 0.5, so world lengths are not voxel
// counts): the seed sits at the centre, grows to the target's volume and
// its surface ends within 2 voxels of the cube's (every vertex), most of it
// within one.
TEST(BubbleFlow3D, DefaultsTakeACubeThroughThePipeline)
{
  const double h = 0.5;
  auto cube = Volume(56, h, [](double x, double y, double z) {
    auto in = [](double u) { return u > 7.9 && u < 19.9; };
    return in(x) && in(y) && in(z);
  });
  Pipeline3D run(cube);
  MessageCatcher fieldMessages(run.Field);
  MessageCatcher flowMessages(run.Flow);
  run.Seed->Update();
  const double* c = run.Seed->GetPlacedCenter();
  EXPECT_NEAR(c[0], 14.0, 0.51) << "the seed sits at the cube's deepest voxel";
  EXPECT_NEAR(c[2], 14.0, 0.51);
  EXPECT_GT(run.Seed->GetPlacedRadius(), 2.0);
  EXPECT_LT(run.Seed->GetPlacedRadius(), 3.5); // half of the 6 world units of room

  vtkPolyData* out = run.At(20.0);
  ASSERT_TRUE(flowMessages.Errors.empty()) << flowMessages.All();
  ASSERT_GT(out->GetNumberOfPolys(), 100);
  const double target = FieldValue(run.Field->GetOutput(), "TargetVolume");
  EXPECT_NEAR(target, 24.0 * 24.0 * 24.0 * h * h * h, 1e-9);
  EXPECT_NEAR(FieldValue(out, "Volume") / target, 1.0, 1e-9) << "the volume reaches the target's";
  EXPECT_NEAR(FieldValue(out, "SimulationTime"), 20.0, 1e-9);

  double worst = 0.0, sum = 0.0;
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    double x[3];
    out->GetPoint(i, x);
    const double d = std::abs(SampleDistance(run.Field->GetOutput(), x)) / h;
    worst = std::max(worst, d);
    sum += d;
  }
  const double mean = sum / out->GetNumberOfPoints();
  EXPECT_LT(worst, 2.0) << "voxels from the target's surface (the issue's Hausdorff goal)";
  EXPECT_LT(mean, 0.5) << "mean voxels from the target's surface";
  std::printf("cube through the pipeline: %lld vertices, worst %.3f voxels, mean %.3f voxels\n",
    static_cast<long long>(out->GetNumberOfPoints()), worst, mean);
}

// 2D loops with a 3D field, a 3D seed on a 2D target, a 2D seed on a 3D
// target: each refused, naming what to connect.
TEST(BubbleFlow3D, MixingTwoAndThreeDimensionsIsRefused)
{
  auto ball = Volume(24, 1.0, [](double x, double y, double z) {
    return std::hypot(x - 12.0, y - 12.0, z - 12.0) < 8.0;
  });
  vtkNew<vtkImageToDriverField> field;
  field->SetInputData(ball);

  vtkNew<vtkBubbleSeedSource> circle; // 2D, no target
  circle->SetCenter(12, 12, 0);
  circle->SetRadius(4);
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(0, circle->GetOutputPort());
  flow->SetInputConnection(1, field->GetOutputPort());
  MessageCatcher flowMessages(flow);
  flow->UpdateTimeStep(1.0);
  EXPECT_TRUE(flowMessages.ErrorContains("2D loops but the DriverField input is a 3D volume"))
    << flowMessages.All();

  vtkNew<vtkBubbleSeedSource> seed2D; // Dimension 2 on a 3D target
  seed2D->SetDimension(vtkBubbleSeedSource::DIMENSION_2D);
  seed2D->SetInputData(ball);
  MessageCatcher seed2DMessages(seed2D);
  seed2D->Update();
  EXPECT_TRUE(seed2DMessages.ErrorContains("set Dimension to 3")) << seed2DMessages.All();

  auto disk = bubbleflow_test::DiskMask(64, 32, 32, 20);
  vtkNew<vtkBubbleSeedSource> seed3D; // Dimension 3 on a 2D target
  seed3D->SetDimension(3);
  seed3D->SetInputData(disk);
  MessageCatcher seed3DMessages(seed3D);
  seed3D->Update();
  EXPECT_TRUE(seed3DMessages.ErrorContains("needs a 3D target volume")) << seed3DMessages.All();
  EXPECT_EQ(seed3D->GetOutput()->GetNumberOfPoints(), 0);
}

// A field with non-cubic voxels, or without the arrays the force needs, is
// refused by Bubble Flow itself (whatever produced it).
TEST(BubbleFlow3D, UnusableThreeDFieldsAreRefused)
{
  auto ball = Volume(24, 1.0, [](double x, double y, double z) {
    return std::hypot(x - 12.0, y - 12.0, z - 12.0) < 8.0;
  });
  vtkNew<vtkImageToDriverField> fieldFilter;
  fieldFilter->SetInputData(ball);
  fieldFilter->Update();
  vtkNew<vtkBubbleSeedSource> seed; // Dimension Automatic: 3D on a 3D target
  seed->SetInputData(ball);

  vtkNew<vtkImageData> stretched;
  stretched->DeepCopy(fieldFilter->GetOutput());
  stretched->SetSpacing(1.0, 1.0, 2.0);
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(0, seed->GetOutputPort());
  flow->SetInputData(1, stretched);
  MessageCatcher messages(flow);
  flow->UpdateTimeStep(1.0);
  EXPECT_TRUE(messages.ErrorContains("cubic voxels")) << messages.All();

  vtkNew<vtkImageData> bare;
  bare->DeepCopy(fieldFilter->GetOutput());
  bare->GetPointData()->RemoveArray("SignedDistance");
  flow->SetInputData(1, bare);
  messages.Errors.clear();
  flow->UpdateTimeStep(1.0);
  EXPECT_TRUE(messages.ErrorContains("no point array 'SignedDistance'")) << messages.All();

  vtkNew<vtkImageData> noVolume;
  noVolume->DeepCopy(fieldFilter->GetOutput());
  noVolume->GetFieldData()->RemoveArray("TargetVolume");
  flow->SetInputData(1, noVolume);
  messages.Errors.clear();
  flow->UpdateTimeStep(1.0);
  EXPECT_TRUE(messages.ErrorContains("no 'TargetVolume'")) << messages.All();
  flow->SetAreaMode(vtkBubbleFlowFilter::AREA_INPUT); // then the bubble keeps its own volume
  messages.Errors.clear();
  flow->UpdateTimeStep(1.0);
  EXPECT_TRUE(messages.Errors.empty()) << messages.All();
}

// A target of two separate balls: Bubble Seed gives one sphere per part
// with the part's volume in its TargetVolume cell array, and Bubble Flow
// grows each to its own part (not both to the whole target's volume).
TEST(BubbleFlow3D, TwoPartsGetOneBubbleEachWithTheirOwnVolume)
{
  auto twoBalls = Volume(48, 1.0, [](double x, double y, double z) {
    return std::hypot(x - 14.0, y - 24.0, z - 24.0) < 9.0 || std::hypot(x - 36.0, y - 24.0, z - 24.0) < 6.0;
  });
  Pipeline3D run(twoBalls);
  MessageCatcher flowMessages(run.Flow);
  run.Seed->Update();
  vtkDataArray* seedVolume = run.Seed->GetOutput()->GetCellData()->GetArray("TargetVolume");
  ASSERT_NE(seedVolume, nullptr);
  double range[2];
  seedVolume->GetRange(range);
  vtkPolyData* out = run.At(run.Flow->GetAreaRampTime() + 1.0); // after the ramp
  ASSERT_TRUE(flowMessages.Errors.empty()) << flowMessages.All();
  vtkDataArray* volume = out->GetFieldData()->GetArray("Volume");
  ASSERT_NE(volume, nullptr);
  ASSERT_EQ(volume->GetNumberOfTuples(), 2);
  // The parts' voxel counts approximate 4/3 pi r^3 (r = 9 and 6 voxels) to
  // a few percent; each bubble reaches its own part's count exactly.
  EXPECT_NEAR(volume->GetComponent(0, 0) / range[1], 1.0, 1e-9) << "the larger ball (left)";
  EXPECT_NEAR(volume->GetComponent(1, 0) / range[0], 1.0, 1e-9) << "the smaller ball (right)";
  EXPECT_NEAR(range[1] / (4.0 / 3.0 * M_PI * 729.0), 1.0, 0.05);
  EXPECT_NEAR(range[0] / (4.0 / 3.0 * M_PI * 216.0), 1.0, 0.05);
  const double total = FieldValue(run.Field->GetOutput(), "TargetVolume");
  EXPECT_NEAR((range[0] + range[1]) / total, 1.0, 1e-12);
}

// The next frame costs one frame of steps, also when the field arrives as a
// new data object with the old content (ParaView's post filter hands one out
// whenever another consumer asks the field for another time); a field whose
// content changed restarts the run.
TEST(BubbleFlow3D, ARedeliveredFieldKeepsTheRun)
{
  auto ball = Volume(32, 1.0, [](double x, double y, double z) {
    return std::hypot(x - 16.0, y - 16.0, z - 16.0) < 10.0;
  });
  vtkNew<vtkImageToDriverField> fieldFilter;
  fieldFilter->SetInputData(ball);
  fieldFilter->Update();
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetInputData(ball);
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(0, seed->GetOutputPort());
  vtkNew<vtkImageData> copy;
  copy->DeepCopy(fieldFilter->GetOutput());
  flow->SetInputData(1, copy);
  const double frame = flow->GetStepsPerFrame() * flow->GetTimeStep();
  flow->UpdateTimeStep(10 * frame);
  const vtkIdType steps = flow->GetStepsComputed();
  EXPECT_EQ(steps, 10 * flow->GetStepsPerFrame());

  copy->DeepCopy(fieldFilter->GetOutput()); // a new MTime, the same content
  flow->UpdateTimeStep(11 * frame);
  EXPECT_EQ(flow->GetStepsComputed() - steps, flow->GetStepsPerFrame()) << "one frame more, not a restart";

  vtkDataArray* phi = copy->GetPointData()->GetArray("SignedDistance");
  phi->SetComponent(0, 0, phi->GetComponent(0, 0) + 1.0);
  phi->Modified();
  const vtkIdType before = flow->GetStepsComputed();
  flow->UpdateTimeStep(12 * frame);
  EXPECT_EQ(flow->GetStepsComputed() - before, 12 * flow->GetStepsPerFrame()) << "a changed field restarts";
}

// Any scalar volume is a target through Threshold / InvertMask: a float
// "Density" 10 - r is inside where it is above 0 (a ball of radius 10), and
// its negative with InvertMask gives the same inside. The field's output
// carries the 0/1 TargetMask it used, which Bubble Seed reads.
TEST(BubbleFlow3D, AnyScalarVolumeIsATargetThroughThreshold)
{
  const int n = 32;
  vtkNew<vtkImageData> volume;
  volume->SetDimensions(n, n, n);
  vtkNew<vtkFloatArray> density, negated;
  density->SetName("Density");
  negated->SetName("Negated");
  density->SetNumberOfTuples(n * n * n);
  negated->SetNumberOfTuples(n * n * n);
  vtkIdType id = 0, inside = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i, ++id)
      {
        const float v = static_cast<float>(10.0 - std::hypot(i - 15.0, j - 16.0, k - 15.5));
        density->SetValue(id, v);
        negated->SetValue(id, -v);
        inside += v > 0.0f ? 1 : 0;
      }
  volume->GetPointData()->AddArray(density);
  volume->GetPointData()->AddArray(negated);
  for (int invert = 0; invert < 2; ++invert)
  {
    vtkNew<vtkImageToDriverField> field;
    field->SetInputData(volume);
    field->SetInputArrayToProcess(
      0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, invert ? "Negated" : "Density");
    field->SetThreshold(invert ? -1e-30 : 0.0); // Negated <= -1e-30 <=> Density > 0 here
    field->SetInvertMask(invert);
    MessageCatcher messages(field);
    field->Update();
    ASSERT_TRUE(messages.Errors.empty()) << messages.All();
    vtkImageData* out = field->GetOutput();
    EXPECT_NEAR(FieldValue(out, "TargetVolume"), static_cast<double>(inside), 1e-9);
    vtkDataArray* mask = out->GetPointData()->GetArray("TargetMask");
    ASSERT_NE(mask, nullptr) << "the 0/1 mask the field used";
    double sum = 0.0;
    for (vtkIdType v = 0; v < mask->GetNumberOfTuples(); ++v)
    {
      sum += mask->GetComponent(v, 0);
    }
    EXPECT_EQ(sum, static_cast<double>(inside));
    EXPECT_NE(out->GetPointData()->GetArray(invert ? "Negated" : "Density"), nullptr) << "passed through";

    vtkNew<vtkBubbleSeedSource> seed;
    seed->SetInputConnection(field->GetOutputPort());
    seed->Update();
    EXPECT_NEAR(seed->GetPlacedCenter()[0], 15.0, 1.01);
    vtkDataArray* seedVolume = seed->GetOutput()->GetCellData()->GetArray("TargetVolume");
    ASSERT_NE(seedVolume, nullptr);
    EXPECT_NEAR(seedVolume->GetComponent(0, 0), static_cast<double>(inside), 1e-9);
  }
}

namespace
{
/// A ball target volume that publishes two time steps (a 3D target that
/// changes in time without Target Motion's pose: a series).
class TemporalBallSource : public vtkImageAlgorithm
{
public:
  static TemporalBallSource* New();
  vtkTypeMacro(TemporalBallSource, vtkImageAlgorithm);

protected:
  TemporalBallSource() { this->SetNumberOfInputPorts(0); }
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector* out) override
  {
    vtkInformation* info = out->GetInformationObject(0);
    const int whole[6] = { 0, 23, 0, 23, 0, 23 };
    info->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole, 6);
    const double times[2] = { 0.0, 10.0 };
    info->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), times, 2);
    const double range[2] = { 0.0, 10.0 };
    info->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
    vtkDataObject::SetPointDataActiveScalarInfo(info, VTK_UNSIGNED_CHAR, 1);
    return 1;
  }
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector* out) override
  {
    vtkImageData* image = vtkImageData::GetData(out, 0);
    auto ball = Volume(24, 1.0, [](double x, double y, double z) {
      return std::hypot(x - 12.0, y - 12.0, z - 12.0) < 8.0;
    });
    image->ShallowCopy(ball);
    return 1;
  }
};
vtkStandardNewMacro(TemporalBallSource);
} // namespace

// A 3D target series is followed with the Region model only
// (TestMorphTarget3D.cxx); with another ForceModel it is refused with a
// message naming what works rather than read as if it were static.
TEST(BubbleFlow3D, ATemporalThreeDFieldIsRefused)
{
  vtkNew<TemporalBallSource> source;
  vtkNew<vtkImageToDriverField> field;
  field->SetInputConnection(source->GetOutputPort());
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetInputConnection(source->GetOutputPort());
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(0, seed->GetOutputPort());
  flow->SetInputConnection(1, field->GetOutputPort());
  flow->SetForceModel(vtkBubbleFlowFilter::GRADIENT);
  MessageCatcher messages(flow);
  flow->UpdateTimeStep(1.0);
  EXPECT_TRUE(messages.ErrorContains("3D DriverField input changes in time")) << messages.All();
  EXPECT_TRUE(messages.ErrorContains("set ForceModel to Region")) << messages.All();
  EXPECT_TRUE(messages.ErrorContains("What works in 3D")) << messages.All();
  EXPECT_EQ(flow->GetOutput()->GetNumberOfPoints(), 0);
}
