# Regression image tests: render with VTK, compare with vtkTesting against the
# explicit baselines in Data/Baselines (see Data/Baselines/README.md).
# Rendering needs an X server: every test runs under xvfb-run.

set(BUBBLEFLOW_BASELINE_DIR "${PROJECT_SOURCE_DIR}/Data/Baselines")

set(rendering_programs RenderDriverField RenderBubbleOnTarget RenderBubble3D RenderBubbleFilm RenderFoam3D
  RenderFoamOnTarget3D)
foreach (prog IN LISTS rendering_programs)
  add_executable(${prog} "${prog}.cxx" RegressionCompare.h)
  target_link_libraries(${prog} PRIVATE
    BubbleFlow::Filters BubbleFlow::Readers
    VTK::TestingRendering VTK::RenderingCore VTK::RenderingOpenGL2
    VTK::InteractionStyle VTK::RenderingFreeType VTK::IOImage VTK::ImagingCore
    VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel
    VTK::FiltersSources VTK::FiltersGeneral VTK::FiltersCore VTK::CommonDataModel)
  target_compile_definitions(${prog} PRIVATE
    BUBBLEFLOW_DATA_DIR="${BUBBLEFLOW_DATA_DIR}"
    BUBBLEFLOW_BASELINE_DIR="${BUBBLEFLOW_BASELINE_DIR}"
    BUBBLEFLOW_TEST_TEMP_DIR="${BUBBLEFLOW_TEST_TEMP_DIR}")
  # Registers the OpenGL2 render window factory (and friends) in main().
  vtk_module_autoinit(TARGETS ${prog}
    MODULES VTK::RenderingOpenGL2 VTK::InteractionStyle VTK::RenderingFreeType)
endforeach ()

# One test per image: name -> program and arguments.
set(rendering_tests Rendering.DriverField Rendering.Bubble3D Rendering.BubbleFilm Rendering.Foam3D
  Rendering.FoamOnTarget3D)
set(Rendering.DriverField_command $<TARGET_FILE:RenderDriverField>)
set(Rendering.Bubble3D_command $<TARGET_FILE:RenderBubble3D>)
set(Rendering.BubbleFilm_command $<TARGET_FILE:RenderBubbleFilm>)
set(Rendering.Foam3D_command $<TARGET_FILE:RenderFoam3D>)
set(Rendering.FoamOnTarget3D_command $<TARGET_FILE:RenderFoamOnTarget3D>)
file(GLOB target_pngs CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/Data/Targets/*.png")
list(SORT target_pngs)
foreach (png IN LISTS target_pngs)
  get_filename_component(target_name "${png}" NAME_WE)
  list(APPEND rendering_tests Rendering.BubbleOnTarget.${target_name})
  set(Rendering.BubbleOnTarget.${target_name}_command
    $<TARGET_FILE:RenderBubbleOnTarget> ${target_name})
endforeach ()

foreach (test IN LISTS rendering_tests)
  if (XVFB_RUN)
    add_test(NAME ${test}
      COMMAND "${XVFB_RUN}" -a -s "-screen 0 1280x1024x24 -noreset" ${${test}_command})
    set_tests_properties(${test} PROPERTIES
      TIMEOUT 300
      LABELS "rendering"
      # vtkTesting reports some problems only as text
      FAIL_REGULAR_EXPRESSION "(^|\n)ERROR: ")
  else ()
    # Never drop the rendering tests silently: fail loudly instead.
    add_test(NAME ${test}
      COMMAND "${CMAKE_COMMAND}" -E echo
        "ERROR: xvfb-run not found; ${test} needs an X server (install xvfb) and cannot run")
    set_tests_properties(${test} PROPERTIES
      FAIL_REGULAR_EXPRESSION "ERROR: xvfb-run not found"
      LABELS "rendering")
  endif ()
endforeach ()
