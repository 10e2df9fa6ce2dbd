// SPDX-FileCopyrightText: Copyright (c) BubbleFlow contributors
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTextTargetSource.h"

#include "vtkOpenCVImageBridge.h"

#include "TextMask.h"

#include "vtkAlgorithm.h"
#include "vtkDataObject.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkFreeTypeTools.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkStdString.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStringArray.h"
#include "vtkTextProperty.h"
#include "vtkUnsignedCharArray.h"

#include "vtk_freetype.h"
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <new>
#include <sstream>
#include <system_error>
#include <vector>

vtkStandardNewMacro(vtkTextTargetSource);

namespace
{
constexpr const char* kDefaultText = "S";
constexpr const char* kDefaultFontFile = "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";
constexpr int kDefaultFontSize = 200;
constexpr double kDefaultPixelSize = 1.0;
constexpr int kDefaultPadding = 24;
constexpr double kDefaultWordDuration = 30.0;
/// Counters open by default: the target is the text as drawn (a picture of
/// it read by Target Image Reader keeps them too), what a foam takes; one
/// bubble per letter asks for FillHoles and gets the warning naming them.
constexpr bool kDefaultFillHoles = false;
/// The same cap as vtkTargetImageReader's default (a test checks they agree).
constexpr vtkIdType kDefaultMaximumPixels = vtkIdType(64) * 1024 * 1024;
/// FreeType sizes are points; at 72 dots per inch a point is a pixel, so
/// FontSize is the em height in pixels.
constexpr int kDpi = 72;

/// vtkFreeTypeTools pads rendered images to powers of two by default (for
/// old GPUs); a text target wants exactly the text. The flag belongs to the
/// process-wide singleton, so it is restored after each render.
class ExactImageSize
{
public:
  explicit ExactImageSize(vtkFreeTypeTools* tools)
    : Tools(tools)
    , Saved(tools->GetScaleToPowerTwo())
  {
    tools->SetScaleToPowerTwo(false);
  }
  ~ExactImageSize() { this->Tools->SetScaleToPowerTwo(this->Saved); }
  ExactImageSize(const ExactImageSize&) = delete;
  ExactImageSize& operator=(const ExactImageSize&) = delete;

private:
  vtkFreeTypeTools* Tools;
  bool Saved;
};

std::string Quoted(const std::string& s)
{
  return "'" + s + "'";
}

/// The output's field data: TargetArea (world units squared), ComponentCount,
/// FilledHoleCount, HoleCount and the Word shown.
void AddFieldData(vtkFieldData* fd, const bubbleflow::WordMask& word, double area,
  const std::string& text)
{
  vtkNew<vtkDoubleArray> targetArea;
  targetArea->SetName("TargetArea");
  targetArea->SetNumberOfTuples(1);
  targetArea->SetValue(0, area);
  vtkNew<vtkIntArray> components;
  components->SetName("ComponentCount");
  components->SetNumberOfTuples(1);
  components->SetValue(0, word.Components);
  vtkNew<vtkIntArray> holes;
  holes->SetName("FilledHoleCount");
  holes->SetNumberOfTuples(1);
  holes->SetValue(0, word.HolesFilled);
  vtkNew<vtkIntArray> open;
  open->SetName("HoleCount");
  open->SetNumberOfTuples(1);
  open->SetValue(0, word.Holes);
  vtkNew<vtkStringArray> shown;
  shown->SetName("Word");
  shown->InsertNextValue(text);
  fd->AddArray(targetArea);
  fd->AddArray(components);
  fd->AddArray(holes);
  fd->AddArray(open);
  fd->AddArray(shown);
}
/// The extruded text volume for the word's placed mask (Depth > 0).
void Extrude(const cv::Mat& mask, const bubbleflow::WordMask& word, const int whole[6], const std::string& text,
  int padding, int depth, double pixelSize, vtkImageData* output)
{
  // The glyph mask on Depth slices between Padding empty ones: a 3D target
  // volume with cubic voxels, as Data/Targets3D's .vti files.
  output->SetExtent(whole[0], whole[1], whole[2], whole[3], whole[4], whole[5]);
  output->SetOrigin(0.0, 0.0, 0.0);
  output->SetSpacing(pixelSize, pixelSize, pixelSize);
  const vtkIdType nx = whole[1] - whole[0] + 1, ny = whole[3] - whole[2] + 1, nz = whole[5] - whole[4] + 1;
  vtkNew<vtkUnsignedCharArray> volume;
  volume->SetName("TargetMask");
  volume->SetNumberOfTuples(nx * ny * nz);
  volume->Fill(0);
  vtkSmartPointer<vtkDataArray> slice = vtkOpenCVImageBridge::MatToArray(mask, "TargetMask");
  for (vtkIdType k = padding; k < padding + depth; ++k)
  {
    for (vtkIdType p = 0; p < nx * ny; ++p)
    {
      volume->SetValue(k * nx * ny + p, slice->GetComponent(p, 0) > 0.5 ? 1 : 0);
    }
  }
  output->GetPointData()->SetScalars(volume);
  const double voxel = pixelSize * pixelSize * pixelSize;
  AddFieldData(output->GetFieldData(), word, static_cast<double>(word.InsideCount) * pixelSize * pixelSize,
    text);
  output->GetFieldData()->RemoveArray("TargetArea");
  vtkNew<vtkDoubleArray> targetVolume;
  targetVolume->SetName("TargetVolume");
  targetVolume->SetNumberOfTuples(1);
  targetVolume->SetValue(0, static_cast<double>(word.InsideCount) * depth * voxel);
  output->GetFieldData()->AddArray(targetVolume);
}
} // namespace

//------------------------------------------------------------------------------
struct vtkTextTargetSource::Internals
{
  // What the cached masks were rendered from.
  bool Valid = false;
  std::string Text;
  std::string FontFile;
  int FontSize = 0;
  bool FillHoles = false;

  std::vector<std::string> Words;
  std::vector<bubbleflow::WordMask> Masks;

  vtkNew<vtkTextProperty> Property;

  /// False with `error` set when a non-empty `fontFile` is not a readable,
  /// scalable font.
  static bool CheckFontFile(const std::string& fontFile, std::string& error);
  /// Masks of every word at the current Property, after refusing an image
  /// over `maximumPixels` from the line boxes.
  bool RenderWords(const std::vector<std::string>& words, int padding, vtkIdType maximumPixels,
    bool fillHoles, std::string& error);
  /// The warning naming the letters whose holes were filled ("" if none).
  std::string HoleWarning(const std::vector<std::string>& words);

  /// Points Property at the font and size.
  void SetUpProperty(const std::string& fontFile, int fontSize)
  {
    vtkTextProperty* p = this->Property;
    if (fontFile.empty())
    {
      p->SetFontFamilyToArial();
      p->SetBold(1);
    }
    else
    {
      p->SetFontFamily(VTK_FONT_FILE);
      p->SetFontFile(fontFile.c_str());
      p->SetBold(0);
    }
    p->SetItalic(0);
    p->SetShadow(0);
    p->SetFrame(0);
    p->SetOrientation(0.0);
    p->SetFontSize(fontSize);
    p->SetColor(1.0, 1.0, 1.0);
    p->SetOpacity(1.0);
    p->SetBackgroundOpacity(0.0);
    p->SetJustificationToLeft();
    p->SetVerticalJustificationToBottom();
  }

  /// Width and height (pixels) of the font's line box around `s`: at least
  /// the ink, known without rendering.
  bool LineBox(const std::string& s, std::int64_t& w, std::int64_t& h)
  {
    int bbox[4] = { 0, -1, 0, -1 };
    if (!vtkFreeTypeTools::GetInstance()->GetBoundingBox(this->Property, vtkStdString(s), kDpi, bbox))
    {
      return false;
    }
    w = std::max<std::int64_t>(0, std::int64_t(bbox[1]) - bbox[0] + 1);
    h = std::max<std::int64_t>(0, std::int64_t(bbox[3]) - bbox[2] + 1);
    return true;
  }

  /// Coverage of `s` (CV_32FC1 in [0,1], row 0 at the bottom).
  bool Render(const std::string& s, cv::Mat& coverage, std::string& error)
  {
    vtkFreeTypeTools* tools = vtkFreeTypeTools::GetInstance();
    vtkNew<vtkImageData> image;
    {
      ExactImageSize exact(tools);
      if (!tools->RenderString(this->Property, vtkStdString(s), kDpi, image))
      {
        error = "FreeType could not render " + Quoted(s) + "; check FontFile and FontSize";
        return false;
      }
    }
    int dims[3];
    image->GetDimensions(dims);
    vtkDataArray* rgba = image->GetPointData()->GetScalars();
    if (!rgba || rgba->GetNumberOfComponents() != 4 || dims[2] != 1)
    {
      error = "FreeType rendered " + Quoted(s) + " in an unexpected image format";
      return false;
    }
    // Alpha is the glyphs' coverage (the colour is white everywhere).
    vtkNew<vtkUnsignedCharArray> alpha;
    alpha->SetNumberOfComponents(1);
    alpha->SetNumberOfTuples(rgba->GetNumberOfTuples());
    alpha->CopyComponent(0, rgba, 3);
    if (!vtkOpenCVImageBridge::ArrayToMat(alpha, dims[0], dims[1], coverage, error))
    {
      return false;
    }
    coverage *= 1.0 / 255.0;
    return true;
  }
};

//------------------------------------------------------------------------------
vtkTextTargetSource::vtkTextTargetSource()
  : FontSize(kDefaultFontSize)
  , PixelSize(kDefaultPixelSize)
  , Padding(kDefaultPadding)
  , WordDuration(kDefaultWordDuration)
  , FillHoles(kDefaultFillHoles)
  , MaximumPixels(kDefaultMaximumPixels)
  , Internal(new Internals)
{
  this->SetText(kDefaultText);
  this->SetFontFile(kDefaultFontFile);
  this->SetNumberOfInputPorts(0);
}

//------------------------------------------------------------------------------
vtkTextTargetSource::~vtkTextTargetSource()
{
  this->SetText(nullptr);
  this->SetFontFile(nullptr);
}

//------------------------------------------------------------------------------
void vtkTextTargetSource::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Text: " << (this->Text ? this->Text : "(none)") << "\n";
  os << indent << "FontFile: "
     << (this->FontFile && *this->FontFile ? this->FontFile : "(VTK's built-in Arial Bold)") << "\n";
  os << indent << "FontSize: " << this->FontSize << "\n";
  os << indent << "PixelSize: " << this->PixelSize << "\n";
  os << indent << "Padding: " << this->Padding << "\n";
  os << indent << "WordDuration: " << this->WordDuration << "\n";
  os << indent << "FillHoles: " << (this->FillHoles ? "on" : "off") << "\n";
  os << indent << "Depth: " << this->Depth << "\n";
  os << indent << "MaximumPixels: " << this->MaximumPixels << "\n";
}

//------------------------------------------------------------------------------
int vtkTextTargetSource::GetNumberOfWords()
{
  std::vector<std::string> words;
  std::string error;
  return bubbleflow::SplitWords(this->Text ? this->Text : "", words, error)
    ? static_cast<int>(words.size())
    : 0;
}

//------------------------------------------------------------------------------
void vtkTextTargetSource::Fail(vtkInformationVector* outputVector, const std::string& message)
{
  vtkErrorMacro(<< "Text Target: " << message);
  if (vtkInformation* outInfo = outputVector->GetInformationObject(0))
  {
    const int empty[6] = { 0, -1, 0, -1, 0, -1 };
    outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), empty, 6);
    outInfo->Remove(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
    outInfo->Remove(vtkStreamingDemandDrivenPipeline::TIME_RANGE());
    if (vtkDataObject* output = outInfo->Get(vtkDataObject::DATA_OBJECT()))
    {
      output->Initialize();
    }
  }
}

//------------------------------------------------------------------------------
bool vtkTextTargetSource::CheckProperties(std::size_t words, std::string& error) const
{
  std::ostringstream os;
  if (this->FontSize < 1 || this->FontSize > MaximumFontSize)
  {
    os << "FontSize is " << this->FontSize << "; set it to a number of pixels from 1 to "
       << MaximumFontSize << " (the em height; a capital letter is about 0.73 x FontSize tall, "
       << "default " << kDefaultFontSize << ")";
  }
  else if (!(this->PixelSize > 0.0) || !std::isfinite(this->PixelSize))
  {
    os << "PixelSize is " << this->PixelSize
       << "; it must be a positive number of world units per pixel (default 1)";
  }
  else if (words > 1 && (!(this->WordDuration > 0.0) || !std::isfinite(this->WordDuration)))
  {
    os << "WordDuration is " << this->WordDuration << " but Text holds " << words
       << " words; set WordDuration to the positive number of time units each word is shown "
       << "(default " << kDefaultWordDuration << ")";
  }
  error = os.str();
  return error.empty();
}

//------------------------------------------------------------------------------
bool vtkTextTargetSource::Internals::CheckFontFile(const std::string& fontFile, std::string& error)
{
  if (fontFile.empty())
  {
    return true; // VTK's built-in font
  }
  std::error_code ec;
  if (!std::filesystem::exists(fontFile, ec))
  {
    error = "the font file " + Quoted(fontFile) +
      " does not exist; install the Debian package fonts-dejavu-core for the default font, "
      "set FontFile to a TrueType (.ttf) or OpenType (.otf) file, or set it empty for VTK's "
      "built-in Arial Bold";
    return false;
  }
  if (!std::filesystem::is_regular_file(fontFile, ec))
  {
    error = "the font file " + Quoted(fontFile) +
      " is not a regular file; set FontFile to a TrueType (.ttf) or OpenType (.otf) file";
    return false;
  }
  // vtkFreeTypeTools silently falls back to its built-in font when a font
  // file does not load: check it with FreeType first.
  FT_Library* library = vtkFreeTypeTools::GetInstance()->GetLibrary();
  FT_Face face = nullptr;
  const bool loads = library && FT_New_Face(*library, fontFile.c_str(), 0, &face) == 0 && face;
  const bool scalable = loads && FT_IS_SCALABLE(face);
  if (face)
  {
    FT_Done_Face(face);
  }
  if (!loads)
  {
    error = "FreeType cannot read " + Quoted(fontFile) +
      " as a font; set FontFile to a TrueType (.ttf) or OpenType (.otf) file";
    return false;
  }
  if (!scalable)
  {
    error = Quoted(fontFile) +
      " is a bitmap font with fixed sizes; set FontFile to a scalable TrueType (.ttf) or "
      "OpenType (.otf) font";
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkTextTargetSource::Internals::RenderWords(const std::vector<std::string>& words,
  int padding, vtkIdType maximumPixels, bool fillHoles, std::string& error)
{
  // Refuse an oversized image before rendering anything: the line box of
  // each word bounds its ink.
  std::int64_t maxW = 0, maxH = 0;
  for (const std::string& word : words)
  {
    std::int64_t w = 0, h = 0;
    if (!this->LineBox(word, w, h))
    {
      error = "FreeType could not measure " + Quoted(word) + " at FontSize " +
        std::to_string(this->Property->GetFontSize()) +
        "; lower FontSize or choose another FontFile";
      return false;
    }
    maxW = std::max(maxW, w);
    maxH = std::max(maxH, h);
  }
  const std::int64_t pad = 2 * static_cast<std::int64_t>(padding);
  if ((maxW + pad) * (maxH + pad) > static_cast<std::int64_t>(maximumPixels))
  {
    std::ostringstream os;
    os << "the text would need an image of about " << maxW + pad << " x " << maxH + pad
       << " pixels, more than MaximumPixels (" << maximumPixels
       << "); lower FontSize or Padding, shorten the text, or raise MaximumPixels";
    error = os.str();
    return false;
  }
  this->Masks.clear();
  for (const std::string& word : words)
  {
    cv::Mat coverage;
    bubbleflow::WordMask mask;
    if (!this->Render(word, coverage, error))
    {
      return false;
    }
    if (!bubbleflow::MakeWordMask(coverage, mask, error, fillHoles))
    {
      error = "word " + Quoted(word) + ": " + error;
      return false;
    }
    this->Masks.push_back(std::move(mask));
  }
  return true;
}

//------------------------------------------------------------------------------
std::string vtkTextTargetSource::Internals::HoleWarning(const std::vector<std::string>& words)
{
  // Render each distinct letter of the words that had holes on its own.
  std::vector<std::string> letters;
  int letterHoles = 0, extraHoles = 0;
  for (std::size_t k = 0; k < words.size() && k < this->Masks.size(); ++k)
  {
    if (this->Masks[k].HolesFilled == 0)
    {
      continue;
    }
    int holesOfLetters = 0;
    for (const std::string& c : bubbleflow::SplitCharacters(words[k]))
    {
      cv::Mat coverage;
      std::string ignored;
      if (bubbleflow::IsBlank(c) || !this->Render(c, coverage, ignored))
      {
        continue;
      }
      const int holes = bubbleflow::CountHoles(bubbleflow::ThresholdCoverage(coverage));
      holesOfLetters += holes;
      if (holes > 0 && std::find(letters.begin(), letters.end(), c) == letters.end())
      {
        letters.push_back(c);
        letterHoles += holes;
      }
    }
    extraHoles += std::max(0, this->Masks[k].HolesFilled - holesOfLetters);
  }
  return bubbleflow::HoleWarning(letters, letterHoles, extraHoles);
}

//------------------------------------------------------------------------------
bool vtkTextTargetSource::Prepare(std::string& error)
{
  Internals& in = *this->Internal;
  const std::string text = this->Text ? this->Text : "";
  std::vector<std::string> words;
  if (!bubbleflow::SplitWords(text, words, error) || !this->CheckProperties(words.size(), error))
  {
    return false;
  }
  const std::string fontFile = this->FontFile ? this->FontFile : "";
  const bool fillHoles = this->FillHoles != 0;
  const bool cached = in.Valid && in.Text == text && in.FontFile == fontFile &&
    in.FontSize == this->FontSize && in.FillHoles == fillHoles;
  if (!cached)
  {
    in.Valid = false;
    if (!Internals::CheckFontFile(fontFile, error))
    {
      return false;
    }
    in.SetUpProperty(fontFile, this->FontSize);
    if (!in.RenderWords(words, this->Padding, this->MaximumPixels, fillHoles, error))
    {
      return false;
    }
    const std::string warning = in.HoleWarning(words);
    in.Words = std::move(words);
    in.Text = text;
    in.FontFile = fontFile;
    in.FontSize = this->FontSize;
    in.FillHoles = fillHoles;
    in.Valid = true;
    if (!warning.empty())
    {
      vtkWarningMacro(<< "Text Target: " << warning << ".");
    }
  }

  const cv::Size canvas = bubbleflow::CommonCanvas(in.Masks, this->Padding);
  if (static_cast<std::int64_t>(canvas.width) * canvas.height >
    static_cast<std::int64_t>(this->MaximumPixels))
  {
    std::ostringstream os;
    os << "the text needs an image of " << canvas.width << " x " << canvas.height
       << " pixels, more than MaximumPixels (" << this->MaximumPixels
       << "); lower FontSize or Padding, shorten the text, or raise MaximumPixels";
    error = os.str();
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
int vtkTextTargetSource::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  try
  {
    std::string error;
    if (!this->Prepare(error))
    {
      this->Fail(outputVector, error);
      return 0;
    }
    const Internals& in = *this->Internal;
    const cv::Size canvas = bubbleflow::CommonCanvas(in.Masks, this->Padding);
    vtkInformation* outInfo = outputVector->GetInformationObject(0);
    const int slices = this->Slices();
    if (slices > 1 && double(canvas.width) * canvas.height * slices > double(this->MaximumPixels))
    {
      std::ostringstream os;
      os << "the extruded text would be " << canvas.width << " x " << canvas.height << " x " << slices
         << " voxels, more than MaximumPixels (" << this->MaximumPixels
         << "); lower FontSize, Depth or Padding";
      this->Fail(outputVector, os.str());
      return 0;
    }
    const int extent[6] = { 0, canvas.width - 1, 0, canvas.height - 1, 0, slices - 1 };
    const double origin[3] = { 0.0, 0.0, 0.0 };
    const double spacing[3] = { this->PixelSize, this->PixelSize, slices > 1 ? this->PixelSize : 1.0 };
    outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
    outInfo->Set(vtkDataObject::ORIGIN(), origin, 3);
    outInfo->Set(vtkDataObject::SPACING(), spacing, 3);
    vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_UNSIGNED_CHAR, 1);
    // Every rank makes the whole (small) image, as the reader does.
    outInfo->Set(vtkAlgorithm::CAN_HANDLE_PIECE_REQUEST(), 1);
    outInfo->Remove(vtkAlgorithm::CAN_PRODUCE_SUB_EXTENT());

    const std::size_t n = in.Words.size();
    if (n > 1)
    {
      std::vector<double> steps(n);
      for (std::size_t k = 0; k < n; ++k)
      {
        steps[k] = static_cast<double>(k) * this->WordDuration;
      }
      // The range runs to the end of the last word's display.
      const double range[2] = { 0.0, static_cast<double>(n) * this->WordDuration };
      outInfo->Set(
        vtkStreamingDemandDrivenPipeline::TIME_STEPS(), steps.data(), static_cast<int>(n));
      outInfo->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
    }
    else
    {
      outInfo->Remove(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
      outInfo->Remove(vtkStreamingDemandDrivenPipeline::TIME_RANGE());
    }
  }
  catch (const std::bad_alloc&)
  {
    this->Fail(outputVector, "not enough memory to render the text; lower FontSize");
    return 0;
  }
  catch (const std::exception& e)
  {
    this->Fail(outputVector, std::string("rendering the text failed: ") + e.what());
    return 0;
  }
  catch (...)
  {
    this->Fail(outputVector, "rendering the text failed with an unknown error");
    return 0;
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkTextTargetSource::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkImageData* output = vtkImageData::GetData(outInfo);
  if (!output)
  {
    vtkErrorMacro(<< "The output is not a vtkImageData; this is a pipeline set-up error.");
    return 0;
  }
  output->Initialize();
  try
  {
    this->UpdateProgress(0.0);
    std::string error;
    if (!this->Prepare(error))
    {
      this->Fail(outputVector, error);
      return 0;
    }
    const Internals& in = *this->Internal;
    const std::size_t n = in.Words.size();
    std::size_t k = 0;
    if (n > 1)
    {
      const double t = outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP())
        ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP())
        : 0.0;
      k = bubbleflow::WordAtTime(t, this->WordDuration, n);
    }
    const bubbleflow::WordMask& word = in.Masks[k];
    const cv::Size canvas = bubbleflow::CommonCanvas(in.Masks, this->Padding);
    int whole[6];
    outInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
    cv::Mat mask, coverage;
    if (whole[1] - whole[0] + 1 != canvas.width || whole[3] - whole[2] + 1 != canvas.height ||
      !bubbleflow::PlaceCentered(word, canvas, mask, coverage))
    {
      this->Fail(outputVector,
        "the image size changed between the information and data requests; update the "
        "pipeline again");
      return 0;
    }
    if (this->Slices() > 1)
    {
      if (whole[5] - whole[4] + 1 != this->Slices())
      {
        this->Fail(outputVector, "Depth changed between the information and data requests; update the "
                                 "pipeline again");
        return 0;
      }
      Extrude(mask, word, whole, in.Words[k], this->Padding, this->Depth, this->PixelSize, output);
      if (n > 1)
      {
        output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), static_cast<double>(k) * this->WordDuration);
      }
      this->UpdateProgress(1.0);
      return 1;
    }
    cv::Mat intensity = 1.0 - coverage;

    output->SetExtent(whole);
    output->SetOrigin(0.0, 0.0, 0.0);
    output->SetSpacing(this->PixelSize, this->PixelSize, 1.0);
    vtkSmartPointer<vtkDataArray> maskArray = vtkOpenCVImageBridge::MatToArray(mask, "TargetMask");
    vtkSmartPointer<vtkDataArray> intensityArray =
      vtkOpenCVImageBridge::MatToArray(intensity, "Intensity");
    if (!maskArray || !intensityArray)
    {
      this->Fail(outputVector, "could not convert the text mask to VTK arrays");
      return 0;
    }
    output->GetPointData()->SetScalars(maskArray);
    output->GetPointData()->AddArray(intensityArray);

    AddFieldData(output->GetFieldData(), word,
      static_cast<double>(word.InsideCount) * this->PixelSize * this->PixelSize, in.Words[k]);

    if (n > 1)
    {
      output->GetInformation()->Set(
        vtkDataObject::DATA_TIME_STEP(), static_cast<double>(k) * this->WordDuration);
    }
    this->UpdateProgress(1.0);
  }
  catch (const std::bad_alloc&)
  {
    this->Fail(outputVector, "not enough memory for the text image; lower FontSize or Padding");
    return 0;
  }
  catch (const std::exception& e)
  {
    this->Fail(outputVector, std::string("making the text image failed: ") + e.what());
    return 0;
  }
  catch (...)
  {
    this->Fail(outputVector, "making the text image failed with an unknown error");
    return 0;
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkTextTargetSource::Slices() const
{
  return this->Depth > 0 ? this->Depth + 2 * this->Padding : 1;
}
