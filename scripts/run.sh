#!/usr/bin/env bash
# The main job on built-in defaults: installs what is missing, builds, and deforms the default
# scenarios (90° bends of builtin:cylinder and builtin:box), printing per scenario the region counts,
# the time, the integration statistics and the relative volume change.
# Outputs (deformed meshes and reports) go to ${OUT_DIR:-results/run}.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
mkdir -p "$root/results"
# Only the tool, configured as scripts/test.sh configures it (the Python module's PIC libraries), so a
# later scripts/test.sh reuses every library instead of compiling them a second time.
BUILD_TARGETS=vfsd "$root/scripts/build.sh" -DVFSD_BUILD_TESTS=OFF -DVFSD_BUILD_BENCH=OFF -DVFSD_BUILD_PYTHON=ON \
  > "$root/results/build.log" 2>&1 \
  || { tail -40 "$root/results/build.log" >&2; echo "run: build failed (log: $root/results/build.log)" >&2; exit 1; }
vfsd="${BUILD_DIR:-$root/build}/bin/vfsd"
out="${OUT_DIR:-$root/results/run}"
mkdir -p "$out"
status=0
for scenario in "$root"/experiments/scenarios/cylinder_bend90.json "$root"/experiments/scenarios/box_bend90.json; do
  name="$(basename "$scenario" .json)"
  "$vfsd" deform "$scenario" -o "$out/$name.off" --report "$out/$name.json" || status=1
  echo
done
echo "run: meshes and reports in $out"
exit $status
