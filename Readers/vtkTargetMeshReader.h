// SPDX-FileCopyrightText: Copyright (c) BubbleFlow contributors
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkTargetMeshReader
 * @brief Reads a closed surface mesh (STL binary or ASCII, OBJ, PLY) as a
 * 3D target's surface, after checking the file, so a broken file gives an
 * error instead of crashing the process.
 *
 * Input: none (a source); the file named by FileName. The format is
 * recognised by its content (bubbleflow::CheckMeshFile, MeshFileCheck.h),
 * which also checks the file against what VTK 9.2's readers would trust:
 * a binary STL's size against its triangle count, a PLY's header, list
 * types, counts against the bytes or lines present and face indices, an
 * OBJ's text and indices; and caps the mesh at MaximumTriangles triangles
 * (and as many vertices). Only a file that passes is handed to
 * vtkSTLReader, vtkOBJReader or vtkPLYReader.
 *
 * Output: vtkPolyData of triangles only (polygons triangulated as fans by
 * vtkTriangleFilter), exactly coincident points merged (as vtkSTLReader
 * does with Merging on, the ParaView default; triangles collapsed by the
 * merge are dropped), no point or cell arrays, no vertex or line cells.
 * Units are the file's. Every rank of a parallel run that asks for piece 0
 * gets the whole mesh (Surface To Target Volume asks for it on every
 * rank); other pieces are empty.
 *
 * Errors: a missing, empty, truncated, garbage or oversized file, or one
 * VTK's reader cannot read, is reported with vtkErrorMacro naming the file,
 * what is wrong and what to do; the request returns 0, the output is empty
 * and GetFileCheckMessage() holds the same text (ParaView's
 * FileCheckMessage). Harmless oddities (bytes after a PLY's last face,
 * OBJ faces VTK drops) are warnings. No exception escapes.
 *
 * @sa vtkSurfaceToTargetVolume vtkTargetImageReader
 */
#ifndef vtkTargetMeshReader_h
#define vtkTargetMeshReader_h

#include "BubbleFlowReadersModule.h"
#include "vtkPolyDataAlgorithm.h"

#include <string> // for std::string

class BUBBLEFLOWREADERS_EXPORT vtkTargetMeshReader : public vtkPolyDataAlgorithm
{
public:
  static vtkTargetMeshReader* New();
  vtkTypeMacro(vtkTargetMeshReader, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The mesh file: STL (binary or ASCII), OBJ or PLY, recognised by content.
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  ///@{
  /// Meshes with more triangles (polygons counted as fans) or more vertices
  /// than this are refused before VTK reads them. Default 16777216 (2^24,
  /// bubbleflow::DefaultMaxMeshTriangles); at least 1.
  vtkSetClampMacro(MaximumTriangles, vtkIdType, 1, VTK_ID_MAX);
  vtkGetMacro(MaximumTriangles, vtkIdType);
  ///@}

  /// The last request's error ("" after a good read): what is wrong with the
  /// file and what to do.
  const char* GetFileCheckMessage() const { return this->FileCheckMessage.c_str(); }

  /// The format of the last file read or checked ("binary STL", "OBJ", ...,
  /// "unknown").
  const char* GetFileFormatName() const { return this->FileFormatName.c_str(); }

  /// 1 for an existing regular file: the content is judged when it is read
  /// (with an error for a bad one), so ParaView never falls back to its own
  /// reader for a broken file.
  int CanReadFile(const char* fileName);

protected:
  vtkTargetMeshReader();
  ~vtkTargetMeshReader() override;

  int RequestInformation(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  char* FileName = nullptr;
  vtkIdType MaximumTriangles; // set from the check's default (one home)
  std::string FileCheckMessage;
  std::string FileFormatName = "unknown";

private:
  vtkTargetMeshReader(const vtkTargetMeshReader&) = delete;
  void operator=(const vtkTargetMeshReader&) = delete;

  /// Reports the error, empties the output; returns 0 for RequestData.
  int Fail(vtkPolyData* output, const std::string& message);
};

#endif
