# Tests of what a user runs by hand: the ParaView GUI with the plugin and the
# example states (Data/Examples/*.py), the user's day of README, the star
# state in pvbatch, and the scripts/batch.py example. All render, so all run
# under Xvfb; the GUI ones drive paraview through the X server (xdotool,
# xwd from x11-apps: scripts/common.sh installs both).
find_program(PARAVIEW_EXECUTABLE paraview)
find_program(XDOTOOL_EXECUTABLE xdotool)
find_program(XWD_EXECUTABLE xwd)

if (NOT XVFB_RUN OR NOT PVPYTHON_EXECUTABLE OR NOT PVBATCH_EXECUTABLE OR NOT PARAVIEW_EXECUTABLE
    OR NOT XDOTOOL_EXECUTABLE OR NOT XWD_EXECUTABLE)
  message(STATUS "BubbleFlow: GUI tests disabled (need xvfb-run, paraview, pvpython, pvbatch, "
    "xdotool and xwd; ./scripts/test installs them)")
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

# The real GUI, every documented way in, for every example state in
# Data/Examples/: `paraview --state=FILE`, `paraview --script=FILE` and
# File > Load State, each from a working directory outside the repository,
# with the plugin from PV_PLUGIN_PATH alone. run_documented_command.py works
# the GUI through the X server (xdotool clicks and keys, xwd pictures of the
# window) and judges the render view: the bubble at the first frame, Play,
# the curve on the target's outline at the last frame, the baseline
# Data/Baselines/gui_<state>_last_frame.png, and a clean Ctrl+Q.
file(GLOB gui_examples "${PROJECT_SOURCE_DIR}/Data/Examples/*.py")
set(gui_display 121)
foreach (example IN LISTS gui_examples)
  get_filename_component(example_name "${example}" NAME_WE)
  # A state may list the ways it is tested in ("# GUI ways: state"): the
  # --script and Load State ways run the same self-locating and plugin
  # loading code in every state, and each way costs a GUI run (about 35 s
  # serialised on the lock), so they are exercised on the star, motion and
  # morph states and the newer states are opened with --state.
  set(ways state script load-state)
  file(STRINGS "${example}" ways_line REGEX "^# GUI ways:")
  if (ways_line)
    string(REGEX REPLACE "^# GUI ways: *" "" ways "${ways_line}")
    string(REPLACE " " ";" ways "${ways}")
  endif ()
  foreach (way IN LISTS ways)
    string(REPLACE "load-state" "LoadState" way_name "${way}")
    string(REPLACE "state" "State" way_name "${way_name}")
    string(REPLACE "script" "Script" way_name "${way_name}")
    set(test_name "GUI.${example_name}.${way_name}")
    bubbleflow_gui_xvfb(gui_xvfb ${gui_display} "${example_name}-${way}")
    math(EXPR gui_display "${gui_display} + 1")
    add_test(NAME ${test_name}
      COMMAND ${gui_xvfb} ${PVPYTHON_EXECUTABLE} "${CMAKE_CURRENT_SOURCE_DIR}/run_documented_command.py"
        --way ${way}
        --example "${example}"
        --paraview "${PARAVIEW_EXECUTABLE}"
        --baseline "${PROJECT_SOURCE_DIR}/Data/Baselines/gui_${example_name}_last_frame.png"
        --threshold ${gui_threshold}
        --out "${gui_temp}/${example_name}-${way}")
    set_tests_properties(${test_name} PROPERTIES
      ENVIRONMENT "PV_PLUGIN_PATH=${bubbleflow_plugin_dir}"
      TIMEOUT 400 ${gui_lock})
  endforeach ()
endforeach ()

# README's user's day (open the image with the BubbleFlow reader, Image To
# Driver Field, Bubble Seed on the target, Bubble Flow, Play, Save
# Animation, Save Data) in the paraview executable, judged on the saved
# files and the X server's picture of the GUI at the end.
bubbleflow_gui_xvfb(gui_xvfb 141 userday)
add_test(NAME GUI.UserDay
  COMMAND ${gui_xvfb} ${PVPYTHON_EXECUTABLE} "${CMAKE_CURRENT_SOURCE_DIR}/run_user_day.py"
    --paraview "${PARAVIEW_EXECUTABLE}"
    --target "${PROJECT_SOURCE_DIR}/Data/Targets/heart.png"
    --baseline "${PROJECT_SOURCE_DIR}/Data/Baselines/gui_user_day_last_frame.png"
    --threshold ${gui_threshold}
    --out "${gui_temp}/userday")
set_tests_properties(GUI.UserDay PROPERTIES
  ENVIRONMENT "PV_PLUGIN_PATH=${bubbleflow_plugin_dir}"
  TIMEOUT 500 ${gui_lock})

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
