#!/usr/bin/env bash
# Runs a regression suite of experiments/regression/ (README "Regression"): generates the datasets
# scenarios the suite uses when they are missing (scripts/datasets.sh with DATASETS_SPECS, without the
# size series and the deform pass), then `vfsd regress`. Exit code: vfsd regress's (0 nothing worse,
# 1 a regression, 2 bad input).
# Usage: scripts/regress.sh [quick|full|SUITE.json] [vfsd regress options: --update, --junit F, ...]
#        (relative -o and --junit paths are taken from the repository root)
# Env: BUILD_DIR (default build). The suites name datasets/scenarios/ of the repository root.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
suite="${1:-quick}"
[ $# -gt 0 ] && shift
case "$suite" in
  quick|full) suite="$root/experiments/regression/$suite.json" ;;
esac
[ -f "$suite" ] || { echo "regress: no suite '$suite' (quick, full or a SUITE.json)" >&2; exit 2; }
suite="$(cd "$(dirname "$suite")" && pwd)/$(basename "$suite")"
build="${BUILD_DIR:-$root/build}"
vfsd="$build/bin/vfsd"
[ -x "$vfsd" ] || { echo "regress: $vfsd missing: build first (scripts/build.sh)" >&2; exit 2; }
# The suite's scenarios under datasets/scenarios/ whose file is missing: their specs are generated.
missing="$(/usr/bin/env python3 - "$suite" <<'PY'
import json, os, sys
suite = sys.argv[1]
base = os.path.dirname(os.path.abspath(suite))
spec = json.load(open(suite))["experiment"]
names = []
for e in spec["scenarios"]:
    f = e if isinstance(e, str) else e["file"]
    p = os.path.normpath(os.path.join(base, f))
    if "/datasets/scenarios/" in p and not os.path.exists(p):
        names.append(os.path.splitext(os.path.basename(p))[0])
print(" ".join(sorted(set(names))))
PY
)"
if [ -n "$missing" ]; then
  echo "regress: generating datasets scenarios: $missing"
  start=$(date +%s)
  DATASETS_DIR="$root/datasets" DATASETS_SPECS="$missing" DATASETS_SKIP_SCALING=1 DATASETS_SKIP_DEFORM=1 BUILD_DIR="$build" \
    "$root/scripts/datasets.sh" > "$build/regress-datasets.log" 2>&1 \
    || { tail -20 "$build/regress-datasets.log" >&2; echo "regress: datasets failed (log: $build/regress-datasets.log)" >&2; exit 2; }
  echo "regress: datasets generated in $(( $(date +%s) - start )) s"
fi
# From the repository root: the run folder defaults to results/regression/<suite name>, and relative
# -o / --junit paths are taken from there.
cd "$root"
exec "$vfsd" regress "$suite" "$@"
