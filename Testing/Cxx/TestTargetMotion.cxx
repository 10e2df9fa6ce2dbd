// vtkTargetMotion: a keyframed rigid motion with uniform scale of a target
// image: time published, pose from the requested time, arrays, area, pose
// metadata, clipping, bad keyframes.
#include "vtkTargetMotion.h"

#include "PipelineTestUtilities.h"
#include "vtkBubbleSeedSource.h"
#include "vtkImageToDriverField.h"

#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTrivialProducer.h"
#include "vtkUnsignedCharArray.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace
{
constexpr double Pi = 3.14159265358979323846;
using bubbleflow_test::MessageCatcher;

/// n x n image of an axis-aligned ellipse (semi-axes a, b about (cx, cy)):
/// TargetMask (uchar), Intensity (float, 0 inside), TargetArea.
vtkSmartPointer<vtkImageData> Ellipse(int n, double cx, double cy, double a, double b)
{
  return bubbleflow_test::TargetImage(n, [=](double i, double j) {
    const double u = (i - cx) / a, v = (j - cy) / b;
    return u * u + v * v <= 1.0;
  });
}

struct Moments
{
  double Count = 0, Cx = 0, Cy = 0, Angle = 0;
};

/// Pixel count, centroid and principal axis angle of a mask array.
Moments MaskMoments(vtkImageData* img)
{
  int dims[3];
  img->GetDimensions(dims);
  vtkDataArray* m = img->GetPointData()->GetArray("TargetMask");
  Moments r;
  double sxx = 0, syy = 0, sxy = 0;
  for (int pass = 0; pass < 2; ++pass)
  {
    for (int j = 0; j < dims[1]; ++j)
    {
      for (int i = 0; i < dims[0]; ++i)
      {
        if (m->GetComponent(static_cast<vtkIdType>(j) * dims[0] + i, 0) <= 0.5)
        {
          continue;
        }
        if (pass == 0)
        {
          r.Count += 1;
          r.Cx += i;
          r.Cy += j;
        }
        else
        {
          sxx += (i - r.Cx) * (i - r.Cx);
          syy += (j - r.Cy) * (j - r.Cy);
          sxy += (i - r.Cx) * (j - r.Cy);
        }
      }
    }
    if (pass == 0 && r.Count > 0)
    {
      r.Cx /= r.Count;
      r.Cy /= r.Count;
    }
  }
  r.Angle = 0.5 * std::atan2(2 * sxy, sxx - syy);
  return r;
}

struct Motion
{
  vtkNew<vtkTrivialProducer> Image;
  vtkNew<vtkTargetMotion> Filter;
  explicit Motion(vtkImageData* still)
  {
    this->Image->SetOutput(still);
    this->Filter->SetInputConnection(this->Image->GetOutputPort());
  }
  void Times(const std::vector<double>& t)
  {
    this->Filter->SetNumberOfKeyframeTimes(static_cast<int>(t.size()));
    for (std::size_t k = 0; k < t.size(); ++k)
    {
      this->Filter->SetKeyframeTime(static_cast<int>(k), t[k]);
    }
  }
  void Offsets(const std::vector<std::array<double, 2>>& o)
  {
    this->Filter->SetNumberOfKeyframeOffsets(static_cast<int>(o.size()));
    for (std::size_t k = 0; k < o.size(); ++k)
    {
      this->Filter->SetKeyframeOffset(static_cast<int>(k), o[k][0], o[k][1], 0.0);
    }
  }
  void Angles(const std::vector<double>& a)
  {
    this->Filter->SetNumberOfKeyframeAngles(static_cast<int>(a.size()));
    for (std::size_t k = 0; k < a.size(); ++k)
    {
      this->Filter->SetKeyframeAngle(static_cast<int>(k), a[k]);
    }
  }
  void Scales(const std::vector<double>& s)
  {
    this->Filter->SetNumberOfKeyframeScales(static_cast<int>(s.size()));
    for (std::size_t k = 0; k < s.size(); ++k)
    {
      this->Filter->SetKeyframeScale(static_cast<int>(k), s[k]);
    }
  }
  vtkImageData* At(double t)
  {
    this->Filter->UpdateTimeStep(t);
    return this->Filter->GetOutput();
  }
  double Field(const char* name, int component = 0)
  {
    vtkDataArray* a = this->Filter->GetOutput()->GetFieldData()->GetArray(name);
    return a ? a->GetComponent(0, component) : std::nan("");
  }
};
} // namespace

// A continuous pose: TIME_RANGE over the keyframes and no TIME_STEPS; no
// keyframes: no time at all.
TEST(TargetMotion, PublishesATimeRangeAndNoTimeSteps)
{
  Motion m(Ellipse(64, 32, 32, 10, 5));
  m.Filter->UpdateInformation();
  vtkInformation* info = m.Filter->GetOutputInformation(0);
  EXPECT_FALSE(info->Has(vtkStreamingDemandDrivenPipeline::TIME_RANGE()));
  EXPECT_FALSE(info->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()));
  m.Times({ 2, 5, 12 });
  m.Filter->UpdateInformation();
  ASSERT_TRUE(info->Has(vtkStreamingDemandDrivenPipeline::TIME_RANGE()));
  EXPECT_EQ(info->Get(vtkStreamingDemandDrivenPipeline::TIME_RANGE())[0], 2.0);
  EXPECT_EQ(info->Get(vtkStreamingDemandDrivenPipeline::TIME_RANGE())[1], 12.0);
  EXPECT_FALSE(info->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()));
  vtkImageData* out = m.At(7.25);
  EXPECT_EQ(out->GetInformation()->Get(vtkDataObject::DATA_TIME_STEP()), 7.25);
}

// Translation: the mask's centroid moves by the interpolated offset (within
// 0.05 px); the arrays and the lattice are the input's; the pose is stamped.
TEST(TargetMotion, TranslatesAlongItsKeyframes)
{
  Motion m(Ellipse(128, 40, 60, 12, 8));
  m.Times({ 0, 10 });
  m.Offsets({ { 0, 0 }, { 30, -10 } });
  const Moments still = MaskMoments(m.At(0));
  vtkImageData* out = m.At(2.5);
  const Moments moved = MaskMoments(out);
  EXPECT_NEAR(moved.Cx - still.Cx, 7.5, 0.05);
  EXPECT_NEAR(moved.Cy - still.Cy, -2.5, 0.05);
  int dims[3];
  out->GetDimensions(dims);
  EXPECT_EQ(dims[0], 128);
  EXPECT_EQ(dims[1], 128);
  EXPECT_NE(vtkUnsignedCharArray::SafeDownCast(out->GetPointData()->GetScalars()), nullptr);
  EXPECT_STREQ(out->GetPointData()->GetScalars()->GetName(), "TargetMask");
  ASSERT_NE(out->GetPointData()->GetArray("Intensity"), nullptr);
  EXPECT_EQ(m.Field("TargetMotionTime"), 2.5);
  EXPECT_NEAR(m.Field("TargetMotionPose", 0), 7.5, 1e-12);
  EXPECT_NEAR(m.Field("TargetMotionPose", 1), -2.5, 1e-12);
  EXPECT_NEAR(m.Field("TargetMotionVelocity", 0), 3.0, 1e-12);
  EXPECT_NEAR(m.Field("TargetMotionVelocity", 1), -1.0, 1e-12);
  EXPECT_NEAR(m.Field("TargetArea"), still.Count, 1e-9); // no scale: the input's area
  // the pose holds before the first and after the last keyframe
  EXPECT_NEAR(MaskMoments(m.At(-4)).Cx, still.Cx, 1e-9);
  EXPECT_NEAR(MaskMoments(m.At(99)).Cx - still.Cx, 30.0, 0.05);
  EXPECT_EQ(m.Field("TargetMotionVelocity", 0), 0.0);
}

// Rotation about the target's centroid (the default centre) turns the
// principal axis by the angle; a scale multiplies TargetArea by s^2 exactly
// and the mask's pixel count within 1 %.
TEST(TargetMotion, RotatesAndScalesAboutTheCentroid)
{
  Motion m(Ellipse(128, 64, 64, 30, 12));
  m.Times({ 0, 10 });
  m.Angles({ 0, 60 });
  m.Scales({ 1, 1.5 });
  const Moments still = MaskMoments(m.At(0));
  const double a0 = m.Field("TargetArea");
  const Moments half = MaskMoments(m.At(5));
  EXPECT_NEAR(half.Angle * 180 / Pi, 30.0, 0.5);
  EXPECT_NEAR(half.Cx, still.Cx, 0.05);
  EXPECT_NEAR(half.Cy, still.Cy, 0.05);
  const double s = 1.25;
  EXPECT_NEAR(m.Field("TargetArea") / a0, s * s, 1e-12);
  EXPECT_NEAR(half.Count / (still.Count * s * s), 1.0, 0.01);
  EXPECT_NEAR(m.Field("TargetMotionVelocity", 2), (60.0 * Pi / 180) / 10, 1e-12);
  EXPECT_NEAR(m.Field("TargetMotionVelocity", 3), 0.05, 1e-12);
  EXPECT_NEAR(m.Field("TargetMotionCenter", 0), still.Cx, 1e-9);
  // a custom centre: rotating half a turn about a point 10 px to the right
  // moves the centroid 20 px to the right
  m.Filter->SetCenterMode(vtkTargetMotion::CUSTOM_CENTER);
  m.Filter->SetCenter(still.Cx + 10, still.Cy, 0);
  m.Angles({ 0, 180 });
  m.Scales({});
  const Moments turned = MaskMoments(m.At(10));
  EXPECT_NEAR(turned.Cx - still.Cx, 20.0, 0.05);
  EXPECT_NEAR(turned.Count, still.Count, 0.5);
}

// Smooth: the spline passes through every keyframe and eases in and out of
// the holds (zero rate at the first and last keyframe, no overshoot).
TEST(TargetMotion, SmoothPassesThroughTheKeyframes)
{
  Motion m(Ellipse(64, 20, 32, 6, 4));
  m.Times({ 0, 4, 10 });
  m.Offsets({ { 0, 0 }, { 10, 0 }, { 10, 0 } });
  m.Filter->SetInterpolation(vtkTargetMotion::SMOOTH);
  for (double t : { 0.0, 4.0, 10.0 })
  {
    m.At(t);
    EXPECT_NEAR(m.Field("TargetMotionPose", 0), t == 0 ? 0.0 : 10.0, 1e-12) << t;
  }
  double previous = -1;
  for (double t = 0; t <= 10; t += 0.25)
  {
    m.At(t);
    const double x = m.Field("TargetMotionPose", 0);
    EXPECT_GE(x, previous - 1e-12) << t; // monotone
    EXPECT_LE(x, 10.0 + 1e-12) << t;     // no overshoot past the hold
    previous = x;
  }
  m.At(1e-9);
  EXPECT_NEAR(m.Field("TargetMotionVelocity", 0), 0.0, 1e-6);
}

// A target moved out of the image is clipped, with a warning.
TEST(TargetMotion, ClippingWarns)
{
  Motion m(Ellipse(64, 32, 32, 10, 6));
  m.Times({ 0, 1 });
  m.Offsets({ { 0, 0 }, { 30, 0 } });
  MessageCatcher messages(m.Filter);
  m.At(0.5);
  EXPECT_TRUE(messages.Warnings.empty());
  vtkImageData* out = m.At(1.0);
  ASSERT_FALSE(messages.Warnings.empty());
  EXPECT_NE(messages.Warnings.back().find("clipped"), std::string::npos) << messages.Warnings.back();
  EXPECT_GT(MaskMoments(out).Count, 0.0);
}

// Bad keyframes: an error naming the property, the request fails, no output.
TEST(TargetMotion, BadKeyframesAreRefused)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case
  {
    const char* Name;
    std::vector<double> Times;
    std::vector<std::array<double, 2>> Offsets;
    std::vector<double> Angles, Scales;
    const char* Expected;
  };
  const std::vector<Case> cases = {
    { "non-monotonic times", { 0, 5, 3 }, {}, {}, {}, "increase strictly" },
    { "repeated time", { 0, 5, 5 }, {}, {}, {}, "increase strictly" },
    { "offsets of another length", { 0, 5 }, { { 0, 0 } }, {}, {}, "KeyframeOffsets has 1" },
    { "angles of another length", { 0, 5 }, {}, { 0, 1, 2 }, {}, "KeyframeAngles has 3" },
    { "scales of another length", { 0, 5 }, {}, {}, { 1 }, "KeyframeScales has 1" },
    { "NaN time", { 0, nan }, {}, {}, {}, "KeyframeTimes[1]" },
    { "NaN offset", { 0, 5 }, { { 0, 0 }, { nan, 1 } }, {}, {}, "KeyframeOffsets[1]" },
    { "NaN angle", { 0, 5 }, {}, { nan, 0 }, {}, "KeyframeAngles[0]" },
    { "infinite scale", { 0, 5 }, {}, {}, { 1, std::numeric_limits<double>::infinity() }, "KeyframeScales[1]" },
    { "zero scale", { 0, 5 }, {}, {}, { 1, 0 }, "positive" },
  };
  for (const Case& c : cases)
  {
    Motion m(Ellipse(32, 16, 16, 5, 3));
    m.Times(c.Times);
    m.Offsets(c.Offsets);
    m.Angles(c.Angles);
    m.Scales(c.Scales);
    MessageCatcher messages(m.Filter);
    vtkImageData* out = m.At(1.0);
    EXPECT_TRUE(messages.ErrorContains(c.Expected)) << c.Name << ": " << messages.All();
    EXPECT_EQ(out->GetNumberOfPoints(), 0) << c.Name;
  }
  // a NaN custom centre, and an input without a mask
  {
    Motion m(Ellipse(32, 16, 16, 5, 3));
    m.Times({ 0, 1 });
    m.Filter->SetCenterMode(vtkTargetMotion::CUSTOM_CENTER);
    m.Filter->SetCenter(nan, 0, 0);
    MessageCatcher messages(m.Filter);
    EXPECT_EQ(m.At(0.5)->GetNumberOfPoints(), 0);
    EXPECT_TRUE(messages.ErrorContains("Center")) << messages.All();
  }
  {
    auto img = Ellipse(32, 16, 16, 5, 3);
    img->GetPointData()->RemoveArray("TargetMask");
    Motion m(img);
    m.Times({ 0, 1 });
    MessageCatcher messages(m.Filter);
    EXPECT_EQ(m.At(0.5)->GetNumberOfPoints(), 0);
    EXPECT_TRUE(messages.ErrorContains("TargetMask")) << messages.All();
  }
  // an index beyond the list is an error, not a crash
  {
    vtkNew<vtkTargetMotion> f;
    MessageCatcher messages(f);
    f->SetKeyframeTime(3, 1.0);
    EXPECT_TRUE(messages.ErrorContains("beyond")) << messages.All();
  }
}

// Image To Driver Field passes the pose through; its TargetArea is the
// moved mask's.
TEST(TargetMotion, DriverFieldCarriesThePose)
{
  Motion m(Ellipse(96, 40, 48, 15, 9));
  m.Times({ 0, 4 });
  m.Offsets({ { 0, 0 }, { 8, 0 } });
  vtkNew<vtkImageToDriverField> field;
  field->SetInputConnection(m.Filter->GetOutputPort());
  field->UpdateTimeStep(2.0);
  vtkFieldData* fd = field->GetOutput()->GetFieldData();
  for (const char* name : { "TargetMotionTime", "TargetMotionPose", "TargetMotionVelocity",
         "TargetMotionCenter", "TargetMotionKeyframeTimes", "TargetMotionKeyframeOffsets",
         "TargetMotionKeyframeAngles", "TargetMotionKeyframeScales", "TargetMotionInterpolation" })
  {
    EXPECT_NE(fd->GetArray(name), nullptr) << name;
  }
  EXPECT_EQ(fd->GetArray("TargetMotionTime")->GetComponent(0, 0), 2.0);
  EXPECT_NEAR(fd->GetArray("TargetMotionPose")->GetComponent(0, 0), 4.0, 1e-12);
}

// Bubble Seed on a moving target is placed where the target starts (its
// first time), whatever time the target was last asked for.
TEST(TargetMotion, SeedIsPlacedAtTheFirstTime)
{
  Motion m(Ellipse(128, 40, 64, 14, 10));
  m.Times({ 0, 10 });
  m.Offsets({ { 0, 0 }, { 40, 0 } });
  m.At(10.0); // the motion's output now holds t = 10
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetInputConnection(m.Filter->GetOutputPort());
  seed->Update();
  double bounds[6];
  seed->GetOutput()->GetBounds(bounds);
  EXPECT_NEAR(0.5 * (bounds[0] + bounds[1]), 40.0, 0.5);
  seed->UpdateInformation();
  EXPECT_FALSE(seed->GetOutputInformation(0)->Has(vtkStreamingDemandDrivenPipeline::TIME_RANGE()));
}
