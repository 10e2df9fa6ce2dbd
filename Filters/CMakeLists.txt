set(classes
  vtkBubbleFlowFilter
  vtkBubbleSeedSource
  vtkBubbleShapeMetrics
  vtkSurfaceToTargetVolume
  vtkFoamSeedSource
  vtkImageToDriverField
  vtkTargetMotion
  vtkTextTargetSource
)

# The OpenCV <-> vtkImageData bridge exposes cv::Mat in its header: private, never wrapped.
set(private_classes
  vtkBubbleFlowConversion
  vtkBubbleFlowExecutive
  vtkFoamNetworkConversion
  vtkFoamSurfaceConversion
  vtkMotion3DConversion
  vtkOpenCVImageBridge
  vtkSurfaceConversion
)

vtk_module_add_module(BubbleFlow::Filters
  CLASSES ${classes}
  PRIVATE_CLASSES ${private_classes}
  SOURCES vtkBubbleFlowLoading.cxx
  PRIVATE_HEADERS vtkBubbleFlowPipelineHelpers.h vtkBubbleFlowFilterInternals.h)
vtk_module_link(BubbleFlow::Filters PRIVATE BubbleFlow::FiltersCore)
vtk_module_link(BubbleFlow::Filters PRIVATE opencv_core)
