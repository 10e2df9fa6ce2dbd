/**
 * @file TestTargetImageDecoder.cxx
 * @brief GoogleTest of bubbleflow::DecodeTargetImage / DecodeTargetImageBuffer.
 *
 * Every test image is made at run time (cv::imencode, or bytes written by
 * hand for what OpenCV cannot write: palette PNG with transparency, gray+alpha
 * PNG, CMYK and big-endian TIFF, crafted oversized headers) and, where a file
 * is needed, written into BUBBLEFLOW_TEST_TEMP_DIR.
 */
#include "TargetImageDecoder.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace
{
using Bytes = std::vector<std::uint8_t>;
using bubbleflow::DecodeTargetImage;
using bubbleflow::DecodeTargetImageBuffer;
using bubbleflow::TargetImage;
using bubbleflow::TargetImageOptions;

//------------------------------------------------------------------------------
// Helpers

std::string TempPath(const std::string& name)
{
  return std::string(BUBBLEFLOW_TEST_TEMP_DIR) + "/TargetImageDecoder_" + name;
}

void WriteFile(const std::string& path, const Bytes& bytes)
{
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(out.good()) << path;
}

Bytes Encode(const std::string& ext, const cv::Mat& img, const std::vector<int>& params = {})
{
  std::vector<uchar> out;
  EXPECT_TRUE(cv::imencode(ext, img, out, params)) << ext;
  return Bytes(out.begin(), out.end());
}

Bytes FromString(const std::string& s)
{
  return Bytes(s.begin(), s.end());
}

bool Decode(const Bytes& bytes, TargetImage& image, std::string& error,
  const TargetImageOptions& options = TargetImageOptions())
{
  return DecodeTargetImageBuffer(bytes.data(), bytes.size(), options, image, error);
}

/// Mask at column x, VTK row y (y = 0 is the bottom of the picture).
int MaskAt(const TargetImage& image, int x, int y)
{
  return image.Mask[static_cast<std::size_t>(y) * image.Width + x];
}

float IntensityAt(const TargetImage& image, int x, int y)
{
  return image.Intensity[static_cast<std::size_t>(y) * image.Width + x];
}

void Append16BE(Bytes& b, std::uint32_t v)
{
  b.push_back(static_cast<std::uint8_t>(v >> 8));
  b.push_back(static_cast<std::uint8_t>(v));
}

void Append32BE(Bytes& b, std::uint32_t v)
{
  for (int s = 24; s >= 0; s -= 8)
  {
    b.push_back(static_cast<std::uint8_t>(v >> s));
  }
}

// --- PNG written by hand: stored (uncompressed) deflate, CRC32, Adler32.
std::uint32_t Crc32(const Bytes& data, std::size_t begin)
{
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = begin; i < data.size(); ++i)
  {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k)
    {
      crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
  }
  return ~crc;
}

void AppendChunk(Bytes& png, const char* type, const Bytes& data)
{
  Append32BE(png, static_cast<std::uint32_t>(data.size()));
  const std::size_t typeStart = png.size();
  png.insert(png.end(), type, type + 4);
  png.insert(png.end(), data.begin(), data.end());
  Bytes crcInput(png.begin() + static_cast<std::ptrdiff_t>(typeStart), png.end());
  Append32BE(png, Crc32(crcInput, 0));
}

Bytes ZlibStored(const Bytes& raw)
{
  Bytes z = { 0x78, 0x01 };
  std::size_t pos = 0;
  do
  {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - pos);
    const bool last = pos + n == raw.size();
    z.push_back(last ? 1 : 0);
    z.push_back(static_cast<std::uint8_t>(n));
    z.push_back(static_cast<std::uint8_t>(n >> 8));
    z.push_back(static_cast<std::uint8_t>(~n));
    z.push_back(static_cast<std::uint8_t>(~n >> 8));
    z.insert(z.end(), raw.begin() + static_cast<std::ptrdiff_t>(pos),
      raw.begin() + static_cast<std::ptrdiff_t>(pos + n));
    pos += n;
  } while (pos < raw.size());
  std::uint32_t a = 1, b = 0;
  for (std::uint8_t v : raw)
  {
    a = (a + v) % 65521;
    b = (b + a) % 65521;
  }
  Append32BE(z, (b << 16) | a);
  return z;
}

struct PngChunk
{
  const char* Type;
  Bytes Data;
};

/// rows: one string of raw sample bytes per row, top row first.
Bytes HandMadePng(std::uint32_t width, std::uint32_t height, int depth, int colorType,
  const std::vector<Bytes>& rows, const std::vector<PngChunk>& extra = {})
{
  Bytes png = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n' };
  Bytes ihdr;
  Append32BE(ihdr, width);
  Append32BE(ihdr, height);
  ihdr.push_back(static_cast<std::uint8_t>(depth));
  ihdr.push_back(static_cast<std::uint8_t>(colorType));
  ihdr.push_back(0); // compression
  ihdr.push_back(0); // filter
  ihdr.push_back(0); // no interlace
  AppendChunk(png, "IHDR", ihdr);
  for (const PngChunk& c : extra)
  {
    AppendChunk(png, c.Type, c.Data);
  }
  if (!rows.empty())
  {
    Bytes raw;
    for (const Bytes& row : rows)
    {
      raw.push_back(0); // filter type None
      raw.insert(raw.end(), row.begin(), row.end());
    }
    AppendChunk(png, "IDAT", ZlibStored(raw));
  }
  AppendChunk(png, "IEND", {});
  return png;
}

// --- Uncompressed single-strip TIFF written by hand, either byte order.
struct TiffWriter
{
  bool Little;
  Bytes Out;
  void U16(std::uint32_t v)
  {
    if (Little)
    {
      Out.push_back(static_cast<std::uint8_t>(v));
      Out.push_back(static_cast<std::uint8_t>(v >> 8));
    }
    else
    {
      Append16BE(Out, v);
    }
  }
  void U32(std::uint32_t v)
  {
    if (Little)
    {
      for (int s = 0; s < 32; s += 8)
        Out.push_back(static_cast<std::uint8_t>(v >> s));
    }
    else
    {
      Append32BE(Out, v);
    }
  }
};

/// samples: interleaved, top row first, already in the file's byte order.
Bytes HandMadeTiff(bool little, std::uint32_t width, std::uint32_t height, int samplesPerPixel,
  int bitsPerSample, int photometric, const Bytes& samples)
{
  TiffWriter w{ little, {} };
  if (little)
  {
    w.Out = { 'I', 'I' };
  }
  else
  {
    w.Out = { 'M', 'M' };
  }
  w.U16(42);
  const std::uint32_t dataOffset = 8;
  const std::uint32_t ifdOffset = dataOffset + static_cast<std::uint32_t>(samples.size()) +
    (samples.size() % 2);
  w.U32(ifdOffset);
  w.Out.insert(w.Out.end(), samples.begin(), samples.end());
  if (samples.size() % 2)
  {
    w.Out.push_back(0);
  }
  const int entries = 10;
  const std::uint32_t bitsOffset = ifdOffset + 2 + entries * 12 + 4;
  auto entry = [&](std::uint16_t tag, std::uint16_t type, std::uint32_t count, std::uint32_t value) {
    w.U16(tag);
    w.U16(type);
    w.U32(count);
    if (type == 3 && count == 1)
    {
      w.U16(value);
      w.U16(0);
    }
    else
    {
      w.U32(value);
    }
  };
  w.U16(entries);
  entry(256, 4, 1, width);
  entry(257, 4, 1, height);
  if (samplesPerPixel <= 2)
  {
    // Up to two SHORTs fit in the value field.
    w.U16(258);
    w.U16(3);
    w.U32(static_cast<std::uint32_t>(samplesPerPixel));
    w.U16(static_cast<std::uint32_t>(bitsPerSample));
    w.U16(samplesPerPixel == 2 ? static_cast<std::uint32_t>(bitsPerSample) : 0);
  }
  else
  {
    entry(258, 3, static_cast<std::uint32_t>(samplesPerPixel), bitsOffset);
  }
  entry(259, 3, 1, 1);                                            // no compression
  entry(262, 3, 1, static_cast<std::uint32_t>(photometric));      // photometric
  entry(273, 4, 1, dataOffset);                                   // strip offset
  entry(277, 3, 1, static_cast<std::uint32_t>(samplesPerPixel));  // samples per pixel
  entry(278, 4, 1, height);                                       // rows per strip
  entry(279, 4, 1, static_cast<std::uint32_t>(samples.size()));   // strip byte count
  entry(284, 3, 1, 1);                                            // chunky
  w.U32(0);                                                       // no next IFD
  for (int s = 0; s < samplesPerPixel && samplesPerPixel > 2; ++s)
  {
    w.U16(static_cast<std::uint32_t>(bitsPerSample));
  }
  return w.Out;
}

/// 8 x 6 white picture with a black 3 x 2 block in its top-left corner.
cv::Mat TopLeftBlock()
{
  cv::Mat img(6, 8, CV_8UC1, cv::Scalar(255));
  img(cv::Rect(0, 0, 3, 2)).setTo(cv::Scalar(0));
  return img;
}

void ExpectTopLeftBlockUpright(const TargetImage& image)
{
  ASSERT_EQ(image.Width, 8);
  ASSERT_EQ(image.Height, 6);
  EXPECT_EQ(image.InsideCount, 6u);
  // The block is at the top of the picture: the highest VTK rows.
  for (int y = 0; y < 6; ++y)
  {
    for (int x = 0; x < 8; ++x)
    {
      const int expected = (y >= 4 && x < 3) ? 1 : 0;
      EXPECT_EQ(MaskAt(image, x, y), expected) << "x=" << x << " y=" << y;
    }
  }
  EXPECT_FLOAT_EQ(IntensityAt(image, 0, 5), 0.0f);
  EXPECT_FLOAT_EQ(IntensityAt(image, 0, 0), 1.0f);
}

//------------------------------------------------------------------------------
// Orientation and formats

TEST(TargetImageDecoder, PngTopLeftBlockComesOutUpright)
{
  TargetImage image;
  std::string error;
  ASSERT_TRUE(Decode(Encode(".png", TopLeftBlock()), image, error)) << error;
  ExpectTopLeftBlockUpright(image);
}

TEST(TargetImageDecoder, FileApiReadsWrittenPng)
{
  const std::string path = TempPath("block.png");
  ASSERT_TRUE(cv::imwrite(path, TopLeftBlock()));
  TargetImage image;
  std::string error;
  ASSERT_TRUE(DecodeTargetImage(path, TargetImageOptions(), image, error)) << error;
  ExpectTopLeftBlockUpright(image);
}

TEST(TargetImageDecoder, BmpTopLeftBlockComesOutUpright)
{
  cv::Mat bgr;
  cv::Mat channels[3] = { TopLeftBlock(), TopLeftBlock(), TopLeftBlock() };
  cv::merge(channels, 3, bgr);
  TargetImage image;
  std::string error;
  ASSERT_TRUE(Decode(Encode(".bmp", bgr), image, error)) << error;
  ExpectTopLeftBlockUpright(image);
}

TEST(TargetImageDecoder, TiffLittleEndianTopLeftBlockComesOutUpright)
{
  const Bytes tiff = Encode(".tiff", TopLeftBlock());
  ASSERT_EQ(tiff[0], 'I');
  TargetImage image;
  std::string error;
  ASSERT_TRUE(Decode(tiff, image, error)) << error;
  ExpectTopLeftBlockUpright(image);
}

TEST(TargetImageDecoder, TiffBigEndianHandMade)
{
  const cv::Mat block = TopLeftBlock();
  Bytes samples(block.datastart, block.dataend);
  const Bytes tiff = HandMadeTiff(false, 8, 6, 1, 8, 1, samples);
  bubbleflow::TargetImageHeader header;
  std::string error;
  ASSERT_TRUE(bubbleflow::ReadTargetImageHeaderBuffer(
    tiff.data(), tiff.size(), TargetImageOptions(), header, error))
    << error;
  EXPECT_EQ(header.FormatName, "TIFF (big-endian)");
  TargetImage image;
  ASSERT_TRUE(Decode(tiff, image, error)) << error;
  ExpectTopLeftBlockUpright(image);
}

TEST(TargetImageDecoder, TiffBigEndianSixteenBitIsScaled)
{
  // Two pixels, big-endian 16-bit samples 300 and 0xFFFF.
  const Bytes samples = { 0x01, 0x2C, 0xFF, 0xFF };
  TargetImage image;
  std::string error;
  ASSERT_TRUE(Decode(HandMadeTiff(false, 2, 1, 1, 16, 1, samples), image, error)) << error;
  EXPECT_NEAR(IntensityAt(image, 0, 0), 300.0 / 65535.0, 1e-6);
  EXPECT_NEAR(IntensityAt(image, 1, 0), 1.0, 1e-6);
}

TEST(TargetImageDecoder, JpegIsDecodedAndThresholded)
{
  cv::Mat img(32, 32, CV_8UC1, cv::Scalar(255));
  img(cv::Rect(0, 0, 16, 32)).setTo(cv::Scalar(0)); // left half black
  TargetImage image;
  std::string error;
  ASSERT_TRUE(Decode(Encode(".jpg", img, { cv::IMWRITE_JPEG_QUALITY, 95 }), image, error)) << error;
  ASSERT_EQ(image.Width, 32);
  ASSERT_EQ(image.Height, 32);
  EXPECT_EQ(MaskAt(image, 4, 10), 1);
  EXPECT_EQ(MaskAt(image, 28, 10), 0);
  EXPECT_NEAR(static_cast<double>(image.InsideCount), 16.0 * 32.0, 32.0);
}

TEST(TargetImageDecoder, PgmPbmPpmVariants)
{
  TargetImage image;
  std::string error;
  // P1: 1 is black. Top-left pixel black -> inside, at the top VTK row.
  ASSERT_TRUE(Decode(FromString("P1\n# comment\n3 2\n1 0 0\n0 0 0\n"), image, error)) << error;
  EXPECT_EQ(image.InsideCount, 1u);
  EXPECT_EQ(MaskAt(image, 0, 1), 1);
  // P4: bit 7 of the first byte is the top-left pixel.
  ASSERT_TRUE(Decode(FromString(std::string("P4\n3 2\n") + "\x80" + std::string(1, '\0')), image, error))
    << error;
  EXPECT_EQ(image.InsideCount, 1u);
  EXPECT_EQ(MaskAt(image, 0, 1), 1);
  // P5 and P2 with maximum value 15: 7 is 7/15 (OpenCV leaves binary samples raw
  // and rescales ASCII ones; both must come out the same).
  ASSERT_TRUE(Decode(FromString(std::string("P5\n2 1\n15\n") + "\x0f\x07"), image, error)) << error;
  EXPECT_NEAR(IntensityAt(image, 0, 0), 1.0, 1e-6);
  EXPECT_NEAR(IntensityAt(image, 1, 0), 7.0 / 15.0, 1e-6);
  ASSERT_TRUE(Decode(FromString("P2\n2 1\n15\n15 7\n"), image, error)) << error;
  EXPECT_NEAR(IntensityAt(image, 1, 0), 7.0 / 15.0, 1e-2);
  // P5 16-bit (maximum 1000): 500 -> 0.5.
  ASSERT_TRUE(Decode(FromString(std::string("P5\n1 1\n1000\n") + "\x01\xf4"), image, error)) << error;
  EXPECT_NEAR(IntensityAt(image, 0, 0), 0.5, 1e-6);
  // P6 colour: pure red at maximum 255.
  ASSERT_TRUE(Decode(FromString(std::string("P6\n1 1\n255\n") + "\xff" + std::string(2, '\0')), image, error))
    << error;
  EXPECT_NEAR(IntensityAt(image, 0, 0), bubbleflow::LumaWeightRed, 1e-6);
}

//------------------------------------------------------------------------------
// Alpha, depth, colour

TEST(TargetImageDecoder, TransparentDarkPixelsAreBackground)
{
  cv::Mat img(2, 4, CV_8UC4, cv::Scalar(0, 0, 0, 255)); // opaque black
  img.at<cv::Vec4b>(0, 1)[3] = 0;                        // transparent black
  img.at<cv::Vec4b>(0, 2)[3] = 127;                      // alpha 0.498: transparent
  img.at<cv::Vec4b>(0, 3)[3] = 128;                      // alpha 0.502: opaque
  TargetImage image;
  std::string error;
  ASSERT_TRUE(Decode(Encode(".png", img), image, error)) << error;
  // Picture row 0 is VTK row 1.
  EXPECT_EQ(MaskAt(image, 0, 1), 1);
  EXPECT_EQ(MaskAt(image, 1, 1), 0);
  EXPECT_EQ(MaskAt(image, 2, 1), 0);
  EXPECT_EQ(MaskAt(image, 3, 1), 1);
  EXPECT_EQ(image.InsideCount, 4u + 2u);
  // Transparency wins over InvertMask too.
  TargetImageOptions inverted;
  inverted.InvertMask = true;
  cv::Mat white(1, 2, CV_8UC4, cv::Scalar(255, 255, 255, 255));
  white.at<cv::Vec4b>(0, 1)[3] = 0;
  ASSERT_TRUE(Decode(Encode(".png", white), image, error, inverted)) << error;
  EXPECT_EQ(MaskAt(image, 0, 0), 1);
  EXPECT_EQ(MaskAt(image, 1, 0), 0);
}

TEST(TargetImageDecoder, GrayAlphaPngHandMade)
{
  // colour type 4 (gray + alpha), 8-bit: opaque black, transparent black, opaque white.
  const Bytes png = HandMadePng(3, 1, 8, 4, { { 0, 255, 0, 0, 255, 255 } });
  TargetImage image;
  std::string error;
  ASSERT_TRUE(Decode(png, image, error)) << error;
  EXPECT_EQ(MaskAt(image, 0, 0), 1);
  EXPECT_EQ(MaskAt(image, 1, 0), 0);
  EXPECT_EQ(MaskAt(image, 2, 0), 0);
  EXPECT_EQ(image.InsideCount, 1u);
}

TEST(TargetImageDecoder, PalettePngWithTransparency)
{
  // Palette: 0 opaque black, 1 opaque white, 2 transparent black (tRNS).
  const Bytes plte = { 0, 0, 0, 255, 255, 255, 0, 0, 0 };
  const Bytes trns = { 255, 255, 0 };
  const Bytes png = HandMadePng(3, 1, 8, 3, { { 0, 1, 2 } }, { { "PLTE", plte }, { "tRNS", trns } });
  TargetImage image;
  std::string error;
  ASSERT_TRUE(Decode(png, image, error)) << error;
  EXPECT_EQ(MaskAt(image, 0, 0), 1);
  EXPECT_EQ(MaskAt(image, 1, 0), 0);
  EXPECT_EQ(MaskAt(image, 2, 0), 0) << "a transparent palette entry must be background";
  EXPECT_FLOAT_EQ(IntensityAt(image, 1, 0), 1.0f);
}

TEST(TargetImageDecoder, SixteenBitIsScaledNotTruncated)
{
  cv::Mat img(1, 4, CV_16UC1);
  img.at<std::uint16_t>(0, 0) = 0x7FFF;
  img.at<std::uint16_t>(0, 1) = 0xFFFF;
  img.at<std::uint16_t>(0, 2) = 300; // 8-bit truncation would give 44/255
  img.at<std::uint16_t>(0, 3) = 0;
  for (const char* ext : { ".png", ".tiff", ".pgm" })
  {
    TargetImage image;
    std::string error;
    ASSERT_TRUE(Decode(Encode(ext, img), image, error)) << ext << ": " << error;
    EXPECT_NEAR(IntensityAt(image, 0, 0), 0x7FFF / 65535.0, 1e-6) << ext;
    EXPECT_NEAR(IntensityAt(image, 1, 0), 1.0, 1e-6) << ext;
    EXPECT_NEAR(IntensityAt(image, 2, 0), 300.0 / 65535.0, 1e-6) << ext;
    EXPECT_GT(std::abs(IntensityAt(image, 2, 0) - 44.0 / 255.0), 0.1) << ext;
    EXPECT_EQ(MaskAt(image, 0, 0), 1) << ext; // 0.49999 < 0.5
    EXPECT_EQ(MaskAt(image, 1, 0), 0) << ext;
  }
}

TEST(TargetImageDecoder, SixteenBitAlphaThreshold)
{
  cv::Mat img(1, 2, CV_16UC4, cv::Scalar(0, 0, 0, 0x7FFF));
  img.at<cv::Vec<std::uint16_t, 4>>(0, 1)[3] = 0x8000;
  TargetImage image;
  std::string error;
  ASSERT_TRUE(Decode(Encode(".png", img), image, error)) << error;
  EXPECT_EQ(MaskAt(image, 0, 0), 0);
  EXPECT_EQ(MaskAt(image, 1, 0), 1);
}

TEST(TargetImageDecoder, ColourUsesRec601Luminance)
{
  cv::Mat img(1, 4, CV_8UC3);
  img.at<cv::Vec3b>(0, 0) = cv::Vec3b(0, 0, 255);     // red (BGR order)
  img.at<cv::Vec3b>(0, 1) = cv::Vec3b(0, 255, 0);     // green
  img.at<cv::Vec3b>(0, 2) = cv::Vec3b(255, 0, 0);     // blue
  img.at<cv::Vec3b>(0, 3) = cv::Vec3b(255, 255, 255); // white
  TargetImage image;
  std::string error;
  ASSERT_TRUE(Decode(Encode(".png", img), image, error)) << error;
  EXPECT_NEAR(IntensityAt(image, 0, 0), 0.299, 1e-6);
  EXPECT_NEAR(IntensityAt(image, 1, 0), 0.587, 1e-6);
  EXPECT_NEAR(IntensityAt(image, 2, 0), 0.114, 1e-6);
  EXPECT_NEAR(IntensityAt(image, 3, 0), 1.0, 1e-6);
  // Red and blue are dark (inside), green (0.587) and white are not.
  EXPECT_EQ(MaskAt(image, 0, 0), 1);
  EXPECT_EQ(MaskAt(image, 1, 0), 0);
  EXPECT_EQ(MaskAt(image, 2, 0), 1);
  EXPECT_EQ(MaskAt(image, 3, 0), 0);
}

TEST(TargetImageDecoder, FloatTiffIsClampedAndNaNIsBackground)
{
  cv::Mat img(1, 4, CV_32FC1);
  img.at<float>(0, 0) = 0.25f;
  img.at<float>(0, 1) = 2.0f;
  img.at<float>(0, 2) = -1.0f;
  img.at<float>(0, 3) = std::numeric_limits<float>::quiet_NaN();
  TargetImage image;
  std::string error;
  ASSERT_TRUE(Decode(Encode(".tiff", img), image, error)) << error;
  EXPECT_NEAR(IntensityAt(image, 0, 0), 0.25, 1e-6);
  EXPECT_NEAR(IntensityAt(image, 1, 0), 1.0, 1e-6);
  EXPECT_NEAR(IntensityAt(image, 2, 0), 0.0, 1e-6);
  EXPECT_EQ(MaskAt(image, 0, 0), 1);
  EXPECT_EQ(MaskAt(image, 1, 0), 0);
  EXPECT_EQ(MaskAt(image, 2, 0), 1);
  EXPECT_EQ(MaskAt(image, 3, 0), 0);
}

//------------------------------------------------------------------------------
// Threshold and InvertMask

TEST(TargetImageDecoder, ThresholdAndInvertMask)
{
  cv::Mat ramp(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i)
  {
    ramp.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
  }
  const Bytes png = Encode(".png", ramp);
  TargetImage image;
  std::string error;
  TargetImageOptions options;
  options.Threshold = 0.5;
  ASSERT_TRUE(Decode(png, image, error, options)) << error;
  EXPECT_EQ(image.InsideCount, 128u); // 0..127 < 127.5
  options.Threshold = 0.25;
  ASSERT_TRUE(Decode(png, image, error, options)) << error;
  EXPECT_EQ(image.InsideCount, 64u); // i / 255 < 0.25 -> i <= 63
  options.InvertMask = true;
  ASSERT_TRUE(Decode(png, image, error, options)) << error;
  EXPECT_EQ(image.InsideCount, 256u - 64u);
  EXPECT_EQ(MaskAt(image, 255, 0), 1);
  EXPECT_EQ(MaskAt(image, 0, 0), 0);
  // Threshold 0: nothing is below; inverted, everything is at or above.
  options.Threshold = 0.0;
  options.InvertMask = false;
  ASSERT_TRUE(Decode(png, image, error, options)) << error;
  EXPECT_EQ(image.InsideCount, 0u);
  options.InvertMask = true;
  ASSERT_TRUE(Decode(png, image, error, options)) << error;
  EXPECT_EQ(image.InsideCount, 256u);
}

TEST(TargetImageDecoder, InvalidOptionsAreRefused)
{
  const Bytes png = Encode(".png", TopLeftBlock());
  TargetImage image;
  std::string error;
  TargetImageOptions options;
  options.Threshold = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(Decode(png, image, error, options));
  EXPECT_NE(error.find("Threshold"), std::string::npos) << error;
  options = TargetImageOptions();
  options.MaxPixels = 0;
  EXPECT_FALSE(Decode(png, image, error, options));
  EXPECT_NE(error.find("MaximumPixels"), std::string::npos) << error;
}

//------------------------------------------------------------------------------
// Edge-case images that must succeed

TEST(TargetImageDecoder, OnePixel)
{
  TargetImage image;
  std::string error;
  ASSERT_TRUE(Decode(Encode(".png", cv::Mat(1, 1, CV_8UC1, cv::Scalar(0))), image, error)) << error;
  EXPECT_EQ(image.Width, 1);
  EXPECT_EQ(image.Height, 1);
  EXPECT_EQ(image.InsideCount, 1u);
}

TEST(TargetImageDecoder, AllWhiteGivesEmptyMask)
{
  TargetImage image;
  std::string error;
  ASSERT_TRUE(Decode(Encode(".png", cv::Mat(5, 7, CV_8UC1, cv::Scalar(255))), image, error)) << error;
  EXPECT_EQ(image.InsideCount, 0u);
  EXPECT_EQ(image.Mask.size(), 35u);
}

TEST(TargetImageDecoder, AllBlackGivesFullMask)
{
  TargetImage image;
  std::string error;
  ASSERT_TRUE(Decode(Encode(".png", cv::Mat(5, 7, CV_8UC1, cv::Scalar(0))), image, error)) << error;
  EXPECT_EQ(image.InsideCount, 35u);
}

TEST(TargetImageDecoder, WrongExtensionIsAcceptedByContent)
{
  // Policy: the content decides. A PNG named .jpg reads as the PNG it is.
  const std::string path = TempPath("really_a_png.jpg");
  WriteFile(path, Encode(".png", TopLeftBlock()));
  TargetImage image;
  std::string error;
  ASSERT_TRUE(DecodeTargetImage(path, TargetImageOptions(), image, error)) << error;
  ExpectTopLeftBlockUpright(image);
  bubbleflow::TargetImageHeader header;
  ASSERT_TRUE(bubbleflow::ReadTargetImageHeader(path, TargetImageOptions(), header, error));
  EXPECT_EQ(header.Format, bubbleflow::TargetImageFormat::Png);
}

TEST(TargetImageDecoder, MultiPageTiffReadsFirstPage)
{
  // Policy: first page only.
  const std::string path = TempPath("multipage.tiff");
  std::vector<cv::Mat> pages = { TopLeftBlock(), cv::Mat(3, 5, CV_8UC1, cv::Scalar(0)) };
  ASSERT_TRUE(cv::imwritemulti(path, pages));
  TargetImage image;
  std::string error;
  ASSERT_TRUE(DecodeTargetImage(path, TargetImageOptions(), image, error)) << error;
  ExpectTopLeftBlockUpright(image);
}

TEST(TargetImageDecoder, CmykTiff)
{
  // Two pixels: pure black ink (K = 255) and no ink (white).
  const Bytes samples = { 0, 0, 0, 255, 0, 0, 0, 0 };
  const Bytes tiff = HandMadeTiff(true, 2, 1, 4, 8, 5 /* separated */, samples);
  TargetImage image;
  std::string error;
  const bool ok = Decode(tiff, image, error);
  if (!ok)
  {
    // Policy: if OpenCV cannot decode it, a clear message, never a crash.
    EXPECT_NE(error.find("TIFF"), std::string::npos) << error;
    GTEST_SKIP() << "this OpenCV build cannot decode CMYK TIFF; the reader reports: " << error;
  }
  ASSERT_EQ(image.Width, 2);
  EXPECT_LT(IntensityAt(image, 0, 0), 0.1) << "black ink must be dark";
  EXPECT_GT(IntensityAt(image, 1, 0), 0.9) << "no ink must be light";
  EXPECT_EQ(MaskAt(image, 0, 0), 1);
  EXPECT_EQ(MaskAt(image, 1, 0), 0);
}

//------------------------------------------------------------------------------
// Bad files: false, a message saying what is wrong, no crash, no exception

void ExpectRefused(const Bytes& bytes, const std::string& mustMention,
  const TargetImageOptions& options = TargetImageOptions())
{
  TargetImage image;
  image.Width = -7; // must stay untouched on failure
  std::string error;
  EXPECT_FALSE(Decode(bytes, image, error, options));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find(mustMention), std::string::npos) << "message: " << error;
  EXPECT_EQ(image.Width, -7);
}

TEST(TargetImageDecoderBadInput, ZeroBytes)
{
  ExpectRefused({}, "empty");
  const std::string path = TempPath("empty.png");
  WriteFile(path, {});
  TargetImage image;
  std::string error;
  EXPECT_FALSE(DecodeTargetImage(path, TargetImageOptions(), image, error));
  EXPECT_NE(error.find("empty (0 bytes)"), std::string::npos) << error;
  EXPECT_NE(error.find(path), std::string::npos) << error;
}

TEST(TargetImageDecoderBadInput, NullPointer)
{
  TargetImage image;
  std::string error;
  EXPECT_FALSE(DecodeTargetImageBuffer(nullptr, 0, TargetImageOptions(), image, error));
  EXPECT_FALSE(DecodeTargetImageBuffer(nullptr, 10, TargetImageOptions(), image, error));
}

TEST(TargetImageDecoderBadInput, TruncatedPng)
{
  const Bytes png = Encode(".png", TopLeftBlock());
  ExpectRefused(Bytes(png.begin(), png.begin() + static_cast<std::ptrdiff_t>(png.size() / 2)),
    "truncated");
  ExpectRefused(Bytes(png.begin(), png.begin() + 20), "truncated"); // inside IHDR
  ExpectRefused(Bytes(png.begin(), png.begin() + 8), "truncated");  // signature only
}

TEST(TargetImageDecoderBadInput, TruncatedJpeg)
{
  cv::Mat img(64, 64, CV_8UC1, cv::Scalar(255));
  cv::circle(img, cv::Point(32, 32), 20, cv::Scalar(0), -1);
  const Bytes jpg = Encode(".jpg", img);
  ExpectRefused(Bytes(jpg.begin(), jpg.begin() + static_cast<std::ptrdiff_t>(jpg.size() * 2 / 3)),
    "truncated");
  ExpectRefused(Bytes(jpg.begin(), jpg.begin() + 30), "truncated");
}

TEST(TargetImageDecoderBadInput, TruncatedOtherFormats)
{
  for (const char* ext : { ".bmp", ".tiff", ".pgm" })
  {
    const Bytes full = Encode(ext, TopLeftBlock());
    std::vector<std::size_t> cuts = { 4, 12, full.size() / 2 };
    if (std::string(ext) != ".tiff")
    {
      // The last byte of these is pixel data. (OpenCV's TIFF ends with
      // directory fields libtiff can do without.)
      cuts.push_back(full.size() - 1);
    }
    for (std::size_t cut : cuts)
    {
      TargetImage image;
      std::string error;
      EXPECT_FALSE(Decode(Bytes(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(cut)), image,
        error))
        << ext << " cut at " << cut;
      EXPECT_FALSE(error.empty());
    }
  }
}

TEST(TargetImageDecoderBadInput, GarbageBytes)
{
  std::mt19937 rng(1234);
  Bytes garbage(4096);
  for (auto& b : garbage)
  {
    b = static_cast<std::uint8_t>(rng() & 0xFF);
  }
  garbage[0] = 0x13; // not a magic byte
  ExpectRefused(garbage, "not an image in a supported format");
  ExpectRefused(FromString("hello"), "too short");
  const std::string path = TempPath("garbage.png");
  WriteFile(path, garbage);
  TargetImage image;
  std::string error;
  EXPECT_FALSE(DecodeTargetImage(path, TargetImageOptions(), image, error));
  EXPECT_NE(error.find("convert"), std::string::npos) << error;
}

TEST(TargetImageDecoderBadInput, UnsupportedFormats)
{
  ExpectRefused(FromString(std::string("GIF89a\x01\x00\x01\x00\x80\x00\x00", 13)), "GIF");
  ExpectRefused(FromString(std::string("RIFF\x10\x00\x00\x00WEBPVP8 ", 16)), "WebP");
  ExpectRefused(FromString("P7\nWIDTH 1\nHEIGHT 1\nDEPTH 1\nMAXVAL 255\nENDHDR\n\x00"), "PAM");
  ExpectRefused(FromString("<svg xmlns=\"http://www.w3.org/2000/svg\"/>"), "SVG");
  ExpectRefused(FromString("GIF89a\x01\x00\x01\x00\x80\x00\x00"), "not supported");
}

TEST(TargetImageDecoderBadInput, HugeHeadersRefusedBeforeDecoding)
{
  // Headers claiming 40000 x 40000 (1.6 Gpixel) with no pixel data at all.
  Bytes png = HandMadePng(40000, 40000, 8, 0, {});
  Bytes jpg = { 0xFF, 0xD8, 0xFF, 0xC0, 0x00, 0x0B, 0x08 };
  Append16BE(jpg, 40000);
  Append16BE(jpg, 40000);
  jpg.insert(jpg.end(), { 0x01, 0x01, 0x11, 0x00, 0xFF, 0xD9 });
  Bytes bmp = { 'B', 'M', 0, 0, 0, 0, 0, 0, 0, 0, 54, 0, 0, 0, 40, 0, 0, 0 };
  const std::uint32_t dims[2] = { 40000, 40000 };
  for (std::uint32_t d : dims)
  {
    for (int s = 0; s < 32; s += 8)
      bmp.push_back(static_cast<std::uint8_t>(d >> s));
  }
  bmp.resize(54, 0);
  bmp[26] = 1;  // planes
  bmp[28] = 24; // bits per pixel
  const Bytes tiff = HandMadeTiff(true, 40000, 40000, 1, 8, 1, { 0, 0 });
  const Bytes pgm = FromString("P5\n40000 40000\n255\n\x00");
  const auto start = std::chrono::steady_clock::now();
  for (const Bytes* b : std::vector<const Bytes*>{ &png, &jpg, &bmp, &tiff, &pgm })
  {
    ExpectRefused(*b, "refused before decoding");
    ExpectRefused(*b, "40000 x 40000");
  }
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 1.0) << "refusal must not decode or allocate";

  // The same through the file API.
  const std::string path = TempPath("huge.png");
  WriteFile(path, png);
  TargetImage image;
  std::string error;
  EXPECT_FALSE(DecodeTargetImage(path, TargetImageOptions(), image, error));
  EXPECT_NE(error.find("MaximumPixels"), std::string::npos) << error;
}

TEST(TargetImageDecoderBadInput, AbsurdDimensions)
{
  ExpectRefused(HandMadePng(0xFFFFFFFFu, 1, 8, 0, {}), "far beyond");
  ExpectRefused(HandMadePng(0, 5, 8, 0, {}), "at least one pixel");
  ExpectRefused(FromString("P5\n99999999999999 1\n255\n"), "too many digits");
  ExpectRefused(FromString("P5\n1 1\n70000\n\x00"), "maximum value");
}

TEST(TargetImageDecoderBadInput, OwnPixelCapIsWhatCounts)
{
  TargetImageOptions options;
  options.MaxPixels = 47; // the 8 x 6 block has 48 pixels
  ExpectRefused(Encode(".png", TopLeftBlock()), "more than the limit of 47", options);
  options.MaxPixels = 48;
  TargetImage image;
  std::string error;
  EXPECT_TRUE(Decode(Encode(".png", TopLeftBlock()), image, error, options)) << error;
}

TEST(TargetImageDecoderBadInput, MissingFileAndDirectory)
{
  TargetImage image;
  std::string error;
  EXPECT_FALSE(DecodeTargetImage(TempPath("does_not_exist.png"), TargetImageOptions(), image, error));
  EXPECT_NE(error.find("does not exist"), std::string::npos) << error;
  EXPECT_FALSE(DecodeTargetImage(BUBBLEFLOW_TEST_TEMP_DIR, TargetImageOptions(), image, error));
  EXPECT_NE(error.find("not a regular file"), std::string::npos) << error;
  EXPECT_FALSE(DecodeTargetImage("", TargetImageOptions(), image, error));
  EXPECT_NE(error.find("FileName"), std::string::npos) << error;
}

TEST(TargetImageDecoderBadInput, CorruptHeaders)
{
  Bytes png = Encode(".png", TopLeftBlock());
  png[12] = 'X'; // first chunk no longer IHDR
  ExpectRefused(png, "IHDR");
  ExpectRefused(FromString("\xFF\xD8\xFF\xD9"), "JPEG");
  ExpectRefused(FromString(std::string("II*\0\xff\xff\xff\x7f", 8)), "TIFF");
  ExpectRefused(FromString("P5 abc"), "expected a number");
}

TEST(TargetImageDecoder, HeaderOnly)
{
  bubbleflow::TargetImageHeader header;
  std::string error;
  const Bytes jpg = Encode(".jpg", cv::Mat(7, 13, CV_8UC3, cv::Scalar(1, 2, 3)));
  ASSERT_TRUE(bubbleflow::ReadTargetImageHeaderBuffer(
    jpg.data(), jpg.size(), TargetImageOptions(), header, error))
    << error;
  EXPECT_EQ(header.Format, bubbleflow::TargetImageFormat::Jpeg);
  EXPECT_EQ(header.Width, 13);
  EXPECT_EQ(header.Height, 7);
  // BigTIFF: header (16), IFD with 2 entries of 20 bytes.
  Bytes big = { 'I', 'I', 0x2B, 0, 8, 0, 0, 0, 16, 0, 0, 0, 0, 0, 0, 0, 2, 0, 0, 0, 0, 0, 0, 0 };
  const Bytes e1 = { 0x00, 0x01, 4, 0, 1, 0, 0, 0, 0, 0, 0, 0, 123, 0, 0, 0, 0, 0, 0, 0 };
  const Bytes e2 = { 0x01, 0x01, 16, 0, 1, 0, 0, 0, 0, 0, 0, 0, 45, 0, 0, 0, 0, 0, 0, 0 };
  big.insert(big.end(), e1.begin(), e1.end());
  big.insert(big.end(), e2.begin(), e2.end());
  ASSERT_TRUE(bubbleflow::ReadTargetImageHeaderBuffer(
    big.data(), big.size(), TargetImageOptions(), header, error))
    << error;
  EXPECT_EQ(header.Width, 123);
  EXPECT_EQ(header.Height, 45);
}

TEST(TargetImageDecoderBadInput, RandomMutationsNeverCrash)
{
  // A small in-test fuzz: flipped bytes and cuts of valid files of every format.
  std::vector<Bytes> seeds = { Encode(".png", TopLeftBlock()), Encode(".jpg", TopLeftBlock()),
    Encode(".bmp", TopLeftBlock()), Encode(".tiff", TopLeftBlock()), Encode(".pgm", TopLeftBlock()),
    HandMadePng(3, 1, 8, 3, { { 0, 1, 2 } },
      { { "PLTE", { 0, 0, 0, 255, 255, 255, 0, 0, 0 } }, { "tRNS", { 255, 255, 0 } } }) };
  std::mt19937 rng(42);
  TargetImageOptions options;
  options.MaxPixels = 1u << 20;
  int decoded = 0;
  for (const Bytes& seed : seeds)
  {
    for (int iteration = 0; iteration < 150; ++iteration)
    {
      Bytes b = seed;
      const int flips = 1 + static_cast<int>(rng() % 4);
      for (int f = 0; f < flips; ++f)
      {
        b[rng() % b.size()] = static_cast<std::uint8_t>(rng());
      }
      if (rng() % 3 == 0)
      {
        b.resize(rng() % b.size());
      }
      TargetImage image;
      std::string error;
      bool ok = false;
      EXPECT_NO_THROW(ok = Decode(b, image, error, options));
      if (ok)
      {
        ++decoded;
        EXPECT_EQ(image.Mask.size(), std::size_t(image.Width) * std::size_t(image.Height));
      }
      else
      {
        EXPECT_FALSE(error.empty());
      }
    }
  }
  RecordProperty("decoded_mutants", decoded);
}

} // namespace
