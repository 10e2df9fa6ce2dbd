# Google Benchmark programs: built, never added as ctest tests (timings are
# machine-dependent). Run by hand, e.g.
#   bin/BenchDriverField --benchmark_min_time=0.2
find_package(benchmark REQUIRED)

add_executable(BenchDriverField BenchDriverField.cxx)
target_link_libraries(BenchDriverField PRIVATE
  BubbleFlow::FiltersCore
  VTK::CommonCore VTK::CommonDataModel VTK::ImagingCore VTK::ImagingGeneral
  opencv_core opencv_imgproc
  benchmark::benchmark)

add_executable(BenchBubbleFlow BenchBubbleFlow.cxx)
target_link_libraries(BenchBubbleFlow PRIVATE BubbleFlow::FiltersCore benchmark::benchmark)

add_executable(BenchFoam BenchFoam.cxx)
target_link_libraries(BenchFoam PRIVATE BubbleFlow::FiltersCore benchmark::benchmark)

add_executable(BenchFoam3D BenchFoam3D.cxx)
target_link_libraries(BenchFoam3D PRIVATE BubbleFlow::FiltersCore benchmark::benchmark)

add_executable(BenchFoamOnTarget3D BenchFoamOnTarget3D.cxx)
target_link_libraries(BenchFoamOnTarget3D PRIVATE BubbleFlow::FiltersCore benchmark::benchmark)

add_executable(BenchSurfaceFlow BenchSurfaceFlow.cxx)
target_link_libraries(BenchSurfaceFlow PRIVATE BubbleFlow::FiltersCore benchmark::benchmark)

add_executable(BenchDriverField3D BenchDriverField3D.cxx)
target_link_libraries(BenchDriverField3D PRIVATE
  BubbleFlow::FiltersCore
  VTK::CommonCore VTK::CommonDataModel VTK::ImagingCore VTK::ImagingGeneral
  opencv_core
  benchmark::benchmark)

add_executable(BenchMaskTopology BenchMaskTopology.cxx)
target_link_libraries(BenchMaskTopology PRIVATE BubbleFlow::FiltersCore benchmark::benchmark)

# The driver field through vtkImageToDriverField::Update against the core call.
add_executable(BenchDriverFieldFilter BenchDriverFieldFilter.cxx)
target_link_libraries(BenchDriverFieldFilter PRIVATE
  BubbleFlow::Filters BubbleFlow::FiltersCore
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::FiltersCore
  opencv_core
  benchmark::benchmark)

# A foam of about 10^4 vertices stepped on a still target and on a moving one.
add_executable(BenchFoamMoving BenchFoamMoving.cxx)
target_link_libraries(BenchFoamMoving PRIVATE BubbleFlow::FiltersCore benchmark::benchmark)
