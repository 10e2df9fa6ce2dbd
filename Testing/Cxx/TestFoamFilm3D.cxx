/**
 * @file TestFoamFilm3D.cxx
 * @brief The soap film on 3D foams through Bubble Flow (issue 22):
 * FilmThickness (double, one per point), FilmColor (unsigned char RGB) and
 * LiquidVolume in both OutputModes, the liquid kept frame after frame, a
 * Films output written and read back continues its film, and a thickness
 * array of the wrong length or with a bad value is refused.
 */
#include "PipelineTestUtilities.h"

#include "vtkBubbleFlowFilter.h"
#include "vtkFoamSeedSource.h"

#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

using bubbleflow_test::MessageCatcher;
using bubbleflow_test::WriteAndRead;

namespace
{
double FieldValue(vtkDataObject* d, const char* name)
{
  vtkDataArray* a = d->GetFieldData()->GetArray(name);
  return a && a->GetNumberOfTuples() > 0 ? a->GetComponent(0, 0) : NAN;
}

/// A double bubble of radii 20 and 15, EdgeLength 4 (a quick foam).
void DoubleBubble(vtkFoamSeedSource* seed)
{
  seed->SetDimension(vtkFoamSeedSource::DIMENSION_3D);
  seed->RemoveAllCenters();
  seed->RemoveAllRadii();
  seed->AddCenter(0.0, 0.0, 0.0);
  seed->AddCenter(24.0, 0.0, 0.0);
  seed->AddRadius(20.0);
  seed->AddRadius(15.0);
  seed->SetEdgeLength(4.0);
}
} // namespace

TEST(FoamFilm3D, FilmArraysInBothModesAndTheLiquidKept)
{
  vtkNew<vtkFoamSeedSource> seed;
  DoubleBubble(seed);
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(seed->GetOutputPort());
  flow->SetNumberOfFrames(4);
  flow->SetGravity(0.0, 0.0, -0.5);
  flow->SetDrainageRate(5.0);
  double liquid0 = NAN;
  for (int mode : { vtkBubbleFlowFilter::FILMS, vtkBubbleFlowFilter::BUBBLES })
  {
    flow->SetOutputMode(mode);
    MessageCatcher messages(flow);
    flow->UpdateTimeStep(0.0);
    ASSERT_TRUE(messages.Errors.empty()) << messages.All();
    if (std::isnan(liquid0))
    {
      liquid0 = FieldValue(flow->GetOutput(), "LiquidVolume");
    }
    flow->UpdateTimeStep(1e9);
    ASSERT_TRUE(messages.Errors.empty()) << messages.All();
    vtkPolyData* out = flow->GetOutput();
    const vtkIdType n = out->GetNumberOfPoints();
    auto* h = vtkDoubleArray::SafeDownCast(out->GetPointData()->GetArray("FilmThickness"));
    auto* c = vtkUnsignedCharArray::SafeDownCast(out->GetPointData()->GetArray("FilmColor"));
    ASSERT_NE(h, nullptr) << "mode " << mode;
    ASSERT_NE(c, nullptr) << "mode " << mode;
    EXPECT_EQ(h->GetNumberOfTuples(), n);
    EXPECT_EQ(h->GetNumberOfComponents(), 1);
    EXPECT_EQ(c->GetNumberOfTuples(), n);
    EXPECT_EQ(c->GetNumberOfComponents(), 3);
    double range[2];
    h->GetRange(range, 0);
    EXPECT_GT(range[1] - range[0], 1.0) << "gravity drained the film";
    EXPECT_GE(range[0], 10.0 - 1e-9);
    const double liquid = FieldValue(out, "LiquidVolume");
    EXPECT_GT(liquid, 0.0);
    EXPECT_NEAR(liquid, liquid0, 1e-9 * liquid0) << "mode " << mode;
  }
}

TEST(FoamFilm3D, AFilmsOutputReadBackContinuesItsFilm)
{
  vtkNew<vtkFoamSeedSource> seed;
  DoubleBubble(seed);
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(seed->GetOutputPort());
  flow->SetNumberOfFrames(3);
  flow->SetOutputMode(vtkBubbleFlowFilter::FILMS);
  flow->SetGravity(0.0, 0.0, -0.5);
  flow->SetDrainageRate(5.0);
  flow->UpdateTimeStep(1e9);
  auto back = WriteAndRead(flow->GetOutput(), "FoamFilm3D_films");
  vtkNew<vtkBubbleFlowFilter> again;
  again->SetInputData(back);
  again->SetOutputMode(vtkBubbleFlowFilter::FILMS);
  MessageCatcher messages(again);
  again->UpdateTimeStep(0.0);
  ASSERT_TRUE(messages.Errors.empty()) << messages.All();
  vtkDataArray* before = back->GetPointData()->GetArray("FilmThickness");
  vtkDataArray* after = again->GetOutput()->GetPointData()->GetArray("FilmThickness");
  ASSERT_NE(before, nullptr);
  ASSERT_NE(after, nullptr);
  ASSERT_EQ(after->GetNumberOfTuples(), before->GetNumberOfTuples());
  double range[2];
  before->GetRange(range, 0);
  ASSERT_GT(range[1] - range[0], 1.0);
  for (vtkIdType i = 0; i < before->GetNumberOfTuples(); ++i)
  {
    ASSERT_NEAR(after->GetComponent(i, 0), before->GetComponent(i, 0), 1e-9 * range[1]) << "point " << i;
  }
  EXPECT_NEAR(FieldValue(again->GetOutput(), "LiquidVolume"), FieldValue(back, "LiquidVolume"),
    1e-9 * FieldValue(back, "LiquidVolume"));
  // SimulateFilm off: the array is not read and no film arrays come out.
  vtkNew<vtkBubbleFlowFilter> off;
  off->SimulateFilmOff();
  off->SetInputData(back);
  off->SetOutputMode(vtkBubbleFlowFilter::FILMS);
  off->UpdateTimeStep(0.0);
  EXPECT_GT(off->GetOutput()->GetNumberOfPoints(), 0);
  EXPECT_EQ(off->GetOutput()->GetPointData()->GetArray("FilmThickness"), nullptr);
  EXPECT_EQ(off->GetOutput()->GetFieldData()->GetArray("LiquidVolume"), nullptr);
}

TEST(FoamFilm3D, BadThicknessArraysOnAFoamAreErrors)
{
  vtkNew<vtkFoamSeedSource> seed;
  DoubleBubble(seed);
  seed->SetOutputModeToFilms();
  seed->Update();
  const vtkIdType n = seed->GetOutput()->GetNumberOfPoints();
  struct Case
  {
    vtkIdType Tuples;
    double Value;
    const char* Message;
  };
  const Case cases[] = { { n - 5, 300.0, "tuples" }, { n, -1.0, "finite number of nanometres" },
    { n, std::numeric_limits<double>::quiet_NaN(), "finite number of nanometres" } };
  for (const Case& c : cases)
  {
    auto pd = vtkSmartPointer<vtkPolyData>::New();
    pd->ShallowCopy(seed->GetOutput());
    vtkNew<vtkDoubleArray> h;
    h->SetName("FilmThickness");
    h->SetNumberOfTuples(c.Tuples);
    h->Fill(300.0);
    h->SetValue(c.Tuples / 2, c.Value);
    pd->GetPointData()->AddArray(h);
    vtkNew<vtkBubbleFlowFilter> flow;
    flow->SetInputData(pd);
    MessageCatcher messages(flow);
    flow->UpdateTimeStep(0.0);
    EXPECT_TRUE(messages.ErrorContains("FilmThickness")) << messages.All();
    EXPECT_TRUE(messages.ErrorContains(c.Message)) << messages.All();
    EXPECT_EQ(flow->GetOutput()->GetNumberOfPoints(), 0);
    // With the film off the array is not read.
    vtkNew<vtkBubbleFlowFilter> off;
    off->SimulateFilmOff();
    off->SetInputData(pd);
    MessageCatcher quiet(off);
    off->UpdateTimeStep(0.0);
    EXPECT_TRUE(quiet.Errors.empty()) << quiet.All();
  }
}
