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
  cmake ninja-build g++ clang libclang-rt-14-dev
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
