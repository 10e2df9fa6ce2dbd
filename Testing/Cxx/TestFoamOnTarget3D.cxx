/**
 * @file TestFoamOnTarget3D.cxx
 * @brief Connected 3D bubbles taking a 3D target through the VTK filters
 * (issue 19): Foam Seed with a 3D Target fills it (Dimension Automatic),
 * Bubble Flow drives the outer films, Bubble Shape Metrics judges the union
 * in both output modes; and the bad inputs of a 3D fill are refused with a
 * message saying what to change (Testing/BadInputs.md, "3D foams").
 */
#include "vtkBubbleFlowFilter.h"
#include "vtkBubbleShapeMetrics.h"
#include "vtkFoamSeedSource.h"
#include "vtkImageToDriverField.h"

#include "PipelineTestUtilities.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkTable.h"
#include "vtkUnsignedCharArray.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>

using bubbleflow_test::MessageCatcher;

namespace
{
vtkSmartPointer<vtkImageData> Volume(int nx, int ny, int nz, const std::function<bool(int, int, int)>& inside)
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

/// A bar 40 x 12 x 12 voxels in a 52 x 24 x 24 volume.
vtkSmartPointer<vtkImageData> Bar()
{
  return Volume(52, 24, 24, [](int i, int j, int k) { return i >= 6 && i < 46 && j >= 6 && j < 18 && k >= 6 && k < 18; });
}

double Column(vtkTable* t, const char* name)
{
  vtkAbstractArray* a = t->GetColumnByName(name);
  return a ? a->GetVariantValue(0).ToDouble() : std::nan("");
}
} // namespace

TEST(FoamOnTarget3D, FoamSeedFillsABarAndBubbleFlowTakesIt)
{
  vtkSmartPointer<vtkImageData> bar = Bar();
  vtkNew<vtkImageToDriverField> field;
  field->SetInputData(bar);
  vtkNew<vtkFoamSeedSource> seed;
  seed->SetInputConnection(field->GetOutputPort());
  seed->SetNumberOfBubbles(4);
  seed->SetSeedScale(0.9);
  seed->Update();
  vtkPolyData* films = seed->GetOutput();
  ASSERT_NE(films->GetCellData()->GetArray("Regions"), nullptr) << "a 3D target gives a 3D foam (Films)";
  vtkDataArray* targets = films->GetFieldData()->GetArray("TargetVolume");
  ASSERT_NE(targets, nullptr);
  ASSERT_EQ(targets->GetNumberOfTuples(), 4);
  double sum = 0.0;
  for (vtkIdType b = 0; b < 4; ++b)
    sum += targets->GetComponent(b, 0);
  EXPECT_DOUBLE_EQ(sum, 40.0 * 12 * 12) << "the bubbles' targets add up to the target's volume";

  vtkNew<vtkBubbleFlowFilter> flow;
  flow->SetInputConnection(seed->GetOutputPort());
  flow->SetInputConnection(1, field->GetOutputPort());
  for (const int mode : { vtkBubbleFlowFilter::FILMS, vtkBubbleFlowFilter::BUBBLES })
  {
    flow->SetOutputMode(mode);
    vtkNew<vtkBubbleShapeMetrics> metrics;
    metrics->SetInputConnection(flow->GetOutputPort());
    metrics->SetInputConnection(1, field->GetOutputPort());
    metrics->UpdateTimeStep(1e30); // the last frame
    vtkTable* row = metrics->GetOutput();
    EXPECT_GE(Column(row, "IoU"), 0.95) << "mode " << mode;
    EXPECT_LE(Column(row, "HausdorffDistance"), 2.0) << "mode " << mode;
    EXPECT_LE(Column(row, "WorstBubbleVolumeError"), 1e-9) << "mode " << mode;
    EXPECT_LE(Column(row, "VolumeError"), 1e-9) << "mode " << mode;
  }
  vtkPolyData* out = flow->GetOutput();
  vtkDataArray* ids = out->GetCellData()->GetArray("BubbleId");
  ASSERT_NE(ids, nullptr);
  std::set<int> seen;
  for (vtkIdType c = 0; c < ids->GetNumberOfTuples(); ++c)
    seen.insert(int(ids->GetComponent(c, 0)));
  EXPECT_EQ(seen.size(), 4u);
}

// A ring asked to be one bubble gets three around its hole (one would go
// around it), as a 2D ring does.
TEST(FoamOnTarget3D, ARingGetsBubblesAroundItsHole)
{
  vtkSmartPointer<vtkImageData> ring = Volume(32, 32, 12, [](int i, int j, int k) {
    const double q = std::hypot(i - 15.5, j - 15.5) - 9.0;
    return q * q + (k - 5.5) * (k - 5.5) <= 9.0;
  });
  vtkNew<vtkFoamSeedSource> seed;
  seed->SetInputData(ring);
  seed->SetNumberOfBubbles(1);
  seed->Update();
  vtkDataArray* targets = seed->GetOutput()->GetFieldData()->GetArray("TargetVolume");
  ASSERT_NE(targets, nullptr);
  EXPECT_EQ(targets->GetNumberOfTuples(), 3);
}

TEST(FoamOnTarget3D, BadFillsAreRefusedWithAReason)
{
  auto refused = [](vtkImageData* target, const std::function<void(vtkFoamSeedSource*)>& set, const char* words) {
    vtkNew<vtkFoamSeedSource> seed;
    seed->SetInputData(target);
    set(seed);
    MessageCatcher messages(seed);
    seed->Update();
    EXPECT_TRUE(messages.ErrorContains(words)) << words << ": " << messages.All();
    EXPECT_EQ(seed->GetOutput()->GetNumberOfPoints(), 0) << words;
  };
  vtkSmartPointer<vtkImageData> small = Volume(8, 8, 8, [](int i, int j, int k) {
    return i >= 2 && i < 5 && j >= 2 && j < 5 && k >= 2 && k < 5; // 27 voxels
  });
  refused(small, [](vtkFoamSeedSource* s) { s->SetNumberOfBubbles(28); }, "more than the 27 inside voxels");
  refused(small, [](vtkFoamSeedSource* s) { s->SetNumberOfBubbles(0); }, "at least 1");
  vtkSmartPointer<vtkImageData> two = Volume(16, 8, 8, [](int i, int j, int k) {
    return j >= 2 && j < 6 && k >= 2 && k < 6 && ((i >= 2 && i < 6) || (i >= 9 && i < 13));
  });
  refused(two, [](vtkFoamSeedSource* s) { s->SetNumberOfBubbles(1); }, "2 separate parts");
  vtkSmartPointer<vtkImageData> empty = Volume(8, 8, 8, [](int, int, int) { return false; });
  refused(empty, [](vtkFoamSeedSource* s) { s->SetNumberOfBubbles(2); }, "no inside voxels");
  vtkSmartPointer<vtkImageData> stretched = Bar();
  stretched->SetSpacing(1.0, 1.0, 2.0);
  refused(stretched, [](vtkFoamSeedSource* s) { s->SetNumberOfBubbles(4); }, "not cubes");
  // A 3D target with a 2D seed, and a 2D target with a 3D seed.
  refused(Bar(), [](vtkFoamSeedSource* s) { s->SetDimension(vtkFoamSeedSource::DIMENSION_2D); },
    "but Dimension is 2");
  vtkSmartPointer<vtkImageData> flat = Volume(16, 16, 1, [](int i, int j, int) { return i > 3 && i < 12 && j > 3 && j < 12; });
  refused(flat, [](vtkFoamSeedSource* s) { s->SetDimension(vtkFoamSeedSource::DIMENSION_3D); },
    "2D image but Dimension is 3");
  refused(Bar(), [](vtkFoamSeedSource* s) { s->SetNumberOfBubbles(4); s->SetEdgeLength(-1.0); }, "EdgeLength");
}
