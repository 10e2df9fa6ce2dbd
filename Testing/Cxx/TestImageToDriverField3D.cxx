// Pipeline tests of vtkImageToDriverField on 3D volumes (issue 13): the
// arrays and field data of a ball against its analytic shape, a torus's genus
// warning, the sub-extent crop, a binary .vti round trip, and the bad inputs.
#include "vtkImageToDriverField.h"

#include "PipelineTestUtilities.h"

#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTrivialProducer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkXMLImageDataReader.h"
#include "vtkXMLImageDataWriter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

using bubbleflow_test::MessageCatcher;

namespace
{
constexpr int N = 48;      // voxels per side
constexpr double C = 24.0; // centre, voxel index
constexpr double R = 12.0; // ball radius, voxels
constexpr double H = 0.5;  // spacing, world units per voxel

/// N^3 volume (spacing H, origin (1, 2, 3)) whose TargetMask is `inside`
/// of the voxel index, with a stale TargetArea in its field data.
vtkSmartPointer<vtkImageData> MakeVolume(const std::function<bool(int, int, int)>& inside,
  int n = N, double h = H)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n, n, n);
  image->SetSpacing(h, h, h);
  image->SetOrigin(1.0, 2.0, 3.0);
  vtkNew<vtkUnsignedCharArray> mask;
  mask->SetName("TargetMask");
  mask->SetNumberOfTuples(static_cast<vtkIdType>(n) * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        mask->SetValue((static_cast<vtkIdType>(k) * n + j) * n + i, inside(i, j, k) ? 1 : 0);
  image->GetPointData()->SetScalars(mask);
  vtkNew<vtkDoubleArray> oldArea;
  oldArea->SetName("TargetArea");
  oldArea->InsertNextValue(-1.0);
  image->GetFieldData()->AddArray(oldArea);
  return image;
}

bool InBall(int i, int j, int k)
{
  return (i - C) * (i - C) + (j - C) * (j - C) + (k - C) * (k - C) <= R * R;
}

bool InTorus(int i, int j, int k)
{
  // Ring radius 14, tube radius 5 voxels, axis z.
  const double rho = std::hypot(i - C, j - C) - 14.0;
  return rho * rho + (k - C) * (k - C) <= 25.0;
}

vtkIdType Id(int i, int j, int k, int n = N)
{
  return (static_cast<vtkIdType>(k) * n + j) * n + i;
}

double FieldValue(vtkImageData* image, const char* name)
{
  vtkDataArray* a = image->GetFieldData()->GetArray(name);
  return a ? a->GetTuple1(0) : std::nan("");
}
} // namespace

TEST(ImageToDriverField3D, BallGivesTheArraysAndTheVolume)
{
  auto input = MakeVolume(InBall);
  vtkNew<vtkImageToDriverField> filter;
  filter->SetInputData(input);
  filter->SetBandWidth(2.0); // 4 voxels
  filter->SetBlurSigma(1.5); // 3 voxels
  MessageCatcher messages(filter);
  filter->Update();
  ASSERT_TRUE(messages.Errors.empty()) << messages.All();
  EXPECT_TRUE(messages.Warnings.empty());
  vtkImageData* out = filter->GetOutput();
  const vtkIdType count = static_cast<vtkIdType>(N) * N * N;
  ASSERT_EQ(out->GetNumberOfPoints(), count);
  int dims[3];
  out->GetDimensions(dims);
  EXPECT_EQ(dims[2], N);
  EXPECT_DOUBLE_EQ(out->GetSpacing()[2], H);
  EXPECT_DOUBLE_EQ(out->GetOrigin()[2], 3.0);

  vtkPointData* pd = out->GetPointData();
  vtkDataArray* field = pd->GetArray("DriverField");
  vtkDataArray* gradient = pd->GetArray("DriverGradient");
  vtkDataArray* distance = pd->GetArray("SignedDistance");
  vtkDataArray* mask = pd->GetArray("TargetMask");
  ASSERT_TRUE(field && gradient && distance && mask);
  EXPECT_EQ(pd->GetScalars(), field);
  EXPECT_EQ(pd->GetVectors(), gradient);
  EXPECT_EQ(field->GetDataType(), VTK_FLOAT);
  EXPECT_EQ(gradient->GetDataType(), VTK_FLOAT);
  EXPECT_EQ(distance->GetDataType(), VTK_FLOAT);
  EXPECT_EQ(field->GetNumberOfComponents(), 1);
  EXPECT_EQ(gradient->GetNumberOfComponents(), 3);
  EXPECT_EQ(distance->GetNumberOfComponents(), 1);
  for (vtkDataArray* a : { field, gradient, distance, mask })
    EXPECT_EQ(a->GetNumberOfTuples(), count) << a->GetName();
  EXPECT_DOUBLE_EQ(field->GetRange()[1], 1.0);

  // Field data: TargetVolume = inside voxels x voxel volume, no TargetArea, genus 0.
  vtkIdType inside = 0;
  for (vtkIdType p = 0; p < count; ++p)
    inside += mask->GetTuple1(p) > 0.5 ? 1 : 0;
  EXPECT_DOUBLE_EQ(FieldValue(out, "TargetVolume"), inside * H * H * H);
  EXPECT_EQ(out->GetFieldData()->GetArray("TargetArea"), nullptr);
  ASSERT_NE(vtkIntArray::SafeDownCast(out->GetFieldData()->GetArray("TargetGenus")), nullptr);
  EXPECT_EQ(FieldValue(out, "TargetGenus"), 0.0);

  // Centre: the nearest outside voxel centre is about R + 0.5 voxels away
  // (the surface half a voxel before it): -(R - 0.5) voxels within 0.5.
  const int c = static_cast<int>(C);
  EXPECT_NEAR(distance->GetTuple1(Id(c, c, c)), -(R - 0.5) * H, 0.5 * H);

  // Across the band the gradient points at the surface: inward (-n) from
  // outside, outward (+n) from inside, n the ball's analytic normal.
  int checked = 0;
  for (int k = 0; k < N; ++k)
    for (int j = 0; j < N; ++j)
      for (int i = 0; i < N; ++i)
      {
        const double n[3] = { i - C, j - C, k - C };
        const double r = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        const bool outside = r >= R + 3.0 && r <= R + 7.0;
        const bool within = r >= R - 7.0 && r <= R - 3.0;
        if (!outside && !within)
          continue;
        double g[3];
        gradient->GetTuple(Id(i, j, k), g);
        const double norm = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
        ASSERT_GT(norm, 0.0) << i << "," << j << "," << k;
        const double cosine = (g[0] * n[0] + g[1] * n[1] + g[2] * n[2]) / (norm * r);
        if (outside)
          EXPECT_LT(cosine, -0.9) << "outside at " << i << "," << j << "," << k;
        else
          EXPECT_GT(cosine, 0.9) << "inside at " << i << "," << j << "," << k;
        ++checked;
      }
  EXPECT_GT(checked, 10000);
}

TEST(ImageToDriverField3D, TorusReportsGenusOneWithAWarning)
{
  vtkNew<vtkImageToDriverField> filter;
  filter->SetInputData(MakeVolume(InTorus));
  MessageCatcher messages(filter);
  filter->Update();
  ASSERT_TRUE(messages.Errors.empty()) << messages.All();
  EXPECT_EQ(FieldValue(filter->GetOutput(), "TargetGenus"), 1.0);
  ASSERT_EQ(messages.Warnings.size(), 1u);
  EXPECT_NE(messages.Warnings[0].find("the target has 1 handle(s) (genus 1, e.g. a torus)"),
    std::string::npos)
    << messages.Warnings[0];
  EXPECT_NE(filter->GetOutput()->GetPointData()->GetArray("DriverField"), nullptr);
}

TEST(ImageToDriverField3D, AllInsideHasItsSurfaceAlongTheFaces)
{
  const int n = 16;
  vtkNew<vtkImageToDriverField> filter;
  filter->SetInputData(MakeVolume([](int, int, int) { return true; }, n, 1.0));
  MessageCatcher messages(filter);
  filter->Update();
  ASSERT_TRUE(messages.Errors.empty()) << messages.All();
  vtkImageData* out = filter->GetOutput();
  EXPECT_DOUBLE_EQ(FieldValue(out, "TargetVolume"), n * n * n);
  EXPECT_EQ(FieldValue(out, "TargetGenus"), 0.0);
  vtkDataArray* distance = out->GetPointData()->GetArray("SignedDistance");
  ASSERT_NE(distance, nullptr);
  // The face layer is half a voxel inside the surface; the centre deepest.
  EXPECT_FLOAT_EQ(distance->GetTuple1(Id(0, 7, 7, n)), -0.5);
  EXPECT_LT(distance->GetRange()[1], 0.0);
  EXPECT_GT(out->GetPointData()->GetArray("DriverField")->GetTuple1(Id(0, 7, 7, n)),
    out->GetPointData()->GetArray("DriverField")->GetTuple1(Id(7, 7, 7, n)));
}

TEST(ImageToDriverField3D, CoarseBlurIsIgnoredWithAWarning)
{
  vtkNew<vtkImageToDriverField> filter;
  filter->SetInputData(MakeVolume(InBall));
  filter->SetCoarseBlurSigma(10.0);
  MessageCatcher messages(filter);
  filter->Update();
  ASSERT_TRUE(messages.Errors.empty()) << messages.All();
  ASSERT_EQ(messages.Warnings.size(), 1u);
  EXPECT_NE(messages.Warnings[0].find("2D-only"), std::string::npos) << messages.Warnings[0];
  EXPECT_EQ(filter->GetOutput()->GetPointData()->GetArray("DriverFieldCoarse"), nullptr);
  EXPECT_EQ(filter->GetOutput()->GetPointData()->GetArray("DriverGradientCoarse"), nullptr);
}

TEST(ImageToDriverField3D, SubExtentRequestGivesTheWholeRunValues)
{
  auto image = MakeVolume(InBall);
  vtkNew<vtkTrivialProducer> producer;
  producer->SetOutput(image);
  vtkNew<vtkImageToDriverField> full;
  full->SetInputConnection(producer->GetOutputPort());
  full->Update();
  auto whole = vtkSmartPointer<vtkImageData>::New();
  whole->DeepCopy(full->GetOutput());

  vtkNew<vtkImageToDriverField> part;
  part->SetInputConnection(producer->GetOutputPort());
  MessageCatcher messages(part);
  part->UpdateInformation();
  int slab[6] = { 0, N - 1, 0, N - 1, N / 2, N - 1 }; // upper z half
  ASSERT_TRUE(part->UpdateExtent(slab));
  ASSERT_TRUE(messages.Errors.empty()) << messages.All();
  int inputRequest[6];
  producer->GetOutputInformation(0)->Get(
    vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), inputRequest);
  EXPECT_EQ(inputRequest[4], 0);
  EXPECT_EQ(inputRequest[5], N - 1);
  vtkImageData* out = part->GetOutput();
  int ext[6];
  out->GetExtent(ext);
  for (int a = 0; a < 6; ++a)
    EXPECT_EQ(ext[a], slab[a]);
  for (const char* name : { "DriverField", "DriverGradient", "SignedDistance" })
  {
    vtkDataArray* a = out->GetPointData()->GetArray(name);
    vtkDataArray* b = whole->GetPointData()->GetArray(name);
    ASSERT_TRUE(a && b) << name;
    for (int k = ext[4]; k <= ext[5]; k += 3)
      for (int j = 0; j < N; j += 2)
        for (int i = 0; i < N; ++i)
        {
          int ijk[3] = { i, j, k };
          for (int c = 0; c < a->GetNumberOfComponents(); ++c)
            ASSERT_EQ(a->GetComponent(out->ComputePointId(ijk), c),
              b->GetComponent(whole->ComputePointId(ijk), c))
              << name;
        }
  }
  EXPECT_EQ(FieldValue(out, "TargetVolume"), FieldValue(whole, "TargetVolume"));
}

TEST(ImageToDriverField3D, BinaryVtiRoundTrip)
{
  vtkNew<vtkImageToDriverField> filter;
  filter->SetInputData(MakeVolume(InTorus));
  MessageCatcher messages(filter); // the genus warning, tested above
  filter->Update();
  const std::string path = std::string(BUBBLEFLOW_TEST_TEMP_DIR) + "/driver_field_3d.vti";
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetInputConnection(filter->GetOutputPort());
  writer->SetDataModeToBinary();
  ASSERT_EQ(writer->Write(), 1);
  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkImageData* back = reader->GetOutput();
  vtkImageData* out = filter->GetOutput();
  ASSERT_EQ(back->GetNumberOfPoints(), out->GetNumberOfPoints());
  for (int a = 0; a < 3; ++a)
  {
    EXPECT_DOUBLE_EQ(back->GetSpacing()[a], out->GetSpacing()[a]);
    EXPECT_DOUBLE_EQ(back->GetOrigin()[a], out->GetOrigin()[a]);
  }
  for (const char* name : { "DriverField", "DriverGradient", "SignedDistance", "TargetMask" })
  {
    vtkDataArray* a = back->GetPointData()->GetArray(name);
    vtkDataArray* b = out->GetPointData()->GetArray(name);
    ASSERT_TRUE(a && b) << name;
    ASSERT_EQ(a->GetNumberOfComponents(), b->GetNumberOfComponents()) << name;
    for (vtkIdType p = 0; p < b->GetNumberOfTuples(); p += 7)
      for (int c = 0; c < b->GetNumberOfComponents(); ++c)
        ASSERT_EQ(a->GetComponent(p, c), b->GetComponent(p, c)) << name << " " << p;
  }
  EXPECT_EQ(FieldValue(back, "TargetVolume"), FieldValue(out, "TargetVolume"));
  EXPECT_EQ(FieldValue(back, "TargetGenus"), 1.0);
}

TEST(ImageToDriverField3D, BadVolumesAreClearErrors)
{
  struct Case
  {
    const char* Name;
    vtkSmartPointer<vtkImageData> Input;
    vtkIdType MaximumVoxels;
    double BlurSigma;
    const char* Expected;
  };
  auto anisotropic = MakeVolume(InBall);
  anisotropic->SetSpacing(0.5, 0.5, 1.0);
  // A 4096^3 extent with a one-value mask: refused from its size before
  // anything is allocated (the mask alone would take 64 GB).
  auto huge = vtkSmartPointer<vtkImageData>::New();
  huge->SetDimensions(4096, 4096, 4096);
  vtkNew<vtkUnsignedCharArray> tiny;
  tiny->SetName("TargetMask");
  tiny->InsertNextValue(1);
  huge->GetPointData()->AddArray(tiny);
  const vtkIdType defaultCap = vtkNew<vtkImageToDriverField>()->GetMaximumVoxels();
  const Case cases[] = {
    { "no inside voxel", MakeVolume([](int, int, int) { return false; }), defaultCap, 3.0,
      "no inside voxels" },
    { "anisotropic", anisotropic, defaultCap, 3.0, "resample the target volume to cubic voxels" },
    { "over the cap", MakeVolume(InBall), 1000, 3.0, "over MaximumVoxels = 1000" },
    { "huge extent", huge, defaultCap, 3.0, "over MaximumVoxels" },
    { "blur larger than the volume",
      MakeVolume([](int i, int j, int k) { return i > 2 && j > 2 && k > 2 && i < 6 && j < 6 && k < 6; },
        8, 1.0),
      defaultCap, 20.0,
      "larger than the volume" },
  };
  for (const Case& c : cases)
  {
    vtkNew<vtkImageToDriverField> filter;
    filter->SetInputData(c.Input);
    filter->SetMaximumVoxels(c.MaximumVoxels);
    filter->SetBlurSigma(c.BlurSigma);
    MessageCatcher messages(filter);
    EXPECT_NO_THROW(filter->Update()) << c.Name;
    ASSERT_EQ(messages.Errors.size(), 1u) << c.Name << ": " << messages.All();
    EXPECT_TRUE(messages.ErrorContains(c.Expected)) << c.Name << ": " << messages.All();
    EXPECT_EQ(filter->GetOutput()->GetPointData()->GetArray("DriverField"), nullptr) << c.Name;
  }
}
