/**
 * @file TargetImageDecoder.h
 * @brief Safe decoding of a target image into intensity and mask (VTK-free, OpenCV).
 *
 * Only formats recognised by their magic bytes are decoded (PNG, JPEG, BMP,
 * TIFF, PGM/PPM/PBM); the pixel count is read from the header and capped
 * before decoding; every OpenCV exception is caught. Output rows are in VTK
 * order (row 0 = bottom of the picture, y up).
 *
 * Policies (one home for each):
 * - The format is decided by the magic bytes, never by the file extension: a
 *   PNG named "shape.jpg" is read as the PNG it is.
 * - The pixel limit is TargetImageOptions::MaxPixels, checked against the
 *   header before any pixel is decoded. OpenCV's own OPENCV_IO_MAX_IMAGE_PIXELS
 *   limit (2^30 by default) is far above it and is never relied on; if a
 *   user sets it lower, OpenCV's refusal is reported as a decoding error.
 * - Depth: 8-bit values are divided by 255, 16-bit values by 65535 (PGM/PPM by
 *   the header's maximum value), float values are used as they are and
 *   clamped to [0,1]. Nothing is truncated to 8 bits.
 * - Colour: luminance Rec. 601, Y = 0.299 R + 0.587 G + 0.114 B, computed on
 *   the stored (gamma-encoded) values, the same weights as OpenCV's
 *   COLOR_BGR2GRAY, so a picture thresholds as it looks in a grey preview.
 * - Alpha: a pixel whose alpha is below 0.5 is background whatever its
 *   colour; Intensity still holds the luminance of its stored colour.
 *   Non-finite float samples are treated the same way (background,
 *   intensity 0).
 * - TIFF: only the first page (first IFD) is read; further pages are ignored.
 *   Colour TIFFs are read as OpenCV returns them: CMYK (photometric
 *   "separated") is converted to RGB by libtiff inside OpenCV 4.6, then
 *   luminance applies. A layout OpenCV cannot decode fails with a message
 *   asking to save the image as PNG. Classic and BigTIFF headers, both byte
 *   orders, are parsed for the size check.
 * - Truncation: libjpeg pads a cut JPEG with grey and reports success, so a
 *   JPEG without an end-of-image marker after its frame header is refused.
 *   For other formats a cut file is refused when OpenCV's decoder fails on
 *   it (PNG, BMP, PNM pixel data).
 * - EXIF orientation tags are not applied (OpenCV ignores them with
 *   IMREAD_UNCHANGED): the stored pixel order is used.
 */
#ifndef bubbleflow_TargetImageDecoder_h
#define bubbleflow_TargetImageDecoder_h

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace bubbleflow
{

/// Luminance weights (Rec. 601), applied to R, G, B scaled to [0,1].
constexpr double LumaWeightRed = 0.299;
constexpr double LumaWeightGreen = 0.587;
constexpr double LumaWeightBlue = 0.114;
/// A pixel with alpha below this (alpha in [0,1]) is transparent, hence background.
constexpr double TransparentAlphaBelow = 0.5;
/// Default pixel cap: 64 Mpixel.
constexpr std::uint64_t DefaultMaxTargetPixels = 64ull * 1024ull * 1024ull;

struct TargetImageOptions
{
  double Threshold{ 0.5 };            ///< intensity below it is the shape (dark on light)
  bool InvertMask{ false };           ///< light shape on dark background (intensity >= Threshold)
  std::uint64_t MaxPixels{ DefaultMaxTargetPixels }; ///< refuse larger images before decoding
};

struct TargetImage
{
  int Width{ 0 };
  int Height{ 0 };
  std::vector<float> Intensity;       ///< luminance in [0,1], row 0 = bottom
  std::vector<std::uint8_t> Mask;     ///< 1 = shape, 0 = background (transparent = background)
  std::size_t InsideCount{ 0 };
};

/// Container formats recognised by their magic bytes.
enum class TargetImageFormat
{
  Unknown,
  Png,
  Jpeg,
  Bmp,
  Tiff,
  Pnm
};

/// What the header says, read without decoding any pixel.
struct TargetImageHeader
{
  TargetImageFormat Format{ TargetImageFormat::Unknown };
  std::string FormatName;             ///< e.g. "PNG", "TIFF (big-endian)", "PGM (P5)"
  int Width{ 0 };
  int Height{ 0 };
  int PnmMaxValue{ 0 };               ///< PGM/PPM maximum sample value, 0 otherwise
};

/// Human-readable name of a format.
const char* TargetImageFormatName(TargetImageFormat format);

/// Reads only the header of the file: format, width, height. Cheap (a few
/// small reads, no decoding); also refuses images over options.MaxPixels.
bool ReadTargetImageHeader(const std::string& fileName, const TargetImageOptions& options,
  TargetImageHeader& header, std::string& error);

/// Same from bytes in memory.
bool ReadTargetImageHeaderBuffer(const std::uint8_t* data, std::size_t size,
  const TargetImageOptions& options, TargetImageHeader& header, std::string& error);

/// Decodes the file; false with a message that says what is wrong and what to do.
bool DecodeTargetImage(const std::string& fileName, const TargetImageOptions& options,
  TargetImage& image, std::string& error);

/// Same from bytes in memory (used by the fuzz target).
bool DecodeTargetImageBuffer(const std::uint8_t* data, std::size_t size,
  const TargetImageOptions& options, TargetImage& image, std::string& error);

} // namespace bubbleflow

#endif
