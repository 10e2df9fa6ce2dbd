# VTK-free core: curve physics, driver field, shape metrics.
# Nothing here may include a VTK header (Testing/Unit/CoreIsVtkFree checks).
add_library(BubbleFlowCore STATIC
  BubbleRemesh.cxx
  BubbleSolver.cxx
  DriverField.cxx
  DriverFieldView.cxx
  FlowSimulation.cxx
  LoopChecks.cxx
  MovedImage.cxx
  RigidMotion.cxx
  SeedPlacement.cxx
  ShapeMetrics.cxx
  TargetField.cxx
  TextMask.cxx)
add_library(BubbleFlow::FiltersCore ALIAS BubbleFlowCore)
target_include_directories(BubbleFlowCore PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(BubbleFlowCore PUBLIC opencv_core opencv_imgproc)
target_compile_options(BubbleFlowCore PRIVATE -Wall -Wextra)
