# README's pictures (scripts/gallery): the user's command as written, run
# from a working directory outside the source tree with ctest's own
# environment, then check_gallery.py looks at what it drew (sizes, the blue
# bubble on the gray outline in every cell, the DriverField inset, the
# strip's circle-to-star frames, the GIF's frames, the motion and morph
# strips, the 3D film's colours, the 3D foam's gold borders and relaxation,
# the 2D word's open counters and the moving foam, check_gallery_foam.py)
# and at a bad-input run.
# scripts/gallery starts its own Xvfb (xvfb-run -a -n 181), so the checker
# needs no display; it needs numpy and matplotlib, hence pvpython.
find_program(FFPROBE_EXECUTABLE ffprobe)
if (NOT XVFB_RUN OR NOT FFPROBE_EXECUTABLE)
  message(STATUS "BubbleFlow: Pictures tests disabled (need xvfb-run and ffmpeg)")
  return ()
endif ()

set(pictures_temp "${BUBBLEFLOW_TEST_TEMP_DIR}/pictures")
file(MAKE_DIRECTORY "${pictures_temp}/cwd")
# Three targets (a round one, one with corners, the star) and a 6-frame GIF
# keep the test near 20 s (plus about 15 s for the 3D foam of foam3d.png and 30-60 s for the 3D word of word3d.png and
# about 10 s for word.png and foam_motion.png);
# the full gallery is the same code per target.
add_test(NAME Pictures.Gallery
  COMMAND ${PVPYTHON_EXECUTABLE} "${CMAKE_CURRENT_SOURCE_DIR}/check_gallery.py"
    --gallery "${PROJECT_SOURCE_DIR}/scripts/gallery"
    --out "${pictures_temp}/gallery"
    --targets circle letter_L star
    --flow star
    --gif-frames 6
    --ffprobe "${FFPROBE_EXECUTABLE}"
  WORKING_DIRECTORY "${pictures_temp}/cwd")
# RESOURCE_LOCK: concurrent `xvfb-run -a` calls can pick the same display
# (see Testing/GUI/CMakeLists.txt).
set_tests_properties(Pictures.Gallery PROPERTIES TIMEOUT 600 RESOURCE_LOCK bubbleflow_xvfb)
# scripts/gallery builds and uses build/ (BF_BUILD in scripts/common.sh); a
# test of another build tree must run that tree's plugin, not configure and
# build a second tree in build/.
get_filename_component(pictures_default_build "${PROJECT_SOURCE_DIR}/build" REALPATH)
get_filename_component(pictures_this_build "${PROJECT_BINARY_DIR}" REALPATH)
if (NOT pictures_this_build STREQUAL pictures_default_build)
  set_tests_properties(Pictures.Gallery PROPERTIES ENVIRONMENT "BF_BUILD=${PROJECT_BINARY_DIR}")
endif ()
