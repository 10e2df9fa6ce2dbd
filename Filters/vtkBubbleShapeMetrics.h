// SPDX-FileCopyrightText: Copyright (c) BubbleFlow contributors
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkBubbleShapeMetrics
 * @brief How well a bubble matches its target shape: one table row of metrics.
 *
 * Input port 0 ("Input"): vtkPolyData holding the bubble as closed loops in
 * z = 0, as polygons or as polylines (a polyline is closed implicitly; a
 * repeated closing point is dropped). z is ignored.
 *
 * Input port 1 ("Target"): a 2D vtkImageData (one z slice, axis-aligned)
 * with a mask point array, chosen with SetInputArrayToProcess(0, 1, 0,
 * vtkDataObject::FIELD_ASSOCIATION_POINTS, name); default `TargetMask`, as
 * written by vtkTargetImageReader and passed on by vtkImageToDriverField. A
 * value above 0.5 is inside the shape. The whole image is requested.
 *
 * Output: vtkTable with one row (METHOD.md section 4; computed by
 * bubbleflow::ComputeShapeMetrics, see ShapeMetrics.h):
 * - `IoU`: intersection over union of the bubble interior (pixel centres,
 *   even-odd over all loops) and the mask, in [0, 1].
 * - `HausdorffDistance`, `MeanDistance`: symmetric Hausdorff and mean
 *   (Chamfer) distance between the bubble curve and the target outline, in
 *   pixels (world distance divided by the image spacing along x).
 * - `AreaError`: |A_bubble - A_target| / A_target, A_target = inside pixels
 *   times pixel area.
 * - `MaxCornerGap`: largest distance from a convex target corner to the
 *   curve, pixels (0 without corners).
 * - `CornerCount`: convex target corners (turn above CornerAngle).
 * - `SimulationTime`: copied when the polydata has field data
 *   `SimulationTime` (first value).
 * Undefined values (an empty mask) are NaN.
 *
 * 3D: with a target volume (more than one z slice, cubic voxels) the
 * bubble must be a closed triangle surface (Bubble Flow in 3D, a source);
 * bubbleflow::ComputeShapeMetrics3D (ShapeMetrics3D.h) fills the same
 * columns in voxels: `IoU` (voxel centres inside the surface, exact
 * winding number), `HausdorffDistance` and `MeanDistance` (surface vertices
 * <-> the mask's boundary faces), `VolumeError` (relative, in place of
 * AreaError), `MaxCornerGap` (largest distance from a convex corner or edge
 * voxel's outer corner to the surface) and `CornerCount` (those voxels).
 * A 3D foam (Bubble Flow's Films output with Regions, or its Bubbles
 * output, each bubble's closed surface repeating the shared walls) is
 * judged by the union of its bubbles, its outer films; with field data
 * Volume and TargetVolume per bubble the row adds
 * `WorstBubbleVolumeError`, the largest relative error of one bubble's
 * volume against its target.
 *
 * Errors (vtkErrorMacro, RequestData returns 0, empty table): a missing
 * input, a missing or multi-component mask array, a polydata without any
 * loop of at least 3 points, 2D loops with a 3D target or a 3D surface with
 * a 2D target, a surface that is not closed, non-cubic voxels, or an
 * oriented (non-identity direction) image. No exception escapes.
 *
 * @sa vtkTargetImageReader vtkImageToDriverField vtkBubbleFlowFilter
 */
#ifndef vtkBubbleShapeMetrics_h
#define vtkBubbleShapeMetrics_h

#include "BubbleFlowFiltersModule.h"
#include "vtkTableAlgorithm.h"

class BUBBLEFLOWFILTERS_EXPORT vtkBubbleShapeMetrics : public vtkTableAlgorithm
{
public:
  static vtkBubbleShapeMetrics* New();
  vtkTypeMacro(vtkBubbleShapeMetrics, vtkTableAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Smallest turn, in degrees, for a point of the target outline to count
  /// as a corner (measured over bubbleflow::CornerChordPixels on either
  /// side). Default 45.
  vtkSetClampMacro(CornerAngle, double, 1.0, 179.0);
  vtkGetMacro(CornerAngle, double);
  ///@}

  /// Connect the target image (port 1).
  void SetTargetConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }

protected:
  vtkBubbleShapeMetrics();
  ~vtkBubbleShapeMetrics() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double CornerAngle{ 45.0 };

private:
  vtkBubbleShapeMetrics(const vtkBubbleShapeMetrics&) = delete;
  void operator=(const vtkBubbleShapeMetrics&) = delete;
};

#endif
