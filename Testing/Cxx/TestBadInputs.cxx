// Bad inputs not covered elsewhere (the full table with pointers to every
// test is Testing/BadInputs.md): each case asserts a clear error (captured on
// vtkCommand::ErrorEvent) or the documented behaviour, and finishes in well
// under a few seconds.
#include "vtkBubbleFlowFilter.h"
#include "vtkBubbleSeedSource.h"
#include "vtkImageToDriverField.h"

#include "LoopChecks.h"
#include "PipelineTestUtilities.h"

#include "vtkAppendPolyData.h"
#include "vtkCallbackCommand.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkSphereSource.h"
#include "vtkTrivialProducer.h"
#include "vtkUnsignedCharArray.h"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

namespace
{
constexpr double Pi = 3.14159265358979323846;
using Points = std::vector<std::array<double, 2>>;
using bubbleflow_test::DiskMask;
using bubbleflow_test::MessageCatcher;


vtkSmartPointer<vtkPolyData> Polygon(const Points& pts)
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> cells;
  cells->InsertNextCell(static_cast<vtkIdType>(pts.size()));
  for (const auto& p : pts)
  {
    cells->InsertCellPoint(points->InsertNextPoint(p[0], p[1], 0.0));
  }
  pd->SetPoints(points);
  pd->SetPolys(cells);
  return pd;
}

Points Circle(double cx, double cy, double r, int n)
{
  Points pts(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
  {
    pts[static_cast<std::size_t>(i)] = { cx + r * std::cos(2 * Pi * i / n), cy + r * std::sin(2 * Pi * i / n) };
  }
  return pts;
}

/// Figure-eight with lobes of different sizes (so its signed area is not
/// zero): the right lobe (radius ~ big) is counter-clockwise, the left one
/// clockwise; the curve crosses itself at the origin.
Points FigureEight(double big, double small, int n)
{
  Points pts;
  for (int i = 0; i < n; ++i)
  {
    const double t = 2 * Pi * (i + 0.5) / n;
    const double s = std::sin(t);
    const double scale = s >= 0 ? big : small;
    pts.push_back({ scale * s, scale * 0.5 * std::sin(2 * t) });
  }
  return pts;
}


struct Pipeline
{
  vtkNew<vtkTrivialProducer> Loops;
  vtkNew<vtkTrivialProducer> Mask;
  vtkNew<vtkImageToDriverField> Field;
  vtkNew<vtkBubbleFlowFilter> Flow;
  Pipeline(vtkPolyData* loops, bool withField)
  {
    this->Loops->SetOutput(loops);
    this->Flow->SetInputConnection(0, this->Loops->GetOutputPort());
    if (withField)
    {
      this->Mask->SetOutput(DiskMask(64, 32, 32, 12));
      this->Field->SetInputConnection(this->Mask->GetOutputPort());
      this->Flow->SetInputConnection(1, this->Field->GetOutputPort());
    }
    this->Flow->SetNumberOfFrames(5);
    this->Flow->SetStepsPerFrame(4);
  }
  vtkPolyData* RunToEnd()
  {
    this->Flow->UpdateTimeStep(1e300);
    return this->Flow->GetOutput();
  }
};

bool AllFinite(vtkPolyData* pd)
{
  for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i)
  {
    double x[3];
    pd->GetPoint(i, x);
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]))
    {
      return false;
    }
  }
  return true;
}

/// Keeps each case well under a few seconds.
struct Deadline
{
  std::chrono::steady_clock::time_point Start = std::chrono::steady_clock::now();
  ~Deadline()
  {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - this->Start).count();
    EXPECT_LT(s, 10.0) << "a bad-input case must not hang";
  }
};
} // namespace

// --- Flow filter -----------------------------------------------------------

TEST(BadInputs, FlowSymmetricFigureEightHasNoArea)
{
  Deadline d;
  Pipeline p(Polygon(FigureEight(10, 10, 80)), false);
  MessageCatcher m(p.Flow);
  vtkPolyData* out = p.RunToEnd();
  // Equal lobes: the signed area cancels, CleanLoop refuses it.
  EXPECT_TRUE(m.ErrorContains("no area")) << m.All();
  EXPECT_EQ(out->GetNumberOfPoints(), 0);
}

TEST(BadInputs, FlowAsymmetricFigureEight)
{
  Deadline d;
  const Points eight = FigureEight(12, 6, 120);
  std::vector<bubbleflow::Vec2> loop;
  for (const auto& q : eight)
  {
    loop.push_back({ q[0], q[1] });
  }
  bubbleflow::LoopIntersection where;
  ASSERT_TRUE(bubbleflow::LoopSelfIntersects(loop, &where));
  EXPECT_NEAR(where.Point.x, 0.0, 1e-9);
  EXPECT_NEAR(where.Point.y, 0.0, 1e-9);

  Pipeline p(Polygon(eight), false);
  MessageCatcher m(p.Flow);
  vtkPolyData* out = p.RunToEnd();
  // Refused with an error naming the crossing (vtkBubbleFlowFilter calls
  // LoopSelfIntersects on every input loop).
  EXPECT_TRUE(m.ErrorContains("crosses itself")) << m.All();
  EXPECT_EQ(out->GetNumberOfPoints(), 0);
}

TEST(BadInputs, FlowHugeTimeStepWithDriverFieldStopsWithAnError)
{
  Deadline d;
  Pipeline p(Polygon(Circle(30, 30, 8, 48)), true);
  p.Flow->SetTimeStep(1e9);
  MessageCatcher m(p.Flow);
  vtkPolyData* out = p.RunToEnd();
  if (m.Errors.empty())
  {
    // Also acceptable: the semi-implicit scheme survives; then every
    // position must be finite.
    EXPECT_TRUE(AllFinite(out));
  }
  else
  {
    EXPECT_TRUE(m.ErrorContains("lower TimeStep")) << m.All();
    EXPECT_EQ(out->GetNumberOfPoints(), 0);
  }
}

TEST(BadInputs, FlowZeroSurfaceTensionIsValid)
{
  Deadline d;
  Pipeline p(Polygon(Circle(30, 30, 8, 48)), true);
  p.Flow->SetSurfaceTension(0.0);
  MessageCatcher m(p.Flow);
  vtkPolyData* out = p.RunToEnd();
  EXPECT_TRUE(m.Errors.empty()) << m.All();
  EXPECT_GT(out->GetNumberOfPoints(), 0);
  EXPECT_TRUE(AllFinite(out));
}

TEST(BadInputs, FlowNegativeSurfaceTensionIsClampedToZero)
{
  Deadline d;
  Pipeline p(Polygon(Circle(30, 30, 8, 48)), false);
  p.Flow->SetSurfaceTension(-1.0);
  EXPECT_EQ(p.Flow->GetSurfaceTension(), 0.0); // vtkSetClampMacro
  MessageCatcher m(p.Flow);
  vtkPolyData* out = p.RunToEnd();
  EXPECT_TRUE(m.Errors.empty()) << m.All();
  EXPECT_GT(out->GetNumberOfPoints(), 0);
  EXPECT_TRUE(AllFinite(out));
}

TEST(BadInputs, FlowNaNParametersAreRefused)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case
  {
    const char* Name;
    void (*Set)(vtkBubbleFlowFilter*, double);
    double Value;
    const char* Expected;
  };
  const Case cases[] = {
    { "NaN DrivingStrength", [](vtkBubbleFlowFilter* f, double v) { f->SetDrivingStrength(v); }, nan,
      "DrivingStrength" },
    { "NaN Attenuation", [](vtkBubbleFlowFilter* f, double v) { f->SetAttenuation(v); }, nan, "Attenuation" },
    { "NaN TimeStep", [](vtkBubbleFlowFilter* f, double v) { f->SetTimeStep(v); }, nan, "TimeStep" },
    { "infinite TimeStep", [](vtkBubbleFlowFilter* f, double v) { f->SetTimeStep(v); }, inf, "TimeStep" },
    { "NaN EdgeLength", [](vtkBubbleFlowFilter* f, double v) { f->SetEdgeLength(v); }, nan, "EdgeLength" },
    { "NaN RegionWidth", [](vtkBubbleFlowFilter* f, double v) { f->SetRegionWidth(v); }, nan, "RegionWidth" },
    { "NaN AreaRampTime", [](vtkBubbleFlowFilter* f, double v) { f->SetAreaRampTime(v); }, nan,
      "AreaRampTime" },
    // The clamp macro turns +inf into VTK_DOUBLE_MAX (finite, so valid);
    // the first step then overflows and stops with an error.
    { "infinite SurfaceTension", [](vtkBubbleFlowFilter* f, double v) { f->SetSurfaceTension(v); }, inf,
      "The simulation stopped" },
  };
  for (const Case& c : cases)
  {
    Deadline d;
    Pipeline p(Polygon(Circle(30, 30, 8, 48)), true);
    c.Set(p.Flow, c.Value);
    MessageCatcher m(p.Flow);
    vtkPolyData* out = p.RunToEnd();
    EXPECT_TRUE(m.ErrorContains(c.Expected)) << c.Name << ": " << m.All();
    EXPECT_EQ(out->GetNumberOfPoints(), 0) << c.Name;
  }
}

TEST(BadInputs, FlowLoopFarFromTheOriginKeepsItsArea)
{
  // A bubble of radius 10 at (1e7, 1e7): the area must not drown in the
  // rounding of coordinates ~1e7 (products ~1e14, so absolute-coordinate
  // shoelace sums carry errors ~1e-2 per term).
  Deadline d;
  const double c = 1e7;
  Pipeline p(Polygon(Circle(c, c, 10, 64)), false);
  p.Flow->SetNumberOfFrames(10);
  MessageCatcher m(p.Flow);
  vtkPolyData* out = p.RunToEnd();
  ASSERT_TRUE(m.Errors.empty()) << m.All();
  vtkDataArray* area = out->GetCellData()->GetArray("Area");
  ASSERT_NE(area, nullptr);
  const double expected = 0.5 * 64 * 100 * std::sin(2 * Pi / 64); // the input polygon's area
  EXPECT_NEAR(area->GetComponent(0, 0), expected, 1e-3 * expected);
}

// --- Flow filter, 3D bubbles ------------------------------------------------

namespace
{
/// ParaView's Sphere source (closed, consistently oriented triangles) in
/// double precision, 16 x 12.
vtkSmartPointer<vtkPolyData> SphereSurface(double cx, double cy, double cz, double r)
{
  vtkNew<vtkSphereSource> src;
  src->SetCenter(cx, cy, cz);
  src->SetRadius(r);
  src->SetThetaResolution(16);
  src->SetPhiResolution(12);
  src->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  src->Update();
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->DeepCopy(src->GetOutput());
  pd->GetPointData()->Initialize(); // only the geometry is the bubble
  return pd;
}

using TriangleList = std::vector<std::array<vtkIdType, 3>>;

TriangleList TrianglesOf(vtkPolyData* pd)
{
  TriangleList tris;
  vtkIdType n;
  const vtkIdType* ids;
  vtkCellArray* polys = pd->GetPolys();
  for (polys->InitTraversal(); polys->GetNextCell(n, ids);)
  {
    tris.push_back({ ids[0], ids[1], ids[2] });
  }
  return tris;
}

void SetTriangles(vtkPolyData* pd, const TriangleList& tris)
{
  vtkNew<vtkCellArray> polys;
  for (const auto& t : tris)
  {
    polys->InsertNextCell(3, t.data());
  }
  pd->SetPolys(polys);
}

vtkSmartPointer<vtkPolyData> Append(vtkPolyData* a, vtkPolyData* b)
{
  vtkNew<vtkAppendPolyData> append;
  append->AddInputData(a);
  append->AddInputData(b);
  append->Update();
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->DeepCopy(append->GetOutput());
  return pd;
}

vtkSmartPointer<vtkPolyData> SphereWithHoles()
{
  auto pd = SphereSurface(0, 0, 0, 1);
  TriangleList tris = TrianglesOf(pd);
  tris.erase(tris.begin() + 40, tris.begin() + 43);
  SetTriangles(pd, tris);
  return pd;
}

/// A triangular bipyramid with its equator triangle added as a membrane:
/// closed (no boundary edge), but each equator edge carries three triangles.
vtkSmartPointer<vtkPolyData> BipyramidWithMembrane()
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (int k = 0; k < 3; ++k)
  {
    points->InsertNextPoint(std::cos(2 * Pi * k / 3), std::sin(2 * Pi * k / 3), 0.0);
  }
  points->InsertNextPoint(0, 0, 1);  // 3: top
  points->InsertNextPoint(0, 0, -1); // 4: bottom
  pd->SetPoints(points);
  SetTriangles(pd, { { 0, 1, 3 }, { 1, 2, 3 }, { 2, 0, 3 }, { 1, 0, 4 }, { 2, 1, 4 }, { 0, 2, 4 }, { 0, 1, 2 } });
  return pd;
}

vtkSmartPointer<vtkPolyData> SphereWithNaN()
{
  auto pd = SphereSurface(0, 0, 0, 1);
  pd->GetPoints()->SetPoint(20, std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
  return pd;
}

/// One triangle (a, b, c) of the sphere split at the midpoint m of its edge
/// ab, and the sliver (a, b, m) closing the seam against the neighbour
/// across ab: closed and consistently oriented, but the sliver has three
/// distinct, collinear corners (zero area).
vtkSmartPointer<vtkPolyData> SphereWithZeroAreaTriangle()
{
  auto pd = SphereSurface(0, 0, 0, 1);
  TriangleList tris = TrianglesOf(pd);
  const auto t = tris[30];
  double a[3], b[3];
  pd->GetPoint(t[0], a);
  pd->GetPoint(t[1], b);
  const vtkIdType m =
    pd->GetPoints()->InsertNextPoint(0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2]));
  tris[30] = { t[0], m, t[2] };
  tris.push_back({ m, t[1], t[2] });
  tris.push_back({ t[0], t[1], m });
  SetTriangles(pd, tris);
  return pd;
}

vtkSmartPointer<vtkPolyData> InterpenetratingSpheres()
{
  return Append(SphereSurface(0, 0, 0, 1), SphereSurface(1, 0, 0, 1));
}

vtkSmartPointer<vtkPolyData> SphereAndPolyline()
{
  auto pd = SphereSurface(0, 0, 0, 1);
  vtkNew<vtkCellArray> lines;
  const vtkIdType ids[3] = { 0, 5, 9 };
  lines->InsertNextCell(3, ids);
  pd->SetLines(lines);
  return pd;
}

struct BadSurfaceCase
{
  std::string Name;
  std::function<vtkSmartPointer<vtkPolyData>()> Make;
  bool WithField;       ///< a 2D driver field connected
  const char* Expected; ///< a key phrase of the error
};

/// The case's name in GoogleTest's and ctest's listings.
void PrintTo(const BadSurfaceCase& c, std::ostream* os)
{
  *os << c.Name;
}
} // namespace

class BadSurfaceInput : public ::testing::TestWithParam<BadSurfaceCase>
{
};

TEST_P(BadSurfaceInput, ErrorAndNoOutput)
{
  const BadSurfaceCase& c = GetParam();
  Deadline d;
  vtkSmartPointer<vtkPolyData> input = c.Make();
  Pipeline p(input, c.WithField);
  MessageCatcher m(p.Flow);
  vtkPolyData* out = p.RunToEnd();
  ASSERT_EQ(m.Errors.size(), 1u) << "one error, saying what is wrong: " << m.All();
  EXPECT_TRUE(m.ErrorContains(c.Expected)) << m.All();
  EXPECT_EQ(out->GetNumberOfPoints(), 0);
  EXPECT_EQ(out->GetNumberOfCells(), 0);
  std::cout << c.Name << ": " << m.Errors[0] << "\n";
}

INSTANTIATE_TEST_SUITE_P(BadInputs, BadSurfaceInput,
  ::testing::Values(BadSurfaceCase{ "OpenSurface", SphereWithHoles, false, "the surface is open" },
    BadSurfaceCase{ "NonManifoldEdge", BipyramidWithMembrane, false, "non-manifold" },
    BadSurfaceCase{ "NaNCoordinate", SphereWithNaN, false, "NaN or infinite coordinate" },
    BadSurfaceCase{ "ZeroAreaTriangle", SphereWithZeroAreaTriangle, false, "zero area" },
    BadSurfaceCase{ "InterpenetratingSpheres", InterpenetratingSpheres, false, "intersects itself" },
    BadSurfaceCase{ "SurfaceMixedWithPolylines", SphereAndPolyline, false, "mixes a 3D surface" },
    BadSurfaceCase{ "DriverFieldOn3DBubble", [] { return SphereSurface(30, 30, 0, 8); }, true,
      "a 2D field cannot drive a 3D bubble" }),
  [](const ::testing::TestParamInfo<BadSurfaceCase>& info) { return info.param.Name; });

TEST(BadInputs, FlowSurfaceWithHalfItsTrianglesFlippedIsReoriented)
{
  // Documented repair (SurfaceMesh.h CleanSurface): each component is
  // reoriented to agree with itself and face outward, with a warning.
  Deadline d;
  auto sphere = SphereSurface(0, 0, 0, 1);
  vtkNew<vtkBubbleFlowFilter> reference;
  reference->SetInputData(sphere);
  reference->SetNumberOfFrames(0);
  reference->UpdateTimeStep(0.0);
  const double volume = reference->GetOutput()->GetFieldData()->GetArray("Volume")->GetComponent(0, 0);

  auto flipped = vtkSmartPointer<vtkPolyData>::New();
  flipped->DeepCopy(sphere);
  TriangleList tris = TrianglesOf(flipped);
  std::size_t turned = 0;
  for (std::size_t f = 0; f < tris.size(); f += 2)
  {
    std::swap(tris[f][1], tris[f][2]);
    ++turned;
  }
  SetTriangles(flipped, tris);
  Pipeline p(flipped, false);
  MessageCatcher m(p.Flow);
  vtkPolyData* out = p.RunToEnd();
  EXPECT_TRUE(m.Errors.empty()) << m.All();
  ASSERT_EQ(m.Warnings.size(), 1u);
  // Half the triangles disagree with the other half: whichever half the
  // breadth-first walk starts in, the other half (or all, then the volume
  // sign) is turned; either way the warning counts what was turned.
  EXPECT_NE(m.Warnings[0].find("turned to face outward"), std::string::npos) << m.Warnings[0];
  EXPECT_TRUE(m.Warnings[0].find(std::to_string(turned)) != std::string::npos ||
    m.Warnings[0].find(std::to_string(tris.size() - turned)) != std::string::npos)
    << m.Warnings[0];
  ASSERT_GT(out->GetNumberOfPolys(), 0);
  vtkDataArray* v = out->GetFieldData()->GetArray("Volume");
  ASSERT_NE(v, nullptr);
  EXPECT_NEAR(v->GetComponent(0, 0), volume, 1e-9 * volume) << "the sphere's own, positive volume";
  std::cout << "reoriented: " << m.Warnings[0] << "\n";
}

TEST(BadInputs, FlowSurfaceCollapsedTriangleIsDropped)
{
  // A triangle repeating a vertex (a, a, b) has no area and no corner of
  // its own: dropped with a warning, the rest is simulated.
  Deadline d;
  auto pd = SphereSurface(0, 0, 0, 1);
  TriangleList tris = TrianglesOf(pd);
  tris.push_back({ tris[7][0], tris[7][0], tris[7][1] });
  SetTriangles(pd, tris);
  Pipeline p(pd, false);
  MessageCatcher m(p.Flow);
  vtkPolyData* out = p.RunToEnd();
  EXPECT_TRUE(m.Errors.empty()) << m.All();
  ASSERT_EQ(m.Warnings.size(), 1u);
  EXPECT_NE(m.Warnings[0].find("1 collapsed triangles were dropped"), std::string::npos) << m.Warnings[0];
  EXPECT_GT(out->GetNumberOfPolys(), 0);
}

namespace
{
struct SeedThenFlow
{
  vtkNew<vtkTrivialProducer> Mask;
  vtkNew<vtkImageToDriverField> Field;
  vtkNew<vtkBubbleSeedSource> Seed;
  vtkNew<vtkBubbleFlowFilter> Flow;
  explicit SeedThenFlow(bool withTarget)
  {
    this->Seed->SetDimension(3);
    this->Seed->SetRadius(1.0);
    this->Seed->SetCenter(0.0, 0.0, 0.0);
    if (withTarget)
    {
      this->Mask->SetOutput(DiskMask(64, 32, 32, 12));
      this->Field->SetInputConnection(this->Mask->GetOutputPort());
      this->Seed->SetInputConnection(0, this->Field->GetOutputPort());
    }
    this->Flow->SetInputConnection(0, this->Seed->GetOutputPort());
    this->Flow->SetNumberOfFrames(2);
  }
};
} // namespace

TEST(BadInputs, SeedDimension3WithA2DTargetIsRefused)
{
  Deadline d;
  SeedThenFlow s(true);
  MessageCatcher seedMessages(s.Seed);
  MessageCatcher flowMessages(s.Flow);
  s.Flow->UpdateTimeStep(1e300);
  EXPECT_TRUE(seedMessages.ErrorContains("Dimension is 3 but the Target is a 2D image")) << seedMessages.All();
  EXPECT_EQ(s.Seed->GetOutput()->GetNumberOfPoints(), 0);
  EXPECT_EQ(s.Flow->GetOutput()->GetNumberOfPoints(), 0);
  std::cout << "seed: " << seedMessages.All() << "\nflow: " << flowMessages.All() << "\n";
}

TEST(BadInputs, SeedDimension3WithNaNRadiusIsRefused)
{
  Deadline d;
  SeedThenFlow s(false);
  s.Seed->SetRadius(std::numeric_limits<double>::quiet_NaN());
  MessageCatcher seedMessages(s.Seed);
  MessageCatcher flowMessages(s.Flow);
  s.Flow->UpdateTimeStep(1e300);
  EXPECT_TRUE(seedMessages.ErrorContains("Radius must be finite")) << seedMessages.All();
  EXPECT_EQ(s.Seed->GetOutput()->GetNumberOfPoints(), 0);
  EXPECT_EQ(s.Flow->GetOutput()->GetNumberOfPoints(), 0);
  std::cout << "seed: " << seedMessages.All() << "\nflow: " << flowMessages.All() << "\n";
}

// --- Driver field filter ---------------------------------------------------

TEST(BadInputs, FieldAllNaNMaskHasNoInsidePixels)
{
  Deadline d;
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(32, 32, 1);
  vtkNew<vtkFloatArray> mask;
  mask->SetName("TargetMask");
  mask->SetNumberOfTuples(32 * 32);
  mask->Fill(std::numeric_limits<float>::quiet_NaN());
  img->GetPointData()->AddArray(mask);
  vtkNew<vtkImageToDriverField> field;
  field->SetInputData(img);
  MessageCatcher m(field);
  field->Update();
  EXPECT_TRUE(m.ErrorContains("no inside pixels")) << m.All();
  EXPECT_EQ(field->GetOutput()->GetPointData()->GetArray("DriverField"), nullptr);
}

TEST(BadInputs, FieldBandWiderThanTheImageIsFlat)
{
  Deadline d;
  vtkNew<vtkImageToDriverField> field;
  field->SetInputData(DiskMask(48, 24, 24, 10));
  field->SetBandWidth(1000.0);
  MessageCatcher m(field);
  field->Update();
  // Documented (vtkImageToDriverField.h, DriverField.h): allowed; the band
  // covers the image, the field is 1 and the gradient 0 everywhere.
  EXPECT_TRUE(m.Errors.empty()) << m.All();
  vtkDataArray* rho = field->GetOutput()->GetPointData()->GetArray("DriverField");
  vtkDataArray* grad = field->GetOutput()->GetPointData()->GetArray("DriverGradient");
  ASSERT_NE(rho, nullptr);
  ASSERT_NE(grad, nullptr);
  for (vtkIdType i = 0; i < rho->GetNumberOfTuples(); ++i)
  {
    ASSERT_NEAR(rho->GetComponent(i, 0), 1.0, 1e-5) << i;
    ASSERT_NEAR(grad->GetComponent(i, 0), 0.0, 1e-5) << i;
    ASSERT_NEAR(grad->GetComponent(i, 1), 0.0, 1e-5) << i;
  }
}

TEST(BadInputs, FieldBlurWiderThanTheImageIsRefused)
{
  Deadline d;
  vtkNew<vtkImageToDriverField> field;
  field->SetInputData(DiskMask(48, 24, 24, 10));
  field->SetBlurSigma(500.0);
  MessageCatcher m(field);
  field->Update();
  EXPECT_TRUE(m.ErrorContains("BlurSigma")) << m.All();
}
