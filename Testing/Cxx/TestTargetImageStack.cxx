/**
 * @file TestTargetImageStack.cxx
 * @brief GoogleTest of vtkTargetImageReader's ReadAsImageStack (issue 13): a
 * list of PNG slices read as one 3D volume (dimensions, z spacing, values,
 * TargetVolume, no time), one slice equal to the 2D read, the option off
 * unchanged, and the bad stacks (slices of different sizes, over the cap, a
 * .series file) as clear errors. Slices are written at run time with
 * vtkPNGWriter (VTK's y-up images upright, so indices match the reader's).
 */
#include "vtkTargetImageReader.h"

#include "PipelineTestUtilities.h"

#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkNew.h"
#include "vtkPNGWriter.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnsignedCharArray.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

using bubbleflow_test::MessageCatcher;

namespace
{
constexpr int W = 24;
constexpr int H = 16;

std::string TempPath(const std::string& name)
{
  return std::string(BUBBLEFLOW_TEST_TEMP_DIR) + "/TargetImageStack_" + name;
}

/// Slice k: a dark (inside) square [2, 2 + 3 (k + 1)) in x and y on white.
bool DarkInSlice(int k, int i, int j)
{
  const int end = 2 + 3 * (k + 1);
  return i >= 2 && i < end && j >= 2 && j < end;
}

std::string WriteSlice(int k, int width = W, int height = H)
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(width, height, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* p = static_cast<unsigned char*>(image->GetScalarPointer());
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i)
      p[j * width + i] = DarkInSlice(k, i, j) ? 0 : 255;
  // Named after the test too: ctest runs each test in its own process, in
  // parallel, and two tests writing the same file race (seen under ASan).
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string path = TempPath(std::string(test ? test->name() : "none") + "_slice" + std::to_string(k) +
    "_" + std::to_string(width) + "x" + std::to_string(height) + ".png");
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetInputData(image);
  writer->Write();
  return path;
}

std::vector<std::string> WriteStack(int n)
{
  std::vector<std::string> files;
  for (int k = 0; k < n; ++k)
    files.push_back(WriteSlice(k));
  return files;
}
} // namespace

TEST(TargetImageStack, ThreeSlicesAreOneVolume)
{
  const std::vector<std::string> files = WriteStack(3);
  vtkNew<vtkTargetImageReader> reader;
  for (const std::string& f : files)
    reader->AddFileName(f.c_str());
  EXPECT_EQ(reader->GetNumberOfFileNames(), 3);
  EXPECT_EQ(std::string(reader->GetFileNameAt(2)), files[2]);
  EXPECT_EQ(reader->GetFileNameAt(3), nullptr);
  reader->SetPixelSize(0.5);
  reader->ReadAsImageStackOn();
  MessageCatcher messages(reader);
  reader->Update();
  ASSERT_TRUE(messages.Errors.empty()) << messages.All();
  vtkImageData* out = reader->GetOutput();
  int dims[3];
  out->GetDimensions(dims);
  EXPECT_EQ(dims[0], W);
  EXPECT_EQ(dims[1], H);
  EXPECT_EQ(dims[2], 3);
  for (int a = 0; a < 3; ++a)
  {
    EXPECT_DOUBLE_EQ(out->GetSpacing()[a], 0.5) << a; // slice k at z = k * 0.5
    EXPECT_DOUBLE_EQ(out->GetOrigin()[a], 0.0) << a;
  }
  vtkDataArray* mask = out->GetPointData()->GetArray("TargetMask");
  vtkDataArray* intensity = out->GetPointData()->GetArray("Intensity");
  ASSERT_TRUE(mask && intensity);
  EXPECT_EQ(out->GetPointData()->GetScalars(), mask);
  int inside = 0;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < H; ++j)
      for (int i = 0; i < W; ++i)
      {
        const vtkIdType p = (static_cast<vtkIdType>(k) * H + j) * W + i;
        const bool dark = DarkInSlice(k, i, j);
        ASSERT_EQ(mask->GetTuple1(p), dark ? 1.0 : 0.0) << i << "," << j << "," << k;
        ASSERT_EQ(intensity->GetTuple1(p), dark ? 0.0 : 1.0) << i << "," << j << "," << k;
        inside += dark ? 1 : 0;
      }
  EXPECT_EQ(inside, 9 + 36 + 81);
  vtkDataArray* volume = out->GetFieldData()->GetArray("TargetVolume");
  ASSERT_NE(volume, nullptr);
  EXPECT_DOUBLE_EQ(volume->GetTuple1(0), inside * 0.125);
  EXPECT_EQ(out->GetFieldData()->GetArray("TargetArea"), nullptr);
  vtkInformation* info = reader->GetOutputInformation(0);
  EXPECT_FALSE(info->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()));
}

TEST(TargetImageStack, OneSliceAndOptionOffReadTheTwoDImage)
{
  const std::vector<std::string> files = WriteStack(2);
  vtkNew<vtkTargetImageReader> plain;
  plain->SetFileName(files[1].c_str());
  plain->Update();

  // Off: the list is ignored, FileName is read as today.
  vtkNew<vtkTargetImageReader> off;
  off->SetFileName(files[1].c_str());
  off->AddFileName(files[0].c_str());
  off->AddFileName(files[1].c_str());
  off->Update();
  // On with one file in the list: that file's 2D image.
  vtkNew<vtkTargetImageReader> one;
  one->AddFileName(files[1].c_str());
  one->ReadAsImageStackOn();
  one->Update();
  for (vtkTargetImageReader* r : { off.Get(), one.Get() })
  {
    vtkImageData* a = r->GetOutput();
    vtkImageData* b = plain->GetOutput();
    int da[3], db[3];
    a->GetDimensions(da);
    b->GetDimensions(db);
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(da[c], db[c]);
    EXPECT_DOUBLE_EQ(a->GetSpacing()[2], 1.0);
    ASSERT_NE(a->GetFieldData()->GetArray("TargetArea"), nullptr);
    EXPECT_EQ(a->GetFieldData()->GetArray("TargetArea")->GetTuple1(0),
      b->GetFieldData()->GetArray("TargetArea")->GetTuple1(0));
    EXPECT_EQ(a->GetFieldData()->GetArray("TargetVolume"), nullptr);
    vtkDataArray* ma = a->GetPointData()->GetArray("TargetMask");
    vtkDataArray* mb = b->GetPointData()->GetArray("TargetMask");
    ASSERT_TRUE(ma && mb);
    for (vtkIdType p = 0; p < mb->GetNumberOfTuples(); ++p)
      ASSERT_EQ(ma->GetTuple1(p), mb->GetTuple1(p)) << p;
  }
}

TEST(TargetImageStack, BadStacksAreClearErrors)
{
  std::vector<std::string> files = WriteStack(2);
  const std::string odd = WriteSlice(2, W + 1, H);
  const std::string series = TempPath("slices.png.series");
  std::ofstream(series) << R"({"file-series-version": "1.0", "files": []})";
  struct Case
  {
    const char* Name;
    std::vector<std::string> Files;
    vtkIdType MaximumPixels;
    std::vector<std::string> Expected;
  };
  const Case cases[] = {
    { "slices of different sizes", { files[0], files[1], odd }, 1 << 20,
      { "must share their size", "24x16", "25x16", odd } },
    { "over the cap", files, 2 * W * H - 1, { "over MaximumPixels", "768 voxels" } },
    { ".series file", { files[0], series }, 1 << 20, { ".series file", "ReadAsImageStack" } },
    { "missing slice", { files[0], TempPath("missing.png") }, 1 << 20, { "slice 1" } },
  };
  for (const Case& c : cases)
  {
    vtkNew<vtkTargetImageReader> reader;
    for (const std::string& f : c.Files)
      reader->AddFileName(f.c_str());
    reader->ReadAsImageStackOn();
    reader->SetMaximumPixels(c.MaximumPixels);
    MessageCatcher messages(reader);
    EXPECT_NO_THROW(reader->Update()) << c.Name;
    EXPECT_EQ(messages.Errors.size(), 1u) << c.Name << ": " << messages.All();
    for (const std::string& e : c.Expected)
      EXPECT_TRUE(messages.ErrorContains(e)) << c.Name << " (" << e << "): " << messages.All();
    EXPECT_EQ(reader->GetOutput()->GetNumberOfPoints(), 0) << c.Name;
  }
}
