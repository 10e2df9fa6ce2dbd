/**
 * @file vtkBubbleFlowFilterInternals.h
 * @brief vtkBubbleFlowFilter's private state (Internals) and the helpers its
 * two sources share: vtkBubbleFlowFilter.cxx (the pipeline passes, stepping,
 * output) and vtkBubbleFlowLoading.cxx (turning the inputs into a simulation).
 * Private to the module; not wrapped.
 */
#ifndef vtkBubbleFlowFilterInternals_h
#define vtkBubbleFlowFilterInternals_h

#include "vtkBubbleFlowFilter.h"

#include "FlowSimulation.h"
#include "TargetField.h"

class vtkImageData;

namespace vtkBubbleFlowFilterDetail
{
/// The solver's parameters from the filter's properties.
bubbleflow::SolverParameters ParametersOf(vtkBubbleFlowFilter* f);
/// A driver field image into core arrays (the first field of a run warns
/// about what it lacks); false after an error, reported on `f`.
bool ReadField(vtkBubbleFlowFilter* f, vtkImageData* field, bool first, bool temporal,
  bubbleflow::FieldArrays& out);
} // namespace vtkBubbleFlowFilterDetail

struct vtkBubbleFlowFilter::Internals
{
  bool Valid = false;
  vtkMTimeType FilterMTime = 0;
  vtkMTimeType InputMTime = 0;
  /// A static field's data MTime; a temporal field's pipeline MTime.
  vtkMTimeType FieldMTime = 0;
  bool HadField = false;
  bool WasTemporal = false;
  bubbleflow::FlowSimulation Simulation;

  // The DriverField input's time (RequestInformation).
  bool FieldTemporal = false;
  double FieldRange[2] = { 0.0, 0.0 }; ///< its first and last time
  int Frames = 0; ///< NumberOfFrames after CoverFieldTimeRange

  // A temporal field's target.
  enum class TargetMode
  {
    None,      ///< no temporal field
    Unknown,   ///< its first field is not loaded yet
    Keyframed, ///< fields at FieldGrid's times
    Rigid      ///< one field moved by Target Motion's pose
  };
  TargetMode Mode = TargetMode::None;
  bubbleflow::TimeGrid FieldGrid;
  bubbleflow::KeyframedTargetField* Keyframes = nullptr; ///< owned by Simulation
  double FieldRequestTime = 0.0; ///< set on port 1 by RequestUpdateExtent
  double WindowStart = 0.0, WindowEnd = 0.0;
};

#endif
