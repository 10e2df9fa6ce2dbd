// vtkTextTargetSource: typed text as a target image with Target Image
// Reader's schema, holes filled, parts counted, a word per time step, bad
// inputs refused with a clear error, and the whole pipeline (field, seed,
// flow, metrics) on a letter. Runs without an X display (DISPLAY is unset
// below): the text is rendered by FreeType alone.
#include "vtkBubbleFlowFilter.h"
#include "vtkBubbleSeedSource.h"
#include "vtkBubbleShapeMetrics.h"
#include "vtkImageToDriverField.h"
#include "vtkTargetImageReader.h"
#include "vtkTextTargetSource.h"

#include "PipelineTestUtilities.h"

#include "vtkAbstractArray.h"
#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStringArray.h"
#include "vtkTable.h"
#include "vtkVariant.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace
{
using bubbleflow_test::MessageCatcher;

// The C++ tests run without Xvfb; make sure nothing here could use a display.
const bool kNoDisplay = (unsetenv("DISPLAY"), true);

const std::string kDataDir = BUBBLEFLOW_DATA_DIR;

struct Box
{
  int i0 = std::numeric_limits<int>::max(), i1 = -1, j0 = std::numeric_limits<int>::max(), j1 = -1;
  bool Empty() const { return i1 < i0; }
};

int Dim(vtkImageData* img, int a)
{
  int d[3];
  img->GetDimensions(d);
  return d[a];
}

vtkDataArray* Mask(vtkImageData* img)
{
  return img->GetPointData()->GetArray("TargetMask");
}

long InsideCount(vtkImageData* img)
{
  vtkDataArray* m = Mask(img);
  long n = 0;
  for (vtkIdType k = 0; m && k < m->GetNumberOfTuples(); ++k)
  {
    n += m->GetTuple1(k) > 0.5;
  }
  return n;
}

Box InkBox(vtkImageData* img)
{
  Box b;
  vtkDataArray* m = Mask(img);
  const int nx = Dim(img, 0), ny = Dim(img, 1);
  for (int j = 0; j < ny; ++j)
  {
    for (int i = 0; i < nx; ++i)
    {
      if (m->GetTuple1(static_cast<vtkIdType>(j) * nx + i) > 0.5)
      {
        b.i0 = std::min(b.i0, i);
        b.i1 = std::max(b.i1, i);
        b.j0 = std::min(b.j0, j);
        b.j1 = std::max(b.j1, j);
      }
    }
  }
  return b;
}

/// Background pixels not reachable from the border through 4-connected
/// background: what a hole is.
long EnclosedBackground(vtkImageData* img)
{
  vtkDataArray* m = Mask(img);
  const int nx = Dim(img, 0), ny = Dim(img, 1);
  std::vector<char> seen(static_cast<std::size_t>(nx) * ny, 0);
  std::vector<int> stack;
  auto push = [&](int i, int j) {
    if (i < 0 || j < 0 || i >= nx || j >= ny)
    {
      return;
    }
    const std::size_t p = static_cast<std::size_t>(j) * nx + i;
    if (!seen[p] && m->GetTuple1(static_cast<vtkIdType>(p)) < 0.5)
    {
      seen[p] = 1;
      stack.push_back(static_cast<int>(p));
    }
  };
  for (int i = 0; i < nx; ++i)
  {
    push(i, 0);
    push(i, ny - 1);
  }
  for (int j = 0; j < ny; ++j)
  {
    push(0, j);
    push(nx - 1, j);
  }
  while (!stack.empty())
  {
    const int p = stack.back();
    stack.pop_back();
    const int i = p % nx, j = p / nx;
    push(i + 1, j);
    push(i - 1, j);
    push(i, j + 1);
    push(i, j - 1);
  }
  long enclosed = 0;
  for (std::size_t p = 0; p < seen.size(); ++p)
  {
    enclosed += !seen[p] && m->GetTuple1(static_cast<vtkIdType>(p)) < 0.5;
  }
  return enclosed;
}

double FieldValue(vtkImageData* img, const char* name)
{
  vtkDataArray* a = vtkDataArray::SafeDownCast(img->GetFieldData()->GetAbstractArray(name));
  return a && a->GetNumberOfTuples() > 0 ? a->GetTuple1(0) : std::nan("");
}

std::string Word(vtkImageData* img)
{
  auto* a = vtkStringArray::SafeDownCast(img->GetFieldData()->GetAbstractArray("Word"));
  return a && a->GetNumberOfValues() > 0 ? a->GetValue(0) : std::string("(none)");
}

double Column(vtkTable* t, const char* name)
{
  vtkAbstractArray* a = t->GetColumnByName(name);
  return a ? a->GetVariantValue(0).ToDouble() : std::nan("");
}

std::string Joined(const std::vector<std::string>& v)
{
  std::string s;
  for (const std::string& e : v)
  {
    s += e + " | ";
  }
  return s;
}

/// Updates `src` for one text, expecting success and no error.
vtkImageData* Make(vtkTextTargetSource* src, const char* text, int fontSize = 120)
{
  src->SetText(text);
  src->SetFontSize(fontSize);
  src->Update();
  return src->GetOutput();
}
} // namespace

TEST(TextTargetSource, RendersWithoutADisplay)
{
  EXPECT_TRUE(kNoDisplay);
  EXPECT_EQ(std::getenv("DISPLAY"), nullptr);
  vtkNew<vtkTextTargetSource> src;
  MessageCatcher catcher(src);
  vtkImageData* img = Make(src, "L");
  EXPECT_TRUE(catcher.Errors.empty()) << catcher.All();
  EXPECT_GT(InsideCount(img), 0);
}

TEST(TextTargetSource, SchemaMatchesTheReader)
{
  vtkNew<vtkTargetImageReader> reader;
  reader->SetFileName((kDataDir + "/Targets/letter_L.png").c_str());
  reader->Update();
  vtkImageData* r = reader->GetOutput();
  vtkNew<vtkTextTargetSource> src;
  vtkImageData* t = Make(src, "L");

  ASSERT_GT(t->GetNumberOfPoints(), 0);
  EXPECT_STREQ(t->GetClassName(), r->GetClassName());
  EXPECT_EQ(t->GetDataDimension(), r->GetDataDimension());
  EXPECT_EQ(Dim(t, 2), 1);
  int te[6], re[6];
  t->GetExtent(te);
  r->GetExtent(re);
  EXPECT_EQ(te[0], re[0]);
  EXPECT_EQ(te[2], re[2]);
  EXPECT_EQ(te[4], 0);
  EXPECT_EQ(te[5], 0);
  for (int a = 0; a < 3; ++a)
  {
    EXPECT_EQ(t->GetOrigin()[a], r->GetOrigin()[a]);
    EXPECT_EQ(t->GetSpacing()[a], r->GetSpacing()[a]);
  }
  ASSERT_NE(t->GetPointData()->GetScalars(), nullptr);
  EXPECT_STREQ(t->GetPointData()->GetScalars()->GetName(), "TargetMask");
  for (const char* name : { "TargetMask", "Intensity" })
  {
    vtkDataArray* ta = t->GetPointData()->GetArray(name);
    vtkDataArray* ra = r->GetPointData()->GetArray(name);
    ASSERT_NE(ta, nullptr) << name;
    ASSERT_NE(ra, nullptr) << name;
    EXPECT_EQ(ta->GetDataType(), ra->GetDataType()) << name;
    EXPECT_EQ(ta->GetNumberOfComponents(), ra->GetNumberOfComponents()) << name;
    EXPECT_EQ(ta->GetNumberOfTuples(), t->GetNumberOfPoints()) << name;
  }
  EXPECT_EQ(t->GetPointData()->GetNumberOfArrays(), r->GetPointData()->GetNumberOfArrays());
  double range[2];
  Mask(t)->GetRange(range);
  EXPECT_EQ(range[0], 0.0);
  EXPECT_EQ(range[1], 1.0);
  t->GetPointData()->GetArray("Intensity")->GetRange(range);
  EXPECT_GE(range[0], 0.0);
  EXPECT_LE(range[1], 1.0);
  vtkAbstractArray* ta = t->GetFieldData()->GetAbstractArray("TargetArea");
  vtkAbstractArray* ra = r->GetFieldData()->GetAbstractArray("TargetArea");
  ASSERT_NE(ta, nullptr);
  ASSERT_NE(ra, nullptr);
  EXPECT_EQ(ta->GetDataType(), ra->GetDataType());
  EXPECT_EQ(ta->GetNumberOfTuples(), 1);
  ASSERT_NE(vtkIntArray::SafeDownCast(t->GetFieldData()->GetAbstractArray("ComponentCount")), nullptr);
  ASSERT_NE(vtkIntArray::SafeDownCast(t->GetFieldData()->GetAbstractArray("FilledHoleCount")), nullptr);
  EXPECT_EQ(Word(t), "L");
  // Upright: the foot of the L is at the bottom (low j), the stem on the left.
  const Box b = InkBox(t);
  const int nx = Dim(t, 0);
  auto rowCount = [&](int j) {
    int n = 0;
    for (int i = 0; i < nx; ++i)
    {
      n += Mask(t)->GetTuple1(static_cast<vtkIdType>(j) * nx + i) > 0.5;
    }
    return n;
  };
  EXPECT_GT(rowCount(b.j0 + 2), 2 * rowCount(b.j1 - 2)) << "the L is upside down";
  // The defaults agree with the reader's.
  EXPECT_EQ(src->GetMaximumPixels(), reader->GetMaximumPixels());
  EXPECT_EQ(vtkTextTargetSource::MinimumPixelSize, vtkTargetImageReader::MinimumPixelSize);
}

TEST(TextTargetSource, TargetAreaIsMaskCountTimesPixelArea)
{
  vtkNew<vtkTextTargetSource> src;
  src->SetPixelSize(0.5);
  vtkImageData* t = Make(src, "Hi");
  const long n = InsideCount(t);
  ASSERT_GT(n, 0);
  EXPECT_DOUBLE_EQ(FieldValue(t, "TargetArea"), n * 0.25);
  EXPECT_EQ(t->GetSpacing()[0], 0.5);
  EXPECT_EQ(t->GetSpacing()[1], 0.5);
  // The mask is exactly the reader's rule on the intensity: Intensity < 0.5.
  vtkDataArray* intensity = t->GetPointData()->GetArray("Intensity");
  long disagree = 0;
  for (vtkIdType k = 0; k < t->GetNumberOfPoints(); ++k)
  {
    disagree += (intensity->GetTuple1(k) < 0.5) != (Mask(t)->GetTuple1(k) > 0.5);
  }
  EXPECT_EQ(disagree, 0);
  std::printf("'Hi' at FontSize 120, PixelSize 0.5: %ld inside pixels, TargetArea %g\n", n,
    FieldValue(t, "TargetArea"));
}

TEST(TextTargetSource, ComponentCount)
{
  vtkNew<vtkTextTargetSource> src;
  MessageCatcher catcher(src);
  const std::vector<std::pair<const char*, int>> cases = { { "L", 1 }, { "LT", 2 }, { "HI", 2 },
    { "Hi", 3 }, { "i", 2 }, { "S", 1 }, { "ST", 2 } };
  for (const auto& c : cases)
  {
    vtkImageData* t = Make(src, c.first);
    EXPECT_EQ(FieldValue(t, "ComponentCount"), c.second) << c.first;
    EXPECT_EQ(FieldValue(t, "FilledHoleCount"), 0) << c.first;
  }
  EXPECT_TRUE(catcher.Errors.empty()) << catcher.All();
  EXPECT_TRUE(catcher.Warnings.empty()) << Joined(catcher.Warnings);
}

TEST(TextTargetSource, CountersStayOpenByDefault)
{
  // FillHoles off (the default): the O as drawn, its counter outside, no
  // warning; FillHoles on: the counter inside, counted and warned about.
  vtkNew<vtkTextTargetSource> src;
  MessageCatcher catcher(src);
  EXPECT_FALSE(src->GetFillHoles());
  vtkImageData* o = Make(src, "O");
  const vtkIdType centre = static_cast<vtkIdType>(Dim(o, 1) / 2) * Dim(o, 0) + Dim(o, 0) / 2;
  const long counter = EnclosedBackground(o);
  const long ink = InsideCount(o);
  EXPECT_GT(counter, ink / 4) << "the O's counter is open (a hole of the mask)";
  EXPECT_EQ(Mask(o)->GetTuple1(centre), 0.0);
  EXPECT_EQ(o->GetPointData()->GetArray("Intensity")->GetTuple1(centre), 1.0);
  EXPECT_EQ(FieldValue(o, "FilledHoleCount"), 0);
  EXPECT_EQ(FieldValue(o, "HoleCount"), 1);
  EXPECT_DOUBLE_EQ(FieldValue(o, "TargetArea"), static_cast<double>(ink));
  EXPECT_TRUE(catcher.Warnings.empty()) << Joined(catcher.Warnings);

  src->FillHolesOn();
  src->Update();
  o = src->GetOutput();
  EXPECT_EQ(EnclosedBackground(o), 0) << "FillHoles on: no hole left";
  EXPECT_EQ(Mask(o)->GetTuple1(centre), 1.0);
  EXPECT_EQ(InsideCount(o), ink + counter) << "exactly the counter was filled";
  EXPECT_EQ(FieldValue(o, "FilledHoleCount"), 1);
  EXPECT_EQ(FieldValue(o, "HoleCount"), 0);
  EXPECT_EQ(catcher.Warnings.size(), 1u) << Joined(catcher.Warnings);

  // Back off: the same open counter again (the cache knows FillHoles).
  src->FillHolesOff();
  src->Update();
  EXPECT_EQ(EnclosedBackground(src->GetOutput()), counter);
  vtkImageData* boat = Make(src, "BOAT");
  EXPECT_EQ(FieldValue(boat, "HoleCount"), 4); // B 2, O 1, A 1
  EXPECT_EQ(FieldValue(boat, "FilledHoleCount"), 0);
  EXPECT_EQ(catcher.Warnings.size(), 1u) << "no warning with the counters open";
  EXPECT_TRUE(catcher.Errors.empty()) << catcher.All();
}

TEST(TextTargetSource, HolesAreFilledAndTheLettersNamed)
{
  vtkNew<vtkTextTargetSource> src;
  src->FillHolesOn();
  MessageCatcher catcher(src);
  vtkImageData* o = Make(src, "O");
  EXPECT_EQ(FieldValue(o, "FilledHoleCount"), 1);
  EXPECT_EQ(FieldValue(o, "ComponentCount"), 1);
  EXPECT_EQ(EnclosedBackground(o), 0);
  // The counter of the O is inside now, and dark in Intensity.
  const vtkIdType centre = static_cast<vtkIdType>(Dim(o, 1) / 2) * Dim(o, 0) + Dim(o, 0) / 2;
  EXPECT_EQ(Mask(o)->GetTuple1(centre), 1.0);
  EXPECT_EQ(o->GetPointData()->GetArray("Intensity")->GetTuple1(centre), 0.0);
  EXPECT_DOUBLE_EQ(FieldValue(o, "TargetArea"), static_cast<double>(InsideCount(o)));
  ASSERT_EQ(catcher.Warnings.size(), 1u) << Joined(catcher.Warnings);
  EXPECT_NE(catcher.Warnings[0].find("Text Target: the letter 'O' has a hole; it is filled because "
                                     "FillHoles is on"),
    std::string::npos)
    << catcher.Warnings[0];

  // The warning comes once per text, not again for another pixel size.
  src->SetPixelSize(2.0);
  src->Update();
  EXPECT_EQ(catcher.Warnings.size(), 1u) << Joined(catcher.Warnings);

  vtkImageData* boat = Make(src, "BOAT");
  EXPECT_EQ(FieldValue(boat, "FilledHoleCount"), 4); // B 2, O 1, A 1
  EXPECT_EQ(FieldValue(boat, "ComponentCount"), 4);
  EXPECT_EQ(EnclosedBackground(boat), 0);
  ASSERT_EQ(catcher.Warnings.size(), 2u) << Joined(catcher.Warnings);
  EXPECT_NE(catcher.Warnings[1].find("the letters 'B', 'O', 'A' have holes; they are filled"),
    std::string::npos)
    << catcher.Warnings[1];
  EXPECT_EQ(catcher.Warnings[1].find("'T'"), std::string::npos) << catcher.Warnings[1];

  Make(src, "LT");
  EXPECT_EQ(catcher.Warnings.size(), 2u) << "no warning for letters without holes";
  EXPECT_TRUE(catcher.Errors.empty()) << catcher.All();
}

TEST(TextTargetSource, AreaGrowsAsFontSizeSquared)
{
  vtkNew<vtkTextTargetSource> src;
  const double a120 = FieldValue(Make(src, "L", 120), "TargetArea");
  const double a240 = FieldValue(Make(src, "L", 240), "TargetArea");
  const double a60 = FieldValue(Make(src, "L", 60), "TargetArea");
  std::printf("'L' TargetArea: FontSize 60 -> %g, 120 -> %g, 240 -> %g (ratios %.3f, %.3f)\n", a60,
    a120, a240, a120 / a60, a240 / a120);
  EXPECT_NEAR(a240 / a120, 4.0, 0.2);
  EXPECT_NEAR(a120 / a60, 4.0, 0.3);
}

TEST(TextTargetSource, PaddingAddsABackgroundBorder)
{
  vtkNew<vtkTextTargetSource> src;
  src->SetPadding(0);
  vtkImageData* t0 = Make(src, "S");
  const int w0 = Dim(t0, 0), h0 = Dim(t0, 1);
  // With no padding the ink (any coverage) reaches all four sides.
  vtkDataArray* in0 = t0->GetPointData()->GetArray("Intensity");
  double minLeft = 1, minRight = 1, minBottom = 1, minTop = 1;
  for (int j = 0; j < h0; ++j)
  {
    minLeft = std::min(minLeft, in0->GetTuple1(static_cast<vtkIdType>(j) * w0));
    minRight = std::min(minRight, in0->GetTuple1(static_cast<vtkIdType>(j) * w0 + w0 - 1));
  }
  for (int i = 0; i < w0; ++i)
  {
    minBottom = std::min(minBottom, in0->GetTuple1(i));
    minTop = std::min(minTop, in0->GetTuple1(static_cast<vtkIdType>(h0 - 1) * w0 + i));
  }
  EXPECT_LT(std::max({ minLeft, minRight, minBottom, minTop }), 1.0);

  src->SetPadding(30);
  src->Update();
  vtkImageData* t30 = src->GetOutput();
  EXPECT_EQ(Dim(t30, 0), w0 + 60);
  EXPECT_EQ(Dim(t30, 1), h0 + 60);
  vtkDataArray* in30 = t30->GetPointData()->GetArray("Intensity");
  const int w = Dim(t30, 0), h = Dim(t30, 1);
  long inkInBorder = 0;
  for (int j = 0; j < h; ++j)
  {
    for (int i = 0; i < w; ++i)
    {
      const bool border = i < 30 || j < 30 || i >= w - 30 || j >= h - 30;
      inkInBorder += border && in30->GetTuple1(static_cast<vtkIdType>(j) * w + i) < 1.0;
    }
  }
  EXPECT_EQ(inkInBorder, 0);
  EXPECT_EQ(InsideCount(t30), FieldValue(t0, "TargetArea"));

  src->SetPadding(-5); // clamped to 0
  EXPECT_EQ(src->GetPadding(), 0);
}

TEST(TextTargetSource, WordsFollowTheRequestedTime)
{
  vtkNew<vtkTextTargetSource> src;
  MessageCatcher catcher(src);
  src->SetText("S|O|N");
  src->SetFontSize(120);
  src->SetWordDuration(10.0);
  src->UpdateInformation();
  vtkInformation* info = src->GetOutputInformation(0);
  ASSERT_TRUE(info->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()));
  ASSERT_EQ(info->Length(vtkStreamingDemandDrivenPipeline::TIME_STEPS()), 3);
  const double* steps = info->Get(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
  EXPECT_EQ(steps[0], 0.0);
  EXPECT_EQ(steps[1], 10.0);
  EXPECT_EQ(steps[2], 20.0);
  ASSERT_TRUE(info->Has(vtkStreamingDemandDrivenPipeline::TIME_RANGE()));
  const double* range = info->Get(vtkStreamingDemandDrivenPipeline::TIME_RANGE());
  EXPECT_EQ(range[0], 0.0);
  EXPECT_EQ(range[1], 30.0) << "the last word is shown for WordDuration too";
  EXPECT_EQ(src->GetNumberOfWords(), 3);

  struct Seen
  {
    std::string Word;
    double Holes, Components, Area, DataTime;
    int Extent[6];
  };
  auto at = [&](double t) {
    EXPECT_TRUE(src->UpdateTimeStep(t)) << "t = " << t;
    vtkImageData* img = src->GetOutput();
    Seen s{ Word(img), FieldValue(img, "HoleCount"), FieldValue(img, "ComponentCount"),
      FieldValue(img, "TargetArea"),
      img->GetInformation()->Get(vtkDataObject::DATA_TIME_STEP()), {} };
    img->GetExtent(s.Extent);
    // Each word is centred in the common box.
    const Box b = InkBox(img);
    EXPECT_LE(std::abs((b.i0 + b.i1) - (Dim(img, 0) - 1)), 3) << s.Word;
    EXPECT_LE(std::abs((b.j0 + b.j1) - (Dim(img, 1) - 1)), 3) << s.Word;
    return s;
  };
  const Seen o = at(15.0);
  EXPECT_EQ(o.Word, "O");
  EXPECT_EQ(o.Holes, 1.0); // the O's signature: its counter, open
  EXPECT_EQ(o.Components, 1.0);
  EXPECT_EQ(o.DataTime, 10.0);
  const Seen s = at(0.0);
  EXPECT_EQ(s.Word, "S");
  EXPECT_EQ(s.Holes, 0.0);
  EXPECT_EQ(s.DataTime, 0.0);
  const Seen n = at(25.0);
  EXPECT_EQ(n.Word, "N");
  EXPECT_EQ(n.Holes, 0.0);
  EXPECT_EQ(n.DataTime, 20.0);
  EXPECT_NE(n.Area, s.Area);
  EXPECT_EQ(at(1000.0).Word, "N"); // clamped
  EXPECT_EQ(at(1000.0).DataTime, 20.0);
  EXPECT_EQ(at(-3.0).Word, "S");
  EXPECT_EQ(at(9.999).Word, "S"); // snapped down, not to the nearest
  EXPECT_EQ(at(10.0).Word, "O");
  // The same extent for every word; the result does not depend on the order.
  for (const Seen& e : { s, n })
  {
    for (int a = 0; a < 6; ++a)
    {
      EXPECT_EQ(e.Extent[a], o.Extent[a]) << e.Word;
    }
  }
  const Seen again = at(15.0);
  EXPECT_EQ(again.Area, o.Area);
  EXPECT_EQ(again.Word, "O");
  EXPECT_TRUE(catcher.Errors.empty()) << catcher.All();
  EXPECT_TRUE(catcher.Warnings.empty()) << "counters open: nothing to warn about; "
                                        << Joined(catcher.Warnings);
  // Filled, the O's counter is named once for the whole sequence.
  src->FillHolesOn();
  EXPECT_EQ(at(15.0).Holes, 0.0);
  ASSERT_EQ(catcher.Warnings.size(), 1u) << Joined(catcher.Warnings);
  EXPECT_NE(catcher.Warnings[0].find("'O'"), std::string::npos);
  at(25.0);
  EXPECT_EQ(catcher.Warnings.size(), 1u) << Joined(catcher.Warnings);
}

TEST(TextTargetSource, ASingleWordPublishesNoTime)
{
  vtkNew<vtkTextTargetSource> src;
  src->SetText("A|B");
  src->SetFontSize(60);
  src->UpdateInformation();
  EXPECT_TRUE(src->GetOutputInformation(0)->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()));
  src->SetText("L");
  src->SetWordDuration(0.0); // ignored for a single word
  src->Update();
  vtkInformation* info = src->GetOutputInformation(0);
  EXPECT_FALSE(info->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()));
  EXPECT_FALSE(info->Has(vtkStreamingDemandDrivenPipeline::TIME_RANGE()));
  EXPECT_FALSE(src->GetOutput()->GetInformation()->Has(vtkDataObject::DATA_TIME_STEP()));
  EXPECT_GT(InsideCount(src->GetOutput()), 0);
}

TEST(TextTargetSource, EmptyFontFileUsesVtksBuiltInFont)
{
  vtkNew<vtkTextTargetSource> src;
  MessageCatcher catcher(src);
  const double dejavu = FieldValue(Make(src, "L"), "TargetArea");
  src->SetFontFile("");
  const double arial = FieldValue(Make(src, "L"), "TargetArea");
  EXPECT_TRUE(catcher.Errors.empty()) << catcher.All();
  EXPECT_GT(arial, 0.0);
  EXPECT_NE(arial, dejavu);
  src->SetFontFile("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf");
  const double regular = FieldValue(Make(src, "L"), "TargetArea");
  EXPECT_LT(regular, 0.8 * dejavu) << "the regular face is thinner than the bold one";
}

TEST(TextTargetSource, PrintSelfShowsEveryParameter)
{
  vtkNew<vtkTextTargetSource> src;
  std::ostringstream os;
  src->Print(os);
  for (const char* p : { "Text: S", "FontFile: /usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf",
         "FontSize: 200", "PixelSize: 1", "Padding: 24", "WordDuration: 30", "FillHoles: off", "Depth: 0",
         "MaximumPixels: 67108864" })
  {
    EXPECT_NE(os.str().find(p), std::string::npos) << p;
  }
}

TEST(TextTargetSource, RenderTime)
{
  vtkNew<vtkTextTargetSource> src;
  for (const auto& c : std::vector<std::pair<const char*, int>>{
         { "L", 120 }, { "S", 200 }, { "BubbleFlow", 200 }, { "S|O|N", 200 }, { "HELLO", 1000 } })
  {
    src->SetText(c.first);
    src->SetFontSize(c.second);
    const auto t0 = std::chrono::steady_clock::now();
    src->Update();
    const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("'%s' at FontSize %d: %d x %d image, TargetArea %g, %.2f ms (render + masks)\n",
      c.first, c.second, Dim(src->GetOutput(), 0), Dim(src->GetOutput(), 1),
      FieldValue(src->GetOutput(), "TargetArea"), ms);
    EXPECT_GT(InsideCount(src->GetOutput()), 0);
    EXPECT_LT(ms, 5000.0);
  }
}

TEST(TextTargetSource, BubbleTakesALetter)
{
  vtkNew<vtkTextTargetSource> src;
  src->SetText("L");
  src->SetFontSize(120);
  vtkNew<vtkImageToDriverField> field;
  field->SetInputConnection(src->GetOutputPort());
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetInputConnection(field->GetOutputPort());
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(0, seed->GetOutputPort());
  flow->SetInputConnection(1, field->GetOutputPort());
  vtkNew<vtkBubbleShapeMetrics> metrics;
  metrics->SetInputConnection(0, flow->GetOutputPort());
  metrics->SetInputConnection(1, field->GetOutputPort());
  MessageCatcher catcher(flow);

  const double tEnd = flow->GetNumberOfFrames() * flow->GetTimeStep() * flow->GetStepsPerFrame();
  ASSERT_TRUE(metrics->UpdateTimeStep(tEnd));
  vtkTable* t = metrics->GetOutput();
  std::printf("'L' FontSize 120 (TargetArea %g): IoU %.4f, Hausdorff %.2f px, area error %.1e, "
              "corner gap %.2f px (%g corners)\n",
    FieldValue(src->GetOutput(), "TargetArea"), Column(t, "IoU"), Column(t, "HausdorffDistance"),
    Column(t, "AreaError"), Column(t, "MaxCornerGap"), Column(t, "CornerCount"));
  EXPECT_GE(Column(t, "IoU"), 0.97);
  EXPECT_LE(Column(t, "HausdorffDistance"), 3.0);
  EXPECT_LE(Column(t, "AreaError"), 1e-3);
  EXPECT_TRUE(catcher.Errors.empty()) << catcher.All();
}

//------------------------------------------------------------------------------
// Bad inputs (Testing/BadInputs.md): an error that says what to do, no
// output, no exception, and a valid output again once the input is fixed.
struct BadCase
{
  std::string Name;
  std::string Text;
  std::string FontFile;
  int FontSize;
  double WordDuration;
  double PixelSize;
  vtkIdType MaximumPixels;
  std::string Expected;
};

/// ctest shows the case's name, not its bytes.
void PrintTo(const BadCase& c, std::ostream* os)
{
  *os << c.Name;
}

class TextTargetBadInput : public ::testing::TestWithParam<BadCase>
{
};

TEST_P(TextTargetBadInput, ErrorAndNoOutput)
{
  const BadCase& c = GetParam();
  vtkNew<vtkTextTargetSource> src;
  MessageCatcher catcher(src);
  src->SetText(c.Text.c_str());
  src->SetFontFile(c.FontFile.c_str());
  src->SetFontSize(c.FontSize);
  src->SetWordDuration(c.WordDuration);
  src->SetPixelSize(c.PixelSize);
  src->SetMaximumPixels(c.MaximumPixels);
  // No timing here (it failed at 2.25 s under ASan on a busy machine): the
  // messages say the size was refused before anything was rendered, and
  // ctest's timeout catches a hang.
  const int ok = src->UpdateTimeStep(0.0);
  EXPECT_FALSE(ok);
  EXPECT_EQ(src->GetOutput()->GetNumberOfPoints(), 0);
  EXPECT_TRUE(catcher.ErrorContains(c.Expected)) << "expected '" << c.Expected << "' in: " << catcher.All();
  EXPECT_TRUE(catcher.ErrorContains("Text Target: ")) << catcher.All();

  // Fixed, the same source works again.
  src->SetText("L|T");
  src->SetFontFile("/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf");
  src->SetFontSize(80);
  src->SetWordDuration(5.0);
  src->SetPixelSize(1.0);
  src->SetMaximumPixels(vtkIdType(64) * 1024 * 1024);
  catcher.Errors.clear();
  EXPECT_TRUE(src->UpdateTimeStep(6.0));
  EXPECT_TRUE(catcher.Errors.empty()) << catcher.All();
  EXPECT_EQ(Word(src->GetOutput()), "T");
}

namespace
{
const std::string kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";
const vtkIdType kMax = vtkIdType(64) * 1024 * 1024;
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();
} // namespace

INSTANTIATE_TEST_SUITE_P(BadInputs, TextTargetBadInput,
  ::testing::Values(BadCase{ "EmptyText", "", kFont, 120, 30, 1, kMax, "the text is empty" },
    BadCase{ "BlankText", "  \t ", kFont, 120, 30, 1, kMax, "the text is empty" },
    BadCase{ "EmptyWord", "A||B", kFont, 120, 30, 1, kMax, "word 2 of 3" },
    BadCase{ "OnlySpacesWord", "A| |B", kFont, 120, 30, 1, kMax, "word 2 of 3" },
    BadCase{ "NoGlyph", "\xC2\xA0", kFont, 120, 30, 1, kMax, "no visible glyph" },
    BadCase{ "MissingFontFile", "L", "/no/such/font.ttf", 120, 30, 1, kMax,
      "'/no/such/font.ttf' does not exist; install the Debian package fonts-dejavu-core" },
    BadCase{ "FontFileIsADirectory", "L", "/usr/share/fonts", 120, 30, 1, kMax,
      "is not a regular file" },
    BadCase{ "FontFileIsNotAFont", "L", kDataDir + "/Targets/README.md", 120, 30, 1, kMax,
      "FreeType cannot read" },
    BadCase{ "FontSizeZero", "L", kFont, 0, 30, 1, kMax, "FontSize is 0; set it to a number of pixels from 1 to 10000" },
    BadCase{ "FontSizeNegative", "L", kFont, -12, 30, 1, kMax, "FontSize is -12" },
    BadCase{ "FontSizeHuge", "L", kFont, 40000, 30, 1, kMax, "FontSize is 40000" },
    BadCase{ "ImageOverMaximumPixels", "WWWWWWWW", kFont, 9000, 30, 1, kMax,
      "more than MaximumPixels (67108864); lower FontSize" },
    BadCase{ "SmallMaximumPixels", "L", kFont, 120, 30, 1, 1000, "more than MaximumPixels (1000)" },
    BadCase{ "WordDurationZero", "A|B", kFont, 120, 0, 1, kMax,
      "WordDuration is 0 but Text holds 2 words; set WordDuration to the positive number" },
    BadCase{ "WordDurationNegative", "A|B|C", kFont, 120, -1, 1, kMax, "WordDuration is -1" },
    BadCase{ "WordDurationNaN", "A|B", kFont, 120, kNaN, 1, kMax, "WordDuration is nan" },
    BadCase{ "WordDurationInfinite", "A|B", kFont, 120, kInf, 1, kMax, "WordDuration is inf" },
    BadCase{ "PixelSizeNaN", "L", kFont, 120, 30, kNaN, kMax, "PixelSize is nan" }),
  [](const ::testing::TestParamInfo<BadCase>& info) { return info.param.Name; });

TEST(TextTargetSource, NullTextIsAnError)
{
  vtkNew<vtkTextTargetSource> src;
  MessageCatcher catcher(src);
  src->SetText(nullptr);
  EXPECT_FALSE(src->UpdateTimeStep(0.0));
  EXPECT_TRUE(catcher.ErrorContains("the text is empty")) << catcher.All();
  EXPECT_EQ(src->GetOutput()->GetNumberOfPoints(), 0);
  EXPECT_EQ(src->GetNumberOfWords(), 0);
}

// Depth > 0 (issue 19): the glyphs extruded into a 3D target volume, the
// 2D mask on Depth slices between Padding empty ones, cubic voxels,
// TargetVolume = inside pixels x Depth x voxel volume, no Intensity; the
// volume counts against MaximumPixels.
TEST(TextTargetSource, DepthExtrudesTheWordIntoAVolume)
{
  vtkNew<vtkTextTargetSource> flat;
  flat->SetText("O");
  flat->SetFontSize(40);
  flat->SetPadding(4);
  flat->SetPixelSize(0.5);
  flat->Update();
  vtkImageData* image = flat->GetOutput();
  int d2[3];
  image->GetDimensions(d2);
  vtkNew<vtkTextTargetSource> text;
  text->SetText("O");
  text->SetFontSize(40);
  text->SetPadding(4);
  text->SetPixelSize(0.5);
  text->SetDepth(6);
  text->Update();
  vtkImageData* volume = text->GetOutput();
  int d3[3];
  volume->GetDimensions(d3);
  ASSERT_EQ(d3[0], d2[0]);
  ASSERT_EQ(d3[1], d2[1]);
  ASSERT_EQ(d3[2], 6 + 2 * 4);
  double spacing[3];
  volume->GetSpacing(spacing);
  EXPECT_EQ(spacing[0], 0.5);
  EXPECT_EQ(spacing[2], 0.5) << "cubic voxels";
  vtkDataArray* mask2 = image->GetPointData()->GetArray("TargetMask");
  vtkDataArray* mask3 = volume->GetPointData()->GetArray("TargetMask");
  ASSERT_NE(mask3, nullptr);
  EXPECT_EQ(volume->GetPointData()->GetArray("Intensity"), nullptr);
  const vtkIdType slice = vtkIdType(d2[0]) * d2[1];
  vtkIdType inside = 0;
  for (int k = 0; k < d3[2]; ++k)
    for (vtkIdType p = 0; p < slice; ++p)
    {
      const bool in2 = mask2->GetComponent(p, 0) > 0.5;
      const bool in3 = mask3->GetComponent(k * slice + p, 0) > 0.5;
      EXPECT_EQ(in3, in2 && k >= 4 && k < 10) << "slice " << k << " pixel " << p;
      inside += in3 ? 1 : 0;
      if (in3 != (in2 && k >= 4 && k < 10))
        return;
    }
  vtkDataArray* target = volume->GetFieldData()->GetArray("TargetVolume");
  ASSERT_NE(target, nullptr);
  EXPECT_DOUBLE_EQ(target->GetComponent(0, 0), double(inside) * 0.125);
  EXPECT_EQ(volume->GetFieldData()->GetArray("TargetArea"), nullptr);
  EXPECT_EQ(volume->GetFieldData()->GetArray("HoleCount")->GetComponent(0, 0), 1.0);
  // The volume is what MaximumPixels limits.
  vtkNew<vtkTextTargetSource> big;
  big->SetText("O");
  big->SetFontSize(40);
  big->SetPadding(4);
  big->SetDepth(6);
  big->SetMaximumPixels(slice * 10);
  MessageCatcher messages(big);
  big->Update();
  EXPECT_TRUE(messages.ErrorContains("more than MaximumPixels")) << messages.All();
}
