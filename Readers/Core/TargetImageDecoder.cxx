/**
 * @file TargetImageDecoder.cxx
 * @brief Header parsing (our own, before OpenCV sees a byte) and conversion
 * of OpenCV's decoded pixels into intensity and mask.
 *
 * The header parsers are deliberately small and bounds-checked: they read
 * through a ByteSource that refuses reads past the end, so a short, crafted
 * or garbage file can only produce an error message. Their width and height
 * are what the pixel cap is checked against; after decoding, OpenCV's result
 * must have exactly that size, so a decoder that disagrees with the header is
 * caught too.
 */
#include "TargetImageDecoder.h"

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

const char* const SupportedList = "PNG, JPEG, BMP, TIFF, PGM/PPM/PBM";
const char* const ConvertAdvice = "save the image as an 8- or 16-bit PNG";

//------------------------------------------------------------------------------
// Random-access bytes with bounds checks: a read past the end fails instead
// of returning garbage.
class ByteSource
{
public:
  virtual ~ByteSource() = default;
  virtual std::uint64_t Size() const = 0;
  /// Exactly n bytes at offset, or false.
  virtual bool Read(std::uint64_t offset, std::size_t n, std::uint8_t* out) = 0;
};

class BufferSource : public ByteSource
{
public:
  BufferSource(const std::uint8_t* data, std::size_t size)
    : Data(data)
    , Length(size)
  {
  }
  std::uint64_t Size() const override { return this->Length; }
  bool Read(std::uint64_t offset, std::size_t n, std::uint8_t* out) override
  {
    if (offset > this->Length || n > this->Length - offset)
    {
      return false;
    }
    if (n > 0)
    {
      std::memcpy(out, this->Data + offset, n);
    }
    return true;
  }

private:
  const std::uint8_t* Data;
  std::size_t Length;
};

class FileSource : public ByteSource
{
public:
  FileSource(std::ifstream& stream, std::uint64_t size)
    : Stream(stream)
    , Length(size)
  {
  }
  std::uint64_t Size() const override { return this->Length; }
  bool Read(std::uint64_t offset, std::size_t n, std::uint8_t* out) override
  {
    if (offset > this->Length || n > this->Length - offset)
    {
      return false;
    }
    this->Stream.clear();
    this->Stream.seekg(static_cast<std::streamoff>(offset));
    this->Stream.read(reinterpret_cast<char*>(out), static_cast<std::streamsize>(n));
    return static_cast<std::size_t>(this->Stream.gcount()) == n;
  }

private:
  std::ifstream& Stream;
  std::uint64_t Length;
};

//------------------------------------------------------------------------------
std::uint32_t BigEndian32(const std::uint8_t* p)
{
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) |
    std::uint32_t(p[3]);
}

std::uint16_t BigEndian16(const std::uint8_t* p)
{
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}

std::uint16_t Read16(const std::uint8_t* p, bool little)
{
  return little ? static_cast<std::uint16_t>(p[0] | (p[1] << 8)) : BigEndian16(p);
}

std::uint32_t Read32(const std::uint8_t* p, bool little)
{
  return little ? (std::uint32_t(p[0]) | (std::uint32_t(p[1]) << 8) | (std::uint32_t(p[2]) << 16) |
                    (std::uint32_t(p[3]) << 24))
                : BigEndian32(p);
}

std::uint64_t Read64(const std::uint8_t* p, bool little)
{
  const std::uint64_t a = Read32(p, little);
  const std::uint64_t b = Read32(p + 4, little);
  return little ? (a | (b << 32)) : ((a << 32) | b);
}

std::string Truncated(const char* format, const char* where)
{
  std::ostringstream msg;
  msg << "the file is truncated: it ends inside the " << format << " " << where
      << "; the file is incomplete (interrupted download or copy?), re-export or copy it again";
  return msg.str();
}

std::string Corrupt(const char* format, const std::string& what)
{
  std::ostringstream msg;
  msg << "the " << format << " header is corrupt (" << what << "); re-export the image, for example as PNG";
  return msg.str();
}

/// Width and height must be positive and fit an int (OpenCV's cv::Mat sizes).
bool CheckDimensions(const char* format, std::uint64_t width, std::uint64_t height,
  TargetImageHeader& header, std::string& error)
{
  if (width == 0 || height == 0)
  {
    std::ostringstream what;
    what << "width " << width << ", height " << height << ": an image needs at least one pixel";
    error = Corrupt(format, what.str());
    return false;
  }
  const std::uint64_t intMax = static_cast<std::uint64_t>(std::numeric_limits<int>::max());
  if (width > intMax || height > intMax)
  {
    std::ostringstream msg;
    msg << "the " << format << " header claims " << width << " x " << height
        << " pixels, far beyond any supported size; the file is corrupt or hostile, use a smaller "
           "image";
    error = msg.str();
    return false;
  }
  header.Width = static_cast<int>(width);
  header.Height = static_cast<int>(height);
  return true;
}

//------------------------------------------------------------------------------
bool ParsePng(ByteSource& src, TargetImageHeader& header, std::string& error)
{
  // Signature (8), then the first chunk, which must be IHDR: length (4),
  // type (4), width (4), height (4), all big-endian.
  std::uint8_t b[24];
  if (!src.Read(0, sizeof(b), b))
  {
    error = Truncated("PNG", "header (IHDR)");
    return false;
  }
  if (std::memcmp(b + 12, "IHDR", 4) != 0)
  {
    error = Corrupt("PNG", "the first chunk is not IHDR");
    return false;
  }
  header.Format = TargetImageFormat::Png;
  header.FormatName = "PNG";
  return CheckDimensions("PNG", BigEndian32(b + 16), BigEndian32(b + 20), header, error);
}

bool IsJpegFrameMarker(std::uint8_t m)
{
  // SOF0..SOF15 except DHT (C4), JPG (C8) and DAC (CC).
  return m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC;
}

bool ParseJpeg(ByteSource& src, TargetImageHeader& header, std::uint64_t& frameOffset,
  std::string& error)
{
  header.Format = TargetImageFormat::Jpeg;
  header.FormatName = "JPEG";
  std::uint64_t pos = 2; // after SOI
  // Every marker segment is at least 2 bytes, so this bounds the loop.
  for (int segments = 0; segments < 100000; ++segments)
  {
    std::uint8_t byte = 0;
    if (!src.Read(pos, 1, &byte))
    {
      error = Truncated("JPEG", "header before the frame size (SOF) marker");
      return false;
    }
    if (byte != 0xFF)
    {
      error = Corrupt("JPEG", "expected a marker before the frame header");
      return false;
    }
    // Fill bytes: any number of 0xFF before the marker code.
    std::uint8_t marker = 0xFF;
    while (marker == 0xFF)
    {
      ++pos;
      if (!src.Read(pos, 1, &marker))
      {
        error = Truncated("JPEG", "header before the frame size (SOF) marker");
        return false;
      }
    }
    ++pos;
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD8))
    {
      continue; // stand-alone markers, no length
    }
    if (marker == 0xD9 || marker == 0xDA)
    {
      error = Corrupt("JPEG", "no frame header (SOF) before the image data");
      return false;
    }
    std::uint8_t lengthBytes[2];
    if (!src.Read(pos, 2, lengthBytes))
    {
      error = Truncated("JPEG", "header before the frame size (SOF) marker");
      return false;
    }
    const std::uint16_t length = BigEndian16(lengthBytes);
    if (length < 2)
    {
      error = Corrupt("JPEG", "a marker segment has an invalid length");
      return false;
    }
    if (IsJpegFrameMarker(marker))
    {
      // length (2), precision (1), height (2), width (2)
      std::uint8_t sof[7];
      if (length < 7 || !src.Read(pos, sizeof(sof), sof))
      {
        error = Truncated("JPEG", "frame header (SOF)");
        return false;
      }
      frameOffset = pos;
      const std::uint16_t height = BigEndian16(sof + 3);
      const std::uint16_t width = BigEndian16(sof + 5);
      if (height == 0)
      {
        error = "the JPEG gives its height only after the image data (DNL marker), which is not "
                "supported; re-save the image as PNG or as a baseline JPEG";
        return false;
      }
      return CheckDimensions("JPEG", width, height, header, error);
    }
    pos += length;
  }
  error = Corrupt("JPEG", "too many marker segments before the frame header");
  return false;
}

bool ParseBmp(ByteSource& src, TargetImageHeader& header, std::string& error)
{
  header.Format = TargetImageFormat::Bmp;
  header.FormatName = "BMP";
  // File header (14), then the DIB header whose first field is its size.
  std::uint8_t b[26];
  if (!src.Read(0, 18, b))
  {
    error = Truncated("BMP", "header");
    return false;
  }
  const std::uint32_t dibSize = Read32(b + 14, true);
  if (dibSize == 12)
  {
    // OS/2 1.x BITMAPCOREHEADER: 16-bit width and height.
    if (!src.Read(0, 22, b))
    {
      error = Truncated("BMP", "header");
      return false;
    }
    return CheckDimensions("BMP", Read16(b + 18, true), Read16(b + 20, true), header, error);
  }
  if (dibSize < 16)
  {
    error = Corrupt("BMP", "unknown DIB header size");
    return false;
  }
  if (!src.Read(0, 26, b))
  {
    error = Truncated("BMP", "header");
    return false;
  }
  const auto width = static_cast<std::int32_t>(Read32(b + 18, true));
  const auto height = static_cast<std::int32_t>(Read32(b + 22, true));
  if (width < 0 || height == std::numeric_limits<std::int32_t>::min())
  {
    error = Corrupt("BMP", "negative width");
    return false;
  }
  // A negative height means rows stored top-down; the size is its magnitude.
  const std::int64_t rows = height < 0 ? -static_cast<std::int64_t>(height) : height;
  return CheckDimensions("BMP", static_cast<std::uint64_t>(width), static_cast<std::uint64_t>(rows),
    header, error);
}

bool ParseTiff(ByteSource& src, TargetImageHeader& header, std::string& error)
{
  header.Format = TargetImageFormat::Tiff;
  std::uint8_t b[16];
  if (!src.Read(0, 8, b))
  {
    error = Truncated("TIFF", "header");
    return false;
  }
  const bool little = b[0] == 'I';
  header.FormatName = little ? "TIFF (little-endian)" : "TIFF (big-endian)";
  const std::uint16_t version = Read16(b + 2, little);
  const bool big = version == 43; // BigTIFF
  std::uint64_t ifd = 0;
  if (big)
  {
    if (!src.Read(0, 16, b))
    {
      error = Truncated("TIFF", "header");
      return false;
    }
    if (Read16(b + 4, little) != 8)
    {
      error = Corrupt("TIFF", "BigTIFF offset size is not 8");
      return false;
    }
    ifd = Read64(b + 8, little);
  }
  else
  {
    ifd = Read32(b + 4, little);
  }
  // Only the first image file directory matters: OpenCV decodes the first page.
  const std::size_t countSize = big ? 8 : 2;
  const std::size_t entrySize = big ? 20 : 12;
  if (!src.Read(ifd, countSize, b))
  {
    error = Truncated("TIFF", "first image directory (or its offset points past the end)");
    return false;
  }
  const std::uint64_t count = big ? Read64(b, little) : Read16(b, little);
  if (count == 0 || count > 4096)
  {
    error = Corrupt("TIFF", "implausible number of directory entries");
    return false;
  }
  std::uint64_t width = 0;
  std::uint64_t height = 0;
  bool haveWidth = false;
  bool haveHeight = false;
  std::uint8_t e[20];
  for (std::uint64_t i = 0; i < count; ++i)
  {
    if (!src.Read(ifd + countSize + i * entrySize, entrySize, e))
    {
      error = Truncated("TIFF", "first image directory");
      return false;
    }
    const std::uint16_t tag = Read16(e, little);
    if (tag != 256 && tag != 257)
    {
      continue;
    }
    const std::uint16_t type = Read16(e + 2, little);
    const std::uint8_t* value = e + (big ? 12 : 8);
    std::uint64_t v = 0;
    if (type == 3) // SHORT
    {
      v = Read16(value, little);
    }
    else if (type == 4) // LONG
    {
      v = Read32(value, little);
    }
    else if (type == 16 && big) // LONG8
    {
      v = Read64(value, little);
    }
    else
    {
      error = Corrupt("TIFF", "image width or length has an invalid type");
      return false;
    }
    // With duplicated tags keep the largest: the cap must hold whichever
    // one the decoder uses.
    if (tag == 256)
    {
      width = std::max(width, v);
      haveWidth = true;
    }
    else
    {
      height = std::max(height, v);
      haveHeight = true;
    }
  }
  if (!haveWidth || !haveHeight)
  {
    error = Corrupt("TIFF", "no image width or length in the first directory");
    return false;
  }
  return CheckDimensions("TIFF", width, height, header, error);
}

bool ParsePnm(ByteSource& src, char kind, TargetImageHeader& header, std::string& error)
{
  header.Format = TargetImageFormat::Pnm;
  const char* name = (kind == '1' || kind == '4') ? "PBM" : (kind == '2' || kind == '5') ? "PGM" : "PPM";
  header.FormatName = std::string(name) + " (P" + kind + ")";
  const bool bitmap = kind == '1' || kind == '4';
  const int fields = bitmap ? 2 : 3;
  std::uint64_t values[3] = { 0, 0, 0 };
  std::uint64_t pos = 2;
  const std::uint64_t headerLimit = 1u << 20; // comments beyond 1 MiB: not a real header
  for (int f = 0; f < fields; ++f)
  {
    std::uint8_t c = 0;
    // Skip white space and comments.
    for (;;)
    {
      if (pos > headerLimit)
      {
        error = Corrupt(name, "header longer than 1 MiB");
        return false;
      }
      if (!src.Read(pos, 1, &c))
      {
        error = Truncated(name, "header");
        return false;
      }
      if (c == '#')
      {
        while (c != '\n' && c != '\r')
        {
          ++pos;
          if (pos > headerLimit || !src.Read(pos, 1, &c))
          {
            error = Truncated(name, "header comment");
            return false;
          }
        }
        continue;
      }
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f')
      {
        ++pos;
        continue;
      }
      break;
    }
    if (c < '0' || c > '9')
    {
      error = Corrupt(name, "expected a number for the width, height or maximum value");
      return false;
    }
    std::uint64_t v = 0;
    int digits = 0;
    while (c >= '0' && c <= '9')
    {
      if (++digits > 12)
      {
        error = Corrupt(name, "a header number has too many digits");
        return false;
      }
      v = v * 10 + static_cast<std::uint64_t>(c - '0');
      ++pos;
      if (!src.Read(pos, 1, &c))
      {
        error = Truncated(name, "header");
        return false;
      }
    }
    values[f] = v;
  }
  if (!bitmap)
  {
    if (values[2] == 0 || values[2] > 65535)
    {
      error = Corrupt(name, "the maximum value must be between 1 and 65535");
      return false;
    }
    header.PnmMaxValue = static_cast<int>(values[2]);
  }
  return CheckDimensions(name, values[0], values[1], header, error);
}

/// Names of formats we recognise but refuse, so the message can say what the file is.
const char* RecogniseUnsupported(const std::uint8_t* b, std::size_t n)
{
  auto starts = [&](const char* magic, std::size_t len) {
    return n >= len && std::memcmp(b, magic, len) == 0;
  };
  if (starts("GIF87a", 6) || starts("GIF89a", 6))
  {
    return "GIF";
  }
  if (n >= 12 && std::memcmp(b, "RIFF", 4) == 0 && std::memcmp(b + 8, "WEBP", 4) == 0)
  {
    return "WebP";
  }
  if (starts("\x00\x00\x00\x0CjP  ", 8) || starts("\xFF\x4F\xFF\x51", 4))
  {
    return "JPEG 2000";
  }
  if (starts("\x76\x2F\x31\x01", 4))
  {
    return "OpenEXR";
  }
  if (starts("#?RADIANCE", 10) || starts("#?RGBE", 6))
  {
    return "Radiance HDR";
  }
  if (starts("P7", 2))
  {
    return "PAM (P7)";
  }
  if (starts("\x59\xA6\x6A\x95", 4))
  {
    return "Sun raster";
  }
  if (starts("%PDF", 4))
  {
    return "PDF";
  }
  if (starts("<?xml", 5) || starts("<svg", 4))
  {
    return "SVG/XML (a vector drawing)";
  }
  if (starts("II\x2A\x00", 4) || starts("MM\x00\x2A", 4))
  {
    return nullptr; // handled as TIFF
  }
  if (n >= 12 && std::memcmp(b + 4, "ftyp", 4) == 0)
  {
    return "HEIF/AVIF";
  }
  return nullptr;
}

/// jpegFrameOffset (optional) receives the offset of the JPEG frame header.
bool ParseHeader(ByteSource& src, const TargetImageOptions& options, TargetImageHeader& header,
  std::string& error, std::uint64_t* jpegFrameOffset = nullptr)
{
  header = TargetImageHeader();
  std::uint64_t frameOffset = 0;
  const std::uint64_t size = src.Size();
  if (size == 0)
  {
    error = "the file is empty (0 bytes); it was probably not written completely, export the "
            "image again";
    return false;
  }
  std::uint8_t magic[16] = {};
  const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(size, sizeof(magic)));
  if (!src.Read(0, n, magic))
  {
    error = "the file could not be read; check that it is readable and not being written";
    return false;
  }
  auto starts = [&](const char* m, std::size_t len) {
    return n >= len && std::memcmp(magic, m, len) == 0;
  };
  bool ok = false;
  if (starts("\x89PNG\r\n\x1A\n", 8))
  {
    ok = ParsePng(src, header, error);
  }
  else if (starts("\xFF\xD8\xFF", 3))
  {
    ok = ParseJpeg(src, header, frameOffset, error);
    if (jpegFrameOffset)
    {
      *jpegFrameOffset = frameOffset;
    }
  }
  else if (starts("BM", 2))
  {
    ok = ParseBmp(src, header, error);
  }
  else if (starts("II\x2A\x00", 4) || starts("MM\x00\x2A", 4) || starts("II\x2B\x00", 4) ||
    starts("MM\x00\x2B", 4))
  {
    ok = ParseTiff(src, header, error);
  }
  else if (n >= 2 && magic[0] == 'P' && magic[1] >= '1' && magic[1] <= '6')
  {
    ok = ParsePnm(src, static_cast<char>(magic[1]), header, error);
  }
  else
  {
    std::ostringstream msg;
    if (const char* known = RecogniseUnsupported(magic, n))
    {
      msg << "the file is " << known << ", which is not supported (supported: " << SupportedList
          << "); convert it, for example to PNG";
    }
    else if (n < 8)
    {
      msg << "the file is only " << size << " bytes, too short to be an image (supported: "
          << SupportedList << "); export the image again";
    }
    else
    {
      msg << "the file is not an image in a supported format (first bytes:";
      for (std::size_t i = 0; i < std::min<std::size_t>(n, 8); ++i)
      {
        static const char* hex = "0123456789abcdef";
        msg << ' ' << hex[magic[i] >> 4] << hex[magic[i] & 15];
      }
      msg << "); supported: " << SupportedList
          << ", recognised by content, not by extension; convert the image to PNG";
    }
    error = msg.str();
    return false;
  }
  if (!ok)
  {
    return false;
  }
  const std::uint64_t pixels = std::uint64_t(header.Width) * std::uint64_t(header.Height);
  if (pixels > options.MaxPixels)
  {
    std::ostringstream msg;
    msg << "the " << header.FormatName << " image is " << header.Width << " x " << header.Height
        << " = " << pixels << " pixels, more than the limit of " << options.MaxPixels
        << " pixels (MaximumPixels); it was refused before decoding. Downscale the image or "
           "raise MaximumPixels if the machine has the memory";
    error = msg.str();
    return false;
  }
  return true;
}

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
