# VTK-free core: safe target image decoding with OpenCV, and the mesh file
# check that runs before VTK's STL, OBJ and PLY readers.
add_library(BubbleFlowReadersCore STATIC
  MeshFileCheck.cxx
  MeshFileCheckObj.cxx
  MeshFileCheckPly.cxx
  MeshFileCheckStl.cxx
  TargetImageDecoder.cxx
  TargetImageHeaderParser.cxx)
add_library(BubbleFlow::ReadersCore ALIAS BubbleFlowReadersCore)
target_include_directories(BubbleFlowReadersCore PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(BubbleFlowReadersCore PUBLIC opencv_core opencv_imgproc opencv_imgcodecs)
target_compile_options(BubbleFlowReadersCore PRIVATE -Wall -Wextra)
