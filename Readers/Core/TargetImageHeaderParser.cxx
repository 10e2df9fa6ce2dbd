/**
 * @file TargetImageHeaderParser.cxx
 * @brief Our own header parsers for PNG, JPEG, BMP, TIFF and PNM (see
 * TargetImageHeaderParser.h): small, bounds-checked, run before any pixel
 * is decoded.
 */
#include "TargetImageHeaderParser.h"

#include <algorithm>
#include <limits>
#include <sstream>

namespace bubbleflow
{
namespace detail
{

const char* const SupportedList = "PNG, JPEG, BMP, TIFF, PGM/PPM/PBM";
const char* const ConvertAdvice = "save the image as an 8- or 16-bit PNG";

namespace
{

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

} // namespace

bool ParseHeader(ByteSource& src, const TargetImageOptions& options, TargetImageHeader& header,
  std::string& error, std::uint64_t* jpegFrameOffset)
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

} // namespace detail
} // namespace bubbleflow
