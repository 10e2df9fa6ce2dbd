// Pipeline tests of vtkImageToDriverField.
#include "vtkImageToDriverField.h"

#include "DriverField.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTrivialProducer.h"
#include "vtkUnsignedCharArray.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace
{
constexpr double kPi = 3.14159265358979323846;
constexpr int N = 256;
constexpr double C = 128.0;
constexpr double R = 40.0;

// N x N disk target (spacing h, origin 0), mask array of the given VTK type.
vtkSmartPointer<vtkImageData> MakeDisk(int type = VTK_UNSIGNED_CHAR, const char* name = "TargetMask",
  double h = 1.0, int nz = 1)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(N, N, nz);
  image->SetSpacing(h, h, h);
  vtkSmartPointer<vtkDataArray> mask;
  mask.TakeReference(vtkDataArray::CreateDataArray(type));
  mask->SetName(name);
  mask->SetNumberOfTuples(static_cast<vtkIdType>(N) * N * nz);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < N; ++j)
      for (int i = 0; i < N; ++i)
      {
        const bool inside = (i - C) * (i - C) + (j - C) * (j - C) <= R * R;
        mask->SetTuple1((static_cast<vtkIdType>(k) * N + j) * N + i, inside ? 1.0 : 0.0);
      }
  image->GetPointData()->AddArray(mask);
  auto oldArea = vtkSmartPointer<vtkDoubleArray>::New();
  oldArea->SetName("TargetArea");
  oldArea->InsertNextValue(-1.0);
  image->GetFieldData()->AddArray(oldArea);
  return image;
}

struct ErrorCatcher
{
  int Count = 0;
  std::string Last;
  vtkNew<vtkCallbackCommand> Command;
  explicit ErrorCatcher(vtkObject* observed)
  {
    this->Command->SetClientData(this);
    this->Command->SetCallback([](vtkObject*, unsigned long, void* client, void* call) {
      auto* self = static_cast<ErrorCatcher*>(client);
      ++self->Count;
      self->Last = call ? static_cast<const char*>(call) : "";
    });
    observed->AddObserver(vtkCommand::ErrorEvent, this->Command);
  }
};

double Value(vtkDataArray* a, int i, int j, int c = 0)
{
  return a->GetComponent(static_cast<vtkIdType>(j) * N + i, c);
}

TEST(ImageToDriverField, DefaultsAndPrintSelf)
{
  vtkNew<vtkImageToDriverField> filter;
  EXPECT_DOUBLE_EQ(filter->GetBandWidth(), 4.0);
  EXPECT_DOUBLE_EQ(filter->GetBlurSigma(), 3.0);
  EXPECT_DOUBLE_EQ(filter->GetCoarseBlurSigma(), 0.0);
  std::ostringstream os;
  filter->Print(os);
  EXPECT_NE(os.str().find("BandWidth: 4"), std::string::npos);
  EXPECT_NE(os.str().find("BlurSigma: 3"), std::string::npos);
  EXPECT_NE(os.str().find("CoarseBlurSigma: 0"), std::string::npos);
  filter->SetCoarseBlurSigma(-1.0);
  EXPECT_DOUBLE_EQ(filter->GetCoarseBlurSigma(), 0.0); // clamped
}

TEST(ImageToDriverField, CoarseArraysOnlyWhenCoarseBlurSigmaIsSet)
{
  vtkNew<vtkImageToDriverField> filter;
  filter->SetInputData(MakeDisk());
  ErrorCatcher errors(filter);
  filter->Update();
  ASSERT_EQ(errors.Count, 0) << errors.Last;
  vtkPointData* off = filter->GetOutput()->GetPointData();
  EXPECT_EQ(off->GetArray("DriverFieldCoarse"), nullptr);
  EXPECT_EQ(off->GetArray("DriverGradientCoarse"), nullptr);
  vtkNew<vtkFloatArray> fineBefore;
  fineBefore->DeepCopy(off->GetArray("DriverField"));

  filter->SetCoarseBlurSigma(12.0);
  filter->Update();
  ASSERT_EQ(errors.Count, 0) << errors.Last;
  vtkPointData* pd = filter->GetOutput()->GetPointData();
  auto* coarse = vtkFloatArray::SafeDownCast(pd->GetArray("DriverFieldCoarse"));
  auto* coarseGradient = vtkFloatArray::SafeDownCast(pd->GetArray("DriverGradientCoarse"));
  ASSERT_TRUE(coarse && coarseGradient);
  EXPECT_EQ(coarse->GetNumberOfComponents(), 1);
  EXPECT_EQ(coarseGradient->GetNumberOfComponents(), 3);
  EXPECT_EQ(coarse->GetNumberOfTuples(), static_cast<vtkIdType>(N) * N);
  EXPECT_DOUBLE_EQ(coarse->GetRange()[1], 1.0);
  EXPECT_DOUBLE_EQ(coarseGradient->GetRange(2)[0], 0.0);
  EXPECT_DOUBLE_EQ(coarseGradient->GetRange(2)[1], 0.0);
  // The active attributes and the fine field are unchanged.
  auto* fine = vtkFloatArray::SafeDownCast(pd->GetArray("DriverField"));
  ASSERT_NE(fine, nullptr);
  EXPECT_EQ(pd->GetScalars(), fine);
  EXPECT_EQ(pd->GetVectors(), pd->GetArray("DriverGradient"));
  for (vtkIdType p = 0; p < fine->GetNumberOfTuples(); ++p)
  {
    ASSERT_EQ(fine->GetValue(p), fineBefore->GetValue(p)) << "point " << p;
  }
  // 20 px outside the disk the fine field (sigma 3) is zero, the coarse one is not.
  EXPECT_EQ(Value(fine, static_cast<int>(C + R + 20), static_cast<int>(C)), 0.0);
  EXPECT_GT(Value(coarse, static_cast<int>(C + R + 20), static_cast<int>(C)), 0.01);

  filter->SetCoarseBlurSigma(0.0);
  filter->Update();
  EXPECT_EQ(filter->GetOutput()->GetPointData()->GetArray("DriverFieldCoarse"), nullptr);
  EXPECT_EQ(filter->GetOutput()->GetPointData()->GetArray("DriverGradientCoarse"), nullptr);
}

TEST(ImageToDriverField, DiskThroughThePipeline)
{
  vtkNew<vtkImageToDriverField> filter;
  filter->SetInputData(MakeDisk());
  ErrorCatcher errors(filter);
  filter->Update();
  ASSERT_EQ(errors.Count, 0) << errors.Last;
  vtkImageData* out = filter->GetOutput();
  int ext[6];
  out->GetExtent(ext);
  EXPECT_EQ(ext[1], N - 1);
  EXPECT_EQ(ext[3], N - 1);
  EXPECT_EQ(ext[5], 0);

  vtkPointData* pd = out->GetPointData();
  auto* field = vtkFloatArray::SafeDownCast(pd->GetArray("DriverField"));
  auto* gradient = vtkFloatArray::SafeDownCast(pd->GetArray("DriverGradient"));
  auto* distance = vtkFloatArray::SafeDownCast(pd->GetArray("SignedDistance"));
  ASSERT_TRUE(field && gradient && distance);
  EXPECT_EQ(field->GetNumberOfComponents(), 1);
  EXPECT_EQ(gradient->GetNumberOfComponents(), 3);
  EXPECT_EQ(distance->GetNumberOfComponents(), 1);
  EXPECT_EQ(pd->GetScalars(), field);
  EXPECT_EQ(pd->GetVectors(), gradient);
  ASSERT_NE(pd->GetArray("TargetMask"), nullptr);
  EXPECT_TRUE(vtkUnsignedCharArray::SafeDownCast(pd->GetArray("TargetMask")));
  EXPECT_DOUBLE_EQ(field->GetRange()[1], 1.0);
  EXPECT_DOUBLE_EQ(gradient->GetRange(2)[0], 0.0);
  EXPECT_DOUBLE_EQ(gradient->GetRange(2)[1], 0.0);

  auto* area = vtkDoubleArray::SafeDownCast(out->GetFieldData()->GetArray("TargetArea"));
  ASSERT_NE(area, nullptr);
  EXPECT_EQ(area->GetNumberOfTuples(), 1);
  EXPECT_NEAR(area->GetValue(0), kPi * R * R, 0.01 * kPi * R * R);

  for (int k = 0; k < 32; ++k)
  {
    const double a = 2.0 * kPi * k / 32.0;
    // Ridge: the largest value on the ray (pixel steps) lies within 1 px of R.
    double best = -1.0;
    double bestRadius = 0.0;
    for (double rho = R - 12.0; rho <= R + 12.0; rho += 0.25)
    {
      const int i = static_cast<int>(std::lround(C + rho * std::cos(a)));
      const int j = static_cast<int>(std::lround(C + rho * std::sin(a)));
      const double v = Value(field, i, j);
      if (v > best)
      {
        best = v;
        bestRadius = std::hypot(i - C, j - C);
      }
    }
    EXPECT_NEAR(bestRadius, R, 1.0) << "angle " << a;
    // Gradient toward the outline from both sides.
    for (double rho : { R - 6.0, R + 6.0 })
    {
      const int i = static_cast<int>(std::lround(C + rho * std::cos(a)));
      const int j = static_cast<int>(std::lround(C + rho * std::sin(a)));
      const double radial =
        (Value(gradient, i, j, 0) * (i - C) + Value(gradient, i, j, 1) * (j - C)) / std::hypot(i - C, j - C);
      if (rho < R)
        EXPECT_GT(radial, 0.0) << "inside, angle " << a;
      else
        EXPECT_LT(radial, 0.0) << "outside, angle " << a;
    }
  }
  double worst = 0.0;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i)
      worst = std::max(worst, std::abs(Value(distance, i, j) - (std::hypot(i - C, j - C) - R)));
  EXPECT_LT(worst, 0.75);
}

TEST(ImageToDriverField, ChosenMaskArrayOfAnyTypeAndNaNIsOutside)
{
  auto image = MakeDisk(VTK_DOUBLE, "Shape");
  // NaN everywhere outside the disk, and a NaN in it.
  vtkDataArray* mask = image->GetPointData()->GetArray("Shape");
  for (vtkIdType p = 0; p < mask->GetNumberOfTuples(); ++p)
    if (mask->GetTuple1(p) == 0.0)
      mask->SetTuple1(p, std::numeric_limits<double>::quiet_NaN());
  mask->SetTuple1(static_cast<vtkIdType>(128) * N + 128, std::numeric_limits<double>::quiet_NaN());

  vtkNew<vtkImageToDriverField> filter;
  filter->SetInputData(image);
  filter->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "Shape");
  ErrorCatcher errors(filter);
  filter->Update();
  ASSERT_EQ(errors.Count, 0) << errors.Last;
  vtkImageData* out = filter->GetOutput();
  ASSERT_NE(out->GetPointData()->GetArray("Shape"), nullptr);
  auto* area = vtkDoubleArray::SafeDownCast(out->GetFieldData()->GetArray("TargetArea"));
  auto reference = vtkSmartPointer<vtkImageToDriverField>::New();
  reference->SetInputData(MakeDisk());
  reference->Update();
  const double refArea =
    vtkDoubleArray::SafeDownCast(reference->GetOutput()->GetFieldData()->GetArray("TargetArea"))->GetValue(0);
  EXPECT_DOUBLE_EQ(area->GetValue(0), refArea - 1.0); // the NaN pixel is outside
  // A one-pixel hole: half a pixel from the surrounding inside centres.
  EXPECT_FLOAT_EQ(out->GetPointData()->GetArray("SignedDistance")->GetTuple1(128 * N + 128), 0.5);
}

TEST(ImageToDriverField, SpacingScalesTheGradientAndTheArea)
{
  const double h = 0.5;
  vtkNew<vtkImageToDriverField> unit;
  unit->SetInputData(MakeDisk());
  unit->Update();
  vtkNew<vtkImageToDriverField> scaled;
  scaled->SetInputData(MakeDisk(VTK_UNSIGNED_CHAR, "TargetMask", h));
  scaled->SetBandWidth(4.0 * h);
  scaled->SetBlurSigma(3.0 * h);
  scaled->Update();
  vtkPointData* a = unit->GetOutput()->GetPointData();
  vtkPointData* b = scaled->GetOutput()->GetPointData();
  for (vtkIdType p = 0; p < static_cast<vtkIdType>(N) * N; p += 97)
  {
    ASSERT_EQ(a->GetArray("DriverField")->GetTuple1(p), b->GetArray("DriverField")->GetTuple1(p));
    ASSERT_FLOAT_EQ(static_cast<float>(a->GetArray("DriverGradient")->GetComponent(p, 0)),
      static_cast<float>(h * b->GetArray("DriverGradient")->GetComponent(p, 0)));
  }
  const double areaA =
    vtkDoubleArray::SafeDownCast(unit->GetOutput()->GetFieldData()->GetArray("TargetArea"))->GetValue(0);
  const double areaB =
    vtkDoubleArray::SafeDownCast(scaled->GetOutput()->GetFieldData()->GetArray("TargetArea"))->GetValue(0);
  EXPECT_DOUBLE_EQ(areaB, areaA * h * h);
}

TEST(ImageToDriverField, SubExtentRequestGivesTheWholeRunValues)
{
  auto image = MakeDisk();
  vtkNew<vtkTrivialProducer> producer;
  producer->SetOutput(image);

  vtkNew<vtkImageToDriverField> full;
  full->SetInputConnection(producer->GetOutputPort());
  full->Update();
  auto whole = vtkSmartPointer<vtkImageData>::New();
  whole->DeepCopy(full->GetOutput());

  vtkNew<vtkImageToDriverField> half;
  half->SetInputConnection(producer->GetOutputPort());
  ErrorCatcher errors(half);
  half->UpdateInformation();
  int halfExtent[6] = { 0, N - 1, N / 2, N - 1, 0, 0 }; // upper half (slab of rank 1 of 2)
  ASSERT_TRUE(half->UpdateExtent(halfExtent));
  ASSERT_EQ(errors.Count, 0) << errors.Last;

  // The input was asked for the whole image.
  int inputRequest[6];
  producer->GetOutputInformation(0)->Get(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), inputRequest);
  EXPECT_EQ(inputRequest[2], 0);
  EXPECT_EQ(inputRequest[3], N - 1);
  int wholeOut[6];
  half->GetOutputInformation(0)->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), wholeOut);
  EXPECT_EQ(wholeOut[3], N - 1);

  vtkImageData* out = half->GetOutput();
  int ext[6];
  out->GetExtent(ext);
  for (int a = 0; a < 6; ++a)
    EXPECT_EQ(ext[a], halfExtent[a]);
  for (const char* name : { "DriverField", "DriverGradient", "SignedDistance", "TargetMask" })
  {
    vtkDataArray* part = out->GetPointData()->GetArray(name);
    vtkDataArray* all = whole->GetPointData()->GetArray(name);
    ASSERT_TRUE(part && all) << name;
    for (int j = ext[2]; j <= ext[3]; ++j)
      for (int i = ext[0]; i <= ext[1]; ++i)
      {
        int ijk[3] = { i, j, 0 };
        const vtkIdType p = out->ComputePointId(ijk);
        const vtkIdType q = whole->ComputePointId(ijk);
        for (int c = 0; c < part->GetNumberOfComponents(); ++c)
          ASSERT_EQ(part->GetComponent(p, c), all->GetComponent(q, c)) << name << " " << i << "," << j;
      }
  }
  EXPECT_NE(out->GetFieldData()->GetArray("TargetArea"), nullptr);
}

TEST(ImageToDriverField, EmptyImageGivesAnEmptyOutputWithoutError)
{
  vtkNew<vtkImageData> empty;
  vtkNew<vtkImageToDriverField> filter;
  filter->SetInputData(empty);
  ErrorCatcher errors(filter);
  filter->Update();
  EXPECT_EQ(errors.Count, 0) << errors.Last;
  EXPECT_EQ(filter->GetOutput()->GetNumberOfPoints(), 0);
}

struct ErrorCase
{
  const char* Name;
  vtkSmartPointer<vtkImageData> Input;
  double BandWidth;
  double BlurSigma;
  const char* Expected;
};

TEST(ImageToDriverField, ErrorsAreReportedNotThrown)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto empty = MakeDisk();
  for (vtkIdType p = 0; p < empty->GetNumberOfPoints(); ++p)
    empty->GetPointData()->GetArray("TargetMask")->SetTuple1(p, 0.0);
  auto nonSquare = MakeDisk();
  nonSquare->SetSpacing(1.0, 2.0, 1.0);
  auto vectorMask = vtkSmartPointer<vtkImageData>::New();
  vectorMask->SetDimensions(8, 8, 1);
  vtkNew<vtkFloatArray> v;
  v->SetName("TargetMask");
  v->SetNumberOfComponents(2);
  v->SetNumberOfTuples(64);
  v->Fill(1.0);
  vectorMask->GetPointData()->AddArray(v);

  const std::vector<ErrorCase> cases = {
    { "missing array", MakeDisk(VTK_UNSIGNED_CHAR, "Other"), 4.0, 3.0,
      "the input has no point array 'TargetMask'; choose the mask array in MaskArray" },
    { "no inside pixel", empty, 4.0, 3.0,
      "the target mask has no inside pixels; check Threshold/InvertMask" },
    { "NaN BandWidth", MakeDisk(), nan, 3.0, "BandWidth" },
    { "NaN BlurSigma", MakeDisk(), 4.0, nan, "BlurSigma" },
    { "zero BandWidth", MakeDisk(), 0.0, 3.0, "BandWidth" },
    { "negative BlurSigma (clamped to 0)", MakeDisk(), 4.0, -2.0, "BlurSigma" },
    { "non-square pixels", nonSquare, 4.0, 3.0, "non-square" },
    { "two-component mask", vectorMask, 4.0, 3.0, "components" },
  };
  for (const ErrorCase& c : cases)
  {
    vtkNew<vtkImageToDriverField> filter;
    filter->SetInputData(c.Input);
    filter->SetBandWidth(c.BandWidth);
    filter->SetBlurSigma(c.BlurSigma);
    ErrorCatcher errors(filter);
    // The executive also reports the failure; silence it.
    vtkNew<vtkCallbackCommand> quiet;
    filter->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, quiet);
    EXPECT_NO_THROW(filter->Update()) << c.Name;
    EXPECT_EQ(errors.Count, 1) << c.Name;
    EXPECT_NE(errors.Last.find(c.Expected), std::string::npos) << c.Name << ": " << errors.Last;
    EXPECT_EQ(filter->GetOutput()->GetPointData()->GetArray("DriverField"), nullptr) << c.Name;
  }
  // No input at all.
  vtkNew<vtkImageToDriverField> filter;
  ErrorCatcher errors(filter);
  vtkNew<vtkCallbackCommand> quiet;
  filter->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, quiet);
  // The executive refuses the missing connection before RequestData; nothing throws.
  EXPECT_NO_THROW(filter->Update());
}

TEST(ImageToDriverField, SignedDistanceIsExactFarFromTheOutline)
{
  // An irregular target (a ring, a bar and a lone pixel) at spacing 0.25 with
  // an origin: SignedDistance at every point equals the brute-force distance
  // to the nearest pixel centre of the other class less half a pixel, far
  // from the outline too (the SignedDistance model and morphs read it there).
  constexpr int nx = 90, ny = 70;
  const double h = 0.25;
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(nx, ny, 1);
  image->SetSpacing(h, h, 1.0);
  image->SetOrigin(-3.0, 5.0, 0.0);
  vtkNew<vtkUnsignedCharArray> mask;
  mask->SetName("TargetMask");
  mask->SetNumberOfTuples(nx * ny);
  std::vector<bool> inside(nx * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
    {
      const double r = std::hypot(i - 30.3, j - 33.8);
      const bool in = (r <= 20.0 && r >= 9.0) || (i >= 60 && i <= 64 && j >= 10 && j <= 60) ||
        (i == 80 && j == 5);
      inside[j * nx + i] = in;
      mask->SetValue(j * nx + i, in ? 1 : 0);
    }
  image->GetPointData()->AddArray(mask);
  vtkNew<vtkImageToDriverField> filter;
  filter->SetInputData(image);
  filter->SetBlurSigma(0.75);
  filter->SetBandWidth(1.0);
  filter->Update();
  vtkDataArray* phi = filter->GetOutput()->GetPointData()->GetArray("SignedDistance");
  ASSERT_NE(phi, nullptr);
  double worst = 0.0, farthest = 0.0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
    {
      const bool in = inside[j * nx + i];
      double best2 = std::numeric_limits<double>::infinity();
      for (int b = 0; b < ny; ++b)
        for (int a = 0; a < nx; ++a)
          if (inside[b * nx + a] != in)
            best2 = std::min(best2, double(a - i) * (a - i) + double(b - j) * (b - j));
      const double exact = (in ? -1.0 : 1.0) * (std::sqrt(best2) - 0.5) * h;
      worst = std::max(worst, std::abs(phi->GetTuple1(j * nx + i) - exact));
      farthest = std::max(farthest, std::abs(exact));
    }
  EXPECT_GT(farthest, 5.0); // world units: 20+ pixels from the outline
  EXPECT_LT(worst, 1e-5);
}

// --- Reuse of the output arrays between runs --------------------------------

// An nx x ny "TargetMask" image: a disk of radius r about (cx, cy), or (star)
// a five-pointed star of outer radius r; mask value `inside` inside.
vtkSmartPointer<vtkImageData> MakeShape(
  int nx, int ny, double cx, double cy, double r, bool star, unsigned char inside = 1)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(nx, ny, 1);
  vtkNew<vtkUnsignedCharArray> mask;
  mask->SetName("TargetMask");
  mask->SetNumberOfTuples(static_cast<vtkIdType>(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
    {
      const double a = std::atan2(j - cy, i - cx);
      const double limit = star ? r * (0.6 + 0.4 * std::cos(5.0 * a)) : r;
      mask->SetValue(static_cast<vtkIdType>(j) * nx + i,
        std::hypot(i - cx, j - cy) <= limit ? inside : 0);
    }
  image->GetPointData()->AddArray(mask);
  return image;
}

// Same shape, type and bits.
::testing::AssertionResult SameBits(vtkDataArray* a, vtkDataArray* b, const char* name)
{
  if (!a || !b)
    return ::testing::AssertionFailure() << name << ": missing (" << a << ", " << b << ")";
  if (a->GetDataType() != b->GetDataType() || a->GetNumberOfComponents() != b->GetNumberOfComponents() ||
    a->GetNumberOfTuples() != b->GetNumberOfTuples())
    return ::testing::AssertionFailure() << name << ": type or shape differs";
  const std::size_t bytes = static_cast<std::size_t>(a->GetNumberOfValues()) * a->GetDataTypeSize();
  if (std::memcmp(a->GetVoidPointer(0), b->GetVoidPointer(0), bytes) != 0)
    return ::testing::AssertionFailure() << name << ": values differ";
  return ::testing::AssertionSuccess();
}

const char* const kOutputArrays[] = { "DriverField", "DriverGradient", "SignedDistance",
  "TargetMask", "DriverFieldCoarse", "DriverGradientCoarse" };

// Every output array of `a` equals `b`'s bit for bit (and both lack the same ones).
void ExpectSameOutput(vtkImageData* a, vtkImageData* b, const std::string& what)
{
  int ea[6], eb[6];
  a->GetExtent(ea);
  b->GetExtent(eb);
  for (int k = 0; k < 6; ++k)
    EXPECT_EQ(ea[k], eb[k]) << what;
  for (const char* name : kOutputArrays)
  {
    vtkDataArray* x = a->GetPointData()->GetArray(name);
    vtkDataArray* y = b->GetPointData()->GetArray(name);
    if (!x && !y)
      continue;
    EXPECT_TRUE(SameBits(x, y, name)) << what;
  }
  EXPECT_EQ(a->GetPointData()->GetScalars(), a->GetPointData()->GetArray("DriverField")) << what;
  EXPECT_EQ(a->GetPointData()->GetVectors(), a->GetPointData()->GetArray("DriverGradient")) << what;
  auto* areaA = vtkDoubleArray::SafeDownCast(a->GetFieldData()->GetArray("TargetArea"));
  auto* areaB = vtkDoubleArray::SafeDownCast(b->GetFieldData()->GetArray("TargetArea"));
  ASSERT_TRUE(areaA && areaB) << what;
  EXPECT_EQ(areaA->GetValue(0), areaB->GetValue(0)) << what;
}

// A new filter's output for these settings (the reference of a re-run).
vtkSmartPointer<vtkImageData> FreshOutput(
  vtkImageData* input, double sigma, double coarseSigma = 0.0, double threshold = 0.5)
{
  vtkNew<vtkImageToDriverField> filter;
  filter->SetInputData(input);
  filter->SetBlurSigma(sigma);
  filter->SetCoarseBlurSigma(coarseSigma);
  filter->SetThreshold(threshold);
  ErrorCatcher errors(filter);
  filter->Update();
  EXPECT_EQ(errors.Count, 0) << errors.Last;
  auto copy = vtkSmartPointer<vtkImageData>::New();
  copy->DeepCopy(filter->GetOutput());
  return copy;
}

TEST(ImageToDriverField, ReRunsEqualAFreshFilterBitForBit)
{
  // Shapes of one size whose fields cover different pixels, so a value left
  // over from an earlier run (a wider blur, another shape) would show.
  auto disk = MakeShape(300, 220, 150.0, 110.0, 60.0, false);
  auto star = MakeShape(300, 220, 140.0, 100.0, 90.0, true);
  vtkNew<vtkImageToDriverField> filter;
  ErrorCatcher errors(filter);
  struct Step
  {
    vtkImageData* Input;
    double Sigma, Coarse;
  };
  const Step steps[] = { { disk, 3.0, 0.0 }, { disk, 9.0, 0.0 }, { disk, 3.0, 0.0 },
    { disk, 3.0, 12.0 }, { star, 2.0, 6.0 }, { disk, 3.0, 0.0 }, { star, 3.0, 0.0 },
    { star, 3.0, 0.0 } };
  int k = 0;
  for (const Step& step : steps)
  {
    filter->SetInputData(step.Input);
    filter->SetBlurSigma(step.Sigma);
    filter->SetCoarseBlurSigma(step.Coarse);
    filter->Modified(); // the last step repeats the one before: re-execute anyway
    filter->Update();
    ASSERT_EQ(errors.Count, 0) << errors.Last;
    const std::string what = "step " + std::to_string(k++);
    ExpectSameOutput(filter->GetOutput(), FreshOutput(step.Input, step.Sigma, step.Coarse), what);
    EXPECT_EQ(filter->GetOutput()->GetPointData()->GetArray("DriverFieldCoarse") != nullptr,
      step.Coarse > 0.0)
      << what;
  }
}

TEST(ImageToDriverField, OutputArraysEqualTheCoreFieldBitForBit)
{
  // The filter writes straight into its arrays; the core's own vectors are
  // the reference (the gradient as (x, y, 0) triples of its two planes).
  auto star = MakeShape(257, 190, 120.0, 90.0, 80.0, true);
  vtkNew<vtkImageToDriverField> filter;
  filter->SetInputData(star);
  filter->SetBlurSigma(2.5);
  filter->SetCoarseBlurSigma(7.0);
  filter->Update();
  // A range cached now must not outlive the values.
  const double firstRange = filter->GetOutput()->GetPointData()->GetArray("DriverGradient")->GetRange(0)[1];
  filter->SetBlurSigma(4.0); // and again into the arrays of the first run
  filter->Update();
  vtkPointData* pd = filter->GetOutput()->GetPointData();

  bubbleflow::Grid2D grid;
  grid.nx = 257;
  grid.ny = 190;
  bubbleflow::DriverFieldParameters params;
  params.BlurSigma = 4.0;
  params.CoarseBlurSigma = 7.0;
  bubbleflow::DriverFieldResult core;
  std::string error;
  auto* mask = vtkUnsignedCharArray::SafeDownCast(star->GetPointData()->GetArray("TargetMask"));
  ASSERT_TRUE(bubbleflow::ComputeDriverField(grid, mask->GetPointer(0), params, core, error)) << error;

  auto plane = [](const std::vector<float>& v) {
    auto a = vtkSmartPointer<vtkFloatArray>::New();
    a->SetNumberOfTuples(static_cast<vtkIdType>(v.size()));
    std::memcpy(a->GetPointer(0), v.data(), v.size() * sizeof(float));
    return a;
  };
  auto triples = [](const std::vector<float>& x, const std::vector<float>& y) {
    auto a = vtkSmartPointer<vtkFloatArray>::New();
    a->SetNumberOfComponents(3);
    a->SetNumberOfTuples(static_cast<vtkIdType>(x.size()));
    for (std::size_t p = 0; p < x.size(); ++p)
    {
      a->SetTypedComponent(static_cast<vtkIdType>(p), 0, x[p]);
      a->SetTypedComponent(static_cast<vtkIdType>(p), 1, y[p]);
      a->SetTypedComponent(static_cast<vtkIdType>(p), 2, 0.0f);
    }
    return a;
  };
  EXPECT_TRUE(SameBits(pd->GetArray("DriverField"), plane(core.Field), "DriverField"));
  EXPECT_TRUE(SameBits(pd->GetArray("SignedDistance"), plane(core.SignedDistance), "SignedDistance"));
  EXPECT_TRUE(SameBits(
    pd->GetArray("DriverGradient"), triples(core.GradientX, core.GradientY), "DriverGradient"));
  EXPECT_TRUE(SameBits(pd->GetArray("DriverFieldCoarse"), plane(core.FieldCoarse), "DriverFieldCoarse"));
  EXPECT_TRUE(SameBits(pd->GetArray("DriverGradientCoarse"),
    triples(core.GradientCoarseX, core.GradientCoarseY), "DriverGradientCoarse"));
  EXPECT_EQ(vtkDoubleArray::SafeDownCast(filter->GetOutput()->GetFieldData()->GetArray("TargetArea"))
              ->GetValue(0),
    core.TargetArea);
  // Cached ranges follow the new values.
  const float largest = *std::max_element(core.GradientX.begin(), core.GradientX.end());
  EXPECT_NE(firstRange, largest);
  EXPECT_EQ(pd->GetArray("DriverGradient")->GetRange(0)[1], largest);
  EXPECT_DOUBLE_EQ(pd->GetArray("DriverField")->GetRange()[1], 1.0);
}

TEST(ImageToDriverField, AHeldOutputKeepsItsValuesWhenTheFilterReRuns)
{
  // A downstream shallow copy of the last output (ParaView's post filter,
  // a cache) holds its arrays: a re-run must not write into them.
  auto disk = MakeShape(200, 200, 100.0, 100.0, 50.0, false);
  vtkNew<vtkImageToDriverField> filter;
  filter->SetInputData(disk);
  filter->SetBlurSigma(3.0);
  filter->Update();
  auto held = vtkSmartPointer<vtkImageData>::New();
  held->ShallowCopy(filter->GetOutput());
  auto first = FreshOutput(disk, 3.0);
  vtkDataArray* heldField = held->GetPointData()->GetArray("DriverField");
  const double heldRange = heldField->GetRange()[1];

  for (double sigma : { 8.0, 5.0, 3.0, 8.0 })
  {
    filter->SetBlurSigma(sigma);
    filter->Update();
    ExpectSameOutput(held, first, "held copy after sigma " + std::to_string(sigma));
    ExpectSameOutput(filter->GetOutput(), FreshOutput(disk, sigma), "sigma " + std::to_string(sigma));
    EXPECT_NE(filter->GetOutput()->GetPointData()->GetArray("DriverField"), heldField);
  }
  EXPECT_EQ(heldField->GetRange()[1], heldRange);

  // Hand over as a pipeline consumer does: hold the newest output instead.
  for (double sigma : { 3.0, 6.0, 3.0 })
  {
    held->ShallowCopy(filter->GetOutput());
    auto expected = vtkSmartPointer<vtkImageData>::New();
    expected->DeepCopy(held);
    filter->SetBlurSigma(sigma);
    filter->Update();
    ExpectSameOutput(held, expected, "handed over, then sigma " + std::to_string(sigma));
    ExpectSameOutput(filter->GetOutput(), FreshOutput(disk, sigma), "sigma " + std::to_string(sigma));
  }
}

TEST(ImageToDriverField, ANewInputSizeGivesArraysOfThatSize)
{
  const struct
  {
    int nx, ny;
  } sizes[] = { { 256, 256 }, { 120, 90 }, { 90, 120 }, { 256, 256 }, { 401, 33 } };
  vtkNew<vtkImageToDriverField> filter;
  ErrorCatcher errors(filter);
  for (const auto& size : sizes)
  {
    auto image = MakeShape(size.nx, size.ny, 0.5 * size.nx, 0.5 * size.ny,
      0.3 * std::min(size.nx, size.ny), true);
    filter->SetInputData(image);
    filter->SetCoarseBlurSigma(size.nx == 90 ? 5.0 : 0.0);
    filter->Update();
    ASSERT_EQ(errors.Count, 0) << errors.Last;
    const std::string what = std::to_string(size.nx) + " x " + std::to_string(size.ny);
    vtkImageData* out = filter->GetOutput();
    int dims[3];
    out->GetDimensions(dims);
    EXPECT_EQ(dims[0], size.nx) << what;
    EXPECT_EQ(dims[1], size.ny) << what;
    for (const char* name : kOutputArrays)
      if (vtkDataArray* a = out->GetPointData()->GetArray(name))
        EXPECT_EQ(a->GetNumberOfTuples(), static_cast<vtkIdType>(size.nx) * size.ny) << what << " " << name;
    ExpectSameOutput(out, FreshOutput(image, 3.0, size.nx == 90 ? 5.0 : 0.0), what);
  }
}

TEST(ImageToDriverField, AMaskReadInPlaceGivesTheThresholdedMasksField)
{
  // Unsigned char values 0/7 with Threshold 0.2 are read in place (nonzero
  // is inside); the field is the 0/1 mask's, and the output's TargetMask is
  // 0/1. Threshold 6.5 thresholds a copy (7 is inside), 7 leaves nothing.
  auto ones = MakeShape(180, 150, 90.0, 75.0, 60.0, true);
  auto sevens = MakeShape(180, 150, 90.0, 75.0, 60.0, true, 7);
  const auto reference = FreshOutput(ones, 3.0);
  for (double threshold : { 0.2, 0.0, 0.999, 6.5 })
  {
    vtkNew<vtkImageToDriverField> filter;
    filter->SetInputData(sevens);
    filter->SetThreshold(threshold);
    ErrorCatcher errors(filter);
    filter->Update();
    filter->Modified(); // re-run into the kept arrays
    filter->Update();
    ASSERT_EQ(errors.Count, 0) << errors.Last;
    ExpectSameOutput(filter->GetOutput(), reference, "threshold " + std::to_string(threshold));
    EXPECT_EQ(sevens->GetPointData()->GetArray("TargetMask")->GetRange()[1], 7.0); // input untouched
  }
  vtkNew<vtkImageToDriverField> none;
  none->SetInputData(sevens);
  none->SetThreshold(7.0);
  ErrorCatcher errors(none);
  none->Update();
  EXPECT_EQ(errors.Count, 1);
}

} // namespace
