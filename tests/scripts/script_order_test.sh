#!/usr/bin/env bash
# The README's two commands in a newcomer's order (issue 19): scripts/run.sh configures build/ with
# tests and benchmarks off, then scripts/test.sh must turn them on again in the same CMake cache and
# run tests (ctest --no-tests=error). Runs the real run.sh, test.sh and build.sh with real CMake and
# ctest on a stand-in project of two options and one test (seconds instead of a rebuild), then checks
# that the same test.sh without its configure flags fails, so this test can fail.
# Usage: script_order_test.sh REPO_ROOT
set -euo pipefail
repo="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

make_root() {  # $1: folder; a copy of the scripts over the stand-in project
  local r="$1"
  mkdir -p "$r/scripts" "$r/experiments/scenarios"
  cp "$repo/scripts/run.sh" "$repo/scripts/test.sh" "$repo/scripts/build.sh" "$r/scripts/"
  printf '#!/usr/bin/env bash\nexit 0\n' > "$r/scripts/setup.sh"   # packages: not this test's subject
  chmod +x "$r/scripts/"*.sh
  cat > "$r/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.16)
project(script_order NONE)
option(VFSD_BUILD_TESTS "tests" ON)
option(VFSD_BUILD_BENCH "benchmarks" ON)
option(VFSD_BUILD_PYTHON "module" OFF)
add_custom_target(vfsd)
file(WRITE "${CMAKE_BINARY_DIR}/bin/vfsd" "#!/bin/sh\nexit 0\n")
file(CHMOD "${CMAKE_BINARY_DIR}/bin/vfsd" PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE)
if(VFSD_BUILD_TESTS)
  enable_testing()
  add_test(NAME script_order_probe COMMAND "${CMAKE_COMMAND}" -E echo probe-ran)
endif()
CMAKE
}

cache_value() { sed -n "s/^$2:BOOL=//p" "$1/build/CMakeCache.txt"; }

# 1. run.sh, then test.sh: the tests are configured back on and the probe runs.
make_root "$tmp/a"
unset BUILD_DIR OUT_DIR
"$tmp/a/scripts/run.sh" > "$tmp/a/run.log" 2>&1 || { cat "$tmp/a/run.log"; echo "FAIL: run.sh"; exit 1; }
[ "$(cache_value "$tmp/a" VFSD_BUILD_TESTS)" = OFF ] || { echo "FAIL: run.sh did not configure tests off"; exit 1; }
# run.sh configures the libraries as test.sh does (PIC for the Python module), so test.sh reuses them.
[ "$(cache_value "$tmp/a" VFSD_BUILD_PYTHON)" = ON ] || { echo "FAIL: run.sh configured VFSD_BUILD_PYTHON differently from test.sh"; exit 1; }
"$tmp/a/scripts/test.sh" > "$tmp/a/test.log" 2>&1 || { cat "$tmp/a/test.log"; echo "FAIL: test.sh after run.sh"; exit 1; }
[ "$(cache_value "$tmp/a" VFSD_BUILD_TESTS)" = ON ] || { echo "FAIL: test.sh left VFSD_BUILD_TESTS off"; exit 1; }
[ "$(cache_value "$tmp/a" VFSD_BUILD_BENCH)" = ON ] || { echo "FAIL: test.sh left VFSD_BUILD_BENCH off"; exit 1; }
grep -q "script_order_probe" "$tmp/a/test.log" || { cat "$tmp/a/test.log"; echo "FAIL: test.sh ran no test"; exit 1; }

# 2. The same order with test.sh's configure flags removed must fail (ctest finds no test).
make_root "$tmp/b"
sed -i 's/ -DVFSD_BUILD_TESTS=ON -DVFSD_BUILD_BENCH=ON//' "$tmp/b/scripts/test.sh"
! grep -q 'build.sh" -DVFSD_BUILD_TESTS=ON' "$tmp/b/scripts/test.sh" || { echo "FAIL: could not strip the flags"; exit 1; }
"$tmp/b/scripts/run.sh" > "$tmp/b/run.log" 2>&1 || { cat "$tmp/b/run.log"; echo "FAIL: run.sh (b)"; exit 1; }
if "$tmp/b/scripts/test.sh" > "$tmp/b/test.log" 2>&1; then
  cat "$tmp/b/test.log"; echo "FAIL: test.sh without its flags passed after run.sh (ctest ran nothing)"; exit 1
fi
echo "script order: run.sh then test.sh runs the tests; without test.sh's flags it fails"
