#!/usr/bin/env bash
# Generates the testbed's datasets into ${DATASETS_DIR:-datasets/} (ignored by git), nothing downloaded:
#   meshes/        the paper's procedural shapes + CGAL's data meshes (libcgal-demo), orientation fixed,
#                  report.md / report.json; meshes/refined/ for scenarios whose rest mesh was refined
#   scaling/       a Loop-subdivision size series up to ~1M vertices
#   scenarios/     one scenario per datasets_gen/specs/*.json, generated.json, index.md
#   reports/, deformed/   the `vfsd deform` run of every scenario (index.md quotes these numbers)
# Builds what it needs first (scripts/setup.sh, then only the `vfsd` tool and the generator
# vfsd_datasets_tool; a first configure leaves tests and benchmarks off). Exit 0 only if every scenario
# generated and deformed with 0 band violations.
# Env: BUILD_DIR (default build), DATASETS_DIR, DATASETS_SKIP_SCALING=1, DATASETS_SKIP_DEFORM=1,
#      DATASETS_SPECS="name ..." (only these datasets_gen/specs/NAME.json scenarios; what
#      scripts/regress.sh asks for: the quick regression suite's few real meshes in ~10 s),
#      DATASETS_CMAKE_ARGS (extra configure arguments for a first build).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
out="${DATASETS_DIR:-$root/datasets}"

"$root/scripts/setup.sh"
if [ ! -f "$build/CMakeCache.txt" ]; then
  mkdir -p "$build"
  # shellcheck disable=SC2086
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" -DVFSD_BUILD_TESTS=OFF \
        -DVFSD_BUILD_BENCH=OFF ${DATASETS_CMAKE_ARGS:-} > "$build/configure.log" 2>&1 \
    || { cat "$build/configure.log" >&2; echo "datasets: configure failed (log: $build/configure.log)" >&2; exit 1; }
fi
cmake --build "$build" -j "${JOBS:-$(nproc)}" --target vfsd vfsd_datasets_tool
vfsd="$build/bin/vfsd"
gen="$build/bin/vfsd_datasets"
[ -x "$vfsd" ] && [ -x "$gen" ] || { echo "datasets: $vfsd or $gen missing after the build" >&2; exit 1; }

archive=/usr/share/doc/libcgal-demo/data.tar.gz
[ -f "$archive" ] || { echo "datasets: $archive missing (is libcgal-demo installed? scripts/setup.sh installs it)" >&2; exit 1; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
names=(ChineseDragon-10kv armadillo bunny00 hand head camel elephant man cactus)
members=()
for n in "${names[@]}"; do members+=("data/meshes/$n.off"); done
tar xzf "$archive" -C "$tmp" "${members[@]}"

mkdir -p "$out"
"$gen" shapes -o "$out"
"$gen" import "$tmp/data/meshes" -o "$out"
[ "${DATASETS_SKIP_SCALING:-0}" = 1 ] || "$gen" scaling -o "$out"
rm -f "$out/scenarios/generated.json"
specs=()
if [ -n "${DATASETS_SPECS:-}" ]; then
  for n in $DATASETS_SPECS; do
    [ -f "$root/datasets_gen/specs/$n.json" ] || { echo "datasets: DATASETS_SPECS: no datasets_gen/specs/$n.json" >&2; exit 2; }
    specs+=("$root/datasets_gen/specs/$n.json")
  done
else
  specs=("$root"/datasets_gen/specs/*.json)
fi
"$gen" scenarios "${specs[@]}" -o "$out"

[ "${DATASETS_SKIP_DEFORM:-0}" = 1 ] && exit 0
mkdir -p "$out/reports" "$out/deformed"
failed=0
for s in "$out"/scenarios/*.json; do
  name="$(basename "$s" .json)"
  [ "$name" = generated ] && continue
  # --stop-at-contact: a spec whose motion meets the static part (finger_thumb_contact) is deformed to
  # just before the contact instead of being refused (its report says so: contact.stopped_at_contact).
  if "$vfsd" deform "$s" -o "$out/deformed/$name.off" --report "$out/reports/$name.json" -q --stop-at-contact; then
    echo "datasets: deform $name: ok"
  else
    echo "datasets: deform $name: FAILED (exit $?)" >&2
    rm -f "$out/reports/$name.json"
    failed=$((failed + 1))
  fi
done
"$gen" index -o "$out"
[ "$failed" -eq 0 ] || { echo "datasets: $failed scenario(s) failed to deform" >&2; exit 1; }
echo "datasets: done in $out"
