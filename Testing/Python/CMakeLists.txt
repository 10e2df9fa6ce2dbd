# pvpython / pvbatch tests of the built plugin. They load it through
# scripts/bubbleflow_pipeline.py, exactly as the demo and user scripts do.
set(py_env
  "BUBBLEFLOW_PLUGIN=${BUBBLEFLOW_PLUGIN_FILE}"
  "BUBBLEFLOW_TEST_TEMP_DIR=${BUBBLEFLOW_TEST_TEMP_DIR}"
  "PYTHONPATH=${PROJECT_SOURCE_DIR}/scripts"
  "OMPI_ALLOW_RUN_AS_ROOT=1" "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
  "OMPI_MCA_rmaps_base_oversubscribe=1")

function (bubbleflow_add_python_test name script)
  add_test(NAME Python.${name}
    COMMAND ${PVPYTHON_EXECUTABLE} "${CMAKE_CURRENT_SOURCE_DIR}/${script}" ${ARGN})
  set_tests_properties(Python.${name} PROPERTIES ENVIRONMENT "${py_env}" TIMEOUT 600)
endfunction ()

bubbleflow_add_python_test(PluginPipeline test_plugin_pipeline.py)
bubbleflow_add_python_test(TargetMotion test_target_motion.py)
bubbleflow_add_python_test(TextTarget test_text_target.py)
bubbleflow_add_python_test(ReaderSeries test_reader_series.py)
bubbleflow_add_python_test(ReaderStack test_reader_stack.py)
bubbleflow_add_python_test(MorphGoals test_morph_goals.py)
bubbleflow_add_python_test(Morph test_morph.py)
bubbleflow_add_python_test(DemoModes test_demo_modes.py)
bubbleflow_add_python_test(BadMesh test_bad_mesh.py)
bubbleflow_add_python_test(Bubble3D test_bubble3d.py)
bubbleflow_add_python_test(SeedScripts test_seed_scripts.py)
bubbleflow_add_python_test(Foam3D test_foam3d.py)
bubbleflow_add_python_test(DemoFoam3D test_demo_foam3d.py)
bubbleflow_add_python_test(Demo3DMotion test_demo_motion3d.py)

if (PVBATCH_EXECUTABLE AND MPIEXEC_EXECUTABLE)
  set(mpi_dir "${BUBBLEFLOW_TEST_TEMP_DIR}/mpi")
  foreach (ranks 1 2 3)
    if (ranks EQUAL 1)
      set(cmd ${PVBATCH_EXECUTABLE})
    else ()
      set(cmd ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -n ${ranks} ${PVBATCH_EXECUTABLE})
    endif ()
    add_test(NAME Python.MpiPipeline${ranks}
      COMMAND ${cmd} "${CMAKE_CURRENT_SOURCE_DIR}/test_mpi_pipeline.py"
        --out "${mpi_dir}/ranks${ranks}.json" --reference "${mpi_dir}/ranks1.json")
    set_tests_properties(Python.MpiPipeline${ranks} PROPERTIES ENVIRONMENT "${py_env}" TIMEOUT 600)
    if (ranks EQUAL 1)
      set_tests_properties(Python.MpiPipeline1 PROPERTIES FIXTURES_SETUP mpi_reference)
    else ()
      set_tests_properties(Python.MpiPipeline${ranks} PROPERTIES FIXTURES_REQUIRED mpi_reference)
    endif ()
  endforeach ()
  # The same with a 3D target (issue 13): 1 and 2 ranks, bit-identical
  # field pieces and bubble surface.
  foreach (ranks 1 2)
    if (ranks EQUAL 1)
      set(cmd ${PVBATCH_EXECUTABLE})
    else ()
      set(cmd ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -n ${ranks} ${PVBATCH_EXECUTABLE})
    endif ()
    add_test(NAME Python.MpiPipeline3D${ranks}
      COMMAND ${cmd} "${CMAKE_CURRENT_SOURCE_DIR}/test_mpi_pipeline_3d.py"
        --out "${mpi_dir}/ranks${ranks}_3d.json" --reference "${mpi_dir}/ranks1_3d.json")
    set_tests_properties(Python.MpiPipeline3D${ranks} PROPERTIES ENVIRONMENT "${py_env}" TIMEOUT 600)
    if (ranks EQUAL 1)
      set_tests_properties(Python.MpiPipeline3D1 PROPERTIES FIXTURES_SETUP mpi_reference_3d)
    else ()
      set_tests_properties(Python.MpiPipeline3D${ranks} PROPERTIES FIXTURES_REQUIRED mpi_reference_3d)
    endif ()
  endforeach ()
endif ()

# scripts/batch.py under mpiexec exactly as README documents it (no extra
# environment, from a working directory of its own): 1 and 2 ranks give the
# same table and files, each image is simulated by one rank (image k on rank
# k mod 2), and bad images on rank 1 fail alone, exit status 1, no hang.
# batch.py renders final.png, so it runs under Xvfb; the driver is a plain
# Python (a pvpython driver would be an MPI process itself).
if (PVBATCH_EXECUTABLE AND MPIEXEC_EXECUTABLE AND XVFB_RUN)
  find_package(Python3 COMPONENTS Interpreter QUIET)
  if (Python3_EXECUTABLE)
    set(mpi_batch_driver "${Python3_EXECUTABLE}")
  else ()
    set(mpi_batch_driver "${PVPYTHON_EXECUTABLE}")
  endif ()
  set(mpi_batch_targets)
  foreach (target star heart plus crescent)
    list(APPEND mpi_batch_targets "${BUBBLEFLOW_DATA_DIR}/Targets/${target}.png")
  endforeach ()
  add_test(NAME Python.MpiBatch
    COMMAND ${XVFB_RUN} -n 191 -a -s "-screen 0 1280x1024x24 -noreset"
      -e "${BUBBLEFLOW_TEST_TEMP_DIR}/xvfb-mpi-batch.log"
      ${mpi_batch_driver} "${CMAKE_CURRENT_SOURCE_DIR}/test_mpi_batch.py"
      --mpiexec "${MPIEXEC_EXECUTABLE}" --pvbatch "${PVBATCH_EXECUTABLE}"
      --plugin "${BUBBLEFLOW_PLUGIN_FILE}" --work "${BUBBLEFLOW_TEST_TEMP_DIR}/mpi_batch"
      ${mpi_batch_targets})
  # Concurrent `xvfb-run -a` calls can pick the same display (GUI tests).
  set_tests_properties(Python.MpiBatch PROPERTIES TIMEOUT 300 RESOURCE_LOCK bubbleflow_xvfb)
endif ()

# scripts/demo starts its own xvfb-run -a; concurrent xvfb-run calls can
# pick the same display, so the demo test never runs beside another X test.
# (its two --3d runs take about 3 minutes of it)
set_tests_properties(Python.DemoModes PROPERTIES RESOURCE_LOCK bubbleflow_xvfb TIMEOUT 900)
# ./scripts/demo --3d --motion: about 100 s (45 frames of the 96^3 jack).
set_tests_properties(Python.Demo3DMotion PROPERTIES RESOURCE_LOCK bubbleflow_xvfb TIMEOUT 400)
# Bad meshes through ./scripts/demo --3d (issue 21): each run ends at the
# mesh check, before any pipeline, but inside the demo's xvfb-run.
set_tests_properties(Python.BadMesh PROPERTIES RESOURCE_LOCK bubbleflow_xvfb TIMEOUT 600)
