#include "DriverField.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <new>
#include <sstream>

namespace bubbleflow
{

struct DriverFieldScratch
{
  cv::Mat Inside, Outside, Band, Dilated, Eroded, Padded, Distance, DistanceIn, DistanceOut;
};

namespace
{

// Band membership is compared with this slack (pixels) so that the distance
// transform path and the morphology path agree on pixels exactly at the radius.
constexpr double kBandTolerancePixels = 1e-4;

bool IsPositiveFinite(double v)
{
  return std::isfinite(v) && v > 0.0;
}

std::string Describe(const char* what, double value)
{
  std::ostringstream os;
  os << what << " must be a positive, finite length in world units (got " << value << ")";
  return os.str();
}

// Wraps a float vector of grid size as a cv::Mat header (no copy).
cv::Mat WrapFloat(std::vector<float>& values, const Grid2D& grid)
{
  values.resize(grid.Size());
  return cv::Mat(grid.ny, grid.nx, CV_32F, values.data());
}

// Band and signed distance from two exact Euclidean distance transforms.
void BandFromDistances(const Grid2D& grid, const cv::Mat& inside, bool allInside,
  double bandRadiusPixels, DriverFieldScratch& s, cv::Mat& band, float* signedDistance)
{
  cv::Mat distIn;  // inside pixels: distance to the nearest outside pixel centre
  cv::Mat distOut; // outside pixels: distance to the nearest inside pixel centre
  if (allInside)
  {
    // No outside pixel: the ring just beyond the image counts as outside.
    cv::copyMakeBorder(inside, s.Padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::distanceTransform(s.Padded, s.Distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    distIn = s.Distance(cv::Rect(1, 1, grid.nx, grid.ny));
  }
  else
  {
    cv::distanceTransform(inside, s.DistanceIn, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    cv::compare(inside, 0, s.Outside, cv::CMP_EQ);
    cv::distanceTransform(s.Outside, s.DistanceOut, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    distIn = s.DistanceIn;
    distOut = s.DistanceOut;
  }

  band.create(grid.ny, grid.nx, CV_8U);
  const float limit = static_cast<float>(bandRadiusPixels - 0.5 + kBandTolerancePixels);
  const float h = static_cast<float>(grid.spacing[0]);
  for (int j = 0; j < grid.ny; ++j)
  {
    const std::uint8_t* m = inside.ptr<std::uint8_t>(j);
    const float* dIn = distIn.ptr<float>(j);
    const float* dOut = allInside ? nullptr : distOut.ptr<float>(j);
    std::uint8_t* b = band.ptr<std::uint8_t>(j);
    float* sd = signedDistance ? signedDistance + static_cast<std::size_t>(j) * grid.nx : nullptr;
    for (int i = 0; i < grid.nx; ++i)
    {
      const float d = m[i] ? 0.5f - dIn[i] : dOut[i] - 0.5f;
      b[i] = std::abs(d) <= limit ? 1 : 0;
      if (sd)
      {
        sd[i] = d * h;
      }
    }
  }
}

// Same band as BandFromDistances, from dilate/erode with the disk of the band
// radius: an outside pixel is in the band iff an inside pixel centre lies
// within the radius (dilation), an inside pixel iff an outside one does
// (erosion). Cost grows with the disk area, so only used for small radii.
void BandFromMorphology(const cv::Mat& inside, bool allInside, double bandRadiusPixels,
  DriverFieldScratch& s, cv::Mat& band)
{
  const double radius = bandRadiusPixels + kBandTolerancePixels;
  const int k = static_cast<int>(std::floor(radius));
  cv::Mat disk(2 * k + 1, 2 * k + 1, CV_8U, cv::Scalar(0));
  for (int y = -k; y <= k; ++y)
  {
    for (int x = -k; x <= k; ++x)
    {
      if (x * x + y * y <= radius * radius)
      {
        disk.at<std::uint8_t>(y + k, x + k) = 1;
      }
    }
  }
  cv::Mat& dilated = s.Dilated;
  cv::Mat& eroded = s.Eroded;
  // Default border values make out-of-image pixels neutral (they do not exist),
  // except for an all-inside mask whose surrounding ring counts as outside.
  cv::dilate(inside, dilated, disk, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT,
    cv::morphologyDefaultBorderValue());
  cv::erode(inside, eroded, disk, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT,
    allInside ? cv::Scalar(0) : cv::morphologyDefaultBorderValue());
  cv::subtract(dilated, eroded, band);
}

// A blur wider than the image gives a flat field: refused.
bool CheckSigmaFitsImage(
  const char* name, double sigma, double sigmaPixels, int largest, std::string& error)
{
  if (!std::isfinite(sigmaPixels) || sigmaPixels > largest)
  {
    std::ostringstream os;
    os << name << " " << sigma << " (" << sigmaPixels << " pixels) is larger than the image ("
       << largest << " pixels): the field would be flat; use a smaller " << name;
    error = os.str();
    return false;
  }
  return true;
}

// The 0/1 band blurred with sigmaPixels, normalised to a maximum of 1, and its
// Sobel gradient per world unit (conventions in DriverField.h).
bool BlurBand(const cv::Mat& band, const Grid2D& grid, double sigmaPixels,
  std::vector<float>& fieldValues, std::vector<float>& gradientX, std::vector<float>& gradientY,
  std::string& error)
{
  cv::Mat field = WrapFloat(fieldValues, grid);
  if (sigmaPixels < kMinimumBlurSigmaPixels)
  {
    band.convertTo(field, CV_32F);
  }
  else
  {
    // The slack keeps the support unchanged when sigma / spacing rounds just
    // above an integer third (scale invariance: (3 * 0.1) / 0.1 is 3.0000000000000004).
    const int kernelSize = 2 * static_cast<int>(std::ceil(3.0 * sigmaPixels - 1e-9)) + 1;
    const cv::Mat kernel = cv::getGaussianKernel(kernelSize, sigmaPixels, CV_32F);
    // 8-bit band in, float out: no separate conversion pass.
    cv::sepFilter2D(band, field, CV_32F, kernel, kernel, cv::Point(-1, -1), 0.0,
      cv::BORDER_REPLICATE);
  }
  double maximum = 0.0;
  cv::minMaxIdx(field, nullptr, &maximum);
  if (!(maximum > 0.0))
  {
    error = "the driver field is zero everywhere (internal error: empty band)";
    return false;
  }
  field *= 1.0 / maximum;

  // Sobel ksize 3 is 8x the per-pixel derivative; 1/(8h) gives per world unit.
  const double gradientScale = 1.0 / (8.0 * grid.spacing[0]);
  cv::Mat gx = WrapFloat(gradientX, grid);
  cv::Mat gy = WrapFloat(gradientY, grid);
  cv::Sobel(field, gx, CV_32F, 1, 0, 3, gradientScale, 0.0, cv::BORDER_REPLICATE);
  cv::Sobel(field, gy, CV_32F, 0, 1, 3, gradientScale, 0.0, cv::BORDER_REPLICATE);
  return true;
}

bool Compute(const Grid2D& grid, const std::uint8_t* mask, const DriverFieldParameters& params,
  DriverFieldResult& result, std::string& error)
{
  if (grid.nx <= 0 || grid.ny <= 0)
  {
    std::ostringstream os;
    os << "the target image is empty (" << grid.nx << " x " << grid.ny << " pixels)";
    error = os.str();
    return false;
  }
  if (!mask)
  {
    error = "no target mask values were given";
    return false;
  }
  if (!IsPositiveFinite(grid.spacing[0]) || !IsPositiveFinite(grid.spacing[1]))
  {
    std::ostringstream os;
    os << "the image spacing must be positive and finite (got " << grid.spacing[0] << " x "
       << grid.spacing[1] << ")";
    error = os.str();
    return false;
  }
  if (std::abs(grid.spacing[0] - grid.spacing[1]) >
    kSquarePixelTolerance * std::max(grid.spacing[0], grid.spacing[1]))
  {
    std::ostringstream os;
    os << "non-square pixels (spacing " << grid.spacing[0] << " x " << grid.spacing[1]
       << ") are not supported; resample the target image to square pixels";
    error = os.str();
    return false;
  }
  if (!IsPositiveFinite(params.BandWidth))
  {
    error = Describe("BandWidth", params.BandWidth);
    return false;
  }
  if (!IsPositiveFinite(params.BlurSigma))
  {
    error = Describe("BlurSigma", params.BlurSigma);
    return false;
  }
  if (!std::isfinite(params.CoarseBlurSigma) || params.CoarseBlurSigma < 0.0)
  {
    std::ostringstream os;
    os << "CoarseBlurSigma must be a finite length >= 0 in world units (0 turns the coarse "
          "field off; got "
       << params.CoarseBlurSigma << ")";
    error = os.str();
    return false;
  }
  const double h = grid.spacing[0];
  const int largest = std::max(grid.nx, grid.ny);
  const double sigmaPixels = params.BlurSigma / h;
  if (!CheckSigmaFitsImage("BlurSigma", params.BlurSigma, sigmaPixels, largest, error))
  {
    return false;
  }
  const bool coarse = params.CoarseBlurSigma > 0.0;
  const double coarseSigmaPixels = params.CoarseBlurSigma / h;
  if (coarse &&
    !CheckSigmaFitsImage("CoarseBlurSigma", params.CoarseBlurSigma, coarseSigmaPixels, largest, error))
  {
    return false;
  }
  const double halfWidthPixels = 0.5 * params.BandWidth / h;
  // Band radius measured from pixel centres: outline offset (0.5) plus half width,
  // at least one pixel so the pixels touching the outline always belong to it.
  const double bandRadiusPixels =
    std::min(std::max(halfWidthPixels, 0.5), 4.0 * largest) + 0.5;

  if (!result.Scratch)
  {
    result.Scratch = std::make_shared<DriverFieldScratch>();
  }
  DriverFieldScratch& scratch = *result.Scratch;

  // 0/1 inside mask, and the inside count.
  cv::Mat& inside = scratch.Inside;
  inside.create(grid.ny, grid.nx, CV_8U);
  std::size_t count = 0;
  {
    std::uint8_t* dst = inside.ptr<std::uint8_t>();
    const std::size_t n = grid.Size();
    for (std::size_t p = 0; p < n; ++p)
    {
      const std::uint8_t v = mask[p] != 0 ? 1 : 0;
      dst[p] = v;
      count += v;
    }
  }
  if (count == 0)
  {
    error = "the target mask has no inside pixels; check Threshold/InvertMask";
    return false;
  }
  const bool allInside = count == grid.Size();

  cv::Mat& band = scratch.Band;
  if (params.ComputeSignedDistance)
  {
    cv::Mat sd = WrapFloat(result.SignedDistance, grid);
    BandFromDistances(grid, inside, allInside, bandRadiusPixels, scratch, band, sd.ptr<float>());
  }
  else
  {
    result.SignedDistance.clear();
    if (bandRadiusPixels <= kMaximumMorphologyRadiusPixels)
    {
      BandFromMorphology(inside, allInside, bandRadiusPixels, scratch, band);
    }
    else
    {
      BandFromDistances(grid, inside, allInside, bandRadiusPixels, scratch, band, nullptr);
    }
  }

  if (!BlurBand(band, grid, sigmaPixels, result.Field, result.GradientX, result.GradientY, error))
  {
    return false;
  }
  if (coarse)
  {
    if (!BlurBand(band, grid, coarseSigmaPixels, result.FieldCoarse, result.GradientCoarseX,
          result.GradientCoarseY, error))
    {
      return false;
    }
  }
  else
  {
    result.FieldCoarse.clear();
    result.GradientCoarseX.clear();
    result.GradientCoarseY.clear();
  }

  result.InsideCount = count;
  result.TargetArea = static_cast<double>(count) * grid.PixelArea();
  return true;
}

} // namespace

bool ComputeDriverField(const Grid2D& grid, const std::uint8_t* mask,
  const DriverFieldParameters& params, DriverFieldResult& result, std::string& error)
{
  try
  {
    return Compute(grid, mask, params, result, error);
  }
  catch (const cv::Exception& e)
  {
    error = std::string("OpenCV failed while computing the driver field: ") + e.what();
  }
  catch (const std::bad_alloc&)
  {
    std::ostringstream os;
    os << "out of memory computing the driver field of a " << grid.nx << " x " << grid.ny
       << " image";
    error = os.str();
  }
  catch (const std::exception& e)
  {
    error = std::string("the driver field failed: ") + e.what();
  }
  return false;
}

} // namespace bubbleflow
