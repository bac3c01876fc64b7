#!/usr/bin/env bash
# Installs the dependencies, builds everything (Release, tests and benchmarks) and runs the test suite.
# Usage: scripts/test.sh [--sanitize | --sanitize-subset]
#   --sanitize         ASan + UBSan build of the whole tree and the whole test suite in build-sanitize
#   --sanitize-subset  ASan + UBSan build of the `vfsd` tool and the input-facing test suites only (core,
#                      mesh, field, deform, scenario, sweep, the CLI and reliability tests) in
#                      build-sanitize: the part of the suite that parses files and runs the deformer, at a
#                      fraction of the time (what CI runs; see README "Testing").
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
sanitize=0
subset=0
for arg in "$@"; do
  case "$arg" in
    --sanitize) sanitize=1 ;;
    --sanitize-subset) sanitize=1; subset=1 ;;
    *) echo "test.sh: unknown argument '$arg' (valid: --sanitize, --sanitize-subset)" >&2; exit 2 ;;
  esac
done
"$root/scripts/setup.sh"
exclude=""
if [ $sanitize -eq 1 ]; then
  export BUILD_DIR="${BUILD_DIR:-$root/build-sanitize}"
  flags=(-DVFSD_SANITIZE=ON -DVFSD_BUILD_TESTS=ON -DVFSD_BUILD_BENCH=OFF)
  if [ $subset -eq 1 ]; then
    # Same configure as scripts/build.sh, then only the subset's targets.
    mkdir -p "$BUILD_DIR"
    cmake -S "$root" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" "${flags[@]}" > "$BUILD_DIR/configure.log" 2>&1 \
      || { cat "$BUILD_DIR/configure.log" >&2; echo "test: configure failed (log: $BUILD_DIR/configure.log)" >&2; exit 1; }
    targets=()
    # The target list is read once: `cmake ... help | grep -q` under pipefail fails whenever grep exits
    # before cmake has written everything (SIGPIPE), which silently dropped most targets.
    help="$(cmake --build "$BUILD_DIR" --target help 2>/dev/null || true)"
    for t in vfsd vfsd_core_test vfsd_mesh_test vfsd_field_test vfsd_deform_test vfsd_scenario_test \
             vfsd_sweep_test vfsd_cli_test vfsd_reliability_test; do
      # Only targets this configuration has (a module may be skipped or not written yet).
      if grep -q "\.\.\. $t\$" <<< "$help"; then targets+=("$t"); fi
    done
    echo "test: sanitizer subset: ${targets[*]}"
    cmake --build "$BUILD_DIR" -j "${JOBS:-$(nproc)}" --target "${targets[@]}"
    # gtest_discover_tests registers "<target>_NOT_BUILT" for the executables left out; the package
    # and Python tests need the whole build (cmake --install, the module). The two accuracy tests against
    # a 2000-step RK4 reference of every support vertex are pure arithmetic on fixed arrays (no input, no
    # allocation that varies) and took two of the subset's five minutes under the sanitizers; the normal
    # build runs them. So do three refinement tests that refine the same cylinder four or five times each
    # (213 s and 96 s under the sanitizers for the first two): the noise floor and deformed-length cuts
    # run there in Refinement.TerminatesConformingWithTheRestGeometryAndRegions; the coherent re-run
    # (RunsANoiseLimitedRefinement...) reuses the integrator and bisection code that test reaches.
    exclude="_NOT_BUILT|^package_|^python_|Integrator.Dopri5MeetsItsToleranceOnTheCylinderBend|LaneDriver.AccurateAgainstRk4Reference"
    exclude+="|Refinement.CutsFacesAcrossTheirDeformedLength|Refinement.MeasuresItsNoiseFloorAndSplitsNoRelativeOrNormalEdgeBelowIt"
    exclude+="|Refinement.RunsANoiseLimitedRefinementAgainOnOneStepSequence"
  else
    "$root/scripts/build.sh" "${flags[@]}"
  fi
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1" UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
         LSAN_OPTIONS="suppressions=$root/tests/sanitizers/lsan.supp:print_suppressions=0"
else
  export BUILD_DIR="${BUILD_DIR:-$root/build}"
  # Tests and benchmarks on explicitly: scripts/run.sh configures the same folder with both off, and the
  # CMake cache would keep that.
  # The Python module too (its pytest suite is a ctest test; README "Using the testbed as a library").
  "$root/scripts/build.sh" -DVFSD_BUILD_TESTS=ON -DVFSD_BUILD_BENCH=ON -DVFSD_BUILD_PYTHON=ON
fi
cd "$BUILD_DIR"
if [ -n "$exclude" ]; then
  ctest --output-on-failure --no-tests=error -j "${JOBS:-$(nproc)}" --timeout 600 -E "$exclude"
else
  ctest --output-on-failure --no-tests=error -j "${JOBS:-$(nproc)}" --timeout 600
fi
