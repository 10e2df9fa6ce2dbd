# Every Test*.cxx here is one GoogleTest program exercising the VTK modules.
file(GLOB cxx_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Test*.cxx")
foreach (src IN LISTS cxx_sources)
  get_filename_component(name "${src}" NAME_WE)
  add_executable(Cxx${name} "${src}")
  target_link_libraries(Cxx${name} PRIVATE
    BubbleFlow::Filters BubbleFlow::Readers BubbleFlow::FiltersCore
    VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel
    VTK::FiltersCore VTK::FiltersSources VTK::IOXML VTK::IOImage VTK::ImagingCore
    VTK::IOGeometry VTK::IOPLY
    GTest::gtest_main)
  target_compile_definitions(Cxx${name} PRIVATE
    BUBBLEFLOW_DATA_DIR="${BUBBLEFLOW_DATA_DIR}"
    BUBBLEFLOW_TEST_TEMP_DIR="${BUBBLEFLOW_TEST_TEMP_DIR}")
  gtest_discover_tests(Cxx${name} TEST_PREFIX "Cxx." DISCOVERY_TIMEOUT 60)
endforeach ()
