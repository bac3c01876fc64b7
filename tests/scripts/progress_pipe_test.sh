#!/usr/bin/env bash
# Progress lines go to a terminal only (issue 22, part 5): `vfsd experiment` (a tiny sweep) and
# `vfsd deform --field-distortion` with stderr piped write no '\r'-redrawn line and no ETA; the same
# experiment on a pseudo-terminal (util-linux `script`) does, so this test can fail. CI and
# VFSD_NO_PROGRESS are unset for both runs (either silences the line on a terminal too).
# Usage: progress_pipe_test.sh REPO_ROOT VFSD_BINARY
set -euo pipefail
repo="$1"
vfsd="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
cat > "$tmp/exp.json" <<JSON
{ "name": "progress_tiny",
  "scenarios": [ { "file": "$repo/experiments/scenarios/box_bend90.json", "label": "box",
                   "mesh": "builtin:box?size_x=1&size_y=1&size_z=4&nx=4&ny=4&nz=16" } ],
  "methods": ["vfsd", "membrane"], "amounts": [0.5, 1], "repetitions": 1, "metrics": ["volume"] }
JSON
has_progress() { grep -q $'\r' "$1" || grep -q "ETA" "$1"; }

env -u CI -u VFSD_NO_PROGRESS "$vfsd" experiment "$tmp/exp.json" -o "$tmp/piped" 2> "$tmp/piped.err" | cat > "$tmp/piped.out" \
  || fail "vfsd experiment (piped)"
! has_progress "$tmp/piped.err" || { cat -A "$tmp/piped.err" | head; fail "progress on a pipe (vfsd experiment)"; }
grep -q "^\[4/4\] ok box membrane" "$tmp/piped.err" || { cat "$tmp/piped.err"; fail "no per-cell log line on the pipe"; }

# The box bend on a coarse box (290 vertices): the same phases (path lines, contact search, metrics with
# the harmonic extension), a second instead of ten.
sed 's/"builtin:box?[^"]*"/"builtin:box?size_x=1\&size_y=1\&size_z=4\&nx=4\&ny=4\&nz=16"/' \
  "$repo/experiments/scenarios/box_bend90.json" > "$tmp/box.json"
grep -q 'nx=4&' "$tmp/box.json" || fail "could not coarsen the box scenario"
env -u CI -u VFSD_NO_PROGRESS "$vfsd" deform "$tmp/box.json" --field-distortion \
  -o "$tmp/d.off" 2> "$tmp/deform.err" | cat > /dev/null || fail "vfsd deform --field-distortion (piped)"
! has_progress "$tmp/deform.err" || { cat -A "$tmp/deform.err" | head; fail "progress on a pipe (vfsd deform)"; }

if command -v script > /dev/null; then
  env -u CI -u VFSD_NO_PROGRESS script -qec "'$vfsd' experiment '$tmp/exp.json' -o '$tmp/tty'" "$tmp/tty.log" > /dev/null \
    || fail "vfsd experiment on a pseudo-terminal"
  grep -q "ETA" "$tmp/tty.log" && grep -q $'\r' "$tmp/tty.log" \
    || { cat -A "$tmp/tty.log" | head; fail "no progress line on a terminal: the check above proves nothing"; }
else
  echo "note: util-linux 'script' missing: the terminal half is not checked"
fi
echo "PASS: no progress on pipes, a progress line on a terminal"
