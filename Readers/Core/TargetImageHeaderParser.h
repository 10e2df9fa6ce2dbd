/**
 * @file TargetImageHeaderParser.h
 * @brief Private to Readers/Core: the bounds-checked byte source and the
 * per-format header parsers that run before OpenCV sees a byte.
 *
 * TargetImageDecoder.cxx decides what to decode from the header these
 * parsers return (format, width, height, depth); the pixel cap is checked
 * against their width and height. The parsers read only through a
 * ByteSource, which refuses reads past the end, so a short, crafted or
 * garbage file can only produce an error message.
 */
#ifndef bubbleflow_TargetImageHeaderParser_h
#define bubbleflow_TargetImageHeaderParser_h

#include "TargetImageDecoder.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

namespace bubbleflow
{
namespace detail
{

/// The formats the decoder accepts, and the advice for any other image.
extern const char* const SupportedList;
extern const char* const ConvertAdvice;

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

/**
 * Parses the header of the image in src (format recognised by its magic
 * bytes) into header and checks its dimensions against options.MaxPixels,
 * or returns false with a message in error. jpegFrameOffset (optional)
 * receives the offset of the JPEG frame header.
 */
bool ParseHeader(ByteSource& src, const TargetImageOptions& options, TargetImageHeader& header,
  std::string& error, std::uint64_t* jpegFrameOffset = nullptr);

} // namespace detail
} // namespace bubbleflow

#endif
