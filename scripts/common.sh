# Shared set-up for scripts/test, scripts/demo and scripts/bench-quality.
# Sourced, not executed. Installs missing Debian packages and builds into build/.
set -euo pipefail

BF_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BF_BUILD="${BF_BUILD:-$BF_ROOT/build}"

# The full package set (see ../shared/docs/PLATFORM.md). libvtk9-dev is
# deliberately absent: it conflicts with python3-paraview.
BF_PACKAGES=(
  paraview paraview-dev python3-paraview libopencv-dev libgtest-dev
  libbenchmark-dev xvfb xauth qtbase5-dev qttools5-dev libqt5svg5-dev
  qtxmlpatterns5-dev-tools libutfcpp-dev libopenmpi-dev openmpi-bin liblz4-dev
  libdouble-conversion-dev liblzma-dev libexpat1-dev zlib1g-dev
  libfreetype-dev libjpeg-dev libtiff-dev libpng-dev libeigen3-dev
  libglew-dev libgl-dev libx11-dev libxt-dev python3-dev libxml2-dev
  cmake ninja-build g++ clang libclang-rt-14-dev libomp-dev
  ffmpeg x11-apps xdotool
  fonts-dejavu-core
)

bf_log() { printf '[bubbleflow] %s\n' "$*" >&2; }

bf_ensure_packages() {
  local missing=()
  for p in "${BF_PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  if ((${#missing[@]})); then
    bf_log "installing missing packages: ${missing[*]}"
    local SUDO=""
    if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
    export DEBIAN_FRONTEND=noninteractive
    $SUDO apt-get update
    $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
  fi
}

bf_build() {
  local build_dir="${1:-$BF_BUILD}"; shift || true
  if [ ! -f "$build_dir/build.ninja" ]; then
    cmake -S "$BF_ROOT" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@"
  fi
  cmake --build "$build_dir" -j "$(nproc)"
}

# --- Sanitizer and fuzz builds (scripts/test --sanitize) -------------------
# build-asan/: the C++ tests with AddressSanitizer + UndefinedBehaviorSanitizer
# (g++). No plugin (pvpython is not instrumented, so an ASan plugin cannot be
# loaded into it) and no benchmarks. build-fuzz/: the VTK-free cores and the
# libFuzzer targets (clang). Neither touches build/.
BF_ASAN_BUILD="${BF_ASAN_BUILD:-$BF_ROOT/build-asan}"
BF_FUZZ_BUILD="${BF_FUZZ_BUILD:-$BF_ROOT/build-fuzz}"
# Seconds of fuzzing per target (0: only replay the corpus).
BF_FUZZ_SECONDS="${BF_FUZZ_SECONDS:-60}"
# Tests run without LeakSanitizer (ctest -R regular expression), still with
# ASan and UBSan. Rendering.*: under Xvfb, Mesa's dlopen()ed GL driver leaves
# two 56-byte calloc blocks at exit that LSan reports as indirect leaks with
# unsymbolizable frames (the driver is already unloaded; LSan attributes the
# addresses to libBubbleFlowFilters although they lie outside its mapping),
# so no narrow suppression can name them. Every other test runs with leaks on
# and needs no suppression. Python.* tests are not configured there (no plugin).
BF_ASAN_NO_LEAK_CHECK="${BF_ASAN_NO_LEAK_CHECK:-^Rendering\\.}"

bf_sanitizer_env() {
  # abort_on_error: a report is a crash ctest sees; detect_leaks: LeakSanitizer
  # at exit. $1 = 0 turns the leak check off (see BF_ASAN_NO_LEAK_CHECK).
  export ASAN_OPTIONS="detect_leaks=${1:-1}:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
}

bf_build_asan() {
  bf_build "$BF_ASAN_BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBUBBLEFLOW_SANITIZE=ON \
    -DBUBBLEFLOW_BUILD_PLUGIN=OFF -DBUBBLEFLOW_BUILD_BENCHMARKS=OFF
}

bf_build_fuzz() {
  if [ ! -f "$BF_FUZZ_BUILD/build.ninja" ]; then
    CC=clang CXX=clang++ cmake -S "$BF_ROOT" -B "$BF_FUZZ_BUILD" -G Ninja \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBUBBLEFLOW_FUZZ=ON
  fi
  cmake --build "$BF_FUZZ_BUILD" -j "$(nproc)"
}

# bf_fuzz TARGET: fuzzes for BF_FUZZ_SECONDS from the checked-in corpus
# (Testing/Fuzz/corpus/TARGET, read-only) plus a scratch corpus in the build
# dir. Fails on any crash, sanitizer report, leak, timeout or OOM; the
# reproducer is left in build-fuzz/fuzz-artifacts/ (copy it into the corpus
# once the bug is fixed).
bf_fuzz() {
  local target="$1"
  local scratch="$BF_FUZZ_BUILD/fuzz-corpus/$target"
  local artifacts="$BF_FUZZ_BUILD/fuzz-artifacts"
  mkdir -p "$scratch" "$artifacts"
  bf_log "fuzzing $target for ${BF_FUZZ_SECONDS}s"
  "$BF_FUZZ_BUILD/bin/$target" -max_total_time="$BF_FUZZ_SECONDS" -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/$target-" \
    "$scratch" "$BF_ROOT/Testing/Fuzz/corpus/$target"
}
