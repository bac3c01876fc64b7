#!/usr/bin/env bash
# scripts/slurm/submit.sh on a real single-node Slurm cluster that this test starts (issue 22, part 4):
#  1. a 4-shard submission of a tiny experiment (2 builtin scenarios x 2 methods x 2 amounts) in which
#     shard 2's task is cancelled (scancel) midway, after its vfsd was killed with records half written:
#     the merge job must not run (afterok), OUTDIR holds no merged result;
#  2. `submit.sh --resume` resubmits shard 2 only and a new merge job (the old one is cancelled);
#  3. the merged OUTDIR equals a one-process `vfsd experiment` run of the same file cell for cell:
#     the same record files, each equal minus its timings, and the same cells.csv minus the timing
#     columns. The comparison is checked to find a changed value, so the test can fail.
# Exit 77 (ctest SKIP) when not root or when slurm-wlm / munge are missing.
# Usage: slurm_submit_test.sh REPO_ROOT VFSD_BINARY
set -euo pipefail
repo="$1"
vfsd_real="$2"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# shellcheck source=slurm_cluster.sh
source "$here/slurm_cluster.sh"

tmp="$(mktemp -d)"
cleanup() { slurm_cluster_stop; rm -rf "$tmp"; }
trap cleanup EXIT
rc=0
slurm_cluster_start "$tmp/cluster" || rc=$?
[ "$rc" -eq 0 ] || exit "$rc"

fail() { echo "FAIL: $*" >&2; for f in "$tmp"/out/slurm/logs/*; do [ -f "$f" ] && { echo "== $f" >&2; cat "$f" >&2; }; done; exit 1; }

# Waits until none of the job ids in $@ is pending or running (30 s at most).
wait_jobs() {
  local ids; ids="$(IFS=,; echo "$*")"
  for _ in $(seq 1 120); do
    [ -z "$(squeue -h -j "$ids" -o %i 2>/dev/null || true)" ] && return 0
    sleep 0.25
  done
  squeue >&2 || true
  fail "jobs $ids still queued after 30 s"
}
job_state() { scontrol show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1; }

cat > "$tmp/exp.json" <<EOF
{
  "name": "slurm_tiny",
  "scenarios": [
    { "file": "$repo/experiments/scenarios/box_bend90.json", "label": "box",
      "mesh": "builtin:box?size_x=1&size_y=1&size_z=4&nx=4&ny=4&nz=16" },
    { "file": "$repo/experiments/scenarios/cylinder_twist90.json", "label": "twist",
      "mesh": "builtin:cylinder?radius=1&height=4&segments=16&rings=20" }
  ],
  "methods": ["vfsd", "membrane"],
  "amounts": [0.5, 1],
  "repetitions": 1,
  "metrics": ["volume", "distortion"]
}
EOF
"$vfsd_real" experiment "$tmp/exp.json" -o "$tmp/local" -q || fail "the one-process run"

# The tool the jobs run: the real one, except that shard 2's first task kills its vfsd once a first
# cell record is written and then hangs until the test cancels the task.
cat > "$tmp/vfsd" <<EOF
#!/usr/bin/env bash
echo "\$*" >> "$tmp/calls"
case " \$* " in
  *" --shard 2/4 "*) [ -e "$tmp/killed-once" ] && exec "$vfsd_real" "\$@" ;;
  *) exec "$vfsd_real" "\$@" ;;
esac
touch "$tmp/killed-once"
"$vfsd_real" "\$@" &
pid=\$!
for _ in \$(seq 1 400); do
  ls "$tmp/out/shards/2/cells/"*.json > /dev/null 2>&1 && break
  kill -0 \$pid 2> /dev/null || break
  sleep 0.05
done
kill -KILL \$pid 2> /dev/null || true
touch "$tmp/hanging"
sleep 300
EOF
chmod +x "$tmp/vfsd"

# 1. The first submission; shard 2 is cancelled midway.
"$repo/scripts/slurm/submit.sh" "$tmp/exp.json" "$tmp/out" --shards 4 --vfsd "$tmp/vfsd" --cpus-per-task=1 \
  > "$tmp/submit1.log" 2>&1 || { cat "$tmp/submit1.log"; fail "submit.sh"; }
array1="$(sed -n 's/^submitted array job \([0-9]*\).*/\1/p' "$tmp/submit1.log")"
merge1="$(sed -n 's/^submitted merge job \([0-9]*\).*/\1/p' "$tmp/submit1.log")"
[ -n "$array1" ] && [ -n "$merge1" ] || { cat "$tmp/submit1.log"; fail "no job ids in submit.sh's output"; }
for _ in $(seq 1 240); do [ -e "$tmp/hanging" ] && break; sleep 0.25; done
[ -e "$tmp/hanging" ] || fail "shard 2's task did not start in 60 s"
scancel "${array1}_2"
wait_jobs "$array1"
[ "$(job_state "${array1}_2")" = CANCELLED ] || fail "shard 2's task is $(job_state "${array1}_2"), not CANCELLED"
for i in 0 1 3; do
  [ "$(job_state "${array1}_$i")" = COMPLETED ] || fail "shard $i's task is $(job_state "${array1}_$i"), not COMPLETED"
done
[ "$(job_state "$merge1")" = PENDING ] || fail "the merge job is $(job_state "$merge1") although shard 2 was cancelled"
[ ! -e "$tmp/out/cells.csv" ] || fail "a merged cells.csv exists although shard 2 was cancelled"
[ ! -e "$tmp/out/slurm/done/2" ] || fail "shard 2 is marked done although it was cancelled"
# Resubmitting without --resume is refused (the folder holds a submission).
if "$repo/scripts/slurm/submit.sh" "$tmp/exp.json" "$tmp/out" --vfsd "$tmp/vfsd" > "$tmp/again.log" 2>&1; then
  fail "a second submission into the same OUTDIR without --resume was accepted"
fi
grep -q -- "--resume" "$tmp/again.log" || { cat "$tmp/again.log"; fail "the refusal does not name --resume"; }

# 2. --resume: shard 2 only, then the merge.
"$repo/scripts/slurm/submit.sh" "$tmp/exp.json" "$tmp/out" --resume --vfsd "$tmp/vfsd" --cpus-per-task=1 \
  > "$tmp/submit2.log" 2>&1 || { cat "$tmp/submit2.log"; fail "submit.sh --resume"; }
grep -q "^submitted array job [0-9]*: shards 2 of 0..3$" "$tmp/submit2.log" \
  || { cat "$tmp/submit2.log"; fail "--resume did not resubmit exactly shard 2"; }
grep -q "^cancelled merge job $merge1" "$tmp/submit2.log" || { cat "$tmp/submit2.log"; fail "the old merge job was not cancelled"; }
array2="$(sed -n 's/^submitted array job \([0-9]*\).*/\1/p' "$tmp/submit2.log")"
merge2="$(sed -n 's/^submitted merge job \([0-9]*\).*/\1/p' "$tmp/submit2.log")"
wait_jobs "$array2" "$merge2"
[ "$(job_state "$merge2")" = COMPLETED ] || fail "the merge job after --resume is $(job_state "$merge2")"
[ -e "$tmp/out/slurm/done/merged" ] || fail "no merge marker"
# Every shard ran once, shard 2 twice (cancelled, resumed).
for i in 0 1 2 3; do
  n="$(grep -c -- "--shard $i/4 " "$tmp/calls" || true)"
  want=1; [ "$i" = 2 ] && want=2
  [ "$n" = "$want" ] || fail "shard $i ran $n times, expected $want"
done
# A further --resume has nothing to do.
"$repo/scripts/slurm/submit.sh" "$tmp/exp.json" "$tmp/out" --resume --vfsd "$tmp/vfsd" > "$tmp/submit3.log" 2>&1 \
  || { cat "$tmp/submit3.log"; fail "submit.sh --resume after the merge"; }
grep -q "nothing to submit" "$tmp/submit3.log" || { cat "$tmp/submit3.log"; fail "a finished submission was resubmitted"; }

# 3. The merged result equals the one-process run, cell for cell, minus timings.
cat > "$tmp/compare.py" <<'PY'
import csv, json, os, sys
TIMING_CSV = {"setup_ms", "deform_ms_median", "deform_ms_min", "deform_ms_max", "normals_ms_median",
              "metrics_ms", "vps_integration", "vps_integration_normals"}
def untimed(o):
    if isinstance(o, dict):
        return {k: untimed(v) for k, v in o.items()
                if not (k in ("timing", "timing_ms") or k.endswith("_ms") or k.startswith("vps_"))}
    if isinstance(o, list):
        return [untimed(v) for v in o]
    return o
def rows(path):
    with open(path, newline="") as f:
        r = list(csv.DictReader(f))
    return [{k: v for k, v in row.items() if k not in TIMING_CSV} for row in r]
a, b = sys.argv[1], sys.argv[2]
ca, cb = sorted(os.listdir(f"{a}/cells")), sorted(os.listdir(f"{b}/cells"))
if ca != cb:
    sys.exit(f"different record files: {ca} vs {cb}")
if len(ca) != int(sys.argv[3]):
    sys.exit(f"{len(ca)} records, expected {sys.argv[3]}")
for name in ca:
    ra, rb = (untimed(json.load(open(f"{d}/cells/{name}"))) for d in (a, b))
    if ra != rb:
        sys.exit(f"record {name} differs")
if rows(f"{a}/cells.csv") != rows(f"{b}/cells.csv"):
    sys.exit("cells.csv differs (timing columns aside)")
print(f"{len(ca)} cells equal")
PY
/usr/bin/python3 "$tmp/compare.py" "$tmp/local" "$tmp/out" 8 || fail "the Slurm result differs from the one-process run"
[ -f "$tmp/out/summary.md" ] || fail "the merge wrote no summary.md"
# The comparison finds a changed value.
cp -r "$tmp/out" "$tmp/changed"
/usr/bin/python3 - "$tmp/changed/cells/0005-twist-vfsd-a1.0000.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); r["report"]["metrics"]["volume_change_pct"] = 12.5
json.dump(r, open(sys.argv[1], "w"))
PY
if /usr/bin/python3 "$tmp/compare.py" "$tmp/local" "$tmp/changed" 8 > /dev/null 2>&1; then
  fail "the comparison did not notice a changed volume"
fi
echo "PASS: 4-shard Slurm run (shard 2 cancelled midway, finished by --resume) equals the one-process run"
