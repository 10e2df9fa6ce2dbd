/**
 * @file DriverFieldPasses.h
 * @brief The 2D driver field's private passes, shared by DriverField.cxx (the
 * computation: checks, blur, gradient) and DriverFieldDistance.cxx (the exact
 * signed distance and the band): the scratch images kept between runs and the
 * two ways to the band. Not part of the core's interface; use DriverField.h.
 */
#ifndef bubbleflow_DriverFieldPasses_h
#define bubbleflow_DriverFieldPasses_h

#include "DriverField.h"

#include <opencv2/core.hpp>

#include <vector>

namespace bubbleflow
{

/// Rectangles of the sparse blur: computed (Spans) and zero (Gaps).
struct BandCover
{
  std::vector<cv::Rect> Spans, Gaps;
};

struct DriverFieldScratch
{
  BandCover Cover;
  cv::Mat Inside, Band, Dilated, Eroded, Padded, PaddedBand, PaddedDistance;
  cv::Mat Columns; ///< rows to the nearest pixel of the other class, same column (CV_16U or CV_32S)
};

namespace field_detail
{
/// Band and signed distance from the exact distance transform (conventions
/// in DriverField.h); signedDistance may be null (band only).
void BandFromDistances(const Grid2D& grid, const cv::Mat& inside, bool allInside,
  double bandRadiusPixels, DriverFieldScratch& s, cv::Mat& band, float* signedDistance);
/// The same band from dilate/erode with the band's disk (small radii).
void BandFromMorphology(const cv::Mat& inside, bool allInside, double bandRadiusPixels,
  DriverFieldScratch& s, cv::Mat& band);
} // namespace field_detail
} // namespace bubbleflow

#endif
