#!/usr/bin/env bash
# One-command check of the GLSL backend (issue 5, issue 21) on a real GPU, or on llvmpipe where there is
# none: the GPU-vs-CPU parity tests, one report through the CLI, the GLSL benchmarks, and then Table 1 (real
# meshes and cylinder stand-ins) and the scaling sweep for both VFSD backends, as experiments whose reports
# (table1.md, table1_synthetic.md, scaling_gpu.md) say the speed against the paper's GPU. Each step has a
# time limit so the whole check ends within 9 minutes (the steps' limits add up to 470 s, and each gets 10 s more to stop); a step that fails or runs out is reported and the
# others still run.
#
#   scripts/gpu_check.sh                    # build in build-gpu-check (needs scripts/setup.sh's packages)
#   scripts/gpu_check.sh --bundle FILE      # a machine with a GPU driver but none of the packages: run the
#                                           # binaries of scripts/gpu_bundle.sh's FILE (unpacked to
#                                           # /tmp/vfsd_gpu_bundle; bring FILE along with the repository)
#   BUILD_DIR=build-gpu SKIP_BUILD=1 scripts/gpu_check.sh   # reuse an existing build
#   VFSD_GL=osmesa scripts/gpu_check.sh     # another provider (not in a bundle: it is EGL only)
#   GPU_CHECK_STEPS="parity table1" scripts/gpu_check.sh    # a subset of: parity cli bench table1
#                                           # table1_synthetic scaling
#
# Output in $OUT (if set) or results/gpu, at most 8 files: device.txt, gpu_check.log, gpu_test.json,
# gpu_bench.json, table1.md, table1_synthetic.md, scaling_gpu.md, and gpu_check_all.tar.gz with every
# log and experiment record (cells.csv, cells/*.json).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
BUNDLE=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --bundle) [[ $# -ge 2 ]] || { echo "gpu_check: --bundle needs a file" >&2; exit 2; }
              BUNDLE="$(realpath -m -- "$2")"; shift 2 ;;
    -h|--help) sed -n '2,20p' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) echo "gpu_check: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
OUT_DIR="${OUT:-$ROOT/results/gpu}"
WORK="$(mktemp -d /tmp/vfsd_gpu_check.XXXXXX)"
JOBS="${JOBS:-$(nproc)}"
export VFSD_GL="${VFSD_GL:-egl}"
BENCH_FILTER="${BENCH_FILTER:-BM_VfsdDeform/}"
BENCH_MIN_TIME="${BENCH_MIN_TIME:-0.2}"
STEPS=" ${GPU_CHECK_STEPS:-parity cli bench table1 table1_synthetic scaling} "
mkdir -p "$OUT_DIR"
START=$(date +%s)
LOG="$OUT_DIR/gpu_check.log"  # written as it goes: a run killed at the machine's limit keeps it
: >"$LOG"
stamp() { echo "[gpu_check +$(( $(date +%s) - START ))s] $*" | tee -a "$LOG"; }
want() { [[ "$STEPS" == *" $1 "* ]]; }
status=0

if [[ -n "$BUNDLE" ]]; then
  [[ -f "$BUNDLE" ]] || { echo "gpu_check: bundle '$BUNDLE' not found (make it with scripts/gpu_bundle.sh)" >&2; exit 2; }
  [[ "$VFSD_GL" == egl ]] || { echo "gpu_check: a bundle is EGL only, VFSD_GL='$VFSD_GL'" >&2; exit 2; }
  command -v xz >/dev/null || { echo "gpu_check: the bundle is a .tar.xz and this machine has no xz" >&2; exit 2; }
  B=/tmp/vfsd_gpu_bundle  # the bundled binaries' interpreter is there (scripts/gpu_bundle.sh)
  stamp "unpack $BUNDLE to $B"
  rm -rf "$B" && mkdir -p /tmp && tar -C /tmp -xJf "$BUNDLE"
  [[ -x "$B/bin/vfsd" ]] || { echo "gpu_check: $BUNDLE holds no vfsd_gpu_bundle/bin/vfsd" >&2; exit 2; }
  VFSD="$B/bin/vfsd" BENCH="$B/bin/vfsd_bench" GPU_TEST="$B/bin/vfsd_gpu_test"
  export VFSD_SOURCE_DIR="$ROOT"  # where the test binary finds experiments/scenarios
  # The Table 1 meshes travel in the bundle; files of a datasets/ already here are kept (tar, not cp -n:
  # coreutils 9.2-9.4 exit 1 when cp -n skips a file).
  mkdir -p "$ROOT/datasets"
  tar -C "$B" -cf - datasets | tar -C "$ROOT" --skip-old-files -xf -
  # glvnd's libEGL (bundled) loads the driver's EGL vendor library: its JSON, and the folder of the library
  # for the loader (the bundle's RPATH comes first, so the driver's folder can't shadow bundled libraries).
  if [[ -z "${__EGL_VENDOR_LIBRARY_FILENAMES:-}" ]]; then
    for j in /usr/local/nvidia/share/glvnd/egl_vendor.d/10_nvidia.json /usr/share/glvnd/egl_vendor.d/10_nvidia.json \
             /etc/glvnd/egl_vendor.d/10_nvidia.json; do
      [[ -f "$j" ]] && { export __EGL_VENDOR_LIBRARY_FILENAMES="$j"; break; }
    done
  fi
  nvidia_lib="$( (ldconfig -p 2>/dev/null | awk '/libEGL_nvidia\.so\.0 .*x86-64/ {print $NF; exit}') || true)"
  [[ -n "$nvidia_lib" ]] || nvidia_lib="$(find /usr/local/nvidia /usr/lib/x86_64-linux-gnu /usr/lib64 -name 'libEGL_nvidia.so.0' 2>/dev/null | head -1 || true)"
  [[ -n "$nvidia_lib" ]] && export LD_LIBRARY_PATH="$(dirname "$nvidia_lib")${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
  # Container images often get the driver's compute libraries only (NVIDIA_DRIVER_CAPABILITIES without
  # "graphics"): then there is no EGL, and the GLSL rows can only be unavailable.
  if [[ -z "$nvidia_lib" ]]; then
    NO_EGL_WARNING="WARNING: no libEGL_nvidia.so.0 on this machine (NVIDIA_DRIVER_CAPABILITIES='${NVIDIA_DRIVER_CAPABILITIES:-unset}'; EGL needs 'graphics'): the GLSL steps cannot run on the GPU"
    echo "gpu_check: $NO_EGL_WARNING" >&2
  fi
else
  BUILD_DIR="${BUILD_DIR:-$ROOT/build-gpu-check}"
  if [[ "${SKIP_BUILD:-0}" != 1 ]]; then
    stamp "configure $BUILD_DIR (Release, GL on)"
    cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DVFSD_WITH_GL=ON -DVFSD_BUILD_TESTS=ON \
          -DVFSD_BUILD_BENCH=ON ${VFSD_SKIP_MODULES:+-DVFSD_SKIP_MODULES="$VFSD_SKIP_MODULES"} >"$WORK/configure.log"
    stamp "build vfsd_gpu_test vfsd_bench vfsd (-j$JOBS)"
    cmake --build "$BUILD_DIR" -j "$JOBS" --target vfsd_gpu_test vfsd_bench vfsd >"$WORK/build.log" 2>&1 ||
      { tail -40 "$WORK/build.log"; exit 1; }
  fi
  VFSD="$BUILD_DIR/bin/vfsd" BENCH="$BUILD_DIR/bin/vfsd_bench" GPU_TEST="$BUILD_DIR/tests/vfsd_gpu_test"
fi

# Device facts (nvidia-smi where there is one).
{
  echo "date: $(date -u +%FT%TZ)"
  echo "git: $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)"
  echo "VFSD_GL: $VFSD_GL"
  echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), $(nproc) logical cores"
  [[ -n "$BUNDLE" ]] && { echo "bundle: $BUNDLE"; sed 's/^/  /' "$B/BUNDLE.txt"; echo "egl vendor: ${__EGL_VENDOR_LIBRARY_FILENAMES:-glvnd default}"
                          echo "libEGL_nvidia: ${nvidia_lib:-not found}"; echo "NVIDIA_DRIVER_CAPABILITIES: ${NVIDIA_DRIVER_CAPABILITIES:-unset}"
                          [[ -n "${NO_EGL_WARNING:-}" ]] && echo "$NO_EGL_WARNING"; }
  command -v nvidia-smi >/dev/null && nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv || true
} >"$OUT_DIR/device.txt"
cat "$OUT_DIR/device.txt" >>"$LOG"

# run_step NAME LIMIT_S COMMAND...: runs with a time limit, output to $WORK/NAME.log; a failure is counted.
run_step() {
  local name="$1" limit="$2"
  shift 2
  stamp "$name (limit ${limit}s)"
  local rc=0
  # SIGTERM lets an experiment finish its repetition and write its record; KILL 10 s later bounds it.
  timeout -k 10 "$limit" "$@" >"$WORK/$name.log" 2>&1 || rc=$?
  [[ $rc -eq 124 || $rc -eq 137 ]] && stamp "$name: ran out of its ${limit}s"
  [[ $rc -ne 0 ]] && { stamp "$name: failed (exit $rc), last lines:"; tail -15 "$WORK/$name.log" | tee -a "$LOG"; status=1; }
  return 0
}

if want parity; then
  run_step parity 90 "$GPU_TEST" --gtest_output="json:$OUT_DIR/gpu_test.json"
  grep -E '^\[(parity|context|chunking|providers)\]|^\[  (PASSED|FAILED|SKIPPED) |FAILED' "$WORK/parity.log" | tee -a "$LOG" || true
fi
if want cli; then
  run_step cli 30 "$VFSD" deform "$ROOT/experiments/scenarios/cylinder_bend90.json" --method vfsd-glsl \
    --report "$WORK/report_cylinder_bend90_glsl.json" --quiet
fi
# experiment NAME LIMIT_S: one experiment of experiments/, its report next to the others in $OUT_DIR.
experiment() {
  local name="$1" limit="$2" report="$3"
  run_step "$name" "$limit" "$VFSD" experiment "$ROOT/experiments/$name.json" -o "$WORK/$name" --allow-failures
  # Cut off by its limit: the report of the cells that finished.
  [[ -f "$WORK/$name/$report.md" || ! -d "$WORK/$name" ]] ||
    "$VFSD" experiment "$ROOT/experiments/$name.json" -o "$WORK/$name" --report-only >>"$WORK/$name.log" 2>&1 || true
  [[ -f "$WORK/$name/$report.md" ]] && cp "$WORK/$name/$report.md" "$OUT_DIR/$name.md"
  [[ -f "$WORK/$name/$report.md" ]] && sed -n '/^|/p' "$WORK/$name/$report.md" | tee -a "$LOG"
  return 0
}
want table1 && experiment table1 130 table1
want scaling && experiment scaling_gpu 100 scaling
want table1_synthetic && experiment table1_synthetic 70 table1
if want bench; then
  run_step bench 50 "$BENCH" --benchmark_filter="$BENCH_FILTER" --benchmark_min_time="$BENCH_MIN_TIME" \
    --benchmark_out="$OUT_DIR/gpu_bench.json" --benchmark_out_format=json \
    --benchmark_context=vfsd_gl="$VFSD_GL" --benchmark_counters_tabular=true
  grep -E '^BM_' "$WORK/bench.log" | tee -a "$LOG" || true
fi

stamp "done (status $status); results in $OUT_DIR"
tar -C "$WORK" -czf "$OUT_DIR/gpu_check_all.tar.gz" .
rm -rf "$WORK"
ls -l "$OUT_DIR"
exit $status
