// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkImageToDriverField
 * @brief   Turns a target mask image into the driver field a bubble follows.
 *
 * Input: a vtkImageData with a numeric, one-component mask point array
 * chosen with SetInputArrayToProcess(0, ...) (default: point array
 * "TargetMask"). A value > Threshold (default 0.5; <= Threshold with
 * InvertMask) is inside the target; anything else, NaN included, is
 * outside, so any scalar volume (a CT, a distance field) can be a target.
 * The output carries that 0/1 mask as "TargetMask" (unsigned char) next to
 * the input's array, so the seeds and metrics downstream read the same
 * inside. Square pixels (cubic voxels in 3D) only. A single
 * slice (one point along z) is a 2D image, more is a 3D volume.
 *
 * 2D output: the input geometry (extent, origin, spacing, direction) with
 * point arrays
 *  - "DriverField" (float, active scalars): the band of full width BandWidth
 *    along the target outline, Gaussian-blurred with standard deviation
 *    BlurSigma, normalised to a maximum of 1 (dimensionless);
 *  - "DriverGradient" (float 3-vector, active vectors): (d/dx, d/dy, 0) of
 *    DriverField per world unit;
 *  - "SignedDistance" (float): distance to the outline in world units,
 *    negative inside, positive outside;
 *  - only when CoarseBlurSigma > 0: "DriverFieldCoarse" (float) and
 *    "DriverGradientCoarse" (float 3-vector, z = 0), the same band blurred
 *    with CoarseBlurSigma, normalised to a maximum of 1, and its gradient per
 *    world unit (the wide field of the bubble flow's BlurAnnealTime);
 *  - the mask array, passed through unchanged;
 * and field data "TargetArea" (double, world units squared): inside pixels
 * times pixel area, replacing any TargetArea of the input. Other input field
 * data is passed through. Definitions, border handling and scaling are in
 * Filters/Core/DriverField.h (bubbleflow::ComputeDriverField does the work).
 *
 * 3D output (a volume, e.g. a .vti mask, a thresholded scalar, or a stack of
 * slices from the Target Image Reader's ReadAsImageStack): the same geometry
 * and arrays computed in 3D by bubbleflow::ComputeDriverField3D
 * (Filters/Core/DriverField3D.h: exact Euclidean signed distance, band,
 * separable Gaussian, central-difference gradient):
 *  - "DriverField" (float, active scalars), "SignedDistance" (float, world
 *    units, < 0 inside) and the mask array, as in 2D;
 *  - "DriverGradient" (float 3-vector, active vectors): (d/dx, d/dy, d/dz)
 *    per world unit;
 *  - no coarse arrays: CoarseBlurSigma > 0 gives a warning (the coarse field
 *    is 2D-only) and is otherwise ignored;
 * field data "TargetVolume" (double, world units cubed: inside voxels times
 * voxel volume) and "TargetGenus" (int: the number of handles of the
 * target's surface, bubbleflow::ComputeMaskTopology, inside voxels
 * 26-connected, outside 6-connected); an input "TargetArea" is removed (a
 * volume has none). A genus above 0 (a torus) gives a warning: a bubble that
 * starts as a sphere keeps its topology and cannot take such a target. A
 * volume that is all inside is valid: its surface runs along the volume's
 * faces. Volumes over MaximumVoxels are refused before anything is
 * allocated.
 *
 * Lengths (BandWidth, BlurSigma) are world units: pixels times spacing.
 * The defaults (4 and 3) suit a target of a few hundred pixels at spacing 1.
 *
 * Pieces and ranks: the filter always asks its input for the WHOLE_EXTENT,
 * computes the field of the whole image (a blur computed per slab would have
 * seams), then crops its output to the requested UPDATE_EXTENT. Every MPI
 * rank therefore gets the same values; a consumer that needs the whole field
 * (the bubble flow) must request the whole extent from this filter.
 *
 * OpenCV's thread pool is left as the application configured it (under
 * mpiexec, cv::setNumThreads is the application's decision).
 *
 * Memory between runs (2D): the field is computed straight into the output
 * arrays, and a re-run at the same size (a new BlurSigma, say) writes into
 * the arrays of an earlier run instead of allocating new ones, but only
 * into arrays nobody else holds any more (reference count 1, as
 * vtkImageData::AllocateScalars decides): a downstream filter that keeps a
 * shallow copy of the previous output (ParaView's post filter behind every
 * proxy) keeps its values. The filter keeps up to two arrays of each kind
 * for this (the one handed out last time and a spare), plus the core's
 * working images; a change of size or of CoarseBlurSigma to 0 releases the
 * arrays that no longer fit. A one-component unsigned char mask with
 * Threshold in [0, 1) and InvertMask off (the reader's TargetMask) is read
 * in place, without a thresholded copy.
 *
 * Errors (vtkErrorMacro, RequestData returns 0): no input, missing or
 * multi-component mask array, a mask without inside pixels (voxels),
 * non-square pixels or anisotropic voxels (resample first), a volume over
 * MaximumVoxels, non-positive or NaN BandWidth/BlurSigma, a BlurSigma or
 * (2D) CoarseBlurSigma larger than the image or volume. An image with no
 * points (an empty piece) gives an empty output without error.
 */
#ifndef vtkImageToDriverField_h
#define vtkImageToDriverField_h

#include "BubbleFlowFiltersModule.h"
#include "vtkImageAlgorithm.h"

#include <cstdint>
#include <memory>

class vtkDataArray;
class vtkPointData;

class BUBBLEFLOWFILTERS_EXPORT vtkImageToDriverField : public vtkImageAlgorithm
{
public:
  static vtkImageToDriverField* New();
  vtkTypeMacro(vtkImageToDriverField, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Full width of the band along the target outline, world units (> 0).
   * Default 4. A width under one pixel still keeps the pixels touching the
   * outline; a width larger than the image makes the field flat.
   */
  vtkSetClampMacro(BandWidth, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(BandWidth, double);
  ///@}

  ///@{
  /**
   * Standard deviation of the Gaussian blur of the band, world units (> 0,
   * at most the image's larger side). Default 3. Larger captures a bubble
   * from farther away but rounds corners by about 0.7 x BlurSigma.
   */
  vtkSetClampMacro(BlurSigma, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(BlurSigma, double);
  ///@}

  ///@{
  /**
   * Standard deviation of a second, coarse Gaussian blur of the same band,
   * world units (>= 0, at most the image's larger side). Default 0: no coarse
   * field. When > 0 the output also has DriverFieldCoarse and
   * DriverGradientCoarse, which the bubble flow blends into the fine field
   * over its BlurAnnealTime (wide capture range first, sharp corners last).
   * Typically 3 to 5 x BlurSigma.
   */
  vtkSetClampMacro(CoarseBlurSigma, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(CoarseBlurSigma, double);
  ///@}

  ///@{
  /**
   * Largest 3D input accepted, in voxels (nx x ny x nz, at least 1),
   * checked before anything is allocated. Default 67108864 (2^26, the Target
   * Image Reader's pixel cap); the 3D field peaks at about 35 bytes per
   * voxel (33 measured at 256^3), so the default allows about 2.3 GB. 2D
   * images are not affected.
   */
  vtkSetClampMacro(MaximumVoxels, vtkIdType, 1, VTK_ID_MAX);
  vtkGetMacro(MaximumVoxels, vtkIdType);
  ///@}

  ///@{
  /**
   * Inside is mask value > Threshold (<= Threshold with InvertMask on; NaN
   * is outside either way). Defaults 0.5 and off: a 0/1 TargetMask as the
   * reader, Surface To Target Volume and .vti targets give it.
   */
  vtkSetMacro(Threshold, double);
  vtkGetMacro(Threshold, double);
  vtkSetMacro(InvertMask, vtkTypeBool);
  vtkGetMacro(InvertMask, vtkTypeBool);
  vtkBooleanMacro(InvertMask, vtkTypeBool);
  ///@}

protected:
  vtkImageToDriverField();
  ~vtkImageToDriverField() override;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double BandWidth = 4.0;
  double BlurSigma = 3.0;
  double CoarseBlurSigma = 0.0;
  vtkIdType MaximumVoxels = vtkIdType(1) << 26;
  double Threshold = 0.5;
  vtkTypeBool InvertMask = 0;

private:
  int Execute(vtkInformationVector** inputVector, vtkInformationVector* outputVector);
  /// The 3D path of Execute (nz > 1); the output structure is not yet set.
  int Execute3D(vtkImageData* input, vtkDataArray* maskArray, vtkImageData* output);
  /// The 2D path of Execute (nz == 1); the output structure is not yet set.
  int Execute2D(vtkImageData* input, vtkDataArray* maskArray, vtkImageData* output);
  /// The input's mask array (unless its name clashes) and the 0/1
  /// "TargetMask" the field was computed from (when it is not that array);
  /// `mask` is nonzero inside, 0/1 when `binary`.
  void AddMaskArrays(vtkPointData* pd, vtkDataArray* maskArray, const std::uint8_t* mask,
    bool binary, bool coarse);
  /// Crops the output to the UPDATE_EXTENT when it asks for a sub-extent.
  static void CropToUpdateExtent(
    vtkImageData* output, const int extent[6], vtkInformationVector* outputVector);

  /// Output arrays and working images kept between runs (see above).
  struct vtkInternals;
  std::unique_ptr<vtkInternals> Internals;

  vtkImageToDriverField(const vtkImageToDriverField&) = delete;
  void operator=(const vtkImageToDriverField&) = delete;
};

#endif
