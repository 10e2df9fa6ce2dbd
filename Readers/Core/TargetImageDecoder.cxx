/**
 * @file TargetImageDecoder.cxx
 * @brief Decoding: our own header check first (TargetImageHeaderParser),
 * then OpenCV's decoder, then conversion of its pixels into intensity and
 * mask.
 *
 * The header parsers are deliberately small and bounds-checked: they read
 * through a ByteSource that refuses reads past the end, so a short, crafted
 * or garbage file can only produce an error message. Their width and height
 * are what the pixel cap is checked against; after decoding, OpenCV's result
 * must have exactly that size, so a decoder that disagrees with the header is
 * caught too.
 */
#include "TargetImageDecoder.h"
#include "TargetImageHeaderParser.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <new>
#include <sstream>
#include <sys/stat.h>
#include <type_traits>
#include <utility>

namespace bubbleflow
{
namespace
{

using detail::BufferSource;
using detail::ConvertAdvice;
using detail::FileSource;
using detail::ParseHeader;

//------------------------------------------------------------------------------
template <typename T>
void ConvertPixels(const cv::Mat& img, double scale, const TargetImageOptions& options,
  TargetImage& out)
{
  const int width = img.cols;
  const int height = img.rows;
  const int channels = img.channels();
  const bool hasAlpha = channels == 2 || channels == 4;
  const float threshold = static_cast<float>(options.Threshold);
  std::size_t inside = 0;
  auto toUnit = [scale](T v) -> float {
    double x = static_cast<double>(v) * scale;
    // Float images may hold anything; PNM samples may exceed maxval.
    return static_cast<float>(x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x));
  };
  for (int r = 0; r < height; ++r)
  {
    // OpenCV row 0 is the top of the picture; VTK row 0 is the bottom.
    const T* src = img.ptr<T>(r);
    const std::size_t base = std::size_t(height - 1 - r) * std::size_t(width);
    for (int c = 0; c < width; ++c, src += channels)
    {
      bool valid = true;
      if constexpr (std::is_floating_point_v<T>)
      {
        for (int k = 0; k < channels; ++k)
        {
          valid = valid && std::isfinite(src[k]);
        }
      }
      float intensity = 0.0f;
      bool transparent = !valid;
      if (valid)
      {
        if (channels <= 2)
        {
          intensity = toUnit(src[0]);
        }
        else
        {
          // OpenCV order is B, G, R(, A).
          const double y = LumaWeightBlue * toUnit(src[0]) + LumaWeightGreen * toUnit(src[1]) +
            LumaWeightRed * toUnit(src[2]);
          intensity = static_cast<float>(std::min(1.0, std::max(0.0, y)));
        }
        if (hasAlpha)
        {
          transparent = toUnit(src[channels - 1]) < TransparentAlphaBelow;
        }
      }
      const bool shape = !transparent &&
        (options.InvertMask ? intensity >= threshold : intensity < threshold);
      out.Intensity[base + std::size_t(c)] = intensity;
      out.Mask[base + std::size_t(c)] = shape ? 1 : 0;
      inside += shape ? 1 : 0;
    }
  }
  out.InsideCount = inside;
}

/// Divisor that maps a decoded sample to [0,1] (see the header's depth policy).
double SampleScale(const cv::Mat& img, const TargetImageHeader& header)
{
  const int depth = img.depth();
  if (depth == CV_32F || depth == CV_64F)
  {
    return 1.0;
  }
  if (header.Format == TargetImageFormat::Pnm && header.PnmMaxValue > 0)
  {
    // OpenCV rescales 8-bit ASCII samples (P2/P3) to 0..255 but leaves binary
    // (P5/P6) 8-bit and all 16-bit samples in 0..maxval.
    const bool ascii = header.FormatName.find("P2") != std::string::npos ||
      header.FormatName.find("P3") != std::string::npos;
    if (depth == CV_8U && ascii)
    {
      return 1.0 / 255.0;
    }
    return 1.0 / header.PnmMaxValue;
  }
  return depth == CV_16U ? 1.0 / 65535.0 : 1.0 / 255.0;
}

bool DecodeChecked(const std::uint8_t* data, std::size_t size, const TargetImageOptions& options,
  TargetImage& image, std::string& error)
{
  if (!(options.Threshold >= 0.0 && options.Threshold <= 1.0))
  {
    error = "the threshold must be a number in [0,1]; set Threshold between 0 and 1";
    return false;
  }
  if (options.MaxPixels == 0)
  {
    error = "the pixel limit is 0, so no image can be read; set MaximumPixels to at least 1";
    return false;
  }
  if (data == nullptr && size > 0)
  {
    error = "no data was given to the decoder";
    return false;
  }
  BufferSource src(data, size);
  TargetImageHeader header;
  std::uint64_t frameOffset = 0;
  if (!ParseHeader(src, options, header, error, &frameOffset))
  {
    return false;
  }
  if (header.Format == TargetImageFormat::Jpeg)
  {
    // libjpeg pads a truncated JPEG with grey and reports success; insist on
    // an end-of-image marker after the main frame header (0xFF 0xD9 cannot
    // occur inside entropy-coded data, where 0xFF is always followed by 0x00
    // or RSTn; an EXIF thumbnail's marker lies before the frame header).
    bool foundEnd = false;
    for (std::size_t i = size; i-- > frameOffset + 1;)
    {
      if (data[i - 1] == 0xFF && data[i] == 0xD9)
      {
        foundEnd = true;
        break;
      }
    }
    if (!foundEnd)
    {
      error = "the JPEG is truncated (no end-of-image marker); the file is incomplete, copy or "
              "export it again";
      return false;
    }
  }

  if (size > static_cast<std::size_t>(std::numeric_limits<int>::max()))
  {
    error = "the file is larger than 2 GiB, which OpenCV cannot decode from memory; use a smaller "
            "or compressed image";
    return false;
  }
  // imdecode only reads the buffer; the Mat header just does not say const.
  const cv::Mat encoded(1, static_cast<int>(size), CV_8UC1, const_cast<std::uint8_t*>(data));
  cv::Mat img = cv::imdecode(encoded, cv::IMREAD_UNCHANGED);
  if (img.empty())
  {
    std::ostringstream msg;
    msg << "the " << header.FormatName << " header says " << header.Width << " x " << header.Height
        << " pixels but the pixel data could not be decoded: the file is truncated, corrupt or "
           "uses an encoding OpenCV does not support; "
        << ConvertAdvice;
    error = msg.str();
    return false;
  }
  if (img.dims != 2 || img.cols != header.Width || img.rows != header.Height)
  {
    std::ostringstream msg;
    msg << "the decoded image is " << img.cols << " x " << img.rows << " but the "
        << header.FormatName << " header says " << header.Width << " x " << header.Height
        << "; the file is inconsistent, " << ConvertAdvice;
    error = msg.str();
    return false;
  }
  const int channels = img.channels();
  if (channels < 1 || channels > 4)
  {
    std::ostringstream msg;
    msg << "the image has " << channels
        << " channels; only gray, gray+alpha, RGB and RGBA are supported, " << ConvertAdvice;
    error = msg.str();
    return false;
  }

  TargetImage result;
  result.Width = img.cols;
  result.Height = img.rows;
  const std::size_t count = std::size_t(img.cols) * std::size_t(img.rows);
  result.Intensity.resize(count);
  result.Mask.resize(count);
  const double scale = SampleScale(img, header);
  switch (img.depth())
  {
    case CV_8U:
      ConvertPixels<std::uint8_t>(img, scale, options, result);
      break;
    case CV_16U:
      ConvertPixels<std::uint16_t>(img, scale, options, result);
      break;
    case CV_32F:
      ConvertPixels<float>(img, scale, options, result);
      break;
    case CV_64F:
      ConvertPixels<double>(img, scale, options, result);
      break;
    default:
    {
      std::ostringstream msg;
      msg << "the image has samples of type " << cv::typeToString(img.type())
          << " (signed integers); only unsigned 8/16-bit and float samples are supported, "
          << ConvertAdvice;
      error = msg.str();
      return false;
    }
  }
  image = std::move(result);
  return true;
}

template <typename Fn>
bool Guarded(Fn&& fn, std::string& error)
{
  try
  {
    return fn();
  }
  catch (const cv::Exception& e)
  {
    error = std::string("OpenCV could not decode the image (") + e.what() +
      "); the file is corrupt or in an unsupported variant, " + ConvertAdvice;
  }
  catch (const std::bad_alloc&)
  {
    error = "not enough memory to decode the image; downscale it or lower MaximumPixels";
  }
  catch (const std::exception& e)
  {
    error = std::string("the image could not be decoded (") + e.what() + "); " + ConvertAdvice;
  }
  catch (...)
  {
    error = std::string("the image could not be decoded (unknown error); ") + ConvertAdvice;
  }
  return false;
}

/// Opens a regular file and returns its size, or false with a message.
bool OpenFile(const std::string& fileName, std::ifstream& stream, std::uint64_t& size,
  std::string& error)
{
  if (fileName.empty())
  {
    error = "no file name was given; set FileName to a PNG, JPEG, BMP, TIFF or PGM/PBM file";
    return false;
  }
  struct stat st;
  if (::stat(fileName.c_str(), &st) != 0)
  {
    error = "'" + fileName + "' does not exist or cannot be accessed; check the path";
    return false;
  }
  if (!S_ISREG(st.st_mode))
  {
    error = "'" + fileName + "' is not a regular file (a directory?); choose an image file";
    return false;
  }
  stream.open(fileName, std::ios::binary);
  if (!stream)
  {
    error = "'" + fileName + "' cannot be opened for reading; check its permissions";
    return false;
  }
  size = static_cast<std::uint64_t>(st.st_size);
  return true;
}

} // namespace

//------------------------------------------------------------------------------
const char* TargetImageFormatName(TargetImageFormat format)
{
  switch (format)
  {
    case TargetImageFormat::Png:
      return "PNG";
    case TargetImageFormat::Jpeg:
      return "JPEG";
    case TargetImageFormat::Bmp:
      return "BMP";
    case TargetImageFormat::Tiff:
      return "TIFF";
    case TargetImageFormat::Pnm:
      return "PGM/PPM/PBM";
    case TargetImageFormat::Unknown:
      break;
  }
  return "unknown";
}

bool ReadTargetImageHeaderBuffer(const std::uint8_t* data, std::size_t size,
  const TargetImageOptions& options, TargetImageHeader& header, std::string& error)
{
  return Guarded(
    [&]() {
      if (data == nullptr && size > 0)
      {
        error = "no data was given to the decoder";
        return false;
      }
      BufferSource src(data, size);
      return ParseHeader(src, options, header, error);
    },
    error);
}

bool ReadTargetImageHeader(const std::string& fileName, const TargetImageOptions& options,
  TargetImageHeader& header, std::string& error)
{
  const bool ok = Guarded(
    [&]() {
      std::ifstream stream;
      std::uint64_t size = 0;
      if (!OpenFile(fileName, stream, size, error))
      {
        return false;
      }
      FileSource src(stream, size);
      return ParseHeader(src, options, header, error);
    },
    error);
  if (!ok && !fileName.empty() && error.compare(0, 1, "'") != 0)
  {
    error = "'" + fileName + "': " + error;
  }
  return ok;
}

bool DecodeTargetImageBuffer(const std::uint8_t* data, std::size_t size,
  const TargetImageOptions& options, TargetImage& image, std::string& error)
{
  return Guarded([&]() { return DecodeChecked(data, size, options, image, error); }, error);
}

bool DecodeTargetImage(const std::string& fileName, const TargetImageOptions& options,
  TargetImage& image, std::string& error)
{
  const bool ok = Guarded(
    [&]() {
      std::ifstream stream;
      std::uint64_t size = 0;
      if (!OpenFile(fileName, stream, size, error))
      {
        return false;
      }
      // Check the header on the file first, so an oversized or bogus file is
      // refused without reading it into memory.
      {
        FileSource src(stream, size);
        TargetImageHeader header;
        if (!ParseHeader(src, options, header, error))
        {
          return false;
        }
        // No sane encoding needs more than 32 bytes per pixel (64-bit float
        // RGBA TIFF) plus metadata; anything larger is not this image.
        const std::uint64_t pixels = std::uint64_t(header.Width) * std::uint64_t(header.Height);
        const std::uint64_t sizeLimit = pixels * 32u + (64u << 20);
        if (size > sizeLimit)
        {
          std::ostringstream msg;
          msg << "the file is " << size << " bytes, far more than a " << header.Width << " x "
              << header.Height << " " << header.FormatName
              << " image needs; it is corrupt or holds something else, export the image again";
          error = msg.str();
          return false;
        }
      }
      std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
      stream.clear();
      stream.seekg(0);
      stream.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size));
      if (static_cast<std::uint64_t>(stream.gcount()) != size)
      {
        error = "the file could not be read completely; check that it is not being written";
        return false;
      }
      return DecodeChecked(bytes.data(), bytes.size(), options, image, error);
    },
    error);
  if (!ok && !fileName.empty() && error.compare(0, 1, "'") != 0)
  {
    error = "'" + fileName + "': " + error;
  }
  return ok;
}

} // namespace bubbleflow
