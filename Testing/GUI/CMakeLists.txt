# Tests of what a user runs by hand: the ParaView GUI with the plugin and the
# example state (Data/Examples/bubbleflow_star.py), the same state in pvbatch,
# and the scripts/batch.py example. All render, so all run under Xvfb.
find_program(PARAVIEW_EXECUTABLE paraview)

if (NOT XVFB_RUN OR NOT PVPYTHON_EXECUTABLE OR NOT PVBATCH_EXECUTABLE OR NOT PARAVIEW_EXECUTABLE)
  message(STATUS "BubbleFlow: GUI tests disabled (need xvfb-run, paraview, pvpython and pvbatch)")
  return ()
endif ()

get_filename_component(bubbleflow_plugin_dir "${BUBBLEFLOW_PLUGIN_FILE}" DIRECTORY)
set(gui_state "${PROJECT_SOURCE_DIR}/Data/Examples/bubbleflow_star.py")
set(gui_baseline "${PROJECT_SOURCE_DIR}/Data/Baselines/bubbleflow_star_last_frame.png")
# vtkTesting's thresholded error, summed over the 512 x 512 screenshot (not
# normalised). Identical software-rendered runs score 0; a bubble a few
# frames early, or a 3 x 3 patch, scores well above it.
set(gui_threshold 0.15)
set(gui_temp "${BUBBLEFLOW_TEST_TEMP_DIR}/gui")
# -noreset: by default Xvfb resets whenever its last client disconnects, and
# refuses connections meanwhile. ParaView opens and closes a probe window
# (OpenGL capability check) before its real one, so without -noreset the real
# window sometimes finds no server: "bad X server connection", SIGABRT.
# Each test searches for a free display from its own number (-n before -a)
# so back-to-back tests do not reuse a display that is still shutting down.
# -e keeps Xvfb's own messages.
function (bubbleflow_gui_xvfb var first_display name)
  set(${var} ${XVFB_RUN} -n ${first_display} -a -s "-screen 0 1280x1024x24 -noreset"
    -e "${gui_temp}/xvfb-${name}.log" PARENT_SCOPE)
endfunction ()
file(MAKE_DIRECTORY "${gui_temp}/home")
# Concurrent `xvfb-run -a` calls can pick the same display number; these
# tests never run at the same time as each other.
set(gui_lock RESOURCE_LOCK bubbleflow_xvfb)

# The real GUI: paraview loads the plugin from PV_PLUGIN_PATH, runs
# gui_session_test.py (--script), which checks the proxies and loads the
# state, goes to the last frame and saves a screenshot; an empty QtTesting
# playback then lets --exit quit normally. run_gui_test.py fails on a crash,
# a hang, any failed check, or a screenshot off the baseline.
bubbleflow_gui_xvfb(gui_xvfb 151 paraview)
add_test(NAME GUI.ParaViewLoadsPluginAndState
  COMMAND ${gui_xvfb} ${PVPYTHON_EXECUTABLE} "${CMAKE_CURRENT_SOURCE_DIR}/run_gui_test.py"
    --paraview "${PARAVIEW_EXECUTABLE}"
    --state "${gui_state}"
    --baseline "${gui_baseline}"
    --threshold ${gui_threshold}
    --size 512
    --out "${gui_temp}/paraview")
set_tests_properties(GUI.ParaViewLoadsPluginAndState PROPERTIES
  ENVIRONMENT "PV_PLUGIN_PATH=${bubbleflow_plugin_dir};HOME=${gui_temp}/home"
  TIMEOUT 300 ${gui_lock})

# The same state without a GUI: pvbatch builds the scene and the final frame,
# and its render matches the GUI's baseline.
bubbleflow_gui_xvfb(gui_xvfb 161 pvbatch)
add_test(NAME GUI.PvbatchLoadsState
  COMMAND ${gui_xvfb} ${PVBATCH_EXECUTABLE} "${CMAKE_CURRENT_SOURCE_DIR}/pvbatch_state_test.py"
    --state "${gui_state}"
    --baseline "${gui_baseline}"
    --threshold ${gui_threshold}
    --size 512
    --out "${gui_temp}/pvbatch")
set_tests_properties(GUI.PvbatchLoadsState PROPERTIES
  ENVIRONMENT "PV_PLUGIN_PATH=${bubbleflow_plugin_dir};HOME=${gui_temp}/home"
  TIMEOUT 300 ${gui_lock})

# scripts/batch.py on two shipped targets, plus its failure reporting.
bubbleflow_gui_xvfb(gui_xvfb 171 batch)
add_test(NAME GUI.BatchExample
  COMMAND ${gui_xvfb} ${PVPYTHON_EXECUTABLE} "${CMAKE_CURRENT_SOURCE_DIR}/check_batch.py"
    --pvbatch "${PVBATCH_EXECUTABLE}"
    --out "${gui_temp}/batch"
    "${PROJECT_SOURCE_DIR}/Data/Targets/star.png"
    "${PROJECT_SOURCE_DIR}/Data/Targets/heart.png")
set_tests_properties(GUI.BatchExample PROPERTIES
  ENVIRONMENT "BUBBLEFLOW_PLUGIN=${BUBBLEFLOW_PLUGIN_FILE};HOME=${gui_temp}/home"
  TIMEOUT 300 ${gui_lock})
