/**
 * @file TestMovingTarget3D.cxx
 * @brief 3D targets that move (issue 20 section 3) through the user's chain:
 * a target volume -> Target Motion -> Image To Driver Field -> Bubble Flow,
 * with Bubble Seed (Dimension 3) on the still volume. The bubble takes a
 * jack, then follows it translating at 1 voxel per time unit while it turns
 * at 0.02 rad per time unit about a tilted axis (IoU >= 0.95 with the moving
 * mask from a second Target Motion, volume exact); Target Motion moves a
 * volume as the pose says; bad axes and 3D inputs that cannot be followed
 * are refused with messages.
 */
#include "PipelineTestUtilities.h"

#include "vtkBubbleFlowFilter.h"
#include "vtkBubbleSeedSource.h"
#include "vtkBubbleShapeMetrics.h"
#include "vtkFoamSeedSource.h"
#include "vtkImageToDriverField.h"
#include "vtkTargetMotion.h"

#include "vtkAbstractArray.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkTable.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVariant.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

using bubbleflow_test::MessageCatcher;

namespace
{
vtkSmartPointer<vtkImageData> Volume(int nx, int ny, int nz, const std::function<bool(double, double, double)>& inside)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(nx, ny, nz);
  vtkNew<vtkUnsignedCharArray> mask;
  mask->SetName("TargetMask");
  mask->SetNumberOfTuples(vtkIdType(nx) * ny * nz);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        mask->SetValue((vtkIdType(k) * ny + j) * nx + i, inside(i, j, k) ? 1 : 0);
  image->GetPointData()->SetScalars(mask);
  return image;
}

/// The jack of scripts/make-targets-3d (three orthogonal square bars) about
/// c, arms of half-length L and half-width w, in a 56 x 44 x 44 volume.
vtkSmartPointer<vtkImageData> Jack(double cx, double cy, double cz, double L, double w, int nx = 56, int nyz = 44)
{
  return Volume(nx, nyz, nyz, [=](double x, double y, double z) {
    double a[3] = { std::abs(x - cx), std::abs(y - cy), std::abs(z - cz) };
    std::sort(a, a + 3);
    return a[1] < w && a[2] < L;
  });
}

double Column(vtkTable* t, const char* name)
{
  vtkAbstractArray* a = t->GetColumnByName(name);
  return a ? a->GetVariantValue(0).ToDouble() : std::nan("");
}

/// Keyframes: still until `start`, then `duration` time units of motion.
void SetMotion(vtkTargetMotion* m, double start, double duration, const double speed[3], double rate,
  const double axis[3])
{
  m->SetNumberOfKeyframeTimes(2);
  m->SetKeyframeTime(0, start);
  m->SetKeyframeTime(1, start + duration);
  m->SetNumberOfKeyframeOffsets(2);
  m->SetKeyframeOffset(0, 0, 0, 0);
  m->SetKeyframeOffset(1, speed[0] * duration, speed[1] * duration, speed[2] * duration);
  m->SetNumberOfKeyframeAngles(2);
  m->SetKeyframeAngle(0, 0);
  m->SetKeyframeAngle(1, rate * duration * 180.0 / M_PI);
  m->SetRotationAxis(axis[0], axis[1], axis[2]);
}

int Inside(vtkImageData* image)
{
  vtkDataArray* mask = image->GetPointData()->GetArray("TargetMask");
  int n = 0;
  for (vtkIdType i = 0; mask && i < mask->GetNumberOfTuples(); ++i)
    n += mask->GetComponent(i, 0) > 0.5;
  return n;
}
} // namespace

// Target Motion on a volume: a translation by whole voxels moves the mask
// exactly; a half turn about x maps the (symmetric) jack onto itself; the
// track and the volume's own size are in field data.
TEST(MovingTarget3D, TargetMotionMovesAVolume)
{
  auto jack = Jack(20.0, 21.0, 21.0, 12.0, 3.5);
  vtkNew<vtkTargetMotion> motion;
  motion->SetInputData(jack);
  const double speed[3] = { 1.0, 0.5, -1.0 }, x[3] = { 1, 0, 0 };
  SetMotion(motion, 0.0, 8.0, speed, M_PI / 8.0, x); // a half turn over 8
  MessageCatcher messages(motion);
  motion->UpdateTimeStep(8.0);
  ASSERT_TRUE(messages.Errors.empty()) << messages.All();
  vtkImageData* out = motion->GetOutput();
  vtkDataArray* moved = out->GetPointData()->GetArray("TargetMask");
  vtkDataArray* still = jack->GetPointData()->GetArray("TargetMask");
  ASSERT_NE(moved, nullptr);
  int mismatched = 0;
  for (int k = 0; k < 44; ++k)
    for (int j = 0; j < 44; ++j)
      for (int i = 0; i < 56; ++i)
      {
        // (i, j, k) comes from (i - 8, j - 4, k + 8), the jack turned onto itself
        const int si = i - 8, sj = j - 4, sk = k + 8;
        const bool in = si >= 0 && sj >= 0 && sk < 44 &&
          still->GetComponent((vtkIdType(sk) * 44 + sj) * 56 + si, 0) > 0.5;
        mismatched += (moved->GetComponent((vtkIdType(k) * 44 + j) * 56 + i, 0) > 0.5) != in;
      }
  EXPECT_EQ(mismatched, 0) << "voxels differing from the translated jack";
  vtkDataArray* pose = out->GetFieldData()->GetArray("TargetMotion3DPose");
  ASSERT_NE(pose, nullptr);
  EXPECT_DOUBLE_EQ(pose->GetComponent(0, 2), -8.0);
  EXPECT_NEAR(pose->GetComponent(0, 3), M_PI, 1e-12);

  // Halfway: a quarter turn about x, the same number of voxels within 1 %.
  motion->UpdateTimeStep(4.0);
  EXPECT_NEAR(Inside(motion->GetOutput()), Inside(jack), 0.01 * Inside(jack));
}

// The goal: the jack taken, then translating at 1 voxel per time unit and
// turning at 0.02 rad per time unit about a tilted axis; the bubble keeps
// IoU >= 0.95 with the moving mask during and after the motion (Hausdorff
// <= 2 voxels), and its volume exactly. Arms 12 voxels wide: at 8 (a 48^3
// jack) the IoU while turning is 0.94-0.96 with Hausdorff <= 0.83 voxels,
// the voxel centres of a turned mask no longer lying half a voxel from its
// faces (translation alone keeps 0.9955 there); docs/moving-targets.md.
TEST(MovingTarget3D, ABubbleFollowsAMovingJack)
{
  auto jack = Jack(28.0, 31.5, 31.5, 21.0, 6.0, 76, 64);
  const double capture = 30.0, duration = 8.0;
  const double speed[3] = { 1.0, 0.0, 0.0 }, axis[3] = { 1.0, 1.0, 1.0 };
  vtkNew<vtkTargetMotion> motion;
  motion->SetInputData(jack);
  SetMotion(motion, capture, duration, speed, 0.02, axis);
  vtkNew<vtkImageToDriverField> field;
  field->SetInputConnection(motion->GetOutputPort());
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetDimension(3);
  seed->SetInputData(jack);
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(0, seed->GetOutputPort());
  flow->SetInputConnection(1, field->GetOutputPort());
  vtkNew<vtkTargetMotion> mask; // the moving mask to compare with
  mask->SetInputData(jack);
  SetMotion(mask, capture, duration, speed, 0.02, axis);
  vtkNew<vtkBubbleShapeMetrics> metrics;
  metrics->SetInputConnection(0, flow->GetOutputPort());
  metrics->SetInputConnection(1, mask->GetOutputPort());
  MessageCatcher flowMessages(flow);
  field->UpdateTimeStep(0.0);
  const double stillVolume = field->GetOutput()->GetFieldData()->GetArray("TargetVolume")->GetComponent(0, 0);
  double worst = 1.0;
  for (double t : { capture, capture + 2.0, capture + 4.0, capture + 6.0, capture + duration, capture + duration + 2.0, capture + duration + 6.0, capture + duration + 12.0 })
  {
    metrics->UpdateTimeStep(t);
    ASSERT_TRUE(flowMessages.Errors.empty()) << flowMessages.All();
    vtkTable* row = metrics->GetOutput();
    const double iou = Column(row, "IoU");
    std::printf("moving jack t = %g: IoU %.4f, Hausdorff %.3f voxels, bubble vs moved-mask voxel volume %.2e\n", t, iou,
      Column(row, "HausdorffDistance"), Column(row, "VolumeError"));
    worst = std::min(worst, iou);
    vtkPolyData* bubble = flow->GetOutput();
    const double volume = bubble->GetFieldData()->GetArray("Volume")->GetComponent(0, 0);
    const double target = bubble->GetFieldData()->GetArray("TargetVolume")->GetComponent(0, 0);
    EXPECT_LE(Column(row, "HausdorffDistance"), 2.0) << "t = " << t;
    EXPECT_NEAR(volume / target, 1.0, 1e-9) << "t = " << t << ": the bubble's volume is exact";
    EXPECT_NEAR(target, stillVolume, 1e-9 * stillVolume) << "a rigid motion keeps the target's volume";
  }
  EXPECT_GE(worst, 0.95) << "IoU with the moving jack";

  // Without the feed-forward the bubble lags behind the moving target.
  flow->SetTargetVelocityFeedForward(0);
  metrics->UpdateTimeStep(capture + duration);
  const double without = Column(metrics->GetOutput(), "IoU");
  std::printf("moving jack without feed-forward at t = %g: IoU %.4f\n", capture + duration, without);
  EXPECT_LT(without, worst) << "the feed-forward keeps the bubble on the target";
}

// Bad axes: zero length or NaN (any input), off z for an image; an error
// naming RotationAxis, no output.
TEST(MovingTarget3D, BadRotationAxesAreRefused)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto jack = Jack(20.0, 21.0, 21.0, 12.0, 3.5);
  auto disk = bubbleflow_test::DiskMask(48, 24, 24, 10);
  struct Case
  {
    vtkImageData* Input;
    double Axis[3];
    const char* Expected;
  };
  const Case cases[] = {
    { jack, { 0, 0, 0 }, "RotationAxis (0, 0, 0) must be a finite vector of nonzero length" },
    { jack, { nan, 0, 1 }, "must be a finite vector of nonzero length" },
    { disk, { 0, 0, 0 }, "must be a finite vector of nonzero length" },
    { disk, { 1, 0, 0 }, "is not along z" },
  };
  for (const Case& c : cases)
  {
    vtkNew<vtkTargetMotion> motion;
    motion->SetInputData(c.Input);
    const double speed[3] = { 1, 0, 0 };
    SetMotion(motion, 0.0, 4.0, speed, 0.1, c.Axis);
    MessageCatcher messages(motion);
    motion->UpdateTimeStep(2.0);
    EXPECT_TRUE(messages.ErrorContains(c.Expected)) << c.Expected << ": " << messages.All();
    EXPECT_EQ(motion->GetOutput()->GetNumberOfPoints(), 0);
  }
  // About -z an image turns clockwise: the same as +z with the angle negated.
  vtkNew<vtkTargetMotion> down, up;
  for (vtkTargetMotion* m : { down.Get(), up.Get() })
  {
    m->SetInputData(bubbleflow_test::DiskMask(48, 20, 24, 6));
    m->SetCenterMode(vtkTargetMotion::CUSTOM_CENTER);
    m->SetCenter(24, 24, 0);
  }
  const double zero[3] = { 0, 0, 0 }, minusZ[3] = { 0, 0, -1 }, plusZ[3] = { 0, 0, 1 };
  SetMotion(down, 0.0, 1.0, zero, M_PI / 2, minusZ);
  SetMotion(up, 0.0, 1.0, zero, -M_PI / 2, plusZ);
  down->UpdateTimeStep(1.0);
  up->UpdateTimeStep(1.0);
  vtkDataArray* a = down->GetOutput()->GetPointData()->GetArray("TargetMask");
  vtkDataArray* b = up->GetOutput()->GetPointData()->GetArray("TargetMask");
  ASSERT_TRUE(a && b);
  int differ = 0;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
    differ += a->GetComponent(i, 0) != b->GetComponent(i, 0);
  EXPECT_EQ(differ, 0);
}

// What Bubble Flow cannot follow in 3D is refused naming what works: a
// scaled moving volume.
TEST(MovingTarget3D, AScaledMovingVolumeIsRefused)
{
  auto jack = Jack(20.0, 21.0, 21.0, 12.0, 3.5);
  vtkNew<vtkTargetMotion> motion;
  motion->SetInputData(jack);
  motion->SetNumberOfKeyframeTimes(2);
  motion->SetKeyframeTime(0, 0.0);
  motion->SetKeyframeTime(1, 4.0);
  motion->SetNumberOfKeyframeScales(2);
  motion->SetKeyframeScale(0, 1.0);
  motion->SetKeyframeScale(1, 1.2);
  vtkNew<vtkImageToDriverField> field;
  field->SetInputConnection(motion->GetOutputPort());
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetDimension(3);
  seed->SetInputData(jack);
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(0, seed->GetOutputPort());
  flow->SetInputConnection(1, field->GetOutputPort());
  MessageCatcher messages(flow);
  flow->UpdateTimeStep(1.0);
  EXPECT_TRUE(messages.ErrorContains("KeyframeScales other than 1")) << messages.All();
  EXPECT_TRUE(messages.ErrorContains("What works in 3D")) << messages.All();
  EXPECT_EQ(flow->GetOutput()->GetNumberOfPoints(), 0);
}

// A 3D foam does not follow a moving 3D target yet: refused naming what works.
TEST(MovingTarget3D, AFoamOnAMovingVolumeIsRefused)
{
  auto jack = Jack(20.0, 21.0, 21.0, 12.0, 3.5);
  vtkNew<vtkTargetMotion> motion;
  motion->SetInputData(jack);
  const double speed[3] = { 1, 0, 0 }, z[3] = { 0, 0, 1 };
  SetMotion(motion, 0.0, 4.0, speed, 0.0, z);
  vtkNew<vtkImageToDriverField> field;
  field->SetInputConnection(motion->GetOutputPort());
  vtkNew<vtkFoamSeedSource> seed;
  seed->SetInputConnection(field->GetOutputPort());
  seed->SetNumberOfBubbles(3);
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(0, seed->GetOutputPort());
  flow->SetInputConnection(1, field->GetOutputPort());
  MessageCatcher messages(flow);
  flow->UpdateTimeStep(1.0);
  EXPECT_TRUE(messages.ErrorContains("3D foams do not follow a moving 3D target yet")) << messages.All();
  EXPECT_TRUE(messages.ErrorContains("What works in 3D")) << messages.All();
  EXPECT_EQ(flow->GetOutput()->GetNumberOfPoints(), 0);
}
