// SPDX-FileCopyrightText: Copyright (c) BubbleFlow contributors
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTargetMeshReader.h"

#include "MeshFileCheck.h"

#include "vtkAlgorithm.h"
#include "vtkCallbackCommand.h"
#include "vtkCellArray.h"
#include "vtkCleanPolyData.h"
#include "vtkCommand.h"
#include "vtkExecutive.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkOBJReader.h"
#include "vtkObjectFactory.h"
#include "vtkPLYReader.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSTLReader.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTriangleFilter.h"

#include <algorithm>
#include <cstdint>
#include <exception>
#include <new>
#include <string>
#include <sys/stat.h>

vtkStandardNewMacro(vtkTargetMeshReader);

namespace
{
/// Collects the errors of an inner VTK reader (and silences its executive's
/// echo), so they are reported once, by this reader, with advice.
struct InnerMessages
{
  std::string Errors;
  vtkNew<vtkCallbackCommand> OnError;
  vtkNew<vtkCallbackCommand> Quiet;
  explicit InnerMessages(vtkAlgorithm* alg)
  {
    this->OnError->SetClientData(&this->Errors);
    this->OnError->SetCallback([](vtkObject*, unsigned long, void* client, void* call) {
      auto* text = static_cast<std::string*>(client);
      if (!text->empty())
      {
        *text += " ";
      }
      *text += call ? static_cast<const char*>(call) : "(no message)";
    });
    this->Algorithm = alg;
    this->Executive = alg->GetExecutive();
    this->Tags[0] = alg->AddObserver(vtkCommand::ErrorEvent, this->OnError);
    this->Tags[1] = alg->AddObserver(vtkCommand::WarningEvent, this->Quiet);
    this->Tags[2] = this->Executive->AddObserver(vtkCommand::ErrorEvent, this->Quiet);
  }
  ~InnerMessages()
  {
    this->Algorithm->RemoveObserver(this->Tags[0]);
    this->Algorithm->RemoveObserver(this->Tags[1]);
    this->Executive->RemoveObserver(this->Tags[2]);
  }
  InnerMessages(const InnerMessages&) = delete;
  InnerMessages& operator=(const InnerMessages&) = delete;
  vtkSmartPointer<vtkAlgorithm> Algorithm;
  vtkSmartPointer<vtkExecutive> Executive;
  unsigned long Tags[3]{ 0, 0, 0 };
};

/// Reads the checked file with VTK's reader for its format; nullptr and a
/// message on failure.
vtkSmartPointer<vtkPolyData> ReadWithVtk(
  bubbleflow::MeshFileFormat format, const char* fileName, std::string& error)
{
  vtkSmartPointer<vtkPolyDataAlgorithm> reader;
  switch (format)
  {
    case bubbleflow::MeshFileFormat::StlBinary:
    case bubbleflow::MeshFileFormat::StlAscii:
    {
      auto stl = vtkSmartPointer<vtkSTLReader>::New();
      stl->SetFileName(fileName);
      stl->MergingOn(); // as ParaView's STL reader
      stl->ScalarTagsOff();
      reader = stl;
      break;
    }
    case bubbleflow::MeshFileFormat::Obj:
    {
      auto obj = vtkSmartPointer<vtkOBJReader>::New();
      obj->SetFileName(fileName);
      reader = obj;
      break;
    }
    case bubbleflow::MeshFileFormat::PlyAscii:
    case bubbleflow::MeshFileFormat::PlyBinaryLittleEndian:
    case bubbleflow::MeshFileFormat::PlyBinaryBigEndian:
    {
      auto ply = vtkSmartPointer<vtkPLYReader>::New();
      ply->SetFileName(fileName);
      reader = ply;
      break;
    }
    case bubbleflow::MeshFileFormat::Unknown:
      error = "the format is not known";
      return nullptr;
  }
  InnerMessages messages(reader);
  const int ok = reader->GetExecutive()->Update();
  if (!ok || !messages.Errors.empty())
  {
    error = messages.Errors.empty() ? std::string("the reader failed without a message")
                                    : messages.Errors;
    return nullptr;
  }
  vtkSmartPointer<vtkPolyData> out = reader->GetOutput();
  return out;
}
} // namespace

//------------------------------------------------------------------------------
vtkTargetMeshReader::vtkTargetMeshReader()
{
  const bubbleflow::MeshFileCheckOptions defaults;
  this->MaximumTriangles = static_cast<vtkIdType>(
    std::min<std::uint64_t>(defaults.MaxTriangles, static_cast<std::uint64_t>(VTK_ID_MAX)));
  this->SetNumberOfInputPorts(0);
}

//------------------------------------------------------------------------------
vtkTargetMeshReader::~vtkTargetMeshReader()
{
  this->SetFileName(nullptr);
}

//------------------------------------------------------------------------------
void vtkTargetMeshReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "MaximumTriangles: " << this->MaximumTriangles << "\n";
  os << indent << "FileFormat: " << this->FileFormatName << "\n";
  os << indent << "FileCheckMessage: " << this->FileCheckMessage << "\n";
}

//------------------------------------------------------------------------------
int vtkTargetMeshReader::CanReadFile(const char* fileName)
{
  struct stat st;
  return fileName && ::stat(fileName, &st) == 0 && S_ISREG(st.st_mode) ? 1 : 0;
}

//------------------------------------------------------------------------------
int vtkTargetMeshReader::Fail(vtkPolyData* output, const std::string& message)
{
  this->FileCheckMessage = message;
  vtkErrorMacro(<< message);
  if (output)
  {
    output->Initialize();
  }
  return 0;
}

//------------------------------------------------------------------------------
int vtkTargetMeshReader::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  // Piece 0 is the whole mesh, other pieces are empty (see RequestData).
  outputVector->GetInformationObject(0)->Set(vtkAlgorithm::CAN_HANDLE_PIECE_REQUEST(), 1);
  return 1;
}

//------------------------------------------------------------------------------
int vtkTargetMeshReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkPolyData* output = vtkPolyData::GetData(outInfo);
  if (!output)
  {
    vtkErrorMacro(<< "The output is not a vtkPolyData; this is a pipeline set-up error.");
    return 0;
  }
  output->Initialize();
  this->FileCheckMessage.clear();
  if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) &&
    outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) > 0)
  {
    return 1; // the whole mesh is piece 0
  }
  if (!this->FileName || !*this->FileName)
  {
    return this->Fail(output, "No FileName was set; set FileName to an STL, OBJ or PLY mesh file.");
  }
  try
  {
    bubbleflow::MeshFileCheckOptions options;
    options.MaxTriangles = static_cast<std::uint64_t>(this->MaximumTriangles);
    options.MaxVertices = static_cast<std::uint64_t>(this->MaximumTriangles);
    this->UpdateProgress(0.0);
    const bubbleflow::MeshFileReport report = bubbleflow::CheckMeshFile(this->FileName, options);
    this->FileFormatName = bubbleflow::MeshFileFormatName(report.Format);
    if (!report.Ok())
    {
      return this->Fail(output, report.Message);
    }
    if (!report.Warning.empty())
    {
      vtkWarningMacro(<< report.Warning);
    }
    this->UpdateProgress(0.3);
    std::string error;
    vtkSmartPointer<vtkPolyData> raw = ReadWithVtk(report.Format, this->FileName, error);
    if (!raw)
    {
      return this->Fail(output,
        std::string(this->FileName) + ": VTK's " + this->FileFormatName +
          " reader could not read the file (" + error + "); re-export the mesh");
    }
    this->UpdateProgress(0.7);
    // VTK's OBJ reader drops faces that give no texture coordinates or
    // normals while others (or the file's vn lines) do: say so.
    vtkIdType rawTriangles = 0;
    {
      const vtkIdType* ids = nullptr;
      vtkIdType n = 0;
      vtkCellArray* polys = raw->GetPolys();
      for (polys->InitTraversal(); polys->GetNextCell(n, ids);)
      {
        rawTriangles += n >= 3 ? n - 2 : 0;
      }
    }
    if (rawTriangles == 0)
    {
      return this->Fail(output,
        std::string(this->FileName) + ": VTK's " + this->FileFormatName +
          " reader kept none of its " + std::to_string(report.Triangles) +
          " triangles (an OBJ's faces are dropped when they give no texture coordinates or "
          "normals while other faces or 'vn' lines do); give them for all faces or none, or "
          "re-export the mesh");
    }
    if (static_cast<std::uint64_t>(rawTriangles) < report.Triangles)
    {
      vtkWarningMacro(<< this->FileName << ": VTK's " << this->FileFormatName << " reader kept "
                      << rawTriangles << " of " << report.Triangles
                      << " triangles (an OBJ's faces are dropped when they give no texture "
                         "coordinates or normals while others do); the surface may have holes");
    }
    // Geometry only: points and polygons, no arrays, vertices or lines.
    vtkNew<vtkPolyData> surface;
    surface->SetPoints(raw->GetPoints());
    surface->SetPolys(raw->GetPolys());
    vtkNew<vtkTriangleFilter> triangles;
    triangles->SetInputData(surface);
    triangles->PassVertsOff();
    triangles->PassLinesOff();
    vtkNew<vtkCleanPolyData> merge;
    merge->SetInputConnection(triangles->GetOutputPort());
    merge->PointMergingOn();
    merge->SetTolerance(0.0);
    merge->ConvertPolysToLinesOff();
    merge->ConvertLinesToPointsOff();
    merge->ConvertStripsToPolysOff();
    InnerMessages triangleMessages(triangles);
    InnerMessages mergeMessages(merge);
    merge->Update();
    if (!triangleMessages.Errors.empty() || !mergeMessages.Errors.empty())
    {
      return this->Fail(output,
        std::string(this->FileName) + ": the mesh could not be triangulated (" +
          triangleMessages.Errors + mergeMessages.Errors + "); re-export it as triangles");
    }
    vtkPolyData* result = merge->GetOutput();
    if (result->GetNumberOfPolys() == 0)
    {
      return this->Fail(output,
        std::string(this->FileName) + ": the " + this->FileFormatName +
          " has no triangle left after merging coincident points (every face is degenerate); "
          "re-export the closed surface");
    }
    output->ShallowCopy(result);
    this->UpdateProgress(1.0);
  }
  catch (const std::bad_alloc&)
  {
    return this->Fail(output,
      std::string(this->FileName) + ": not enough memory to read the mesh; simplify it or lower "
                                    "MaximumTriangles");
  }
  catch (const std::exception& e)
  {
    return this->Fail(output, std::string(this->FileName) + ": the mesh could not be read (" + e.what() + ")");
  }
  catch (...)
  {
    return this->Fail(output, std::string(this->FileName) + ": the mesh could not be read (unknown error)");
  }
  return 1;
}
