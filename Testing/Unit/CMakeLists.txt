# Every Test*.cxx here is one GoogleTest program against the VTK-free cores.
file(GLOB unit_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Test*.cxx")
foreach (src IN LISTS unit_sources)
  get_filename_component(name "${src}" NAME_WE)
  add_executable(Unit${name} "${src}")
  target_link_libraries(Unit${name} PRIVATE
    BubbleFlow::FiltersCore BubbleFlow::ReadersCore GTest::gtest_main)
  # Eigen (header-only): the 3D foam measures' sphere fits (FoamSurfaceMeasures.h).
  target_include_directories(Unit${name} SYSTEM PRIVATE /usr/include/eigen3)
  target_compile_definitions(Unit${name} PRIVATE
    BUBBLEFLOW_DATA_DIR="${BUBBLEFLOW_DATA_DIR}"
    BUBBLEFLOW_TEST_TEMP_DIR="${BUBBLEFLOW_TEST_TEMP_DIR}")
  gtest_discover_tests(Unit${name} TEST_PREFIX "Unit." DISCOVERY_TIMEOUT 60)
endforeach ()

# The core must stay VTK-free: fail if any core source includes a VTK header.
add_test(NAME Unit.CoreIsVtkFree
  COMMAND sh -c "! grep -rnE '#include *[<\"]vtk' Filters/Core Readers/Core"
  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
