#!/usr/bin/env bash
# One-command check of the GLSL backend (issue 5) on a real GPU, or on llvmpipe where there is none:
# builds with EGL as the GL provider, runs the GPU-vs-CPU parity tests and the GLSL benchmarks, and
# writes their JSON to $OUT (if set) or results/gpu. Budgeted to finish in under 5 minutes.
#
#   scripts/gpu_check.sh                  # build in build-gpu-check, test, bench
#   BUILD_DIR=build-gpu SKIP_BUILD=1 scripts/gpu_check.sh   # reuse an existing build
#   VFSD_GL=osmesa scripts/gpu_check.sh   # another provider
#   BENCH_FILTER=cylinder scripts/gpu_check.sh
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
OUT_DIR="${OUT:-$ROOT/results/gpu}"
BUILD_DIR="${BUILD_DIR:-$ROOT/build-gpu-check}"
JOBS="${JOBS:-$(nproc)}"
export VFSD_GL="${VFSD_GL:-egl}"
BENCH_FILTER="${BENCH_FILTER:-BM_VfsdDeform/}"
BENCH_MIN_TIME="${BENCH_MIN_TIME:-0.2}"
mkdir -p "$OUT_DIR"
START=$(date +%s)
stamp() { echo "[gpu_check +$(( $(date +%s) - START ))s] $*"; }

if [[ "${SKIP_BUILD:-0}" != 1 ]]; then
  stamp "configure $BUILD_DIR (Release, GL on)"
  cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DVFSD_WITH_GL=ON -DVFSD_BUILD_TESTS=ON \
        -DVFSD_BUILD_BENCH=ON ${VFSD_SKIP_MODULES:+-DVFSD_SKIP_MODULES="$VFSD_SKIP_MODULES"} >"$OUT_DIR/configure.log"
  stamp "build vfsd_gpu_test vfsd_bench vfsd (-j$JOBS)"
  cmake --build "$BUILD_DIR" -j "$JOBS" --target vfsd_gpu_test vfsd_bench vfsd >"$OUT_DIR/build.log" 2>&1 ||
    { tail -40 "$OUT_DIR/build.log"; exit 1; }
fi

# Device facts (nvidia-smi where there is one).
{
  echo "date: $(date -u +%FT%TZ)"
  echo "git: $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)"
  echo "VFSD_GL: $VFSD_GL"
  command -v nvidia-smi >/dev/null && nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv || true
} >"$OUT_DIR/device.txt"

stamp "parity tests (VFSD_GL=$VFSD_GL)"
status=0
timeout 150 "$BUILD_DIR/tests/vfsd_gpu_test" --gtest_output="json:$OUT_DIR/gpu_test.json" \
  2>&1 | tee "$OUT_DIR/gpu_test.log" | grep -E '^\[(parity|context|chunking|providers)\]|^\[  (PASSED|FAILED|SKIPPED) |FAILED' || true
[[ ${PIPESTATUS[0]} -eq 0 ]] || status=1

stamp "one report through the CLI"
"$BUILD_DIR/bin/vfsd" deform "$ROOT/experiments/scenarios/cylinder_bend90.json" --method vfsd-glsl \
  --report "$OUT_DIR/report_cylinder_bend90_glsl.json" --quiet || status=1

stamp "benchmarks ($BENCH_FILTER, min time ${BENCH_MIN_TIME}s)"
timeout 120 "$BUILD_DIR/bin/vfsd_bench" --benchmark_filter="$BENCH_FILTER" --benchmark_min_time="$BENCH_MIN_TIME" \
  --benchmark_out="$OUT_DIR/gpu_bench.json" --benchmark_out_format=json \
  --benchmark_context=vfsd_gl="$VFSD_GL" --benchmark_counters_tabular=true 2>&1 | tee "$OUT_DIR/gpu_bench.log" || status=1

stamp "done (status $status); results in $OUT_DIR"
ls -l "$OUT_DIR"
exit $status
