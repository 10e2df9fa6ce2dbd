/**
 * @file TestBubbleFlowFilm.cxx
 * @brief The soap film through Bubble Flow (issue 22): FilmThickness,
 * FilmColor and LiquidVolume on a 3D bubble's output, the liquid conserved
 * frame after frame, gravity draining the top into the bottom, a film
 * continued from a previous run's output written and read back as a user
 * would (XML), and the bad inputs the issue names refused with messages.
 */
#include "PipelineTestUtilities.h"

#include "ThinFilmOptics.h"
#include "vtkBubbleFlowFilter.h"
#include "vtkBubbleSeedSource.h"

#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkXMLPolyDataReader.h"
#include "vtkXMLPolyDataWriter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

using bubbleflow_test::MessageCatcher;

namespace
{
double FieldValue(vtkDataObject* d, const char* name)
{
  vtkDataArray* a = d->GetFieldData()->GetArray(name);
  return a && a->GetNumberOfTuples() > 0 ? a->GetComponent(0, 0) : NAN;
}

/// A free 3D bubble of radius 12 (Bubble Seed by hand) into Bubble Flow.
struct FreeBubble
{
  vtkNew<vtkBubbleSeedSource> Seed;
  vtkNew<vtkBubbleFlowFilter> Flow;
  FreeBubble()
  {
    this->Seed->SetDimension(3);
    this->Seed->SetCenter(0.0, 0.0, 0.0);
    this->Seed->SetRadius(12.0);
    this->Flow->SetInputConnection(this->Seed->GetOutputPort());
    this->Flow->SetNumberOfFrames(8);
    this->Flow->SimulateFilmOn();
  }
  vtkPolyData* At(double t)
  {
    this->Flow->UpdateTimeStep(t);
    return this->Flow->GetOutput();
  }
};

/// Thickness-weighted mean height of the points above (z > 0) and below.
void MeanThicknessTopBottom(vtkPolyData* out, double& top, double& bottom)
{
  vtkDataArray* h = out->GetPointData()->GetArray("FilmThickness");
  double sum[2] = { 0.0, 0.0 };
  int count[2] = { 0, 0 };
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    double x[3];
    out->GetPoint(i, x);
    if (std::abs(x[2]) < 6.0)
    {
      continue; // only the caps
    }
    const int k = x[2] > 0.0 ? 0 : 1;
    sum[k] += h->GetComponent(i, 0);
    ++count[k];
  }
  top = sum[0] / std::max(1, count[0]);
  bottom = sum[1] / std::max(1, count[1]);
}
} // namespace

// The film's defaults: uniform at 500 nm on a still bubble, coloured by the
// interference table, its liquid 500 nm x the area and kept.
TEST(BubbleFlowFilm, FilmIsUniformColouredAndConserved)
{
  FreeBubble run;
  MessageCatcher messages(run.Flow);
  vtkPolyData* first = run.At(0.0);
  ASSERT_TRUE(messages.Errors.empty()) << messages.All();
  vtkDataArray* h = first->GetPointData()->GetArray("FilmThickness");
  auto* rgb = vtkUnsignedCharArray::SafeDownCast(first->GetPointData()->GetArray("FilmColor"));
  ASSERT_NE(h, nullptr);
  ASSERT_NE(rgb, nullptr);
  ASSERT_EQ(h->GetNumberOfTuples(), first->GetNumberOfPoints());
  ASSERT_EQ(rgb->GetNumberOfComponents(), 3);
  ASSERT_EQ(rgb->GetNumberOfTuples(), first->GetNumberOfPoints());
  const bubbleflow::FilmColorTable table;
  for (vtkIdType i = 0; i < first->GetNumberOfPoints(); ++i)
  {
    ASSERT_NEAR(h->GetComponent(i, 0), 500.0, 1e-9);
    const auto expected = table.Color8(h->GetComponent(i, 0));
    for (int c = 0; c < 3; ++c)
    {
      ASSERT_EQ(rgb->GetValue(3 * i + c), expected[c]);
    }
  }
  const double liquid0 = FieldValue(first, "LiquidVolume");
  // 500 nm over the seed's polyhedral area, within 1 % of the sphere's.
  EXPECT_NEAR(liquid0, 500.0 * 4.0 * M_PI * 144.0, 0.01 * 500.0 * 4.0 * M_PI * 144.0);
  double lo = 1e300, hi = -1e300;
  for (int frame = 1; frame <= 8; ++frame)
  {
    vtkPolyData* out = run.At(frame * 1.0);
    EXPECT_NEAR(FieldValue(out, "LiquidVolume"), liquid0, 1e-9 * liquid0) << "frame " << frame;
    h = out->GetPointData()->GetArray("FilmThickness");
    ASSERT_NE(h, nullptr);
    double range[2];
    h->GetRange(range, 0);
    lo = std::min(lo, range[0]);
    hi = std::max(hi, range[1]);
  }
  // A still sphere without gravity keeps a uniform film (its remeshing
  // shares liquid by area: a few tenths of a percent at most).
  EXPECT_GT(lo, 500.0 * 0.99);
  EXPECT_LT(hi, 500.0 * 1.01);
}

// Gravity along -z: the top thins, the bottom thickens, the liquid stays.
TEST(BubbleFlowFilm, GravityDrainsTheTopIntoTheBottom)
{
  FreeBubble run;
  run.Flow->SetGravity(0.0, 0.0, -0.5);
  run.Flow->SetDrainageRate(5.0);
  MessageCatcher messages(run.Flow);
  const double liquid0 = FieldValue(run.At(0.0), "LiquidVolume");
  double lastTop = 500.0, lastBottom = 500.0;
  for (int frame = 2; frame <= 8; frame += 2)
  {
    vtkPolyData* out = run.At(frame * 1.0);
    ASSERT_TRUE(messages.Errors.empty()) << messages.All();
    double top = 0.0, bottom = 0.0;
    MeanThicknessTopBottom(out, top, bottom);
    EXPECT_LT(top, lastTop) << "frame " << frame;
    EXPECT_GT(bottom, lastBottom) << "frame " << frame;
    lastTop = top;
    lastBottom = bottom;
    EXPECT_NEAR(FieldValue(out, "LiquidVolume"), liquid0, 1e-9 * liquid0) << "frame " << frame;
    double range[2];
    out->GetPointData()->GetArray("FilmThickness")->GetRange(range, 0);
    EXPECT_GE(range[0], 10.0 - 1e-9); // the black-film floor
  }
  EXPECT_LT(lastTop, 0.9 * 500.0);
  EXPECT_GT(lastBottom, 1.1 * 500.0);
}

// A run's output written to .vtp and read back continues its film: the
// new run's first frame has the same thickness, point by point.
TEST(BubbleFlowFilm, AWrittenOutputContinuesItsFilm)
{
  FreeBubble run;
  run.Flow->SetGravity(0.0, 0.0, -0.5);
  run.Flow->SetDrainageRate(5.0);
  vtkPolyData* out = run.At(4.0);
  const std::string file = std::string(BUBBLEFLOW_TEST_TEMP_DIR) + "/film_continue.vtp";
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(out);
  writer->SetFileName(file.c_str());
  writer->SetDataModeToBinary();
  ASSERT_EQ(writer->Write(), 1);
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(file.c_str());
  vtkNew<vtkBubbleFlowFilter> next;
  next->SimulateFilmOn();
  next->SetInputConnection(reader->GetOutputPort());
  MessageCatcher messages(next);
  next->UpdateTimeStep(0.0);
  ASSERT_TRUE(messages.Errors.empty()) << messages.All();
  vtkDataArray* before = out->GetPointData()->GetArray("FilmThickness");
  vtkDataArray* after = next->GetOutput()->GetPointData()->GetArray("FilmThickness");
  ASSERT_NE(after, nullptr);
  ASSERT_EQ(after->GetNumberOfTuples(), before->GetNumberOfTuples());
  double range[2];
  before->GetRange(range, 0);
  ASSERT_GT(range[1] - range[0], 50.0); // a film that is not uniform
  for (vtkIdType i = 0; i < before->GetNumberOfTuples(); ++i)
  {
    ASSERT_NEAR(after->GetComponent(i, 0), before->GetComponent(i, 0), 1e-9 * range[1]) << "point " << i;
  }
  EXPECT_NEAR(FieldValue(next->GetOutput(), "LiquidVolume"), FieldValue(out, "LiquidVolume"),
    1e-9 * FieldValue(out, "LiquidVolume"));
}

TEST(BubbleFlowFilm, OnByDefaultAndOffMeansNoFilmArrays)
{
  // A 3D bubble gets its film without asking (Bubble Flow's defaults).
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetDimension(3);
  seed->SetRadius(10.0);
  vtkNew<vtkBubbleFlowFilter> fresh;
  EXPECT_EQ(fresh->GetSimulateFilm(), 1);
  fresh->SetInputConnection(seed->GetOutputPort());
  fresh->UpdateTimeStep(0.0);
  EXPECT_NE(fresh->GetOutput()->GetPointData()->GetArray("FilmColor"), nullptr);
  EXPECT_NE(fresh->GetOutput()->GetFieldData()->GetArray("LiquidVolume"), nullptr);
  FreeBubble run;
  run.Flow->SimulateFilmOff();
  vtkPolyData* out = run.At(1.0);
  EXPECT_EQ(out->GetPointData()->GetArray("FilmThickness"), nullptr);
  EXPECT_EQ(out->GetPointData()->GetArray("FilmColor"), nullptr);
  EXPECT_EQ(out->GetFieldData()->GetArray("LiquidVolume"), nullptr);
  EXPECT_GT(out->GetNumberOfPoints(), 100);
}

TEST(BubbleFlowFilm, BadParametersAreErrorsWithTheReason)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double bad : { 0.0, -5.0, nan })
  {
    FreeBubble run;
    run.Flow->SetInitialThickness(bad);
    MessageCatcher messages(run.Flow);
    vtkPolyData* out = run.At(0.0);
    EXPECT_TRUE(messages.ErrorContains("soap film")) << bad << ": " << messages.All();
    EXPECT_TRUE(messages.ErrorContains("InitialThickness")) << bad << ": " << messages.All();
    EXPECT_EQ(out->GetNumberOfPoints(), 0);
  }
  {
    FreeBubble run;
    run.Flow->SetGravity(0.0, nan, 0.0);
    MessageCatcher messages(run.Flow);
    EXPECT_EQ(run.At(0.0)->GetNumberOfPoints(), 0);
    EXPECT_TRUE(messages.ErrorContains("Gravity")) << messages.All();
  }
  {
    FreeBubble run;
    run.Flow->SetFilmDiffusion(-1.0);
    MessageCatcher messages(run.Flow);
    EXPECT_EQ(run.At(0.0)->GetNumberOfPoints(), 0);
    EXPECT_TRUE(messages.ErrorContains("Diffusion")) << messages.All();
  }
  {
    FreeBubble run;
    run.Flow->SetDrainageRate(-1.0);
    MessageCatcher messages(run.Flow);
    EXPECT_EQ(run.At(0.0)->GetNumberOfPoints(), 0);
    EXPECT_TRUE(messages.ErrorContains("DrainageRate")) << messages.All();
  }
  {
    // Off, the film's parameters are not looked at.
    FreeBubble run;
    run.Flow->SetInitialThickness(nan);
    run.Flow->SimulateFilmOff();
    MessageCatcher messages(run.Flow);
    EXPECT_GT(run.At(0.0)->GetNumberOfPoints(), 0);
    EXPECT_TRUE(messages.Errors.empty()) << messages.All();
  }
}

TEST(BubbleFlowFilm, BadThicknessArraysOnTheInputAreErrors)
{
  vtkNew<vtkBubbleSeedSource> seed;
  seed->SetDimension(3);
  seed->SetRadius(10.0);
  seed->Update();
  const vtkIdType n = seed->GetOutput()->GetNumberOfPoints();
  auto withThickness = [&](vtkIdType tuples, double value) {
    auto pd = vtkSmartPointer<vtkPolyData>::New();
    pd->ShallowCopy(seed->GetOutput());
    vtkNew<vtkDoubleArray> h;
    h->SetName("FilmThickness");
    h->SetNumberOfTuples(tuples);
    h->Fill(300.0);
    if (tuples > 0)
    {
      h->SetValue(tuples / 2, value);
    }
    pd->GetPointData()->AddArray(h);
    return pd;
  };
  struct Case
  {
    vtkIdType Tuples;
    double Value;
    const char* Message;
  };
  const Case cases[] = { { n - 7, 300.0, "tuples" }, { n, -1.0, "finite number of nanometres" },
    { n, std::numeric_limits<double>::quiet_NaN(), "finite number of nanometres" } };
  for (const Case& c : cases)
  {
    vtkNew<vtkBubbleFlowFilter> flow;
    flow->SimulateFilmOn();
    flow->SetInputData(withThickness(c.Tuples, c.Value));
    MessageCatcher messages(flow);
    flow->UpdateTimeStep(0.0);
    EXPECT_TRUE(messages.ErrorContains("FilmThickness")) << messages.All();
    EXPECT_TRUE(messages.ErrorContains(c.Message)) << messages.All();
    EXPECT_EQ(flow->GetOutput()->GetNumberOfPoints(), 0);
  }
  {
    // A point no triangle uses is dropped by the repair: the thickness no
    // longer matches the points.
    auto pd = withThickness(n, 300.0);
    vtkNew<vtkPoints> points;
    points->DeepCopy(pd->GetPoints());
    points->InsertNextPoint(100.0, 100.0, 100.0);
    pd->SetPoints(points);
    vtkNew<vtkDoubleArray> h;
    h->SetName("FilmThickness");
    h->SetNumberOfTuples(n + 1);
    h->Fill(300.0);
    pd->GetPointData()->Initialize();
    pd->GetPointData()->AddArray(h);
    vtkNew<vtkBubbleFlowFilter> flow;
    flow->SimulateFilmOn();
    flow->SetInputData(pd);
    MessageCatcher messages(flow);
    flow->UpdateTimeStep(0.0);
    EXPECT_TRUE(messages.ErrorContains("merged or dropped")) << messages.All();
    EXPECT_EQ(flow->GetOutput()->GetNumberOfPoints(), 0);
  }
  // A valid one is continued.
  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SimulateFilmOn();
  flow->SetInputData(withThickness(n, 300.0));
  flow->UpdateTimeStep(0.0);
  vtkDataArray* h = flow->GetOutput()->GetPointData()->GetArray("FilmThickness");
  ASSERT_NE(h, nullptr);
  EXPECT_NEAR(h->GetComponent(0, 0), 300.0, 1e-9);
}
