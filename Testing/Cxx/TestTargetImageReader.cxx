/**
 * @file TestTargetImageReader.cxx
 * @brief GoogleTest of vtkTargetImageReader in a real pipeline.
 *
 * Test images are written at run time into BUBBLEFLOW_TEST_TEMP_DIR, either
 * by hand (PGM, whose file row 0 is the top of the picture, and bad files) or
 * with vtkPNGWriter (which writes VTK's y-up images upright). Errors are
 * captured with an ErrorEvent observer on the reader.
 */
#include "vtkTargetImageReader.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationIntegerKey.h"
#include "vtkInformationRequestKey.h"
#include "vtkInformationStringKey.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkPNGWriter.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnsignedShortArray.h"

#include <gtest/gtest.h>

#include <cctype>
#include <cstdint>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace
{
using Bytes = std::vector<std::uint8_t>;

std::string TempPath(const std::string& name)
{
  return std::string(BUBBLEFLOW_TEST_TEMP_DIR) + "/TargetImageReader_" + name;
}

void WriteFile(const std::string& path, const Bytes& bytes)
{
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(out.good()) << path;
}

void WriteFile(const std::string& path, const std::string& bytes)
{
  WriteFile(path, Bytes(bytes.begin(), bytes.end()));
}

/// Binary PGM, picture row 0 (the top) first. value(x, row) gives the sample.
std::string WritePgm(const std::string& name, int width, int height,
  const std::function<std::uint8_t(int x, int row)>& value)
{
  std::ostringstream pgm;
  pgm << "P5\n" << width << " " << height << "\n255\n";
  for (int row = 0; row < height; ++row)
  {
    for (int x = 0; x < width; ++x)
    {
      pgm.put(static_cast<char>(value(x, row)));
    }
  }
  const std::string path = TempPath(name);
  WriteFile(path, pgm.str());
  return path;
}

/// 8 x 6 white picture with a black 3 x 2 block in its top-left corner.
std::string WriteTopLeftBlock(const std::string& name)
{
  return WritePgm(name, 8, 6, [](int x, int row) { return (x < 3 && row < 2) ? 0 : 255; });
}

/// PNG through vtkPNGWriter; value(x, y, c) with VTK y (0 = bottom).
template <typename ArrayT>
std::string WritePngVtk(const std::string& name, int width, int height, int components,
  const std::function<double(int x, int y, int c)>& value)
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(width, height, 1);
  vtkNew<ArrayT> scalars;
  scalars->SetNumberOfComponents(components);
  scalars->SetNumberOfTuples(static_cast<vtkIdType>(width) * height);
  for (int y = 0; y < height; ++y)
  {
    for (int x = 0; x < width; ++x)
    {
      for (int c = 0; c < components; ++c)
      {
        scalars->SetTypedComponent(static_cast<vtkIdType>(y) * width + x, c,
          static_cast<typename ArrayT::ValueType>(value(x, y, c)));
      }
    }
  }
  image->GetPointData()->SetScalars(scalars);
  const std::string path = TempPath(name);
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputData(image);
  writer->SetFileName(path.c_str());
  writer->Write();
  return path;
}

struct ErrorLog
{
  int Count = 0;
  std::string Messages;
};

void OnError(vtkObject*, unsigned long, void* clientData, void* callData)
{
  auto* log = static_cast<ErrorLog*>(clientData);
  ++log->Count;
  if (callData)
  {
    log->Messages += static_cast<const char*>(callData);
    log->Messages += "\n";
  }
}

/// A reader with an error observer attached.
struct ObservedReader
{
  vtkNew<vtkTargetImageReader> Reader;
  vtkNew<vtkCallbackCommand> Callback;
  ErrorLog Log;
  ObservedReader()
  {
    this->Callback->SetCallback(OnError);
    this->Callback->SetClientData(&this->Log);
    this->Reader->AddObserver(vtkCommand::ErrorEvent, this->Callback);
  }
  vtkImageData* Output() { return this->Reader->GetOutput(); }
};

int MaskAt(vtkImageData* image, int x, int y)
{
  return static_cast<int>(image->GetScalarComponentAsDouble(x, y, 0, 0));
}

double ArrayAt(vtkImageData* image, const char* name, int x, int y)
{
  int dims[3];
  image->GetDimensions(dims);
  vtkDataArray* array = image->GetPointData()->GetArray(name);
  return array ? array->GetTuple1(static_cast<vtkIdType>(y) * dims[0] + x) : -1.0;
}

double TargetArea(vtkImageData* image)
{
  vtkDataArray* area = image->GetFieldData()->GetArray("TargetArea");
  return area && area->GetNumberOfTuples() == 1 ? area->GetTuple1(0) : -1.0;
}

//------------------------------------------------------------------------------
TEST(TargetImageReader, UprightGeometryAndArrays)
{
  const std::string path = WriteTopLeftBlock("block.pgm");
  ObservedReader r;
  r.Reader->SetFileName(path.c_str());
  r.Reader->SetPixelSize(0.5);
  r.Reader->UpdateInformation();
  int whole[6];
  r.Reader->GetOutputInformation(0)->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
  EXPECT_EQ(whole[0], 0);
  EXPECT_EQ(whole[1], 7);
  EXPECT_EQ(whole[2], 0);
  EXPECT_EQ(whole[3], 5);
  EXPECT_EQ(whole[4], 0);
  EXPECT_EQ(whole[5], 0);

  r.Reader->Update();
  EXPECT_EQ(r.Log.Count, 0) << r.Log.Messages;
  vtkImageData* out = r.Output();
  int dims[3];
  out->GetDimensions(dims);
  EXPECT_EQ(dims[0], 8);
  EXPECT_EQ(dims[1], 6);
  EXPECT_EQ(dims[2], 1);
  double spacing[3], origin[3];
  out->GetSpacing(spacing);
  out->GetOrigin(origin);
  EXPECT_DOUBLE_EQ(spacing[0], 0.5);
  EXPECT_DOUBLE_EQ(spacing[1], 0.5);
  EXPECT_DOUBLE_EQ(spacing[2], 1.0);
  EXPECT_DOUBLE_EQ(origin[0], 0.0);
  EXPECT_DOUBLE_EQ(origin[1], 0.0);
  EXPECT_DOUBLE_EQ(origin[2], 0.0);

  vtkDataArray* scalars = out->GetPointData()->GetScalars();
  ASSERT_NE(scalars, nullptr);
  EXPECT_STREQ(scalars->GetName(), "TargetMask");
  EXPECT_NE(vtkUnsignedCharArray::SafeDownCast(scalars), nullptr);
  EXPECT_NE(vtkFloatArray::SafeDownCast(out->GetPointData()->GetArray("Intensity")), nullptr);
  EXPECT_NE(vtkDoubleArray::SafeDownCast(out->GetFieldData()->GetArray("TargetArea")), nullptr);

  // The block at the top of the picture is at high y.
  for (int y = 0; y < 6; ++y)
  {
    for (int x = 0; x < 8; ++x)
    {
      EXPECT_EQ(MaskAt(out, x, y), (x < 3 && y >= 4) ? 1 : 0) << "x=" << x << " y=" << y;
    }
  }
  EXPECT_DOUBLE_EQ(ArrayAt(out, "Intensity", 0, 5), 0.0);
  EXPECT_DOUBLE_EQ(ArrayAt(out, "Intensity", 7, 0), 1.0);
  // 6 inside pixels of 0.5 x 0.5.
  EXPECT_DOUBLE_EQ(TargetArea(out), 6 * 0.25);
}

TEST(TargetImageReader, PngWrittenByVtkIsUpright)
{
  // Dark block at high y in VTK; vtkPNGWriter stores it at the top of the picture.
  const std::string path = WritePngVtk<vtkUnsignedCharArray>(
    "vtkblock.png", 10, 4, 1, [](int x, int y, int) { return (x < 2 && y == 3) ? 0.0 : 255.0; });
  ObservedReader r;
  r.Reader->SetFileName(path.c_str());
  r.Reader->Update();
  EXPECT_EQ(r.Log.Count, 0) << r.Log.Messages;
  EXPECT_EQ(MaskAt(r.Output(), 0, 3), 1);
  EXPECT_EQ(MaskAt(r.Output(), 1, 3), 1);
  EXPECT_EQ(MaskAt(r.Output(), 0, 0), 0);
  EXPECT_DOUBLE_EQ(TargetArea(r.Output()), 2.0);
}

TEST(TargetImageReader, PixelSizeScalesSpacingAndArea)
{
  const std::string path = WriteTopLeftBlock("block_scaled.pgm");
  ObservedReader r;
  r.Reader->SetFileName(path.c_str());
  r.Reader->SetPixelSize(3.0);
  r.Reader->Update();
  double bounds[6];
  r.Output()->GetBounds(bounds);
  EXPECT_DOUBLE_EQ(bounds[1], 7 * 3.0);
  EXPECT_DOUBLE_EQ(bounds[3], 5 * 3.0);
  EXPECT_DOUBLE_EQ(TargetArea(r.Output()), 6 * 9.0);
  r.Reader->SetPixelSize(1.0);
  r.Reader->Update();
  EXPECT_DOUBLE_EQ(TargetArea(r.Output()), 6.0);
  EXPECT_EQ(r.Log.Count, 0) << r.Log.Messages;
}

TEST(TargetImageReader, TransparentDarkPixelsAreBackground)
{
  // Black everywhere; the right half is transparent.
  const std::string path = WritePngVtk<vtkUnsignedCharArray>("alpha.png", 4, 2, 4,
    [](int x, int, int c) { return c < 3 ? 0.0 : (x < 2 ? 255.0 : 0.0); });
  ObservedReader r;
  r.Reader->SetFileName(path.c_str());
  r.Reader->Update();
  EXPECT_EQ(r.Log.Count, 0) << r.Log.Messages;
  EXPECT_EQ(MaskAt(r.Output(), 0, 0), 1);
  EXPECT_EQ(MaskAt(r.Output(), 3, 0), 0);
  EXPECT_DOUBLE_EQ(TargetArea(r.Output()), 4.0);
}

TEST(TargetImageReader, SixteenBitIsScaled)
{
  const std::string path = WritePngVtk<vtkUnsignedShortArray>("sixteen.png", 3, 1, 1,
    [](int x, int, int) { return x == 0 ? 300.0 : (x == 1 ? 32767.0 : 65535.0); });
  ObservedReader r;
  r.Reader->SetFileName(path.c_str());
  r.Reader->Update();
  EXPECT_EQ(r.Log.Count, 0) << r.Log.Messages;
  EXPECT_NEAR(ArrayAt(r.Output(), "Intensity", 0, 0), 300.0 / 65535.0, 1e-6);
  EXPECT_NEAR(ArrayAt(r.Output(), "Intensity", 1, 0), 32767.0 / 65535.0, 1e-6);
  EXPECT_NEAR(ArrayAt(r.Output(), "Intensity", 2, 0), 1.0, 1e-6);
}

TEST(TargetImageReader, ColourUsesLuminance)
{
  // Pure red, pure blue (RGB order in VTK).
  const std::string path = WritePngVtk<vtkUnsignedCharArray>("colour.png", 2, 1, 3,
    [](int x, int, int c) { return (x == 0 && c == 0) || (x == 1 && c == 2) ? 255.0 : 0.0; });
  ObservedReader r;
  r.Reader->SetFileName(path.c_str());
  r.Reader->Update();
  EXPECT_EQ(r.Log.Count, 0) << r.Log.Messages;
  EXPECT_NEAR(ArrayAt(r.Output(), "Intensity", 0, 0), 0.299, 1e-6);
  EXPECT_NEAR(ArrayAt(r.Output(), "Intensity", 1, 0), 0.114, 1e-6);
}

TEST(TargetImageReader, ThresholdAndInvertMask)
{
  const std::string path =
    WritePgm("ramp.pgm", 256, 1, [](int x, int) { return static_cast<std::uint8_t>(x); });
  ObservedReader r;
  r.Reader->SetFileName(path.c_str());
  r.Reader->Update();
  EXPECT_DOUBLE_EQ(TargetArea(r.Output()), 128.0);
  r.Reader->SetThreshold(0.25);
  r.Reader->Update();
  EXPECT_DOUBLE_EQ(TargetArea(r.Output()), 64.0);
  r.Reader->InvertMaskOn();
  r.Reader->Update();
  EXPECT_DOUBLE_EQ(TargetArea(r.Output()), 192.0);
  EXPECT_EQ(MaskAt(r.Output(), 255, 0), 1);
  EXPECT_EQ(MaskAt(r.Output(), 0, 0), 0);
  EXPECT_EQ(r.Log.Count, 0) << r.Log.Messages;
}

TEST(TargetImageReader, AllWhiteSucceedsWithZeroArea)
{
  const std::string path = WritePgm("white.pgm", 5, 5, [](int, int) { return 255; });
  ObservedReader r;
  r.Reader->SetFileName(path.c_str());
  EXPECT_EQ(r.Reader->GetExecutive()->Update(), 1);
  EXPECT_EQ(r.Log.Count, 0) << r.Log.Messages;
  EXPECT_EQ(r.Output()->GetNumberOfPoints(), 25);
  EXPECT_DOUBLE_EQ(TargetArea(r.Output()), 0.0);
}

TEST(TargetImageReader, AllBlackAndOnePixel)
{
  ObservedReader r;
  const std::string black = WritePgm("black.pgm", 4, 3, [](int, int) { return 0; });
  r.Reader->SetFileName(black.c_str());
  r.Reader->Update();
  EXPECT_DOUBLE_EQ(TargetArea(r.Output()), 12.0);
  const std::string one = WritePgm("one.pgm", 1, 1, [](int, int) { return 0; });
  r.Reader->SetFileName(one.c_str());
  r.Reader->Update();
  EXPECT_EQ(r.Output()->GetNumberOfPoints(), 1);
  EXPECT_DOUBLE_EQ(TargetArea(r.Output()), 1.0);
  EXPECT_EQ(r.Log.Count, 0) << r.Log.Messages;
}

TEST(TargetImageReader, WrongExtensionIsReadByContent)
{
  const std::string png = WritePngVtk<vtkUnsignedCharArray>(
    "content.png", 3, 3, 1, [](int x, int, int) { return x == 0 ? 0.0 : 255.0; });
  std::ifstream in(png, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string path = TempPath("content_is_png.bmp");
  WriteFile(path, bytes);
  ObservedReader r;
  r.Reader->SetFileName(path.c_str());
  r.Reader->Update();
  EXPECT_EQ(r.Log.Count, 0) << r.Log.Messages;
  EXPECT_DOUBLE_EQ(TargetArea(r.Output()), 3.0);
}

TEST(TargetImageReader, AnyPieceRequestGivesTheWholeImage)
{
  const std::string path = WriteTopLeftBlock("pieces.pgm");
  for (int piece = 0; piece < 3; ++piece)
  {
    ObservedReader r;
    r.Reader->SetFileName(path.c_str());
    r.Reader->UpdatePiece(piece, 3, 0);
    EXPECT_EQ(r.Log.Count, 0) << r.Log.Messages;
    EXPECT_EQ(r.Output()->GetNumberOfPoints(), 48) << "piece " << piece;
    int extent[6];
    r.Output()->GetExtent(extent);
    EXPECT_EQ(extent[1], 7);
    EXPECT_EQ(extent[3], 5);
    EXPECT_DOUBLE_EQ(TargetArea(r.Output()), 6.0);
  }
}

TEST(TargetImageReader, PrintSelfAndClamps)
{
  vtkNew<vtkTargetImageReader> reader;
  EXPECT_DOUBLE_EQ(reader->GetPixelSize(), 1.0);
  EXPECT_DOUBLE_EQ(reader->GetThreshold(), 0.5);
  EXPECT_EQ(reader->GetInvertMask(), 0);
  EXPECT_EQ(reader->GetMaximumPixels(), vtkIdType(64) * 1024 * 1024);
  reader->SetThreshold(2.0);
  EXPECT_DOUBLE_EQ(reader->GetThreshold(), 1.0);
  reader->SetThreshold(-1.0);
  EXPECT_DOUBLE_EQ(reader->GetThreshold(), 0.0);
  reader->SetPixelSize(-5.0);
  EXPECT_GT(reader->GetPixelSize(), 0.0);
  reader->SetMaximumPixels(0);
  EXPECT_EQ(reader->GetMaximumPixels(), 1);
  reader->SetFileName("some.png");
  std::ostringstream os;
  reader->Print(os);
  for (const char* name : { "FileName: some.png", "PixelSize:", "Threshold:", "InvertMask:",
         "MaximumPixels:" })
  {
    EXPECT_NE(os.str().find(name), std::string::npos) << name << " missing from\n" << os.str();
  }
}

//------------------------------------------------------------------------------
// Bad inputs: an error naming the problem, return failure, no points.

struct BadCase
{
  const char* Name;
  std::string File;     ///< bytes to write, unless Path is set
  const char* Mention;  ///< expected in the error message
  std::string Path;     ///< use this path as is (missing file, directory, empty name)
};

Bytes HugePng()
{
  // Signature and an IHDR claiming 40000 x 40000; nothing else is needed.
  Bytes b = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R' };
  for (int i = 0; i < 2; ++i)
  {
    b.insert(b.end(), { 0x00, 0x00, 0x9C, 0x40 }); // 40000
  }
  b.insert(b.end(), { 8, 0, 0, 0, 0, 0, 0, 0, 0 });
  return b;
}

std::string TruncatedPng()
{
  const std::string path = WritePngVtk<vtkUnsignedCharArray>("full_for_cut.png", 64, 64, 1,
    [](int x, int y, int) { return ((x * 7 + y * 13) % 255); });
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return bytes.substr(0, bytes.size() / 2);
}

class TargetImageReaderBadInput : public ::testing::TestWithParam<int>
{
};

std::vector<BadCase> BadCases()
{
  const Bytes huge = HugePng();
  std::string garbage;
  for (int i = 0; i < 1000; ++i)
  {
    garbage.push_back(static_cast<char>((i * 7919 + 13) % 251));
  }
  return {
    { "zero_bytes.png", "", "empty (0 bytes)", "" },
    { "truncated.png", TruncatedPng(), "truncated", "" },
    { "garbage.png", garbage, "not an image in a supported format", "" },
    { "anim.gif", std::string("GIF89a\x01\x00\x01\x00\x80\x00\x00", 13), "GIF", "" },
    { "huge.png", std::string(huge.begin(), huge.end()), "40000 x 40000", "" },
    { "missing", "", "does not exist", TempPath("no_such_file.png") },
    { "directory", "", "not a regular file", BUBBLEFLOW_TEST_TEMP_DIR },
    { "no_file_name", "", "No FileName", "-" },
  };
}

TEST_P(TargetImageReaderBadInput, ErrorAndNoOutput)
{
  const BadCase c = BadCases()[static_cast<std::size_t>(GetParam())];
  std::string path = c.Path;
  if (path.empty())
  {
    path = TempPath(c.Name);
    WriteFile(path, c.File);
  }
  ObservedReader r;
  if (path != "-")
  {
    r.Reader->SetFileName(path.c_str());
  }
  r.Reader->Update();
  EXPECT_GE(r.Log.Count, 1) << c.Name;
  EXPECT_NE(r.Log.Messages.find(c.Mention), std::string::npos)
    << c.Name << ": " << r.Log.Messages;
  if (path != "-")
  {
    EXPECT_NE(r.Log.Messages.find(path), std::string::npos)
      << "the message must name the file: " << r.Log.Messages;
  }
  EXPECT_EQ(r.Output()->GetNumberOfPoints(), 0) << c.Name;
}

INSTANTIATE_TEST_SUITE_P(BadFiles, TargetImageReaderBadInput, ::testing::Range(0, 8),
  [](const ::testing::TestParamInfo<int>& param) {
    std::string name = BadCases()[static_cast<std::size_t>(param.param)].Name;
    for (char& ch : name)
    {
      if (!isalnum(static_cast<unsigned char>(ch)))
      {
        ch = '_';
      }
    }
    return name;
  });

TEST(TargetImageReader, MaximumPixelsRefusesBeforeDecoding)
{
  const std::string path = WriteTopLeftBlock("limit.pgm");
  ObservedReader r;
  r.Reader->SetFileName(path.c_str());
  r.Reader->SetMaximumPixels(47);
  r.Reader->Update();
  EXPECT_EQ(r.Log.Count, 1);
  EXPECT_NE(r.Log.Messages.find("MaximumPixels"), std::string::npos) << r.Log.Messages;
  EXPECT_EQ(r.Output()->GetNumberOfPoints(), 0);
  r.Reader->SetMaximumPixels(48);
  r.Reader->Update();
  EXPECT_EQ(r.Output()->GetNumberOfPoints(), 48);
}

TEST(TargetImageReader, RecoversAfterBadFileAndClearsAfterGoodFile)
{
  const std::string good = WriteTopLeftBlock("good.pgm");
  const std::string bad = TempPath("bad_zero.png");
  WriteFile(bad, std::string());
  ObservedReader r;
  r.Reader->SetFileName(good.c_str());
  r.Reader->Update();
  EXPECT_EQ(r.Output()->GetNumberOfPoints(), 48);
  r.Reader->SetFileName(bad.c_str());
  r.Reader->Update();
  EXPECT_EQ(r.Log.Count, 1);
  EXPECT_EQ(r.Output()->GetNumberOfPoints(), 0) << "stale output after a failure";
  r.Reader->SetFileName(good.c_str());
  r.Reader->Update();
  EXPECT_EQ(r.Log.Count, 1);
  EXPECT_EQ(r.Output()->GetNumberOfPoints(), 48);
  EXPECT_DOUBLE_EQ(TargetArea(r.Output()), 6.0);
}

//------------------------------------------------------------------------------
// File series. ParaView reads a series through its vtkFileSeriesReader
// (paraview_plugin.xml wraps the reader in it): the wrapper publishes its
// number of files and its first file in FILE_SERIES_* keys of the output
// information, runs RequestInformation on the first file with the real output
// information (so WHOLE_EXTENT is the first file's), and per time step sets
// FileName, runs RequestInformation into a scratch information and
// RequestData into the real one. SeriesDriver makes exactly those calls; the
// keys are made here by name (the reader looks them up by name), since this
// test links no ParaView library. Python.ReaderSeries runs the real wrapper.

vtkInformationIntegerKey* SeriesCountKey()
{
  // Made once and kept for the whole process, as VTK's own keys are.
  static vtkInformationIntegerKey* key = new vtkInformationIntegerKey("FILE_SERIES_NUMBER_OF_FILES", "vtkFileSeriesReader");
  return key;
}

vtkInformationStringKey* SeriesFirstKey()
{
  // Made once and kept for the whole process, as VTK's own keys are.
  static vtkInformationStringKey* key = new vtkInformationStringKey("FILE_SERIES_FIRST_FILENAME", "vtkFileSeriesReader");
  return key;
}

struct SeriesDriver
{
  ObservedReader R;
  std::vector<std::string> Files;
  vtkNew<vtkInformationVector> Outputs;
  vtkNew<vtkInformation> OutInfo;
  vtkNew<vtkImageData> Output;

  explicit SeriesDriver(std::vector<std::string> files)
    : Files(std::move(files))
  {
    this->Outputs->Append(this->OutInfo);
    this->OutInfo->Set(vtkDataObject::DATA_OBJECT(), this->Output);
    this->OutInfo->Set(SeriesCountKey(), static_cast<int>(this->Files.size()));
    this->OutInfo->Set(SeriesFirstKey(), this->Files[0].c_str());
  }

  int Pass(vtkInformationRequestKey* which, vtkInformationVector* outputs)
  {
    vtkNew<vtkInformation> request;
    request->Set(which);
    return this->R.Reader->ProcessRequest(request, nullptr, outputs);
  }

  /// The series' RequestInformation: the first file, into the real information.
  int Information()
  {
    this->R.Reader->SetFileName(this->Files[0].c_str());
    return this->Pass(vtkDemandDrivenPipeline::REQUEST_INFORMATION(), this->Outputs);
  }

  /// One time step: the file's information into a scratch vector, its data
  /// into the real output.
  int Read(std::size_t index)
  {
    this->R.Reader->SetFileName(this->Files[index].c_str());
    vtkNew<vtkInformationVector> scratch;
    vtkNew<vtkInformation> scratchInfo;
    scratch->Append(scratchInfo);
    this->Pass(vtkDemandDrivenPipeline::REQUEST_INFORMATION(), scratch);
    return this->Pass(vtkDemandDrivenPipeline::REQUEST_DATA(), this->Outputs);
  }

  std::vector<int> WholeExtent()
  {
    std::vector<int> whole(6, 0);
    this->OutInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole.data());
    return whole;
  }
};

/// w x h white picture with a black block of bw x bh pixels at the top left.
std::string WriteBlock(const std::string& name, int w, int h, int bw, int bh)
{
  return WritePgm(name, w, h, [=](int x, int row) { return (x < bw && row < bh) ? 0 : 255; });
}

TEST(TargetImageReader, SeriesOfOneSizeReadsEachFile)
{
  SeriesDriver s({ WriteBlock("series_a.pgm", 8, 6, 1, 1), WriteBlock("series_b.pgm", 8, 6, 2, 3),
    WriteBlock("series_c.pgm", 8, 6, 8, 6) });
  ASSERT_EQ(s.Information(), 1) << s.R.Log.Messages;
  EXPECT_EQ(s.WholeExtent(), std::vector<int>({ 0, 7, 0, 5, 0, 0 }));
  // Any order; each time step has its own file's mask.
  const double areas[3] = { 1.0, 6.0, 48.0 };
  for (std::size_t index : { 2, 0, 1, 2 })
  {
    EXPECT_EQ(s.Read(index), 1) << index << ": " << s.R.Log.Messages;
    EXPECT_EQ(s.Output->GetNumberOfPoints(), 48) << index;
    EXPECT_DOUBLE_EQ(TargetArea(s.Output), areas[index]) << index;
  }
  EXPECT_EQ(s.R.Log.Count, 0) << s.R.Log.Messages;
}

TEST(TargetImageReader, SeriesImagesOfDifferentSizesAreAnErrorNamingBoth)
{
  const std::string first = WriteBlock("series_size_a.pgm", 8, 6, 2, 2);
  const std::string other = WriteBlock("series_size_b.pgm", 5, 4, 2, 2);
  SeriesDriver s({ first, TempPath("series_size_a.pgm"), other });
  ASSERT_EQ(s.Information(), 1) << s.R.Log.Messages;
  EXPECT_EQ(s.Read(0), 1);
  EXPECT_EQ(s.R.Log.Count, 0) << s.R.Log.Messages;

  EXPECT_EQ(s.Read(2), 0);
  EXPECT_EQ(s.R.Log.Count, 1) << s.R.Log.Messages;
  for (const std::string& part : { std::string("The images of a series must share their size"),
         "'" + first + "' is 8x6 pixels", "'" + other + "' is 5x4", std::string("resize them") })
  {
    EXPECT_NE(s.R.Log.Messages.find(part), std::string::npos)
      << "missing \"" << part << "\" in: " << s.R.Log.Messages;
  }
  EXPECT_EQ(s.Output->GetNumberOfPoints(), 0) << "no image of the wrong size";
  // The series keeps its extent: the other time steps still read.
  EXPECT_EQ(s.WholeExtent(), std::vector<int>({ 0, 7, 0, 5, 0, 0 }));
  EXPECT_EQ(s.Read(1), 1) << s.R.Log.Messages;
  EXPECT_EQ(s.Output->GetNumberOfPoints(), 48);
  EXPECT_DOUBLE_EQ(TargetArea(s.Output), 4.0);
  EXPECT_EQ(s.R.Log.Count, 1);
}

TEST(TargetImageReader, SeriesWithABadFileKeepsTheOtherStepsReadable)
{
  const std::string good = WriteBlock("series_good.pgm", 8, 6, 3, 2);
  const std::string missing = TempPath("series_no_such_file.png");
  const std::string empty = TempPath("series_empty.png");
  WriteFile(empty, std::string());
  SeriesDriver s({ good, missing, empty });
  ASSERT_EQ(s.Information(), 1) << s.R.Log.Messages;
  EXPECT_EQ(s.Read(1), 0);
  EXPECT_NE(s.R.Log.Messages.find("does not exist"), std::string::npos) << s.R.Log.Messages;
  EXPECT_NE(s.R.Log.Messages.find(missing), std::string::npos) << s.R.Log.Messages;
  EXPECT_EQ(s.Output->GetNumberOfPoints(), 0);
  EXPECT_EQ(s.Read(2), 0);
  EXPECT_NE(s.R.Log.Messages.find("empty (0 bytes)"), std::string::npos) << s.R.Log.Messages;
  EXPECT_EQ(s.WholeExtent(), std::vector<int>({ 0, 7, 0, 5, 0, 0 }));
  const int errors = s.R.Log.Count;
  EXPECT_EQ(s.Read(0), 1) << s.R.Log.Messages;
  EXPECT_DOUBLE_EQ(TargetArea(s.Output), 6.0);
  EXPECT_EQ(s.R.Log.Count, errors);
}

TEST(TargetImageReader, OutsideASeriesAFileOfAnotherSizeIsNotASeriesError)
{
  // A plain pipeline (no FILE_SERIES_* keys): changing FileName re-runs
  // RequestInformation, so another size is simply read.
  ObservedReader r;
  r.Reader->SetFileName(WriteBlock("plain_a.pgm", 8, 6, 1, 1).c_str());
  r.Reader->Update();
  EXPECT_EQ(r.Output()->GetNumberOfPoints(), 48);
  r.Reader->SetFileName(WriteBlock("plain_b.pgm", 5, 4, 1, 1).c_str());
  r.Reader->Update();
  EXPECT_EQ(r.Output()->GetNumberOfPoints(), 20);
  EXPECT_EQ(r.Log.Count, 0) << r.Log.Messages;
}

} // namespace
