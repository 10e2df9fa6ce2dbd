// SPDX-License-Identifier: BSD-3-Clause
#include "vtkOpenCVImageBridge.h"

#include "vtkArrayDispatch.h"
#include "vtkDataArray.h"
#include "vtkDataArrayRange.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnsignedShortArray.h"

#include <cmath>
#include <cstdint>
#include <sstream>

namespace
{

bool CheckShape(vtkDataArray* array, int nx, int ny, std::string& error)
{
  if (!array)
  {
    error = "no array";
    return false;
  }
  if (nx <= 0 || ny <= 0)
  {
    error = "the image is empty";
    return false;
  }
  const vtkIdType expected = static_cast<vtkIdType>(nx) * ny;
  if (array->GetNumberOfTuples() != expected)
  {
    std::ostringstream os;
    os << "the array '" << (array->GetName() ? array->GetName() : "") << "' has "
       << array->GetNumberOfTuples() << " tuples, expected " << expected << " (" << nx << " x "
       << ny << " pixels)";
    error = os.str();
    return false;
  }
  return true;
}

struct MaskWorker
{
  template <typename ArrayT>
  void operator()(ArrayT* array, double threshold, bool invert, std::uint8_t* out)
  {
    const auto values = vtk::DataArrayValueRange<1>(array);
    std::size_t p = 0;
    for (const auto v : values)
    {
      // Both comparisons are false for NaN: NaN counts as outside.
      const double x = static_cast<double>(v);
      out[p++] = (invert ? x <= threshold : x > threshold) ? 1 : 0;
    }
  }
};

struct FloatWorker
{
  template <typename ArrayT>
  void operator()(ArrayT* array, float* out)
  {
    std::size_t p = 0;
    for (const auto v : vtk::DataArrayValueRange(array))
    {
      out[p++] = static_cast<float>(v);
    }
  }
};

template <typename VtkArrayT, typename T>
vtkSmartPointer<vtkDataArray> CopyMat(const cv::Mat& mat, const char* name)
{
  auto array = vtkSmartPointer<VtkArrayT>::New();
  array->SetName(name);
  const int channels = mat.channels();
  array->SetNumberOfComponents(channels);
  array->SetNumberOfTuples(static_cast<vtkIdType>(mat.rows) * mat.cols);
  T* dst = array->GetPointer(0);
  const std::size_t rowValues = static_cast<std::size_t>(mat.cols) * channels;
  for (int r = 0; r < mat.rows; ++r)
  {
    const T* src = mat.ptr<T>(r);
    std::copy(src, src + rowValues, dst + r * rowValues);
  }
  return array;
}

} // namespace

bool vtkOpenCVImageBridge::ArrayToMask(
  vtkDataArray* array, int nx, int ny, double threshold, cv::Mat& mask, std::string& error, bool invert)
{
  if (!CheckShape(array, nx, ny, error))
  {
    return false;
  }
  if (array->GetNumberOfComponents() != 1)
  {
    std::ostringstream os;
    os << "the mask array '" << (array->GetName() ? array->GetName() : "") << "' has "
       << array->GetNumberOfComponents() << " components; choose a one-component array";
    error = os.str();
    return false;
  }
  mask.create(ny, nx, CV_8UC1);
  MaskWorker worker;
  if (!vtkArrayDispatch::Dispatch::Execute(array, worker, threshold, invert, mask.ptr<std::uint8_t>()))
  {
    worker(array, threshold, invert, mask.ptr<std::uint8_t>()); // generic vtkDataArray path
  }
  return true;
}

bool vtkOpenCVImageBridge::ArrayToMaskView(vtkDataArray* array, int nx, int ny, double threshold,
  bool invert, cv::Mat& storage, cv::Mat& mask, bool& binary, std::string& error)
{
  auto* bytes = vtkUnsignedCharArray::FastDownCast(array);
  if (bytes && !invert && threshold >= 0.0 && threshold < 1.0 &&
    bytes->GetNumberOfComponents() == 1 && CheckShape(array, nx, ny, error))
  {
    // Unsigned char > threshold in [0, 1) is exactly != 0: the core reads it as is.
    mask = cv::Mat(ny, nx, CV_8UC1, bytes->GetPointer(0));
    binary = false;
    return true;
  }
  if (!ArrayToMask(array, nx, ny, threshold, storage, error, invert))
  {
    return false;
  }
  mask = storage;
  binary = true;
  return true;
}

bool vtkOpenCVImageBridge::ArrayToMat(
  vtkDataArray* array, int nx, int ny, cv::Mat& mat, std::string& error)
{
  if (!CheckShape(array, nx, ny, error))
  {
    return false;
  }
  const int components = array->GetNumberOfComponents();
  if (components < 1 || components > 4)
  {
    std::ostringstream os;
    os << "the array '" << (array->GetName() ? array->GetName() : "") << "' has " << components
       << " components; 1 to 4 are supported";
    error = os.str();
    return false;
  }
  mat.create(ny, nx, CV_32FC(components));
  FloatWorker worker;
  if (!vtkArrayDispatch::Dispatch::Execute(array, worker, mat.ptr<float>()))
  {
    worker(array, mat.ptr<float>());
  }
  return true;
}

vtkSmartPointer<vtkDataArray> vtkOpenCVImageBridge::MatToArray(const cv::Mat& mat, const char* name)
{
  if (mat.empty() || mat.dims != 2 || mat.channels() > 4)
  {
    return nullptr;
  }
  switch (mat.depth())
  {
    case CV_8U:
      return CopyMat<vtkUnsignedCharArray, unsigned char>(mat, name);
    case CV_16U:
      return CopyMat<vtkUnsignedShortArray, unsigned short>(mat, name);
    case CV_32F:
      return CopyMat<vtkFloatArray, float>(mat, name);
    case CV_64F:
      return CopyMat<vtkDoubleArray, double>(mat, name);
    default:
      return nullptr;
  }
}

vtkSmartPointer<vtkFloatArray> vtkOpenCVImageBridge::MatsToVectorArray(
  const cv::Mat& x, const cv::Mat& y, const char* name)
{
  if (x.type() != CV_32FC1 || y.type() != CV_32FC1 || x.size() != y.size() || x.empty())
  {
    return nullptr;
  }
  auto array = vtkSmartPointer<vtkFloatArray>::New();
  array->SetName(name);
  array->SetNumberOfComponents(3);
  array->SetNumberOfTuples(static_cast<vtkIdType>(x.rows) * x.cols);
  float* dst = array->GetPointer(0);
  for (int r = 0; r < x.rows; ++r)
  {
    const float* px = x.ptr<float>(r);
    const float* py = y.ptr<float>(r);
    for (int c = 0; c < x.cols; ++c)
    {
      *dst++ = px[c];
      *dst++ = py[c];
      *dst++ = 0.0f;
    }
  }
  return array;
}
