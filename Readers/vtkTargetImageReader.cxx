// SPDX-FileCopyrightText: Copyright (c) BubbleFlow contributors
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTargetImageReader.h"

#include "TargetImageDecoder.h"

#include "vtkAlgorithm.h"
#include "vtkDataObject.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationIntegerKey.h"
#include "vtkInformationKeyLookup.h"
#include "vtkInformationStringKey.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>
#include <new>
#include <string>

vtkStandardNewMacro(vtkTargetImageReader);

namespace
{
/// Default spacing: one world unit per pixel.
constexpr double DefaultPixelSize = 1.0;

bubbleflow::TargetImageOptions MakeOptions(double threshold, bool invert, vtkIdType maxPixels)
{
  bubbleflow::TargetImageOptions options;
  options.Threshold = threshold;
  options.InvertMask = invert;
  options.MaxPixels = maxPixels > 0 ? static_cast<std::uint64_t>(maxPixels) : 0;
  return options;
}

/// What ParaView's file-series wrapper (vtkFileSeriesReader, which reads one
/// file of the series at a time through SetFileName) tells the reader in its
/// output information. Its keys are looked up by name, so this module needs
/// no ParaView library: in a plain VTK pipeline they do not exist and the
/// reader is not in a series.
struct SeriesContext
{
  bool InSeries = false;     ///< driven by a vtkFileSeriesReader (even for one file)
  std::string FirstFileName; ///< the file whose size the series has (file 0)
};

SeriesContext GetSeriesContext(vtkInformation* outInfo)
{
  SeriesContext context;
  if (!outInfo)
  {
    return context;
  }
  auto* countKey = vtkInformationIntegerKey::SafeDownCast(
    vtkInformationKeyLookup::Find("FILE_SERIES_NUMBER_OF_FILES", "vtkFileSeriesReader"));
  auto* firstKey = vtkInformationStringKey::SafeDownCast(
    vtkInformationKeyLookup::Find("FILE_SERIES_FIRST_FILENAME", "vtkFileSeriesReader"));
  if (countKey && outInfo->Has(countKey))
  {
    context.InSeries = true;
    if (firstKey && outInfo->Has(firstKey) && outInfo->Get(firstKey))
    {
      context.FirstFileName = outInfo->Get(firstKey);
    }
  }
  return context;
}
/// A stack lists image files; a NAME.series file is a time series.
bool CheckStackFiles(const std::vector<std::string>& files, std::string& error)
{
  const std::string suffix = ".series";
  for (const std::string& name : files)
  {
    if (name.size() >= suffix.size() &&
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
    {
      error = "ReadAsImageStack reads a list of image files as the slices of a volume, but '" +
        name +
        "' is a .series file (a time series); open the numbered slice images themselves, or "
        "turn ReadAsImageStack off to read the series in time.";
      return false;
    }
  }
  return true;
}

std::string SizeText(int width, int height)
{
  return std::to_string(width) + "x" + std::to_string(height);
}
} // namespace

//------------------------------------------------------------------------------
vtkTargetImageReader::vtkTargetImageReader()
{
  const bubbleflow::TargetImageOptions defaults;
  this->PixelSize = DefaultPixelSize;
  this->Threshold = defaults.Threshold;
  this->InvertMask = defaults.InvertMask ? 1 : 0;
  this->MaximumPixels = static_cast<vtkIdType>(
    std::min<std::uint64_t>(defaults.MaxPixels, static_cast<std::uint64_t>(VTK_ID_MAX)));
  // A source: no input port.
  this->SetNumberOfInputPorts(0);
}

//------------------------------------------------------------------------------
vtkTargetImageReader::~vtkTargetImageReader()
{
  this->SetFileName(nullptr);
}

//------------------------------------------------------------------------------
void vtkTargetImageReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "PixelSize: " << this->PixelSize << "\n";
  os << indent << "Threshold: " << this->Threshold << "\n";
  os << indent << "InvertMask: " << (this->InvertMask ? "On" : "Off") << "\n";
  os << indent << "MaximumPixels: " << this->MaximumPixels << "\n";
  os << indent << "ReadAsImageStack: " << (this->ReadAsImageStack ? "On" : "Off") << "\n";
  os << indent << "FileNames: " << this->FileNames.size() << "\n";
  for (const std::string& name : this->FileNames)
  {
    os << indent.GetNextIndent() << name << "\n";
  }
}

//------------------------------------------------------------------------------
void vtkTargetImageReader::AddFileName(const char* fileName)
{
  if (fileName && *fileName)
  {
    this->FileNames.emplace_back(fileName);
    this->Modified();
  }
}

//------------------------------------------------------------------------------
void vtkTargetImageReader::RemoveAllFileNames()
{
  if (!this->FileNames.empty())
  {
    this->FileNames.clear();
    this->Modified();
  }
}

//------------------------------------------------------------------------------
const char* vtkTargetImageReader::GetFileNameAt(int index) const
{
  if (index < 0 || index >= static_cast<int>(this->FileNames.size()))
  {
    return nullptr;
  }
  return this->FileNames[static_cast<std::size_t>(index)].c_str();
}

//------------------------------------------------------------------------------
std::vector<std::string> vtkTargetImageReader::FilesToRead() const
{
  if (this->ReadAsImageStack && !this->FileNames.empty())
  {
    return this->FileNames;
  }
  if (this->FileName && *this->FileName)
  {
    return { this->FileName };
  }
  return {};
}

//------------------------------------------------------------------------------
void vtkTargetImageReader::Fail(
  vtkInformationVector* outputVector, const std::string& message, bool keepWholeExtent)
{
  vtkErrorMacro(<< message);
  if (vtkInformation* outInfo = outputVector->GetInformationObject(0))
  {
    if (!keepWholeExtent)
    {
      // An empty whole extent: nothing to produce, and no second complaint
      // from the executive about a missing extent.
      const int empty[6] = { 0, -1, 0, -1, 0, -1 };
      outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), empty, 6);
    }
    if (vtkDataObject* output = outInfo->Get(vtkDataObject::DATA_OBJECT()))
    {
      output->Initialize();
    }
  }
}

//------------------------------------------------------------------------------
bool vtkTargetImageReader::CheckProperties()
{
  // The clamp macros cannot stop NaN.
  if (!(this->PixelSize > 0.0) || !std::isfinite(this->PixelSize))
  {
    vtkErrorMacro(<< "PixelSize is " << this->PixelSize
                  << "; it must be a positive number of world units per pixel (default 1).");
    return false;
  }
  if (!(this->Threshold >= 0.0 && this->Threshold <= 1.0))
  {
    vtkErrorMacro(<< "Threshold is " << this->Threshold << "; set it in [0,1] (default 0.5).");
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
int vtkTargetImageReader::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  const std::vector<std::string> files = this->FilesToRead();
  if (files.empty())
  {
    this->Fail(outputVector,
      "No FileName was set; set FileName to a PNG, JPEG, BMP, TIFF or PGM/PBM target image.");
    return 0;
  }
  const std::string fileName = files.front();
  if (!this->CheckProperties())
  {
    this->Fail(outputVector, "Invalid properties for '" + fileName + "'.");
    return 0;
  }
  std::string stackError;
  if (this->ReadAsImageStack && !CheckStackFiles(files, stackError))
  {
    this->Fail(outputVector, stackError);
    return 0;
  }
  if (files.size() > 1)
  {
    return this->RequestStackInformation(outputVector, files);
  }
  try
  {
    // Header only: cheap, and refuses oversized images before any decoding.
    bubbleflow::TargetImageHeader header;
    std::string error;
    if (!bubbleflow::ReadTargetImageHeader(fileName,
          MakeOptions(this->Threshold, this->InvertMask != 0, this->MaximumPixels), header, error))
    {
      this->Fail(outputVector, "Cannot read target image " + error);
      return 0;
    }
    const int extent[6] = { 0, header.Width - 1, 0, header.Height - 1, 0, 0 };
    const double origin[3] = { 0.0, 0.0, 0.0 };
    const double spacing[3] = { this->PixelSize, this->PixelSize, 1.0 };
    outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
    outInfo->Set(vtkDataObject::ORIGIN(), origin, 3);
    outInfo->Set(vtkDataObject::SPACING(), spacing, 3);
    vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_UNSIGNED_CHAR, 1);
    // Every rank reads the whole (small) image: accept any piece request,
    // never split into sub-extents.
    outInfo->Set(vtkAlgorithm::CAN_HANDLE_PIECE_REQUEST(), 1);
    outInfo->Remove(vtkAlgorithm::CAN_PRODUCE_SUB_EXTENT());
  }
  catch (const std::exception& e)
  {
    this->Fail(outputVector, "Cannot read target image '" + fileName + "': " + e.what());
    return 0;
  }
  catch (...)
  {
    this->Fail(outputVector, "Cannot read target image '" + fileName + "': unknown error.");
    return 0;
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkTargetImageReader::RequestData(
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
  // In a file series, a failure concerns this file only: keep the series'
  // whole extent (from its first file) so the other time steps still read.
  // An image stack is one volume, never a time series (ParaView's wrapper
  // then passes every request straight to this reader).
  const SeriesContext series =
    this->ReadAsImageStack ? SeriesContext{} : GetSeriesContext(outInfo);
  const bool keepExtent = series.InSeries;
  const std::vector<std::string> files = this->FilesToRead();
  if (files.empty())
  {
    this->Fail(outputVector,
      "No FileName was set; set FileName to a PNG, JPEG, BMP, TIFF or PGM/PBM target image.",
      keepExtent);
    return 0;
  }
  const std::string fileName = files.front();
  if (!this->CheckProperties())
  {
    this->Fail(outputVector, "Invalid properties for '" + fileName + "'.", keepExtent);
    return 0;
  }
  std::string stackError;
  if (this->ReadAsImageStack && !CheckStackFiles(files, stackError))
  {
    this->Fail(outputVector, stackError);
    return 0;
  }
  if (files.size() > 1)
  {
    return this->RequestStackData(outputVector, files);
  }
  try
  {
    this->UpdateProgress(0.0);
    bubbleflow::TargetImage image;
    std::string error;
    if (!bubbleflow::DecodeTargetImage(fileName,
          MakeOptions(this->Threshold, this->InvertMask != 0, this->MaximumPixels), image, error))
    {
      this->Fail(outputVector, "Cannot read target image " + error, keepExtent);
      return 0;
    }
    this->UpdateProgress(0.7);

    int whole[6];
    outInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
    const int wholeWidth = whole[1] - whole[0] + 1;
    const int wholeHeight = whole[3] - whole[2] + 1;
    if (wholeWidth != image.Width || wholeHeight != image.Height)
    {
      if (series.InSeries && !series.FirstFileName.empty() && series.FirstFileName != fileName)
      {
        // vtkFileSeriesReader publishes the first file's extent for the whole
        // series and then reads one file per time step.
        this->Fail(outputVector,
          "The images of a series must share their size: '" + series.FirstFileName + "' is " +
            std::to_string(wholeWidth) + "x" + std::to_string(wholeHeight) + " pixels but '" +
            fileName + "' is " + std::to_string(image.Width) + "x" +
            std::to_string(image.Height) + "; resize them to one size (all " +
            std::to_string(wholeWidth) + "x" + std::to_string(wholeHeight) + ", for example).",
          keepExtent);
        return 0;
      }
      this->Fail(outputVector,
        "Target image '" + fileName +
          "' changed size between reading its header and its pixels (was it rewritten "
          "meanwhile?); update the pipeline again.",
        keepExtent);
      return 0;
    }

    // Always the whole extent, whatever piece was requested.
    output->SetExtent(whole);
    output->SetOrigin(0.0, 0.0, 0.0);
    output->SetSpacing(this->PixelSize, this->PixelSize, 1.0);

    const vtkIdType count = static_cast<vtkIdType>(image.Width) * image.Height;
    vtkNew<vtkUnsignedCharArray> mask;
    mask->SetName("TargetMask");
    mask->SetNumberOfComponents(1);
    mask->SetNumberOfTuples(count);
    std::memcpy(mask->GetPointer(0), image.Mask.data(), static_cast<std::size_t>(count));

    vtkNew<vtkFloatArray> intensity;
    intensity->SetName("Intensity");
    intensity->SetNumberOfComponents(1);
    intensity->SetNumberOfTuples(count);
    std::memcpy(intensity->GetPointer(0), image.Intensity.data(),
      static_cast<std::size_t>(count) * sizeof(float));

    output->GetPointData()->SetScalars(mask);
    output->GetPointData()->AddArray(intensity);

    vtkNew<vtkDoubleArray> area;
    area->SetName("TargetArea");
    area->SetNumberOfComponents(1);
    area->SetNumberOfTuples(1);
    area->SetValue(
      0, static_cast<double>(image.InsideCount) * this->PixelSize * this->PixelSize);
    output->GetFieldData()->AddArray(area);
    this->UpdateProgress(1.0);
  }
  catch (const std::bad_alloc&)
  {
    this->Fail(outputVector,
      "Not enough memory for target image '" + fileName +
        "'; downscale the image or lower MaximumPixels.",
      keepExtent);
    return 0;
  }
  catch (const std::exception& e)
  {
    this->Fail(
      outputVector, "Cannot read target image '" + fileName + "': " + e.what(), keepExtent);
    return 0;
  }
  catch (...)
  {
    this->Fail(
      outputVector, "Cannot read target image '" + fileName + "': unknown error.", keepExtent);
    return 0;
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkTargetImageReader::RequestStackInformation(
  vtkInformationVector* outputVector, const std::vector<std::string>& files)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  try
  {
    // Headers only: every slice's size and the whole volume's voxel count are
    // checked before any pixel is decoded.
    const bubbleflow::TargetImageOptions options =
      MakeOptions(this->Threshold, this->InvertMask != 0, this->MaximumPixels);
    bubbleflow::TargetImageHeader first;
    std::string error;
    for (std::size_t k = 0; k < files.size(); ++k)
    {
      bubbleflow::TargetImageHeader header;
      if (!bubbleflow::ReadTargetImageHeader(files[k], options, header, error))
      {
        this->Fail(outputVector, "Cannot read slice " + std::to_string(k) +
            " of the image stack: target image " + error);
        return 0;
      }
      if (k == 0)
      {
        first = header;
      }
      else if (header.Width != first.Width || header.Height != first.Height)
      {
        this->Fail(outputVector,
          "The slices of an image stack must share their size: '" + files[0] + "' is " +
            SizeText(first.Width, first.Height) + " pixels but '" + files[k] + "' (slice " +
            std::to_string(k) + ") is " + SizeText(header.Width, header.Height) +
            "; resize them to one size (all " + SizeText(first.Width, first.Height) +
            ", for example).");
        return 0;
      }
    }
    const std::uint64_t voxels = static_cast<std::uint64_t>(first.Width) *
      static_cast<std::uint64_t>(first.Height) * files.size();
    if (voxels > static_cast<std::uint64_t>(this->MaximumPixels) ||
      files.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    {
      this->Fail(outputVector,
        "The image stack of " + std::to_string(files.size()) + " slices of " +
          SizeText(first.Width, first.Height) + " pixels has " + std::to_string(voxels) +
          " voxels, over MaximumPixels = " + std::to_string(this->MaximumPixels) +
          "; read fewer or smaller slices, or raise MaximumPixels if the machine has the "
          "memory (5 bytes per voxel here, about 35 more for the 3D driver field).");
      return 0;
    }
    const int extent[6] = { 0, first.Width - 1, 0, first.Height - 1, 0,
      static_cast<int>(files.size()) - 1 };
    const double origin[3] = { 0.0, 0.0, 0.0 };
    const double spacing[3] = { this->PixelSize, this->PixelSize, this->PixelSize };
    outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
    outInfo->Set(vtkDataObject::ORIGIN(), origin, 3);
    outInfo->Set(vtkDataObject::SPACING(), spacing, 3);
    vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_UNSIGNED_CHAR, 1);
    // A volume, not a time series; every rank reads all of it.
    outInfo->Remove(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
    outInfo->Remove(vtkStreamingDemandDrivenPipeline::TIME_RANGE());
    outInfo->Set(vtkAlgorithm::CAN_HANDLE_PIECE_REQUEST(), 1);
    outInfo->Remove(vtkAlgorithm::CAN_PRODUCE_SUB_EXTENT());
  }
  catch (const std::exception& e)
  {
    this->Fail(outputVector, "Cannot read the image stack starting at '" + files[0] + "': " +
        e.what());
    return 0;
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkTargetImageReader::RequestStackData(
  vtkInformationVector* outputVector, const std::vector<std::string>& files)
{
  // The headers again (a few small reads): a stack refused in
  // RequestInformation is refused here with the same message, not read.
  if (!this->RequestStackInformation(outputVector, files))
  {
    return 0;
  }
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkImageData* output = vtkImageData::GetData(outInfo);
  int whole[6];
  outInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
  const int width = whole[1] - whole[0] + 1;
  const int height = whole[3] - whole[2] + 1;
  if (whole[5] - whole[4] + 1 != static_cast<int>(files.size()) || width <= 0 || height <= 0)
  {
    this->Fail(outputVector,
      "The image stack changed between reading its headers and its pixels; update the "
      "pipeline again.");
    return 0;
  }
  const std::string* current = &files[0];
  try
  {
    const bubbleflow::TargetImageOptions options =
      MakeOptions(this->Threshold, this->InvertMask != 0, this->MaximumPixels);
    const vtkIdType slice = static_cast<vtkIdType>(width) * height;
    const vtkIdType count = slice * static_cast<vtkIdType>(files.size());
    vtkNew<vtkUnsignedCharArray> mask;
    mask->SetName("TargetMask");
    mask->SetNumberOfTuples(count);
    vtkNew<vtkFloatArray> intensity;
    intensity->SetName("Intensity");
    intensity->SetNumberOfTuples(count);
    std::size_t inside = 0;
    bubbleflow::TargetImage image;
    for (std::size_t k = 0; k < files.size(); ++k)
    {
      current = &files[k];
      std::string error;
      if (!bubbleflow::DecodeTargetImage(files[k], options, image, error))
      {
        this->Fail(outputVector,
          "Cannot read slice " + std::to_string(k) + " of the image stack: target image " + error);
        return 0;
      }
      if (image.Width != width || image.Height != height)
      {
        this->Fail(outputVector,
          "The slices of an image stack must share their size: '" + files[0] + "' is " +
            SizeText(width, height) + " pixels but '" + files[k] + "' (slice " +
            std::to_string(k) + ") is " + SizeText(image.Width, image.Height) +
            "; resize them to one size (all " + SizeText(width, height) + ", for example).");
        return 0;
      }
      const vtkIdType offset = slice * static_cast<vtkIdType>(k);
      std::memcpy(mask->GetPointer(offset), image.Mask.data(), static_cast<std::size_t>(slice));
      std::memcpy(intensity->GetPointer(offset), image.Intensity.data(),
        static_cast<std::size_t>(slice) * sizeof(float));
      inside += image.InsideCount;
      this->UpdateProgress(0.9 * static_cast<double>(k + 1) / static_cast<double>(files.size()));
    }
    output->SetExtent(whole);
    output->SetOrigin(0.0, 0.0, 0.0);
    output->SetSpacing(this->PixelSize, this->PixelSize, this->PixelSize);
    output->GetPointData()->SetScalars(mask);
    output->GetPointData()->AddArray(intensity);
    vtkNew<vtkDoubleArray> volume;
    volume->SetName("TargetVolume");
    volume->SetNumberOfTuples(1);
    volume->SetValue(0, static_cast<double>(inside) * this->PixelSize * this->PixelSize *
        this->PixelSize);
    output->GetFieldData()->AddArray(volume);
    this->UpdateProgress(1.0);
  }
  catch (const std::bad_alloc&)
  {
    this->Fail(outputVector,
      "Not enough memory for the image stack starting at '" + files[0] +
        "'; read fewer or smaller slices, or lower MaximumPixels.");
    return 0;
  }
  catch (const std::exception& e)
  {
    this->Fail(outputVector, "Cannot read slice '" + *current + "' of the image stack: " + e.what());
    return 0;
  }
  catch (...)
  {
    this->Fail(outputVector, "Cannot read slice '" + *current + "' of the image stack: unknown error.");
    return 0;
  }
  return 1;
}
