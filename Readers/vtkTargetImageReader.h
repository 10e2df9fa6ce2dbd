// SPDX-FileCopyrightText: Copyright (c) BubbleFlow contributors
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkTargetImageReader
 * @brief Reads the picture of a target shape (PNG, JPEG, BMP, TIFF, PGM/PPM/PBM)
 * into a mask and an intensity image.
 *
 * Input: none (a source); the file named by FileName. The format is
 * recognised by its content (magic bytes), not by its extension. Images with
 * more than MaximumPixels pixels are refused from their header, before any
 * decoding. Decoding is done by bubbleflow::DecodeTargetImage (OpenCV), see
 * TargetImageDecoder.h for the depth, colour, alpha and TIFF policies.
 *
 * Output: vtkImageData, one point per pixel, extent (0..w-1, 0..h-1, 0..0),
 * origin (0,0,0), spacing (PixelSize, PixelSize, 1) in world units. Row 0 is
 * the bottom of the picture (y up), so the picture is upright in a render
 * view. Point arrays:
 * - `TargetMask` (vtkUnsignedCharArray, active scalars): 1 inside the shape,
 *   0 outside. Inside means intensity < Threshold (>= Threshold with
 *   InvertMask); transparent pixels (alpha < 0.5) are always outside.
 * - `Intensity` (vtkFloatArray): luminance in [0,1] (Rec. 601 weights for
 *   colour images; 16-bit samples divided by 65535).
 * Field data `TargetArea` (vtkDoubleArray, 1 tuple): number of inside pixels
 * times PixelSize^2, in world units squared. An all-white image gives an
 * empty mask and TargetArea 0; that is not an error here.
 *
 * Parallel: the image is small and every rank needs all of it, so the reader
 * accepts any piece request and always produces the whole extent on every
 * rank (it does not advertise CAN_PRODUCE_SUB_EXTENT).
 *
 * Errors: any failure (missing, empty, truncated, corrupt, unsupported or
 * oversized file) is reported with vtkErrorMacro naming the file and what to
 * do; the request returns 0 and the output is left empty. No exception
 * escapes.
 *
 * File series: the reader reads one file. ParaView reads a series of target
 * images (a list of files, numbered files, or a NAME.png.series JSON file) by
 * wrapping it in its vtkFileSeriesReader (paraview_plugin.xml), which sets
 * FileName to the file of the requested time step and publishes the first
 * file's extent for the whole series. The reader recognises that situation
 * from the wrapper's FILE_SERIES_* information keys (looked up by name, no
 * ParaView link): a file whose size differs from the first file's is then an
 * error naming both files and both sizes ("The images of a series must share
 * their size: ..."), and a failing file leaves the series' WHOLE_EXTENT in
 * place so the other time steps still read. Outside a series nothing changes.
 *
 * Image stack (ReadAsImageStack on, as ParaView's own image readers): the
 * files given with AddFileName (or FileName alone when none were added) are
 * the slices of one 3D volume, in the order given, instead of time steps:
 * extent (0..w-1, 0..h-1, 0..n-1), spacing (PixelSize, PixelSize,
 * PixelSize), slice k at z = k * PixelSize (cubic voxels, as the 3D driver
 * field needs), the same TargetMask and Intensity arrays, and field data
 * `TargetVolume` (inside voxels times PixelSize^3, world units cubed)
 * instead of TargetArea. A stack of one file is that file's 2D image,
 * exactly as with ReadAsImageStack off. Every slice must have the first
 * one's size (checked from the headers, before decoding: an error names
 * both files and both sizes) and MaximumPixels caps the whole stack's voxel
 * count. A NAME.png.series file lists a time series and is refused in a
 * stack. In ParaView the Target Image Reader proxy (vtkImageFileSeriesReader)
 * hands the whole file list to this reader when its ReadAsImageStack is on
 * and publishes no time steps. Off (default): FileName is read, the file
 * list is ignored, nothing changes.
 */
#ifndef vtkTargetImageReader_h
#define vtkTargetImageReader_h

#include "BubbleFlowReadersModule.h"
#include "vtkImageAlgorithm.h"

#include <string> // for std::string
#include <vector> // for std::vector

class BUBBLEFLOWREADERS_EXPORT vtkTargetImageReader : public vtkImageAlgorithm
{
public:
  static vtkTargetImageReader* New();
  vtkTypeMacro(vtkTargetImageReader, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Smallest accepted PixelSize (world units); PixelSize must be positive.
  static constexpr double MinimumPixelSize = 1e-9;

  ///@{
  /// The image file to read.
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  ///@{
  /// Size of one pixel in world units (the output spacing in x and y).
  /// Default 1 (world units are pixels); clamped to [MinimumPixelSize, max double].
  vtkSetClampMacro(PixelSize, double, MinimumPixelSize, VTK_DOUBLE_MAX);
  vtkGetMacro(PixelSize, double);
  ///@}

  ///@{
  /// Intensity in [0,1] separating shape from background. Default 0.5.
  vtkSetClampMacro(Threshold, double, 0.0, 1.0);
  vtkGetMacro(Threshold, double);
  ///@}

  ///@{
  /// Off (default): the shape is dark on a light background (intensity <
  /// Threshold is inside). On: the shape is light on a dark background
  /// (intensity >= Threshold is inside).
  vtkSetMacro(InvertMask, vtkTypeBool);
  vtkGetMacro(InvertMask, vtkTypeBool);
  vtkBooleanMacro(InvertMask, vtkTypeBool);
  ///@}

  ///@{
  /// Images with more pixels than this are refused before decoding.
  /// Default 64 Mpixel (64*1024*1024); at least 1. For an image stack the
  /// cap applies to the whole volume (width x height x slices).
  vtkSetClampMacro(MaximumPixels, vtkIdType, 1, VTK_ID_MAX);
  vtkGetMacro(MaximumPixels, vtkIdType);
  ///@}

  ///@{
  /// Off (default): read FileName as one 2D image. On: read the file list
  /// (AddFileName; FileName when the list is empty) as the slices of one 3D
  /// volume, slice k at z = k * PixelSize.
  vtkSetMacro(ReadAsImageStack, vtkTypeBool);
  vtkGetMacro(ReadAsImageStack, vtkTypeBool);
  vtkBooleanMacro(ReadAsImageStack, vtkTypeBool);
  ///@}

  ///@{
  /// The slices of an image stack, bottom (z = 0) first; only read with
  /// ReadAsImageStack on. GetFileNameAt returns nullptr out of range.
  void AddFileName(const char* fileName);
  void RemoveAllFileNames();
  int GetNumberOfFileNames() const { return static_cast<int>(this->FileNames.size()); }
  const char* GetFileNameAt(int index) const;
  ///@}

protected:
  vtkTargetImageReader();
  ~vtkTargetImageReader() override;

  int RequestInformation(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  // Defaults are set in the constructor from the decoder's options (one home).
  char* FileName = nullptr;
  double PixelSize;
  double Threshold;
  vtkTypeBool InvertMask;
  vtkIdType MaximumPixels;
  vtkTypeBool ReadAsImageStack = 0;
  std::vector<std::string> FileNames;

private:
  vtkTargetImageReader(const vtkTargetImageReader&) = delete;
  void operator=(const vtkTargetImageReader&) = delete;

  /// Checks FileName and the numeric properties; false after reporting an error.
  bool CheckProperties();
  /// Empties the output and reports the message. Unless keepWholeExtent, the
  /// output's WHOLE_EXTENT is also emptied (a failed file has no extent); in a
  /// file series RequestData keeps it, since it is the series' extent.
  void Fail(vtkInformationVector* outputVector, const std::string& message,
    bool keepWholeExtent = false);
  /// The files to read: the stack's slices, or the one file.
  std::vector<std::string> FilesToRead() const;
  /// RequestInformation and RequestData of a stack of two or more slices.
  int RequestStackInformation(vtkInformationVector* outputVector,
    const std::vector<std::string>& files);
  int RequestStackData(vtkInformationVector* outputVector, const std::vector<std::string>& files);
};

#endif
