// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkOpenCVImageBridge
 * @brief   The one place that converts between cv::Mat and vtkImageData point arrays.
 *
 * Static helpers only. A point array of a vtkImageData with dimensions
 * nx x ny (one slice) holds tuple j * nx + i for pixel (i, j), row j = 0 at
 * the lowest y. A cv::Mat made here has rows() = ny, cols() = nx and its row
 * r is vtkImageData row j = r: the same order as the core's Grid2D, so there
 * is NO vertical flip in this class. (A picture decoded by cv::imread has row
 * 0 at the top; flipping it to y-up is the reader's job, done once there.)
 *
 * The header exposes OpenCV types, so the class is a PRIVATE_CLASS of
 * BubbleFlow::Filters: the ClientServer/Python wrappers never see it.
 */
#ifndef vtkOpenCVImageBridge_h
#define vtkOpenCVImageBridge_h

#include "BubbleFlowFiltersModule.h"
#include "vtkSmartPointer.h"

#include <opencv2/core.hpp>

#include <string>

class vtkDataArray;
class vtkFloatArray;

class BUBBLEFLOWFILTERS_EXPORT vtkOpenCVImageBridge
{
public:
  /**
   * Binary mask from a one-component numeric point array of nx * ny tuples:
   * `mask` becomes CV_8UC1 (continuous), 1 where the value is > threshold
   * (with `invert`: <= threshold), 0 elsewhere (NaN is 0 either way).
   * Returns false with `error` set on a wrong size or component count.
   */
  static bool ArrayToMask(vtkDataArray* array, int nx, int ny, double threshold, cv::Mat& mask,
    std::string& error, bool invert = false);

  /**
   * The same mask as ArrayToMask, as bytes that are nonzero inside (not
   * necessarily 0/1), read in place when the array already is such a mask:
   * a one-component vtkUnsignedCharArray with `invert` off and 0 <= threshold
   * < 1 (value > threshold is then value != 0). `mask` is then a CV_8UC1
   * header over the array's own values (valid while the array is unchanged)
   * and `binary` is false; otherwise ArrayToMask thresholds into `storage`
   * (reused when it has the size), `mask` shares it and `binary` is true
   * (0/1). Returns false with `error` set as ArrayToMask does.
   */
  static bool ArrayToMaskView(vtkDataArray* array, int nx, int ny, double threshold, bool invert,
    cv::Mat& storage, cv::Mat& mask, bool& binary, std::string& error);

  /**
   * Copy of a numeric point array of nx * ny tuples as a CV_32FC(n) cv::Mat
   * (n = number of components, 1 to 4). Returns false with `error` set otherwise.
   */
  static bool ArrayToMat(vtkDataArray* array, int nx, int ny, cv::Mat& mat, std::string& error);

  /**
   * New point array named `name` holding `mat` (CV_8U, CV_16U, CV_32F or
   * CV_64F, 1 to 4 channels) as unsigned char, unsigned short, float or
   * double tuples. Returns nullptr for other depths.
   */
  static vtkSmartPointer<vtkDataArray> MatToArray(const cv::Mat& mat, const char* name);

  /**
   * New 3-component float array named `name` with tuples (x, y, 0) from two
   * CV_32FC1 mats of the same size (a 2D vector field in a z = 0 image).
   * Returns nullptr on a size or type mismatch.
   */
  static vtkSmartPointer<vtkFloatArray> MatsToVectorArray(
    const cv::Mat& x, const cv::Mat& y, const char* name);
};

#endif
