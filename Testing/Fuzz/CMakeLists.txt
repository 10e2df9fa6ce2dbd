# libFuzzer targets on the VTK-free cores. Configured only by the fuzz-only
# branch of the top-level CMakeLists.txt (BUBBLEFLOW_FUZZ=ON, clang, own build
# dir), which already compiles the cores with
# -fsanitize=fuzzer-no-link,address,undefined. They link the core libraries
# and OpenCV only, never VTK.
#
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DBUBBLEFLOW_FUZZ=ON
#   cmake --build build-fuzz
#   build-fuzz/bin/FuzzBubbleSolver -max_total_time=60 <scratch-dir> Testing/Fuzz/corpus/FuzzBubbleSolver
#
# scripts/test --sanitize does this for every target (scripts/common.sh,
# bf_fuzz). Each corpus directory holds the seeds and every crash reproducer
# found so far; the ctest tests below replay them (no mutation), so a fixed
# crash stays fixed.
set(bubbleflow_fuzz_targets
  FuzzTargetImageDecoder BubbleFlow::ReadersCore
  FuzzMeshFileCheck BubbleFlow::ReadersCore
  FuzzBubbleSolver BubbleFlow::FiltersCore
  FuzzSurfaceSolver BubbleFlow::FiltersCore)

while (bubbleflow_fuzz_targets)
  list(POP_FRONT bubbleflow_fuzz_targets name lib)
  add_executable(${name} ${name}.cxx)
  target_link_libraries(${name} PRIVATE ${lib})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_test(NAME Fuzz.${name}.Corpus
    COMMAND ${name} -runs=0 -rss_limit_mb=2048 -timeout=30
      "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}")
  set_tests_properties(Fuzz.${name}.Corpus PROPERTIES TIMEOUT 300
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endwhile ()
