#!/usr/bin/env bash
# Flow-adaptive refinement on the fold-over cases (docs/method.md "Flow-adaptive refinement"): every
# scenario of datasets/scenarios (Fig. 4 box bend, Fig. 7, Fig. 8 and the real meshes) and the fat-tube
# armadillo cases of §6.13 (thresholds 2.5 ≈ 0.3 × the ankle loop radius; written here from the dataset's
# armadillo_leg_bend.json), each deformed with `vfsd deform` without and with `--refine EPS`; one table
# row per case: new self-intersecting pairs and flipped faces before and after, vertex growth, epsilon
# reached, refinement and deformation time, and the cause of every pair left after refinement (metric
# attribution: piecewise, collision, rest-adjacent, discretisation or other; docs/method.md §6.14).
#   usage: experiments/refinement/run_cases.sh [OUT_DIR] [EPS]     (defaults /tmp/vfsd_refine, 1e-3)
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
vfsd="${VFSD:-$here/build/bin/vfsd}"
data="${DATASETS:-$here/datasets}/scenarios"
out="${1:-/tmp/vfsd_refine}"
eps="${2:-1e-3}"
mkdir -p "$out/scenarios"
[ -x "$vfsd" ] || { echo "run_cases.sh: $vfsd not built" >&2; exit 2; }
[ -d "$data" ] || { echo "run_cases.sh: $data missing (scripts/datasets.sh)" >&2; exit 2; }
# The fat-tube variants (§6.13): thresholds 2.5 on the armadillo ankle loop, bent and translated.
/usr/bin/python3 - "$data/armadillo_leg_bend.json" "$out/scenarios" <<'PY'
import json, os, sys
src, dst = sys.argv[1], sys.argv[2]
base = json.load(open(src))
base["mesh"] = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(src)), base["mesh"]))
for name, motion in [("armadillo_fat_bend", base["motion"]),
                     ("armadillo_fat_translate", {"type": "translate", "offset": [0.0, -3.0, 3.0]})]:
    s = json.loads(json.dumps(base))
    s["name"] = name
    s["boundaries"]["inner"]["threshold"] = 2.5
    s["boundaries"]["outer"]["threshold"] = 2.5
    s["motion"] = motion
    json.dump(s, open(os.path.join(dst, name + ".json"), "w"), indent=1)
PY
cases=()
for f in "$data"/*.json; do
  [ "$(basename "$f")" = generated.json ] && continue
  cases+=("$f")
done
cases+=("$out/scenarios/armadillo_fat_bend.json" "$out/scenarios/armadillo_fat_translate.json")
for f in "${cases[@]}"; do
  n="$(basename "$f" .json)"
  if ! "$vfsd" deform "$f" -q -r "$out/$n.plain.json" -j 0 2> "$out/$n.plain.err"; then
    echo "$n: refused: $(tail -1 "$out/$n.plain.err")"; continue
  fi
  "$vfsd" deform "$f" --refine "$eps" -q -r "$out/$n.refined.json" -j 0 \
    --metrics volume,self_intersections,distortion,regions,attribution 2> "$out/$n.refined.err" ||
    echo "$n: refined run failed: $(tail -1 "$out/$n.refined.err")"
done
/usr/bin/python3 - "$out" <<'PY'
import glob, json, os, sys
out = sys.argv[1]
print("| case | V | new pairs (strict) | flipped | V refined (×) | added per round | eps reached | stop | normal angle p95/max ° | refine s | new pairs (strict) refined | flipped refined | cause of the pairs left |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
def causes(m):
    a = m.get("attribution_pairs")
    if not a: return m.get("attribution_null_reason") or "n/a"
    left = [f"{k} {v}" for k, v in a.items() if k != "total" and v]
    regions = ", ".join(f"{k.replace('|', '–')} {v}" for k, v in (m.get("attribution_pairs_by_regions") or {}).items())
    return ("; ".join(left) + (f" ({regions})" if regions else "")) if left else "none"
for p in sorted(glob.glob(os.path.join(out, "*.plain.json"))):
    n = os.path.basename(p)[:-len(".plain.json")]
    a = json.load(open(p)); q = os.path.join(out, n + ".refined.json")
    if not os.path.exists(q): print(f"| {n} | {a['vertices']} | ... | refined run failed |"); continue
    b = json.load(open(q)); m, mb, f = a["metrics"], b["metrics"], b["refinement"]
    rounds = " ".join(str(x["added"]) for x in f["rounds"] if x["added"])
    print(f"| {n} | {a['vertices']} | {m['self_intersections_new']} ({m['self_intersections_new_strict']}) | {m['flipped_faces']} "
          f"| {b['vertices']} ({b['vertices']/a['vertices']:.2f}) | {rounds} | {f['epsilon_reached']:.2e} | {f['stop_reason']} "
          f"| {f['normal_angle_p95_deg']:.1f}/{f['normal_angle_max_deg']:.1f} | {f['ms']/1000:.2f} "
          f"| {mb['self_intersections_new']} ({mb['self_intersections_new_strict']}) | {mb['flipped_faces']} | {causes(mb)} |")
PY
