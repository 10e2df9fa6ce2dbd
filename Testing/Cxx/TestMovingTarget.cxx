// Bubble Flow on targets that change in time: Target Motion's rigid motion
// (tracking, feed-forward, lag without it), keyframed fields (Hold and
// Linear, each field read once), order independence and the time cache.
#include "vtkBubbleFlowFilter.h"
#include "vtkBubbleSeedSource.h"
#include "vtkImageToDriverField.h"
#include "vtkTargetMotion.h"

#include "PipelineTestUtilities.h"
#include "ShapeMetrics.h"

#include "vtkCallbackCommand.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkImageAlgorithm.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTrivialProducer.h"
#include "vtkUnsignedCharArray.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <vector>

namespace
{
constexpr double Pi = 3.14159265358979323846;
using bubbleflow::Vec2;
using bubbleflow_test::MessageCatcher;
using bubbleflow_test::TargetImage;

/// A five-pointed star (one tip up) of outer radius ro and inner ri about (cx, cy).
bool InStar(double x, double y, double cx, double cy, double ro, double ri)
{
  const double dx = x - cx, dy = y - cy;
  const double r = std::hypot(dx, dy);
  if (r < 1e-12)
  {
    return true;
  }
  // polar boundary of the star polygon: interpolate between tip and notch
  double a = std::atan2(dy, dx) - Pi / 2;
  const double sector = 2 * Pi / 5;
  a = std::fmod(std::fmod(a, sector) + sector, sector); // 0 at a tip
  const double u = std::min(a, sector - a) / (sector / 2); // 0 tip, 1 notch
  // the edge from tip (ro, 0) to notch (ri, sector/2), in the sector's frame
  const Vec2 tip{ ro, 0.0 };
  const Vec2 notch{ ri * std::cos(sector / 2), ri * std::sin(sector / 2) };
  const double phi = u * sector / 2;
  const Vec2 dir{ std::cos(phi), std::sin(phi) };
  const Vec2 e = notch - tip;
  // ray dir * s meets tip + e * v
  const double det = dir.x * (-e.y) - dir.y * (-e.x);
  const double s = (tip.x * (-e.y) - tip.y * (-e.x)) / det;
  return r <= s;
}

struct Loops
{
  std::vector<std::vector<Vec2>> L;
};

Loops LoopsOf(vtkPolyData* pd)
{
  Loops out;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < pd->GetNumberOfCells(); ++c)
  {
    pd->GetCellPoints(c, ids);
    std::vector<Vec2> loop;
    for (vtkIdType i = 0; i + 1 < ids->GetNumberOfIds(); ++i)
    {
      double p[3];
      pd->GetPoint(ids->GetId(i), p);
      loop.push_back({ p[0], p[1] });
    }
    out.L.push_back(loop);
  }
  return out;
}

Vec2 Centroid(const std::vector<Vec2>& x)
{
  double a = 0, cx = 0, cy = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
  {
    const Vec2 p = x[i], q = x[(i + 1) % x.size()];
    const double c = p.x * q.y - q.x * p.y;
    a += c;
    cx += (p.x + q.x) * c;
    cy += (p.y + q.y) * c;
  }
  return { cx / (3 * a), cy / (3 * a) };
}

/// Orientation of the principal axis of a polygon's area (radians, mod pi).
double PrincipalAngle(const std::vector<Vec2>& x)
{
  const Vec2 c = Centroid(x);
  double sxx = 0, syy = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
  {
    // second moments by triangle fan from the centroid (area weighted)
    const Vec2 p = x[i] - c, q = x[(i + 1) % x.size()] - c;
    const double w = p.x * q.y - q.x * p.y;
    sxx += w * (p.x * p.x + p.x * q.x + q.x * q.x);
    syy += w * (p.y * p.y + p.y * q.y + q.y * q.y);
    sxy += w * (2 * p.x * p.y + p.x * q.y + q.x * p.y + 2 * q.x * q.y);
  }
  sxy *= 0.5;
  return 0.5 * std::atan2(2 * sxy, sxx - syy);
}

/// The moving-target pipeline: image -> Target Motion -> field -> flow.
struct MovingPipeline
{
  vtkNew<vtkTrivialProducer> Image;
  vtkNew<vtkTargetMotion> Motion;
  vtkNew<vtkImageToDriverField> Field;
  vtkNew<vtkBubbleSeedSource> Seed;
  vtkNew<vtkBubbleFlowFilter> Flow;
  int FieldRuns = 0;
  vtkNew<vtkCallbackCommand> Counter;

  explicit MovingPipeline(vtkImageData* still)
  {
    this->Image->SetOutput(still);
    this->Motion->SetInputConnection(this->Image->GetOutputPort());
    this->Field->SetInputConnection(this->Motion->GetOutputPort());
    this->Seed->SetInputConnection(this->Field->GetOutputPort());
    this->Flow->SetInputConnection(0, this->Seed->GetOutputPort());
    this->Flow->SetInputConnection(1, this->Field->GetOutputPort());
    this->Counter->SetClientData(&this->FieldRuns);
    this->Counter->SetCallback([](vtkObject*, unsigned long, void* cd, void*) { ++*static_cast<int*>(cd); });
    this->Field->AddObserver(vtkCommand::EndEvent, this->Counter);
  }
  /// Keyframes: times, offsets (x, y), angles (degrees).
  void SetKeyframes(const std::vector<double>& t, const std::vector<Vec2>& o, const std::vector<double>& deg)
  {
    this->Motion->SetNumberOfKeyframeTimes(static_cast<int>(t.size()));
    this->Motion->SetNumberOfKeyframeOffsets(static_cast<int>(o.size()));
    this->Motion->SetNumberOfKeyframeAngles(static_cast<int>(deg.size()));
    for (std::size_t k = 0; k < t.size(); ++k)
    {
      this->Motion->SetKeyframeTime(static_cast<int>(k), t[k]);
    }
    for (std::size_t k = 0; k < o.size(); ++k)
    {
      this->Motion->SetKeyframeOffset(static_cast<int>(k), o[k].x, o[k].y, 0.0);
    }
    for (std::size_t k = 0; k < deg.size(); ++k)
    {
      this->Motion->SetKeyframeAngle(static_cast<int>(k), deg[k]);
    }
  }
  vtkPolyData* At(double t)
  {
    this->Flow->UpdateTimeStep(t);
    return this->Flow->GetOutput();
  }
  /// Target Motion's mask at time t (a copy).
  std::vector<std::uint8_t> MaskAt(double t, bubbleflow::Grid2D& grid)
  {
    vtkNew<vtkTargetMotion> m;
    m->SetInputConnection(this->Image->GetOutputPort());
    m->SetNumberOfKeyframeTimes(this->Motion->GetNumberOfKeyframeTimes());
    m->SetNumberOfKeyframeOffsets(this->Motion->GetNumberOfKeyframeOffsets());
    m->SetNumberOfKeyframeAngles(this->Motion->GetNumberOfKeyframeAngles());
    for (int k = 0; k < m->GetNumberOfKeyframeTimes(); ++k)
    {
      m->SetKeyframeTime(k, this->Motion->GetKeyframeTime(k));
      double o[3];
      this->Motion->GetKeyframeOffset(k, o);
      if (k < m->GetNumberOfKeyframeOffsets())
      {
        m->SetKeyframeOffset(k, o[0], o[1], o[2]);
      }
      if (k < m->GetNumberOfKeyframeAngles())
      {
        m->SetKeyframeAngle(k, this->Motion->GetKeyframeAngle(k));
      }
    }
    m->UpdateTimeStep(t);
    vtkImageData* img = m->GetOutput();
    int dims[3];
    img->GetDimensions(dims);
    grid.nx = dims[0];
    grid.ny = dims[1];
    vtkDataArray* a = img->GetPointData()->GetArray("TargetMask");
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(a->GetNumberOfTuples()));
    for (std::size_t i = 0; i < mask.size(); ++i)
    {
      mask[i] = a->GetComponent(static_cast<vtkIdType>(i), 0) > 0.5 ? 1 : 0;
    }
    return mask;
  }
};

std::vector<double> Flatten(vtkPolyData* pd)
{
  std::vector<double> v;
  for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i)
  {
    double x[3];
    pd->GetPoint(i, x);
    v.push_back(x[0]);
    v.push_back(x[1]);
    const double* u = pd->GetPointData()->GetArray("Velocity")->GetTuple3(i);
    v.push_back(u[0]);
    v.push_back(u[1]);
  }
  return v;
}
} // namespace

// A star translating at 2 px per time unit after a 25-unit capture: from 5
// time units into the motion on, IoU with the moving mask >= 0.97 and the
// area centroid within 0.5 px of the target's.
TEST(MovingTarget, TranslatingStarIsTracked)
{
  const double cx = 70, cy = 128;
  MovingPipeline p(TargetImage(256, [&](double x, double y) { return InStar(x, y, cx, cy, 50, 22); }));
  p.SetKeyframes({ 0, 25, 75 }, { { 0, 0 }, { 0, 0 }, { 100, 0 } }, {});
  double worstIoU = 1, worstGap = 0;
  Vec2 still;
  {
    bubbleflow::Grid2D g;
    const auto m = p.MaskAt(0, g);
    double sx = 0, sy = 0, n = 0;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        if (m[static_cast<std::size_t>(j) * g.nx + i])
        {
          sx += i;
          sy += j;
          n += 1;
        }
    still = { sx / n, sy / n };
  }
  for (double t = 30; t <= 75; t += 5)
  {
    vtkPolyData* out = p.At(t);
    ASSERT_EQ(out->GetNumberOfCells(), 1) << "t = " << t;
    const Loops loops = LoopsOf(out);
    bubbleflow::Grid2D g;
    const auto mask = p.MaskAt(t, g);
    const double iou = bubbleflow::ComputeShapeMetrics(g, mask.data(), loops.L).IoU;
    const Vec2 c = Centroid(loops.L[0]);
    const double offset = 2.0 * (t - 25);
    const double gap = std::hypot(c.x - (still.x + offset), c.y - still.y);
    std::cout << "t " << t << " IoU " << iou << " centroid gap " << gap << "\n";
    worstIoU = std::min(worstIoU, iou);
    worstGap = std::max(worstGap, gap);
  }
  EXPECT_GE(worstIoU, 0.97);
  EXPECT_LE(worstGap, 0.5);
  // rigid motion: the field was computed once (the seed and the flow share it)
  EXPECT_EQ(p.FieldRuns, 1);
}

namespace
{
/// Mean centroid lag (along x, behind the target) of a disk bubble on a disk
/// target translating at u px per time unit, over t in [t0, t1].
double MeanLag(double u, bool feedForward, bool usePose, int interpolation, double& spread, double dt)
{
  const double cx = 60, cy = 128, r = 30;
  MovingPipeline p(TargetImage(256, [&](double x, double y) { return std::hypot(x - cx, y - cy) <= r; }));
  // capture until 25, then move for 60 time units
  p.SetKeyframes({ 0, 25, 85 }, { { 0, 0 }, { 0, 0 }, { 60 * u, 0 } }, {});
  p.Flow->SetTargetVelocityFeedForward(feedForward);
  p.Flow->SetUseTargetMotionPose(usePose);
  p.Flow->SetTargetInterpolation(interpolation);
  p.Flow->SetTimeStep(dt);
  p.Flow->SetStepsPerFrame(static_cast<int>(std::lround(1.0 / dt)));
  double sum = 0, lo = 1e9, hi = -1e9;
  int n = 0;
  for (double t = 45; t <= 85; t += 2)
  {
    const Loops loops = LoopsOf(p.At(t));
    const Vec2 c = Centroid(loops.L[0]);
    const double lag = (cx + u * (t - 25)) - c.x;
    sum += lag;
    lo = std::min(lo, lag);
    hi = std::max(hi, lag);
    ++n;
  }
  spread = hi - lo;
  return sum / n;
}
} // namespace

// Without the feed-forward the bubble lags gamma u / V_f behind (METHOD.md
// section 5: 1 px at u = 1 with gamma = V_f = 4, the Region force's linear
// zone). Discrete time damps at (1 - exp(-gamma dt)) / dt instead of gamma
// (3.30 at dt = 0.1: 0.82 px); the sigmoid softens the drive by about 3 % at
// this lag. Measured 0.89, 0.99 and 1.05 px at dt = 0.1, 0.05, 0.025. Stated
// tolerances: within 15 % of gamma u / V_f at the default TimeStep, within
// 8 % at TimeStep 0.025, and within 12 % of the discrete-time value at both;
// twice the speed gives twice the lag within 10 %.
TEST(MovingTarget, LagWithoutFeedForwardIsGammaUOverVf)
{
  double spread = 0;
  const double gammaUOverVf = 4.0 * 1.0 / 4.0;
  const double lag = MeanLag(1.0, false, true, vtkBubbleFlowFilter::HOLD, spread, 0.1);
  const double fine = MeanLag(1.0, false, true, vtkBubbleFlowFilter::HOLD, spread, 0.025);
  const double twice = MeanLag(2.0, false, true, vtkBubbleFlowFilter::HOLD, spread, 0.1);
  std::cout << "lag without feed-forward: " << lag << " px (dt 0.1), " << fine << " px (dt 0.025), "
            << twice << " px at u = 2\n";
  EXPECT_NEAR(lag, gammaUOverVf, 0.15 * gammaUOverVf);
  EXPECT_NEAR(fine, gammaUOverVf, 0.08 * gammaUOverVf);
  for (double dt : { 0.1, 0.025 })
  {
    const double discrete = (1.0 - std::exp(-4.0 * dt)) / dt * 1.0 / 4.0;
    EXPECT_NEAR(dt == 0.1 ? lag : fine, discrete, 0.12 * discrete) << "dt " << dt;
  }
  EXPECT_NEAR(twice / lag, 2.0, 0.2);
  EXPECT_LT(spread, 0.05); // a steady lag, not a drift
}

// With the feed-forward the lag is gone: exactly for Target Motion's pose,
// and measured from the field's time derivative when the same motion is
// read as a sampled field blended Linearly. A sampled field held per frame
// has no velocity: its staircase adds half a frame of motion.
TEST(MovingTarget, FeedForwardRemovesTheLag)
{
  double spread = 0;
  const double exact = MeanLag(1.0, true, true, vtkBubbleFlowFilter::HOLD, spread, 0.1);
  const double measured = MeanLag(1.0, true, false, vtkBubbleFlowFilter::LINEAR, spread, 0.1);
  const double held = MeanLag(1.0, true, false, vtkBubbleFlowFilter::HOLD, spread, 0.1);
  const double linearNoFF = MeanLag(1.0, false, false, vtkBubbleFlowFilter::LINEAR, spread, 0.1);
  std::cout << "lag with feed-forward: exact " << exact << " px, measured (Linear) " << measured
            << " px; held per frame " << held << " px; Linear without feed-forward " << linearNoFF
            << " px\n";
  EXPECT_LT(std::abs(exact), 0.05);
  EXPECT_LT(std::abs(measured), 0.1);
  EXPECT_NEAR(linearNoFF, MeanLag(1.0, false, true, vtkBubbleFlowFilter::HOLD, spread, 0.1), 0.05);
  EXPECT_GT(held, 1.2); // 0.89 + 0.5 frame of motion, within tolerance
}

// An ellipse turning at 0.05 rad per time unit: the bubble turns with it
// (IoU >= 0.97 with the rotated mask, principal axis within 1 degree).
TEST(MovingTarget, RotatingEllipseIsTracked)
{
  const double c = 128;
  MovingPipeline p(TargetImage(256, [&](double x, double y) {
    const double u = (x - c) / 45, v = (y - c) / 22;
    return u * u + v * v <= 1;
  }));
  const double omega = 0.05;
  p.SetKeyframes({ 0, 25, 85 }, {}, { 0, 0, omega * 60 * 180 / Pi });
  double worstIoU = 1, worstAngle = 0;
  for (double t = 30; t <= 85; t += 5)
  {
    const Loops loops = LoopsOf(p.At(t));
    bubbleflow::Grid2D g;
    const auto mask = p.MaskAt(t, g);
    const double iou = bubbleflow::ComputeShapeMetrics(g, mask.data(), loops.L).IoU;
    double d = PrincipalAngle(loops.L[0]) - omega * (t - 25);
    d = std::remainder(d, Pi);
    std::cout << "t " << t << " IoU " << iou << " axis error " << d * 180 / Pi << " deg\n";
    worstIoU = std::min(worstIoU, iou);
    worstAngle = std::max(worstAngle, std::abs(d) * 180 / Pi);
  }
  EXPECT_GE(worstIoU, 0.97);
  EXPECT_LE(worstAngle, 1.0);
}

// The same rotation without the feed-forward: the bubble trails the target
// by a steady angle (2.7 degrees measured) and loses the shape goal.
TEST(MovingTarget, RotationWithoutFeedForwardLags)
{
  const double c = 128;
  MovingPipeline p(TargetImage(256, [&](double x, double y) {
    const double u = (x - c) / 45, v = (y - c) / 22;
    return u * u + v * v <= 1;
  }));
  const double omega = 0.05;
  p.SetKeyframes({ 0, 25, 85 }, {}, { 0, 0, omega * 60 * 180 / Pi });
  p.Flow->SetTargetVelocityFeedForward(false);
  for (double t = 45; t <= 85; t += 20)
  {
    const Loops loops = LoopsOf(p.At(t));
    bubbleflow::Grid2D g;
    const auto mask = p.MaskAt(t, g);
    const double iou = bubbleflow::ComputeShapeMetrics(g, mask.data(), loops.L).IoU;
    const double d = std::remainder(PrincipalAngle(loops.L[0]) - omega * (t - 25), Pi) * 180 / Pi;
    std::cout << "without feed-forward t " << t << " IoU " << iou << " axis error " << d << " deg\n";
    EXPECT_LT(d, -1.5); // behind the target
    EXPECT_LT(iou, 0.97);
  }
}

namespace
{
/// A temporal source of disk targets: keyframe k (at Times[k], published as
/// TIME_STEPS) is a disk of radius Radii[k] about (Cx, Cy). It records the
/// times it was asked for and can fail at one time.
class KeyframeDisks : public vtkImageAlgorithm
{
public:
  static KeyframeDisks* New();
  vtkTypeMacro(KeyframeDisks, vtkImageAlgorithm);
  std::vector<double> Times{ 0.0, 10.0 };
  std::vector<double> Radii{ 20.0, 35.0 };
  double Cx = 128, Cy = 128;
  int Size = 256;
  double FailAt = -1e300; ///< RequestData fails for this time
  bool BrokenPose = false; ///< carry a Target Motion pose without its other arrays
  std::vector<double> Requested;

protected:
  KeyframeDisks() { this->SetNumberOfInputPorts(0); }
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector* out) override
  {
    vtkInformation* info = out->GetInformationObject(0);
    int extent[6] = { 0, this->Size - 1, 0, this->Size - 1, 0, 0 };
    info->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
    info->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), this->Times.data(),
      static_cast<int>(this->Times.size()));
    double range[2] = { this->Times.front(), this->Times.back() };
    info->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
    return 1;
  }
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector* out) override
  {
    vtkInformation* info = out->GetInformationObject(0);
    double t = this->Times.front();
    if (info->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
    {
      t = info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
    }
    this->Requested.push_back(t);
    if (t == this->FailAt)
    {
      vtkErrorMacro(<< "no target at t = " << t);
      return 0;
    }
    std::size_t k = 0;
    while (k + 1 < this->Times.size() && this->Times[k + 1] <= t)
    {
      ++k;
    }
    const double r = this->Radii[k];
    vtkSmartPointer<vtkImageData> img =
      TargetImage(this->Size, [&](double x, double y) { return std::hypot(x - this->Cx, y - this->Cy) <= r; });
    vtkImageData* output = vtkImageData::GetData(info);
    output->ShallowCopy(img);
    if (this->BrokenPose)
    {
      vtkNew<vtkDoubleArray> times;
      times->SetName("TargetMotionKeyframeTimes");
      times->InsertNextValue(0.0);
      output->GetFieldData()->AddArray(times);
    }
    output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), this->Times[k]);
    return 1;
  }
};
vtkStandardNewMacro(KeyframeDisks);

struct KeyframePipeline
{
  vtkNew<KeyframeDisks> Source;
  vtkNew<vtkImageToDriverField> Field;
  vtkNew<vtkBubbleSeedSource> Seed;
  vtkNew<vtkBubbleFlowFilter> Flow;
  KeyframePipeline()
  {
    this->Field->SetInputConnection(this->Source->GetOutputPort());
    this->Seed->SetInputConnection(this->Field->GetOutputPort());
    this->Flow->SetInputConnection(0, this->Seed->GetOutputPort());
    this->Flow->SetInputConnection(1, this->Field->GetOutputPort());
  }
  vtkPolyData* At(double t)
  {
    this->Flow->UpdateTimeStep(t);
    return this->Flow->GetOutput();
  }
  double TargetAreaAt(double t)
  {
    return this->At(t)->GetCellData()->GetArray("TargetArea")->GetComponent(0, 0);
  }
  double Area(double r)
  {
    double n = 0;
    for (int j = 0; j < this->Source->Size; ++j)
      for (int i = 0; i < this->Source->Size; ++i)
        n += std::hypot(i - this->Source->Cx, j - this->Source->Cy) <= r ? 1 : 0;
    return n;
  }
};
} // namespace

// Two keyframes, a disk of radius 20 at t = 0 and 35 at t = 10. Hold keeps
// the first until t = 10; Linear blends them (areas blended, exactly). Each
// keyframe is read once, at exactly its published time.
TEST(MovingTarget, HoldAndLinearOnTwoKeyframes)
{
  for (int mode : { vtkBubbleFlowFilter::HOLD, vtkBubbleFlowFilter::LINEAR })
  {
    KeyframePipeline p;
    const double a0 = p.Area(20), a1 = p.Area(35);
    p.Flow->SetTargetInterpolation(mode);
    p.Flow->SetAreaRampTime(0.0); // the field's area at once: the interpolation shows
    p.Flow->SetNumberOfFrames(20);
    const double at5 = p.TargetAreaAt(5.0);
    const double at2 = p.TargetAreaAt(2.0);
    const double at10 = p.TargetAreaAt(10.0);
    const double at20 = p.TargetAreaAt(20.0);
    if (mode == vtkBubbleFlowFilter::HOLD)
    {
      EXPECT_DOUBLE_EQ(at2, a0);
      EXPECT_DOUBLE_EQ(at5, a0);
    }
    else
    {
      EXPECT_NEAR(at2, 0.8 * a0 + 0.2 * a1, 1e-9 * a1);
      EXPECT_NEAR(at5, 0.5 * (a0 + a1), 1e-9 * a1);
    }
    EXPECT_DOUBLE_EQ(at10, a1);
    EXPECT_DOUBLE_EQ(at20, a1);
    // the bubble's own area follows exactly (the exact area correction)
    vtkPolyData* out = p.At(20.0);
    EXPECT_NEAR(out->GetCellData()->GetArray("Area")->GetComponent(0, 0) / a1, 1.0, 1e-9);
    std::vector<double> asked = p.Source->Requested;
    std::sort(asked.begin(), asked.end());
    asked.erase(std::unique(asked.begin(), asked.end()), asked.end());
    EXPECT_EQ(asked, (std::vector<double>{ 0.0, 10.0 })) << "mode " << mode;
    EXPECT_EQ(p.Source->Requested.size(), 2u) << "each keyframe read once, mode " << mode;
  }
}

// A held keyframe's change of area is reached smoothly, along the same
// smoothstep over AreaRampTime as the start: half-way 10 time units after
// the jump at t = 10 (AreaRampTime 20).
TEST(MovingTarget, EveryAreaChangeIsRamped)
{
  KeyframePipeline p;
  const double a0 = p.Area(20), a1 = p.Area(35);
  p.Source->Times = { 0.0, 30.0 };
  p.Flow->SetNumberOfFrames(60);
  EXPECT_NEAR(p.TargetAreaAt(25.0), a0, 1e-9 * a0); // the start ramp is over at 20
  EXPECT_NEAR(p.TargetAreaAt(30.0), a0, 1e-9 * a0); // the jump starts at 30
  EXPECT_NEAR(p.TargetAreaAt(40.0), 0.5 * (a0 + a1), 1e-9 * a1);
  EXPECT_NEAR(p.TargetAreaAt(35.0), a0 + (a1 - a0) * (0.25 * 0.25 * (3 - 0.5)), 1e-9 * a1);
  EXPECT_NEAR(p.TargetAreaAt(50.0), a1, 1e-9 * a1);
  // and the bubble takes the new disk
  vtkPolyData* out = p.At(60.0);
  const Vec2 c = Centroid(LoopsOf(out).L[0]);
  EXPECT_NEAR(c.x, 128.0, 0.5);
  EXPECT_NEAR(c.y, 128.0, 0.5);
}

// Frames asked for out of order are bit-identical to frames computed in
// order, for a keyframed field (Linear) and for Target Motion's pose.
TEST(MovingTarget, FramesAreIdenticalWhateverTheRequestOrder)
{
  auto run = [](bool rigid, const std::vector<int>& order) {
    std::vector<std::vector<double>> frames(21);
    if (rigid)
    {
      MovingPipeline p(TargetImage(200, [](double x, double y) { return InStar(x, y, 80, 100, 40, 18); }));
      p.SetKeyframes({ 0, 8, 20 }, { { 0, 0 }, { 0, 0 }, { 30, 10 } }, { 0, 0, 40 });
      p.Motion->SetInterpolation(vtkTargetMotion::SMOOTH);
      p.Flow->SetNumberOfFrames(20);
      for (int k : order)
      {
        frames[k] = Flatten(p.At(k));
      }
    }
    else
    {
      KeyframePipeline p;
      p.Source->Times = { 0.0, 4.0, 9.0, 15.0 };
      p.Source->Radii = { 20.0, 30.0, 25.0, 35.0 };
      p.Flow->SetTargetInterpolation(vtkBubbleFlowFilter::LINEAR);
      p.Flow->SetNumberOfFrames(20);
      for (int k : order)
      {
        frames[k] = Flatten(p.At(k));
      }
    }
    return frames;
  };
  for (bool rigid : { true, false })
  {
    std::vector<int> inOrder;
    for (int k = 0; k <= 20; ++k)
    {
      inOrder.push_back(k);
    }
    const auto a = run(rigid, inOrder);
    const auto b = run(rigid, { 17, 3, 20, 9, 9, 0, 12, 5 });
    for (int k : { 17, 3, 20, 9, 0, 12, 5 })
    {
      ASSERT_EQ(a[k].size(), b[k].size()) << "frame " << k << (rigid ? " rigid" : " keyframed");
      EXPECT_TRUE(a[k] == b[k]) << "frame " << k << (rigid ? " rigid" : " keyframed"); // bit-identical
    }
    EXPECT_NE(a[0], a[20]);
  }
}

// A field that fails at one of its times stops the flow with an error (no
// hang, no crash) and the output is empty.
TEST(MovingTarget, FieldFailingAtOneTimeStopsWithAnError)
{
  KeyframePipeline p;
  p.Source->FailAt = 10.0;
  p.Flow->SetNumberOfFrames(20);
  MessageCatcher m(p.Flow);
  MessageCatcher sourceMessages(p.Source);
  p.At(5.0);
  EXPECT_GT(p.Flow->GetOutput()->GetNumberOfPoints(), 0);
  p.At(15.0); // needs the field at t = 10: VTK 9.2 alone would loop forever here
  EXPECT_EQ(p.Flow->GetOutput()->GetNumberOfPoints(), 0);
  EXPECT_FALSE(sourceMessages.Errors.empty());
  EXPECT_TRUE(m.ErrorContains("failed to produce its field for time 10")) << m.All();
  // the frames before the failure are still there
  const std::size_t errors = m.Errors.size();
  p.At(7.0);
  EXPECT_GT(p.Flow->GetOutput()->GetNumberOfPoints(), 0);
  EXPECT_EQ(m.Errors.size(), errors);

  // a keyframe with an empty mask: Image To Driver Field fails at its time
  KeyframePipeline q;
  q.Source->Radii = { 20.0, 0.0 };
  q.Source->Cx = 128.5; // radius 0 about a point between pixel centres: no inside pixel
  q.Flow->SetNumberOfFrames(20);
  MessageCatcher flowMessages(q.Flow);
  MessageCatcher fieldMessages(q.Field);
  EXPECT_GT(q.At(9.0)->GetNumberOfPoints(), 0);
  EXPECT_EQ(q.At(12.0)->GetNumberOfPoints(), 0);
  EXPECT_TRUE(fieldMessages.ErrorContains("no inside pixels")) << fieldMessages.All();
  EXPECT_TRUE(flowMessages.ErrorContains("failed to produce its field for time 10")) << flowMessages.All();
}

// An incomplete Target Motion pose in the field is an error; with
// UseTargetMotionPose off the field is read as any temporal field.
TEST(MovingTarget, BrokenPoseIsAnError)
{
  KeyframePipeline p;
  p.Source->BrokenPose = true;
  MessageCatcher m(p.Flow);
  EXPECT_EQ(p.At(3.0)->GetNumberOfPoints(), 0);
  EXPECT_TRUE(m.ErrorContains("incomplete Target Motion pose")) << m.All();
  p.Flow->SetUseTargetMotionPose(false);
  EXPECT_GT(p.At(3.0)->GetNumberOfPoints(), 0);
}

// Target Motion without keyframes publishes no time: the flow treats its
// output as a static field, bit-identical to the still image's.
TEST(MovingTarget, NoKeyframesIsTheStaticTarget)
{
  auto still = TargetImage(128, [](double x, double y) { return InStar(x, y, 64, 60, 40, 18); });
  MovingPipeline moving(still);
  vtkNew<vtkTrivialProducer> image;
  image->SetOutput(still);
  vtkNew<vtkImageToDriverField> field;
  field->SetInputConnection(image->GetOutputPort());
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetInputConnection(field->GetOutputPort());
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(0, seed->GetOutputPort());
  flow->SetInputConnection(1, field->GetOutputPort());
  flow->UpdateTimeStep(30.0);
  EXPECT_TRUE(Flatten(flow->GetOutput()) == Flatten(moving.At(30.0)));
  EXPECT_EQ(moving.Flow->GetOutputInformation(0)->Length(vtkStreamingDemandDrivenPipeline::TIME_STEPS()), 61);
}

// A field with a time range and no time steps is computed once per sample:
// once per frame by default, every FieldSampleInterval otherwise; Target
// Motion's pose is computed once. CoverFieldTimeRange extends the frames to
// the field's last time.
TEST(MovingTarget, SamplingOfAContinuousField)
{
  auto still = TargetImage(128, [](double x, double y) { return std::hypot(x - 50, y - 64) <= 15; });
  struct Case
  {
    bool Pose;
    double Interval;
    int Runs;
  };
  for (const Case& c : { Case{ true, 0.0, 1 }, Case{ false, 0.0, 21 }, Case{ false, 0.5, 41 } })
  {
    MovingPipeline p(still);
    p.SetKeyframes({ 0, 20 }, { { 0, 0 }, { 20, 0 } }, {});
    p.Flow->SetUseTargetMotionPose(c.Pose);
    p.Flow->SetFieldSampleInterval(c.Interval);
    p.Flow->SetNumberOfFrames(5); // CoverFieldTimeRange makes it 20
    p.Flow->UpdateInformation();
    EXPECT_EQ(p.Flow->GetOutputInformation(0)->Length(vtkStreamingDemandDrivenPipeline::TIME_STEPS()), 21);
    p.At(20.0);
    EXPECT_EQ(p.FieldRuns, c.Runs) << "pose " << c.Pose << " interval " << c.Interval;
    // held samples have no velocity: about 0.9 px of lag plus half a sample of motion
    EXPECT_NEAR(Centroid(LoopsOf(p.Flow->GetOutput()).L[0]).x, 70.0, c.Pose ? 0.1 : 1.6);
  }
  MovingPipeline p(still);
  p.SetKeyframes({ 0, 20 }, { { 0, 0 }, { 20, 0 } }, {});
  p.Flow->SetNumberOfFrames(5);
  p.Flow->SetCoverFieldTimeRange(false);
  p.Flow->UpdateInformation();
  EXPECT_EQ(p.Flow->GetOutputInformation(0)->Length(vtkStreamingDemandDrivenPipeline::TIME_STEPS()), 6);
}
