// Helpers shared by the Testing/Cxx pipeline tests.
#ifndef BubbleFlowPipelineTestUtilities_h
#define BubbleFlowPipelineTestUtilities_h

#include "vtkAlgorithm.h"
#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkXMLPolyDataReader.h"
#include "vtkXMLPolyDataWriter.h"

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace bubbleflow_test
{
/// Errors and warnings one algorithm reports (its executive's echo of a
/// failed request is silenced, so the log shows the algorithm's own words).
struct MessageCatcher
{
  std::vector<std::string> Errors, Warnings;
  vtkNew<vtkCallbackCommand> ErrorCb, WarningCb, Quiet;
  explicit MessageCatcher(vtkAlgorithm* alg)
  {
    this->ErrorCb->SetClientData(&this->Errors);
    this->ErrorCb->SetCallback(&MessageCatcher::Store);
    this->WarningCb->SetClientData(&this->Warnings);
    this->WarningCb->SetCallback(&MessageCatcher::Store);
    this->Algorithm = alg;
    this->Executive = alg->GetExecutive();
    this->Tags[0] = alg->AddObserver(vtkCommand::ErrorEvent, this->ErrorCb);
    this->Tags[1] = alg->AddObserver(vtkCommand::WarningEvent, this->WarningCb);
    this->Tags[2] = this->Executive->AddObserver(vtkCommand::ErrorEvent, this->Quiet);
  }
  /// Stops listening: an algorithm that outlives the catcher (one catcher
  /// per block on one filter) must not write into a destroyed vector.
  ~MessageCatcher()
  {
    this->Algorithm->RemoveObserver(this->Tags[0]);
    this->Algorithm->RemoveObserver(this->Tags[1]);
    this->Executive->RemoveObserver(this->Tags[2]);
  }
  MessageCatcher(const MessageCatcher&) = delete;
  MessageCatcher& operator=(const MessageCatcher&) = delete;
  // Held, so a catcher declared before its algorithm still detaches safely.
  vtkSmartPointer<vtkAlgorithm> Algorithm;
  vtkSmartPointer<vtkExecutive> Executive;
  unsigned long Tags[3]{ 0, 0, 0 };
  static void Store(vtkObject*, unsigned long, void* client, void* call)
  {
    static_cast<std::vector<std::string>*>(client)->push_back(call ? static_cast<const char*>(call) : "");
  }
  bool ErrorContains(const std::string& s) const
  {
    for (const std::string& e : this->Errors)
    {
      if (e.find(s) != std::string::npos)
      {
        return true;
      }
    }
    return false;
  }
  /// Every error, for a failure message.
  std::string All() const
  {
    std::string s;
    for (const std::string& e : this->Errors)
    {
      s += e + " | ";
    }
    return s;
  }
};

/// `pd` through VTK's XML writer (binary: Debian's expat mis-reads appended
/// raw data) into BUBBLEFLOW_TEST_TEMP_DIR/<name>.vtp and back; <name> must
/// be unique to the test (tests run in parallel).
inline vtkSmartPointer<vtkPolyData> WriteAndRead(vtkPolyData* pd, const std::string& name)
{
  const std::string path = std::string(BUBBLEFLOW_TEST_TEMP_DIR) + "/" + name + ".vtp";
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(pd);
  writer->SetFileName(path.c_str());
  writer->SetDataModeToBinary();
  if (writer->Write() != 1)
  {
    return nullptr;
  }
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(reader->GetOutput());
  return out;
}

/// n x n image whose active scalars "TargetMask" (unsigned char) hold a disk
/// of radius r about pixel (cx, cy).
inline vtkSmartPointer<vtkImageData> DiskMask(int n, double cx, double cy, double r)
{
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(n, n, 1);
  vtkNew<vtkUnsignedCharArray> mask;
  mask->SetName("TargetMask");
  mask->SetNumberOfTuples(static_cast<vtkIdType>(n) * n);
  for (int j = 0; j < n; ++j)
  {
    for (int i = 0; i < n; ++i)
    {
      mask->SetValue(static_cast<vtkIdType>(j) * n + i, std::hypot(i - cx, j - cy) <= r ? 1 : 0);
    }
  }
  img->GetPointData()->SetScalars(mask);
  return img;
}

/// n x n target image as Target Image Reader makes one, of `inside(i, j)`
/// at pixel (i, j): TargetMask (unsigned char 0/1, the active scalars),
/// Intensity (float, 0 inside, 1 outside), field data TargetArea (pixels).
inline vtkSmartPointer<vtkImageData> TargetImage(
  int n, const std::function<bool(double, double)>& inside)
{
  auto img = vtkSmartPointer<vtkImageData>::New();
  img->SetDimensions(n, n, 1);
  vtkNew<vtkUnsignedCharArray> mask;
  mask->SetName("TargetMask");
  mask->SetNumberOfTuples(static_cast<vtkIdType>(n) * n);
  vtkNew<vtkFloatArray> intensity;
  intensity->SetName("Intensity");
  intensity->SetNumberOfTuples(static_cast<vtkIdType>(n) * n);
  double count = 0;
  for (int j = 0; j < n; ++j)
  {
    for (int i = 0; i < n; ++i)
    {
      const bool in = inside(i, j);
      mask->SetValue(static_cast<vtkIdType>(j) * n + i, in ? 1 : 0);
      intensity->SetValue(static_cast<vtkIdType>(j) * n + i, in ? 0.0f : 1.0f);
      count += in ? 1 : 0;
    }
  }
  img->GetPointData()->SetScalars(mask);
  img->GetPointData()->AddArray(intensity);
  vtkNew<vtkDoubleArray> area;
  area->SetName("TargetArea");
  area->InsertNextValue(count);
  img->GetFieldData()->AddArray(area);
  return img;
}
} // namespace bubbleflow_test

#endif
