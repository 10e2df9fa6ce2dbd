/**
 * @file TestFoamControl.cxx
 * @brief Control of many bubbles (issue 11 section 3): with the Bubble Flow
 * defaults, a foam filled into a target and shrunk about the target's
 * centroid grows back into it, and separate bubbles driven into each other
 * form a shared wall instead of overlapping.
 *
 * Goals (METHOD.md section 4, the single-target goals applied to the
 * union of the bubbles): IoU >= 0.97, Hausdorff of the union's outer
 * boundary <= 3 px, every bubble's area exact (1e-9 relative), and a valid
 * network (no two films cross) at the end.
 */
#include "BubbleSolver.h"
#include "DriverField.h"
#include "DriverFieldView.h"
#include "FoamNetwork.h"
#include "FoamSeed.h"
#include "FoamSolver.h"
#include "ShapeMetrics.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace bubbleflow;

namespace
{
/// A target mask and its driver field (the Region force reads SignedDistance).
struct Target
{
  Grid2D Grid;
  std::vector<unsigned char> Mask;
  DriverFieldResult Field;
  DriverFieldView View;
  Vec2 Centroid;

  bool Build(std::string& error)
  {
    double si = 0.0, sj = 0.0;
    std::size_t count = 0;
    for (int j = 0; j < this->Grid.ny; ++j)
    {
      for (int i = 0; i < this->Grid.nx; ++i)
      {
        if (this->Mask[static_cast<std::size_t>(j) * this->Grid.nx + i])
        {
          si += i;
          sj += j;
          ++count;
        }
      }
    }
    if (count == 0)
    {
      error = "empty mask";
      return false;
    }
    this->Centroid = { si / count, sj / count };
    if (!ComputeDriverField(this->Grid, this->Mask.data(), DriverFieldParameters{}, this->Field, error))
    {
      return false;
    }
    this->View.Grid = this->Grid;
    this->View.Field = this->Field.Field.data();
    this->View.GradientX = this->Field.GradientX.data();
    this->View.GradientY = this->Field.GradientY.data();
    this->View.SignedDistance = this->Field.SignedDistance.data();
    return true;
  }
};

/// A shipped target (dark shape on light, y up as the reader gives it).
bool ReadTarget(const std::string& name, Target& t, std::string& error)
{
  cv::Mat img = cv::imread(std::string(BUBBLEFLOW_DATA_DIR) + "/Targets/" + name + ".png", cv::IMREAD_GRAYSCALE);
  if (img.empty())
  {
    error = "cannot read target " + name;
    return false;
  }
  cv::flip(img, img, 0);
  t.Grid.nx = img.cols;
  t.Grid.ny = img.rows;
  t.Mask.assign(t.Grid.Size(), 0);
  for (int j = 0; j < img.rows; ++j)
  {
    for (int i = 0; i < img.cols; ++i)
    {
      t.Mask[static_cast<std::size_t>(j) * t.Grid.nx + i] = img.at<unsigned char>(j, i) < 128;
    }
  }
  return t.Build(error);
}

double MaxAreaError(const FoamSolver& s)
{
  const std::vector<double> a = RegionAreas(s.Network());
  double worst = 0.0;
  for (std::size_t r = 0; r < a.size(); ++r)
  {
    worst = std::max(worst, std::abs(a[r] / s.Network().TargetArea[r] - 1.0));
  }
  return worst;
}

/// Foam Seed's fill (0.75 px films, 50 Lloyd iterations) shrunk by `scale`
/// about the target's centroid, run with the defaults for `steps` steps.
void GrowFoam(const std::string& name, int bubbles, double scale, int steps)
{
  Target t;
  std::string error;
  ASSERT_TRUE(ReadTarget(name, t, error)) << error;
  FoamNetwork net;
  ASSERT_TRUE(FoamFillingMask(t.Grid, t.Mask, bubbles, 0.75 / scale, 50, net, error)) << error;
  for (Vec2& x : net.X)
  {
    x = t.Centroid + scale * (x - t.Centroid);
  }
  FoamSolver s;
  s.SetParameters(SolverParameters{});
  s.SetField(&t.View);
  ASSERT_TRUE(s.SetNetwork(net, error)) << error;
  for (int k = 0; k < steps; ++k)
  {
    ASSERT_EQ(s.Step(), FoamSolver::Status::Ok) << name << " at t = " << s.Time() << ": " << s.LastError();
  }
  const ShapeMetricsResult m = ComputeShapeMetrics(t.Grid, t.Mask.data(), RegionLoops(s.Network()));
  EXPECT_GE(m.IoU, 0.97) << name;
  EXPECT_LE(m.Hausdorff, 3.0) << name;
  EXPECT_LE(MaxAreaError(s), 1e-9) << name;
  EXPECT_TRUE(ValidateNetwork(s.Network(), error)) << name << ": " << error;
  // The foam grew back without wrinkling: a few times the films' length in
  // vertices, not the runaway's 64 times.
  EXPECT_LT(s.Network().X.size(), 4 * net.X.size()) << name;
}
} // namespace

TEST(FoamControl, ShrunkFoamGrowsIntoStar)
{
  GrowFoam("star", 8, 0.6, 400);
}

TEST(FoamControl, ShrunkFoamGrowsIntoComb)
{
  // The comb's teeth (10 px wide) are the elongated, branching case one
  // bubble cannot take; the teeth fill last (IoU 0.95 at t ~ 37).
  GrowFoam("comb", 8, 0.6, 600);
}

TEST(FoamControl, BubblesDrivenTogetherShareAWall)
{
  // Two touching disks of radius 30 px as the target; one small bubble in
  // each, growing to its disk's area. Where they press together the films
  // merge into one wall; at no step do they overlap (the network stays
  // valid: no two films cross).
  Target t;
  t.Grid.nx = 200;
  t.Grid.ny = 120;
  t.Mask.assign(t.Grid.Size(), 0);
  const Vec2 c0{ 70.0, 60.0 }, c1{ 130.0, 60.0 };
  const double r = 30.0;
  for (int j = 0; j < t.Grid.ny; ++j)
  {
    for (int i = 0; i < t.Grid.nx; ++i)
    {
      const Vec2 p{ double(i), double(j) };
      t.Mask[static_cast<std::size_t>(j) * t.Grid.nx + i] =
        Dot(p - c0, p - c0) <= r * r || Dot(p - c1, p - c1) <= r * r;
    }
  }
  std::string error;
  ASSERT_TRUE(t.Build(error)) << error;
  auto circle = [](Vec2 c, double radius, int n) {
    std::vector<Vec2> x;
    for (int k = 0; k < n; ++k)
    {
      const double a = 2.0 * 3.14159265358979323846 * k / n;
      x.push_back({ c.x + radius * std::cos(a), c.y + radius * std::sin(a) });
    }
    return x;
  };
  const double area = 0.5 * t.Field.TargetArea;
  FoamSolver s;
  s.SetParameters(SolverParameters{});
  s.SetField(&t.View);
  ASSERT_TRUE(s.SetNetwork(NetworkFromLoops({ circle(c0, 15.0, 126), circle(c1, 15.0, 126) }, { area, area }), error))
    << error;
  for (int k = 0; k < 500; ++k)
  {
    ASSERT_EQ(s.Step(), FoamSolver::Status::Ok) << s.LastError();
    if (k % 10 == 0)
    {
      ASSERT_TRUE(ValidateNetwork(s.Network(), error)) << "t = " << s.Time() << ": " << error;
    }
  }
  EXPECT_GE(s.MergeCount(), 1);
  const std::vector<int> degree = JunctionDegrees(s.Network());
  EXPECT_EQ(std::count(degree.begin(), degree.end(), 3), 2) << "one wall, a junction at each end";
  EXPECT_TRUE(ValidateNetwork(s.Network(), error)) << error;
  EXPECT_LE(MaxAreaError(s), 1e-9);
  const ShapeMetricsResult m = ComputeShapeMetrics(t.Grid, t.Mask.data(), RegionLoops(s.Network()));
  EXPECT_GE(m.IoU, 0.97);
}
