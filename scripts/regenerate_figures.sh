#!/usr/bin/env bash
# Regenerates the paper's figures and our comparisons into paper_figures/out/ (ignored by git):
# one or more PNGs per figure, figN_<what>.png, and Table 1 as table1.md (+ table1_*.png).
# Each figure's spec is paper_figures/figN.sh (sourced with the helpers of paper_figures/lib.sh);
# paper_figures/README.md lists them.
# Builds what is missing first (scripts/setup.sh, scripts/build.sh); generates datasets/ with
# scripts/datasets.sh when a scenario a figure names is missing from it (if that fails, the specs
# substitute builtin shapes and say so).
# Env: BUILD_DIR (default build), FIGURES_OUT (default paper_figures/out), FIG_W / FIG_H (800×600),
#      FIGURES_ONLY="1 4" (only these figures; "table1" for the table), FIGURES_SKIP_SETUP=1,
#      FIGURES_SKIP_DATASETS=1, FIGURES_SKIP_COMPARE=1 (no baselines: VFSD only).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${BUILD_DIR:-$ROOT/build}"
OUT="${FIGURES_OUT:-$ROOT/paper_figures/out}"
WORK="$OUT/work"
DATASETS="${DATASETS_DIR:-$ROOT/datasets}"
PY=/usr/bin/python3
start=$(date +%s)

[ "${FIGURES_SKIP_SETUP:-0}" = 1 ] || "$ROOT/scripts/setup.sh"
"$PY" -c "import matplotlib" 2>/dev/null || { echo "figures: $PY lacks matplotlib (apt-get install python3-matplotlib; scripts/setup.sh does)" >&2; exit 1; }

VFSD="$BUILD/bin/vfsd"
if ! "$VFSD" render --help > /dev/null 2>&1; then
  echo "figures: building vfsd with the renderer in $BUILD"
  if [ ! -f "$BUILD/CMakeCache.txt" ]; then
    BUILD_DIR="$BUILD" "$ROOT/scripts/build.sh" -DVFSD_BUILD_BENCH=OFF -DVFSD_BUILD_TESTS=OFF
  else
    cmake --build "$BUILD" -j "${JOBS:-$(nproc)}" --target vfsd
  fi
fi
"$VFSD" render --help > /dev/null 2>&1 || { echo "figures: $VFSD has no render command (is VFSD_WITH_GL on and libpng installed?)" >&2; exit 1; }

# Every scenario a figure names (`scene NAME ...` in paper_figures/*.sh): a datasets/ that holds only some
# of them (the quick regression suite generates four) is completed, not silently substituted.
missing_scenes=()
for name in $(sed -n 's/^ *\(scene\|fig4_scene\) \([a-z0-9_]*\) .*/\2/p' "$ROOT"/paper_figures/fig*.sh "$0" | sort -u); do
  [ -f "$DATASETS/scenarios/$name.json" ] || missing_scenes+=("$name")
done
if [ "${#missing_scenes[@]}" -gt 0 ] && [ "${FIGURES_SKIP_DATASETS:-0}" != 1 ] && [ -x "$ROOT/scripts/datasets.sh" ]; then
  echo "figures: ${#missing_scenes[@]} scenarios missing from datasets/ (${missing_scenes[*]}); running scripts/datasets.sh (scaling series and deform runs skipped)"
  BUILD_DIR="$BUILD" DATASETS_DIR="$DATASETS" DATASETS_SKIP_SCALING=1 DATASETS_SKIP_DEFORM=1 "$ROOT/scripts/datasets.sh" \
    || echo "figures: scripts/datasets.sh failed; builtin substitutes are used where scenarios are missing" >&2
fi

mkdir -p "$OUT" "$WORK"
export ROOT VFSD OUT WORK DATASETS PY
NOTES="$WORK/notes.txt"
# shellcheck source=../paper_figures/lib.sh
source "$ROOT/paper_figures/lib.sh"
have_compare=0
"$VFSD" compare --help > /dev/null 2>&1 && [ "${FIGURES_SKIP_COMPARE:-0}" != 1 ] && have_compare=1
want() { [ -z "${FIGURES_ONLY:-}" ] || [[ " $FIGURES_ONLY " == *" $1 "* ]]; }

# Progress with an ETA (from the mean time of the steps so far) on a terminal only: CI logs and pipes
# get the step lines alone (the same rule as the tool's progress line, src/core/progress.h).
steps=0
for n in 1 2 3 4 5 6 7 8; do want "$n" && steps=$((steps + 1)); done
{ want table1 || want 4; } && steps=$((steps + 1))
step=0
progress() {  # before step k of $steps
  [ -t 2 ] && [ -z "${CI:-}" ] && [ -z "${VFSD_NO_PROGRESS:-}" ] || return 0
  local el=$(( $(date +%s) - start )) eta="?"
  [ "$step" -gt 0 ] && eta="$(( el * (steps - step) / step )) s"
  echo "figures: [$((step + 1))/$steps] elapsed $el s, ETA $eta" >&2
}

failed=()
for n in 1 2 3 4 5 6 7 8; do
  want "$n" || continue
  progress
  echo "figures: Fig. $n"
  t0=$(date +%s)
  if [ "$n" = 4 ] && [ "$have_compare" = 0 ]; then
    # No baselines in this build: VFSD only.
    fig4_only_vfsd() {
      for s in "fig4_box_bend substitute_box_bend90.json box 1,0.35,-0.25 0,0,1" \
               "table1_dragon substitute_dragon_cylinder.json dragon 1,0.2,-0.4 0,1,0" \
               "table1_leg1 substitute_leg_cylinder.json leg1 1,0.2,0.3 0,1,0" \
               "table1_leg2 substitute_leg2_cylinder.json leg2 0.3,0.2,1 0,1,0" \
               "table1_finger substitute_finger_cylinder.json finger -0.4,-0.3,-1 0,1,0"; do
        set -- $s
        scene "$1" "$2"
        deform "fig4_$3"
        render "fig4_$3_rest.png" --color labels --view="$4" --up="$5" --title "Fig. 4 $3: rest$SUBST"
        render "fig4_$3_vfsd.png" --deformed "$WORK/fig4_$3.off" --color labels --view="$4" --up="$5" --title "Fig. 4 $3: VFSD$SUBST"
      done
    }
    ( fig4_only_vfsd ) || failed+=("4")
  else
    ( source "$ROOT/paper_figures/fig$n.sh" ) || failed+=("$n")
  fi
  echo "figures: Fig. $n done in $(( $(date +%s) - t0 )) s"
  step=$((step + 1))
done

if want table1 || want 4; then
  progress
  echo "figures: comparison plots and Table 1"
  if [ "$have_compare" = 1 ]; then
    # Volume change vs bend angle: a sweep of amounts on the finger (Fig. 4 / Table 1 finger).
    scene fig4_finger_capsule_bend substitute_finger_cylinder.json
    rm -rf "$WORK/compare_sweep"  # compare refuses a folder that holds its records (the runner's rule)
    mkdir -p "$WORK/compare_sweep"
    cp "$SCEN" "$WORK/compare_sweep/scenario.json"
    "$VFSD" compare "$SCEN" --amounts 0.25,0.5,0.75,1 -o "$WORK/compare_sweep" > "$WORK/compare_sweep.log" 2>&1 || true
    # Vertices/s vs mesh size: the builtin box at three resolutions, every method.
    for nz in 32 64 96; do
      n=$((nz / 4))
      "$PY" - "$ROOT/paper_figures/scenes/substitute_box_bend90.json" "$WORK/scaling_box_$nz.json" "$n" "$nz" <<'PYEOF'
import json, sys
d = json.load(open(sys.argv[1])); n, nz = int(sys.argv[3]), int(sys.argv[4])
d["name"] = f"box_{nz}"; d["mesh"] = f"builtin:box?size_x=1&size_y=1&size_z=4&nx={n}&ny={n}&nz={nz}"
t = 0.05 * 16 / n
d["boundaries"]["inner"]["threshold"] = d["boundaries"]["outer"]["threshold"] = min(0.2, t)
json.dump(d, open(sys.argv[2], "w"), indent=1)
PYEOF
      rm -rf "$WORK/scaling_$nz"
      "$VFSD" compare "$WORK/scaling_box_$nz.json" --amounts 1 -o "$WORK/scaling_$nz" > "$WORK/scaling_$nz.log" 2>&1 || true
    done
    "$PY" "$ROOT/paper_figures/plots.py" "$WORK" "$OUT" || failed+=("plots")
  fi
  # Table 1: the experiments engine's table when this build has it, else vfsd deform timings.
  if "$VFSD" experiment --help > /dev/null 2>&1 && [ -f "$ROOT/experiments/table1.json" ]; then
    # The paper's shapes (real meshes from datasets/; a missing one is skipped and listed), then the
    # cylinder stand-ins as the second, synthetic table.
    rm -rf "$WORK/table1" "$WORK/table1_synthetic"  # vfsd experiment refuses a folder holding another run's records
    if "$VFSD" experiment "$ROOT/experiments/table1.json" -o "$WORK/table1" -q > "$WORK/table1.log" 2>&1 \
       && [ -f "$WORK/table1/table1.md" ]; then
      { echo "<!-- from: vfsd experiment experiments/table1.json and table1_synthetic.json (measured on this machine) -->"
        cat "$WORK/table1/table1.md"
        if "$VFSD" experiment "$ROOT/experiments/table1_synthetic.json" -o "$WORK/table1_synthetic" -q \
             > "$WORK/table1_synthetic.log" 2>&1 && [ -f "$WORK/table1_synthetic/table1.md" ]; then
          echo
          sed '1s/^# Table 1:/# Table 1, synthetic (cylinder stand-ins):/' "$WORK/table1_synthetic/table1.md"
        else
          echo; echo "Synthetic table: vfsd experiment failed (see work/table1_synthetic.log)."
        fi
      } > "$OUT/table1.md"
      echo "  table1.md (vfsd experiment: real and synthetic)"
    else
      echo "figures: vfsd experiment failed (see $WORK/table1.log); Table 1 from vfsd deform" >&2
    fi
  fi
  if [ ! -f "$OUT/table1.md" ] || ! grep -q "vfsd experiment" "$OUT/table1.md"; then
    reports=()
    for s in box dragon_substitute leg_bend1 leg_bend2 finger; do
      f="$ROOT/experiments/scenarios/table1_$s.json"
      [ -f "$f" ] || continue
      label=${s%_substitute}; label=${label/leg_bend/leg}
      "$VFSD" deform "$f" --report "$WORK/table1_$label.json" -q && reports+=("$WORK/table1_$label.json")
    done
    "$PY" "$ROOT/paper_figures/table1_from_reports.py" "$OUT/table1.md" "${reports[@]}" || failed+=("table1")
  fi
fi

if [ -s "$NOTES" ]; then
  echo "figures: substitutions:"
  sed 's/^/  /' "$NOTES"
fi
echo "figures: $(find "$OUT" -maxdepth 1 -name '*.png' | wc -l) PNGs in $OUT, $(( $(date +%s) - start )) s"
if [ ${#failed[@]} -gt 0 ]; then
  echo "figures: FAILED: ${failed[*]}" >&2
  exit 1
fi
