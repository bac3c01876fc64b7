#!/usr/bin/env bash
# Configures and builds the testbed (Release) into ${BUILD_DIR:-build}. Extra arguments go to CMake.
# Usage: [BUILD_TARGETS="vfsd ..."] scripts/build.sh [-DVFSD_BUILD_BENCH=OFF ...]
#   BUILD_TARGETS: build only these targets (default: all).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
jobs="${JOBS:-$(nproc)}"
mkdir -p "$build"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" "$@" > "$build/configure.log" 2>&1 \
  || { cat "$build/configure.log" >&2; echo "build: configure failed (log: $build/configure.log)" >&2; exit 1; }
if [ -n "${BUILD_TARGETS:-}" ]; then
  # shellcheck disable=SC2086
  cmake --build "$build" -j "$jobs" --target $BUILD_TARGETS
else
  cmake --build "$build" -j "$jobs"
fi
