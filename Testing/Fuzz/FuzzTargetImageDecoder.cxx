/**
 * @file FuzzTargetImageDecoder.cxx
 * @brief libFuzzer entry point for bubbleflow::DecodeTargetImageBuffer.
 *
 * Any input must give true or false with a message, never a crash, a hang,
 * an escaping exception or an allocation beyond the pixel cap. The cap is
 * lowered to 4 Mpixel so the fuzzer explores parsers instead of spending its
 * time decoding big (valid) images; the threshold and mask sense come from
 * the last byte (the magic bytes are at the start) so both mask paths are exercised.
 */
#include "TargetImageDecoder.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  bubbleflow::TargetImageOptions options;
  options.MaxPixels = 4u * 1024u * 1024u;
  if (size > 0)
  {
    options.InvertMask = (data[size - 1] & 1) != 0;
    options.Threshold = (data[size - 1] >> 1) / 127.0;
  }
  bubbleflow::TargetImage image;
  std::string error;
  const bool ok = bubbleflow::DecodeTargetImageBuffer(data, size, options, image, error);
  if (ok)
  {
    const std::size_t count = static_cast<std::size_t>(image.Width) * static_cast<std::size_t>(image.Height);
    if (image.Width <= 0 || image.Height <= 0 || image.Mask.size() != count ||
      image.Intensity.size() != count || image.InsideCount > count)
    {
      std::abort(); // inconsistent success
    }
  }
  else if (error.empty())
  {
    std::abort(); // every failure must explain itself
  }
  bubbleflow::TargetImageHeader header;
  bubbleflow::ReadTargetImageHeaderBuffer(data, size, options, header, error);
  return 0;
}
