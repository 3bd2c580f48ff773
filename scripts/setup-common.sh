#!/usr/bin/env bash
# Shared set-up for scripts/run-demo and scripts/run-tests: installs the Debian packages that are
# missing (and only those), then configures and builds graspctl with CMake into build/.
# Sourced, not run. Honours BUILD_DIR, BUILD_TYPE (default Release) and GRASPCTL_CMAKE_ARGS.
# configure_and_build_in builds elsewhere (scripts/run-tests: the sanitizer build).
set -euo pipefail

GRASPCTL_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$GRASPCTL_ROOT/build}"
BUILD_TYPE="${BUILD_TYPE:-Release}"

# what building and running graspctl needs
GRASPCTL_BUILD_PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libode-dev libccd-dev libsqlite3-dev sqlite3 libncurses-dev
  libosmesa6-dev libpng-dev libfreetype-dev fonts-dejavu-core
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libfmt-dev libqhull-dev
)
# what the test suite needs on top: the test frameworks, a terminal for the console tests,
# Open MPI for graspctl-mpi and its tests under mpirun (optional for a build: without it
# graspctl-mpi refuses to run), MuJoCo for the second physics engine (optional too: without it
# the engine 'mujoco' is refused), a real kernel with CAN under qemu for the CAN bus tests, and
# clang with its sanitizer and libFuzzer run-time libraries and the symbolizer for the sanitizer
# build (build-sanitize/)
GRASPCTL_TEST_PACKAGES=(
  googletest libgtest-dev libgmock-dev libbenchmark-dev tmux can-utils
  libopenmpi-dev openmpi-bin libmujoco-dev
  qemu-system-x86 linux-image-amd64 busybox-static cpio gzip kmod
  clang-format clang-tidy
  clang-14 libclang-rt-14-dev llvm-14
)

# install_missing PKG...: apt-get install only the packages dpkg does not list as installed
install_missing() {
  local missing=() p
  for p in "$@"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
      missing+=("$p")
    fi
  done
  if [ ${#missing[@]} -eq 0 ]; then
    return 0
  fi
  echo "graspctl: installing missing packages: ${missing[*]}"
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then sudo=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -q || true
  "${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
}

# configure_and_build [CMAKE_ARGS...]: configure build/ (once) and build every target
configure_and_build() {
  configure_and_build_in "$BUILD_DIR" -DCMAKE_BUILD_TYPE="$BUILD_TYPE" "$@"
}

# configure_and_build_in DIR [CMAKE_ARGS...]: the same in the build directory DIR
configure_and_build_in() {
  local dir="$1"
  shift
  cmake -S "$GRASPCTL_ROOT" -B "$dir" -G Ninja ${GRASPCTL_CMAKE_ARGS:-} "$@"
  cmake --build "$dir" --parallel "$(nproc)"
}
