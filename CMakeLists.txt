cmake_minimum_required(VERSION 3.16)
project(BubbleFlow VERSION 0.1.0 LANGUAGES C CXX)

# BubbleFlow: 2D soap bubbles steered toward a target image.
# Layout: Filters/Core and Readers/Core are VTK-free libraries (physics, field,
# decoding); Filters/ and Readers/ are thin VTK modules; Plugin/ builds the
# ParaView plugin from the root paraview_plugin.xml; Testing/ holds the tests
# by kind.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# VTK modules and the plugin are shared libraries (ParaView loads a .so).
set(BUILD_SHARED_LIBS ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

option(BUBBLEFLOW_BUILD_PLUGIN "Build the ParaView plugin" ON)
option(BUBBLEFLOW_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(BUBBLEFLOW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BUBBLEFLOW_FUZZ "Build libFuzzer targets (needs clang)" OFF)

if (BUBBLEFLOW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif ()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/lib")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/lib")

if (BUBBLEFLOW_FUZZ)
  # Fuzz-only build (own build dir, CC=clang CXX=clang++): the VTK-free cores
  # instrumented for libFuzzer + ASan + UBSan, and Testing/Fuzz. No VTK,
  # ParaView, plugin or other tests. See Testing/Fuzz/CMakeLists.txt.
  if (NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "BUBBLEFLOW_FUZZ needs clang (CC=clang CXX=clang++ in a fresh build dir).")
  endif ()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
  enable_testing()
  add_subdirectory(Filters/Core)
  add_subdirectory(Readers/Core)
  add_subdirectory(Testing/Fuzz)
  return ()
endif ()

find_package(ParaView REQUIRED COMPONENTS RemotingCore RemotingServerManager)
find_package(VTK REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel CommonMisc
  FiltersCore FiltersSources FiltersGeneral ImagingCore ImagingGeneral
  IOImage IOXML IOGeometry IOPLY RenderingCore RenderingOpenGL2 RenderingFreeType
  InteractionStyle TestingRendering)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Threads REQUIRED)

include(GNUInstallDirs)
include(CTest)

# VTK-free cores.
add_subdirectory(Filters/Core)
add_subdirectory(Readers/Core)

# VTK modules.
vtk_module_scan(
  MODULE_FILES
    "${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/Readers/vtk.module"
  REQUEST_MODULES BubbleFlow::Filters BubbleFlow::Readers
  PROVIDES_MODULES bubbleflow_modules
  ENABLE_TESTS OFF)
vtk_module_build(
  MODULES ${bubbleflow_modules}
  PACKAGE BubbleFlow
  INSTALL_HEADERS OFF
  INSTALL_EXPORT BubbleFlow
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/bubbleflow"
  CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/bubbleflow"
  VERSION "${PROJECT_VERSION}")

if (BUBBLEFLOW_BUILD_PLUGIN)
  paraview_plugin_scan(
    PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
    PROVIDES_PLUGINS bubbleflow_plugins
    ENABLE_BY_DEFAULT ON)
  paraview_plugin_build(
    PLUGINS ${bubbleflow_plugins}
    RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    LIBRARY_SUBDIRECTORY "paraview-5.11/plugins"
    AUTOLOAD BubbleFlow)
  set(BUBBLEFLOW_PLUGIN_FILE
    "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/paraview-5.11/plugins/BubbleFlow/BubbleFlow.so")
endif ()

if (BUILD_TESTING)
  add_subdirectory(Testing)
endif ()
