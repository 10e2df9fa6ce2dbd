# The documentation as a user reads it (Testing/Docs/test_docs.py): the
# commands of README.md and docs/*.md are each run by a named test or by a
# ./scripts/bench-all section, the measured tables carry their commit and
# load, and the pvpython examples run as written.
find_package(Python3 COMPONENTS Interpreter QUIET)
if (Python3_EXECUTABLE)
  set(docs_python "${Python3_EXECUTABLE}")
else ()
  set(docs_python "${PVPYTHON_EXECUTABLE}")
endif ()
set(docs_test "${CMAKE_CURRENT_SOURCE_DIR}/test_docs.py")
add_test(NAME Docs.Commands
  COMMAND ${docs_python} ${docs_test} commands "${PROJECT_SOURCE_DIR}" "${PROJECT_BINARY_DIR}")
add_test(NAME Docs.Tables
  COMMAND ${docs_python} ${docs_test} tables "${PROJECT_SOURCE_DIR}")
add_test(NAME Docs.PythonExamples
  COMMAND ${docs_python} ${docs_test} python "${PROJECT_SOURCE_DIR}" "${PVPYTHON_EXECUTABLE}")
set_tests_properties(Docs.Commands Docs.Tables Docs.PythonExamples PROPERTIES TIMEOUT 900)
