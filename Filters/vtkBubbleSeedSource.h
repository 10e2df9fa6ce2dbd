// BubbleFlow seed source.
/**
 * @class vtkBubbleSeedSource
 * @brief One circular bubble: a closed counter-clockwise loop in z = 0.
 *
 * Output: vtkPolyData with one polygon of Resolution points on the circle of
 * Radius (world units) about Center (z ignored), counter-clockwise so its
 * signed area is positive.
 *
 * Optional input (port 0, "Target"): a vtkImageData with a mask point array
 * (default TargetMask, > 0.5 inside), e.g. the reader's or the driver field's
 * output. With it and PlaceOnTarget on (default), the circle gets the
 * target's area and sits at the target's centroid when that lies inside the
 * shape, otherwise at the inside point farthest from the outline; Center and
 * Radius are then ignored. A Target that changes in time (a moving target, a
 * series) is read at its first time, where the animation starts; the seed
 * itself publishes no time.
 *
 * Resolution 0 (default) picks one point per 0.75 pixel of the target along
 * the circle (per 0.75 world units without a target), at least 32. Under MPI only piece 0 holds the loop; other
 * pieces are empty, so a parallel pipeline simulates the bubble once.
 *
 * @sa vtkBubbleFlowFilter
 */
#ifndef vtkBubbleSeedSource_h
#define vtkBubbleSeedSource_h

#include "BubbleFlowFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"

class BUBBLEFLOWFILTERS_EXPORT vtkBubbleSeedSource : public vtkPolyDataAlgorithm
{
public:
  static vtkBubbleSeedSource* New();
  vtkTypeMacro(vtkBubbleSeedSource, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Centre of the circle, world units (z is ignored). Default (128, 128, 0).
  vtkSetVector3Macro(Center, double);
  vtkGetVector3Macro(Center, double);
  ///@}

  ///@{
  /// Radius, world units, > 0. Default 40.
  vtkSetClampMacro(Radius, double, 1e-12, VTK_DOUBLE_MAX);
  vtkGetMacro(Radius, double);
  ///@}

  ///@{
  /// Number of points on the circle: >= 3, or 0 (default) for automatic.
  vtkSetClampMacro(Resolution, int, 0, 100000000);
  vtkGetMacro(Resolution, int);
  ///@}

  ///@{
  /// With a Target connected, place and size the circle from it. Default on.
  vtkSetMacro(PlaceOnTarget, vtkTypeBool);
  vtkGetMacro(PlaceOnTarget, vtkTypeBool);
  vtkBooleanMacro(PlaceOnTarget, vtkTypeBool);
  ///@}

  ///@{
  /// The centre and radius actually used by the last execution.
  vtkGetVector3Macro(PlacedCenter, double);
  vtkGetMacro(PlacedRadius, double);
  ///@}

protected:
  vtkBubbleSeedSource();
  ~vtkBubbleSeedSource() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double Center[3] = { 128.0, 128.0, 0.0 };
  double Radius = 40.0;
  int Resolution = 0;
  vtkTypeBool PlaceOnTarget = 1;
  /// A Target that changes in time is read at its first time.
  bool TargetIsTemporal = false;
  double TargetStartTime = 0.0;
  double PlacedCenter[3] = { 0.0, 0.0, 0.0 };
  double PlacedRadius = 0.0;

private:
  vtkBubbleSeedSource(const vtkBubbleSeedSource&) = delete;
  void operator=(const vtkBubbleSeedSource&) = delete;
};

#endif
