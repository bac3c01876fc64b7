#!/usr/bin/env bash
# Installs the dependencies, builds everything (Release, tests and benchmarks) and runs the test suite.
# Usage: scripts/test.sh [--sanitize]    (--sanitize: ASan + UBSan build in build-sanitize)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
sanitize=0
for arg in "$@"; do
  case "$arg" in
    --sanitize) sanitize=1 ;;
    *) echo "test.sh: unknown argument '$arg' (valid: --sanitize)" >&2; exit 2 ;;
  esac
done
"$root/scripts/setup.sh"
if [ $sanitize -eq 1 ]; then
  export BUILD_DIR="${BUILD_DIR:-$root/build-sanitize}"
  "$root/scripts/build.sh" -DVFSD_SANITIZE=ON -DVFSD_BUILD_BENCH=OFF
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1" UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
else
  export BUILD_DIR="${BUILD_DIR:-$root/build}"
  "$root/scripts/build.sh"
fi
cd "$BUILD_DIR"
ctest --output-on-failure -j "${JOBS:-$(nproc)}" --timeout 600
