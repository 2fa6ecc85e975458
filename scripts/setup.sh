#!/usr/bin/env bash
# setup.sh: install the build dependencies (Debian 12 packages) when they are missing, then configure and build
# libsph, its plugins, apps and tests (Release, Ninja) into build/.
#
#   scripts/setup.sh                 # from anywhere; works on a fresh Debian 12 machine
#   BUILD_DIR=build-foo scripts/setup.sh
#
# Environment: BUILD_DIR (default: build, relative to the repository root), BUILD_TYPE (default: Release),
# JOBS (parallel build jobs, default: ninja's choice), SPH_SKIP_DEPS=1 (do not check/install packages).
# Packages are checked with dpkg -s; apt-get update and apt-get install run only if something is missing, through
# sudo when not root.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

BUILD_DIR=${BUILD_DIR:-build}
BUILD_TYPE=${BUILD_TYPE:-Release}
packages=(cmake ninja-build g++ pkg-config libgtest-dev
          libeigen3-dev libnanoflann-dev libyaml-cpp-dev libvtk9-dev libmuparser-dev libhypre-dev libtrilinos-zoltan-dev
          python3-matplotlib)

installed() { dpkg -s "$1" 2>/dev/null | grep -q '^Status: install ok installed'; }

if [[ "${SPH_SKIP_DEPS:-0}" != 1 ]]; then
  if ! command -v dpkg >/dev/null 2>&1; then
    echo "setup.sh: no dpkg (not Debian/Ubuntu): install these packages' equivalents yourself: ${packages[*]}" >&2
  else
    missing=()
    for p in "${packages[@]}"; do installed "$p" || missing+=("$p"); done
    if ((${#missing[@]})); then
      echo "setup.sh: installing missing packages: ${missing[*]}"
      sudo=()
      if [[ $(id -u) -ne 0 ]]; then
        if command -v sudo >/dev/null 2>&1; then
          sudo=(sudo)
        else
          echo "setup.sh: not root and no sudo: install these packages as root: ${missing[*]}" >&2
          exit 1
        fi
      fi
      "${sudo[@]}" apt-get update
      "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
    else
      echo "setup.sh: all required packages are installed"
    fi
  fi
fi

cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE="$BUILD_TYPE"
if [[ -n "${JOBS:-}" ]]; then
  cmake --build "$BUILD_DIR" --parallel "$JOBS"
else
  cmake --build "$BUILD_DIR"
fi
echo "setup.sh: built into $BUILD_DIR (run: $BUILD_DIR/bin/sphRun -case cases/lidDrivenCavityRe1000 -endTime 5)"
