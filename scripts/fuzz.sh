#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (clang-14, ASan + UBSan) and runs each for a bounded time.
# Usage: scripts/fuzz.sh [SECONDS]      (SECONDS per target, default 60)
# Environment: FUZZ_TARGETS="fuzz_scenario ..." to run a subset; BUILD_DIR (default build-fuzz).
# Every target first replays tests/fuzz/regressions/<target>/ (earlier findings), then fuzzes starting from
# the seed corpus tests/fuzz/corpus/<target>/ (copied into the build folder, so the tree is not changed).
# A crash, hang (-timeout=10), leak or sanitizer report leaves its input in BUILD_DIR/artifacts/<target>/
# and makes the script exit 1. Before fixing, add the input to tests/fuzz/regressions/<target>/: it is then
# replayed here and by the vfsd_reliability_test GoogleTest in the normal build.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
[[ "$seconds" =~ ^[0-9]+$ ]] && [ "$seconds" -gt 0 ] || { echo "fuzz.sh: SECONDS must be a positive integer, got '$seconds'" >&2; exit 2; }
build="${BUILD_DIR:-$root/build-fuzz}"

# Toolchain: clang-14 and its runtime (libFuzzer, sanitizers), installed only for fuzzing.
mapfile -t packages < <(grep -v '^\s*#' "$root/scripts/fuzz-packages.txt" | grep -v '^\s*$')
"$root/scripts/setup.sh" "${packages[@]}"

mkdir -p "$build"
CC=clang-14 CXX=clang++-14 cmake -S "$root/tests/fuzz" -B "$build" > "$build/configure.log" 2>&1 \
  || { cat "$build/configure.log" >&2; echo "fuzz: configure failed" >&2; exit 1; }
cmake --build "$build" -j "${JOBS:-$(nproc)}"

targets="${FUZZ_TARGETS:-}"
if [ -z "$targets" ]; then
  for t in fuzz_mesh_reader fuzz_scenario fuzz_experiment; do
    [ -x "$build/bin/$t" ] && targets="$targets $t"
  done
fi

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
failed=0
summary=()
for t in $targets; do
  bin="$build/bin/$t"
  [ -x "$bin" ] || { echo "fuzz: $t not built" >&2; failed=1; continue; }
  name="${t#fuzz_}"
  seeds="$root/tests/fuzz/corpus/$name"
  regressions="$root/tests/fuzz/regressions/$name"
  work="$build/corpus/$name"
  artifacts="$build/artifacts/$name/"
  mkdir -p "$work" "$artifacts"
  log="$build/$t.log"
  # 1. Earlier findings must stay fixed.
  if compgen -G "$regressions/*" > /dev/null; then
    if ! "$bin" -timeout=10 -rss_limit_mb=2048 "$regressions"/* > "$build/$t.regressions.log" 2>&1; then
      echo "fuzz: $t: a regression input fails again (log: $build/$t.regressions.log)" >&2
      tail -30 "$build/$t.regressions.log" >&2
      failed=1
      continue
    fi
  fi
  # 2. Bounded fuzzing from the seeds plus what earlier runs found (the working corpus).
  echo "fuzz: $t for ${seconds}s"
  dict=()
  [ -f "$root/tests/fuzz/$name.dict" ] && dict=(-dict="$root/tests/fuzz/$name.dict")
  marker="$build/.started_$name"
  touch "$marker"
  rc=0
  "$bin" "${dict[@]}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$artifacts" "$work" "$seeds" \
    > "$log" 2>&1 || rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | awk '{s+=$2} END {print s+0}')
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | awk '{print $2}')
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | awk '{print $2}')
  crashes=$(find "$artifacts" -type f -newer "$marker" | wc -l)  # this run's findings only
  summary+=("$(printf '%-18s %6ss  execs %10s  cov %6s  ft %6s  corpus %5s  findings %s' "$t" "$seconds" "$execs" \
    "${cov:-?}" "${ft:-?}" "$(ls "$work" | wc -l)" "$crashes")")
  if [ $rc -ne 0 ] || [ "$crashes" -gt 0 ]; then
    echo "fuzz: $t: FAILED (exit $rc); inputs in $artifacts, log $log" >&2
    grep -E "ERROR|SUMMARY|runtime error|deadly signal|uncaught|Test unit written" "$log" | head -20 >&2 || true
    failed=1
  fi
done
echo "fuzz: summary"
for line in "${summary[@]}"; do echo "  $line"; done
[ $failed -eq 0 ] && echo "fuzz: no crashes, hangs or sanitizer reports" || echo "fuzz: FINDINGS (see above)"
exit $failed
