/**
 * @file TargetImageDecoder.h
 * @brief Safe decoding of a target image into intensity and mask (VTK-free, OpenCV).
 *
 * Only formats recognised by their magic bytes are decoded (PNG, JPEG, BMP,
 * TIFF, PGM/PPM/PBM); the pixel count is read from the header and capped
 * before decoding; every OpenCV exception is caught. Output rows are in VTK
 * order (row 0 = bottom of the picture, y up).
 */
#ifndef bubbleflow_TargetImageDecoder_h
#define bubbleflow_TargetImageDecoder_h

#include <cstdint>
#include <string>
#include <vector>

namespace bubbleflow
{

struct TargetImageOptions
{
  double Threshold{ 0.5 };            ///< intensity below it is the shape (dark on light)
  bool InvertMask{ false };           ///< light shape on dark background
  std::uint64_t MaxPixels{ 64ull * 1024ull * 1024ull }; ///< refuse larger images before decoding
};

struct TargetImage
{
  int Width{ 0 };
  int Height{ 0 };
  std::vector<float> Intensity;       ///< luminance in [0,1], row 0 = bottom
  std::vector<std::uint8_t> Mask;     ///< 1 = shape, 0 = background (transparent = background)
  std::size_t InsideCount{ 0 };
};

/// Decodes the file; false with a message that says what is wrong and what to do.
bool DecodeTargetImage(const std::string& fileName, const TargetImageOptions& options,
  TargetImage& image, std::string& error);

/// Same from bytes in memory (used by the fuzz target).
bool DecodeTargetImageBuffer(const std::uint8_t* data, std::size_t size,
  const TargetImageOptions& options, TargetImage& image, std::string& error);

} // namespace bubbleflow

#endif
