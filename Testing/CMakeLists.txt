# Tests by kind:
#   Unit/        GoogleTest on the VTK-free cores, no pipeline
#   Cxx/         GoogleTest on the VTK filters and readers in real pipelines
#   Rendering/   regression image tests (vtkTesting, explicit baselines), under Xvfb
#   Python/      pvpython / pvbatch / mpiexec tests of the built plugin
#   GUI/         the paraview executable under Xvfb, driven as a user does
#   Pictures/    README's pictures as ./scripts/gallery writes them
#   Docs/        README.md and docs/: commands covered, tables dated, examples run
#   Benchmarks/  Google Benchmark programs (never run as timed tests)
#   Fuzz/        libFuzzer targets (clang, BUBBLEFLOW_FUZZ)
find_package(GTest REQUIRED)
include(GoogleTest)

set(BUBBLEFLOW_DATA_DIR "${PROJECT_SOURCE_DIR}/Data")
set(BUBBLEFLOW_TEST_TEMP_DIR "${PROJECT_BINARY_DIR}/Testing/Temporary")
file(MAKE_DIRECTORY "${BUBBLEFLOW_TEST_TEMP_DIR}")
find_program(XVFB_RUN xvfb-run)
find_program(PVPYTHON_EXECUTABLE pvpython)
find_program(PVBATCH_EXECUTABLE pvbatch)
find_program(MPIEXEC_EXECUTABLE mpiexec)

add_subdirectory(Unit)
add_subdirectory(Cxx)
add_subdirectory(Rendering)
if (BUBBLEFLOW_BUILD_PLUGIN AND PVPYTHON_EXECUTABLE)
  add_subdirectory(Python)
  add_subdirectory(GUI)
  add_subdirectory(Pictures)
  add_subdirectory(Docs)
endif ()
if (BUBBLEFLOW_BUILD_BENCHMARKS)
  add_subdirectory(Benchmarks)
endif ()
if (BUBBLEFLOW_FUZZ)
  add_subdirectory(Fuzz)
endif ()
