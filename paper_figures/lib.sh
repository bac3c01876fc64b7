# Helpers sourced by scripts/regenerate_figures.sh for the figure specs paper_figures/fig*.sh.
# Provided by the caller: ROOT, VFSD (the vfsd binary), OUT (paper_figures/out), WORK (scratch:
# deformed meshes, reports, compare folders), DATASETS (datasets/), PY (/usr/bin/python3).
# Image size: FIG_W × FIG_H (default 800×600).
FIG_W="${FIG_W:-800}"
FIG_H="${FIG_H:-600}"
: > "${NOTES:=$WORK/notes.txt}"

# scene NAME SUBSTITUTE_JSON: sets SCEN to datasets/scenarios/NAME.json when it exists, else to the
# builtin substitute paper_figures/scenes/SUBSTITUTE_JSON, and SUBST to a note for titles.
scene() {
  if [ -f "$DATASETS/scenarios/$1.json" ]; then
    SCEN="$DATASETS/scenarios/$1.json"
    SUBST=""
  else
    SCEN="$ROOT/paper_figures/scenes/$2"
    SUBST=" (SUBSTITUTE: builtin shape, datasets/ missing)"
    echo "$1: datasets/scenarios/$1.json missing; substituted paper_figures/scenes/$2" >> "$NOTES"
  fi
}

# deform STEM [vfsd deform options...]: deforms $SCEN into $WORK/STEM.off with report $WORK/STEM.json.
deform() {
  local stem="$1"
  shift
  "$VFSD" deform "$SCEN" -o "$WORK/$stem.off" --report "$WORK/$stem.json" -q "$@"
}

# [RW=W RH=H] render OUT_NAME [vfsd render options...]: renders $SCEN to $OUT/OUT_NAME (RW×RH
# pixels, default FIG_W×FIG_H).
render() {
  local name="$1"
  shift
  "$VFSD" render "$SCEN" -W "${RW:-$FIG_W}" -H "${RH:-$FIG_H}" -o "$OUT/$name" -q "$@"
  echo "  $name"
}

# metric REPORT.json KEY: prints metrics.KEY of a report ("n/a" when absent).
metric() {
  "$PY" - "$1" "$2" <<'PYEOF'
import json, sys
try:
    v = json.load(open(sys.argv[1]))["metrics"].get(sys.argv[2])
except Exception:
    v = None
print("n/a" if v is None else (f"{v:.4g}" if isinstance(v, float) else v))
PYEOF
}

# motion_text: the motion of $SCEN in words ("rotated 35 deg about (0, 1, 0)", "translated by (...)").
motion_text() {
  "$PY" - "$SCEN" <<'PYEOF'
import json, sys
m = json.load(open(sys.argv[1]))["motion"]
vec = lambda v: "(" + ", ".join(f"{x:g}" for x in v) + ")"
if m.get("type") in ("rotate", "twist"):
    word = "rotated" if m["type"] == "rotate" else "twisted"
    print(f"{word} {m.get('angle_deg', 0):g} deg about {vec(m.get('axis', [0, 0, 1]))}")
elif m.get("type") == "translate":
    print(f"translated by {vec(m.get('offset', [0, 0, 0]))}")
else:
    print(m.get("type", "moved"))
PYEOF
}

# method_panel OUT_NAME CMP_DIR METHOD [render options...]: METHOD's mesh at amount 1 from the `vfsd compare`
# folder CMP_DIR, drawn over $SCEN with region colours (480×400); over the method's own rest mesh where it
# changed the mesh (CMP_DIR/METHOD_rest.off, vfsd-refined: `vfsd render --rest-mesh`, regions computed there).
method_panel() {
  local name="$1" cmp="$2" m="$3"
  shift 3
  local rest=()
  [ -f "$cmp/${m}_rest.off" ] && rest=(--rest-mesh "$cmp/${m}_rest.off")
  RW=480 RH=400 render "$name" "${rest[@]}" --deformed "$cmp/${m}_1.off" --color labels "$@"
}

# method_row LABEL TITLE [render options...]: `vfsd compare` of $SCEN at amount 1 with the methods
# FIG_ROW_METHODS (default vfsd, vfsd-refined and the Laplacian and ARAP baselines) and the volume,
# self-intersection and distortion metrics; one image per method, all from the camera of VFSD's mesh,
# with the volume change, new self-intersections and flipped faces under each; and the row
# $OUT/LABEL_comparison.png (method_panel each). FIGURES_SKIP_COMPARE=1 skips it.
method_row() {
  local label="$1" title="$2"
  shift 2
  [ "${FIGURES_SKIP_COMPARE:-0}" = 1 ] && return 0
  local cmp="$WORK/compare_$label"
  rm -rf "$cmp"  # compare refuses a folder that holds its records (the runner's rule)
  "$VFSD" compare "$SCEN" --methods "${FIG_ROW_METHODS:-vfsd,vfsd-refined,membrane,thin-plate,lse,arap}" --amounts 1 \
    --metrics volume,self_intersections,distortion -o "$cmp" > "$cmp.log" 2>&1 \
    || echo "  compare $label: some methods failed (see $cmp.log)"
  local methods m caption images=()
  methods=$(tail -n +2 "$cmp/cells.csv" 2>/dev/null | cut -d, -f4 | awk '!seen[$0]++')
  for m in $methods; do
    [ -f "$cmp/${m}_1.off" ] || continue
    caption=$("$PY" "$ROOT/paper_figures/caption.py" "$cmp/cells.csv" "$m")
    method_panel "${label}_row_${m}.png" "$cmp" "$m" --fit-mesh "$cmp/vfsd_1.off" --zoom 0.9 --title "$m" \
      --caption "$caption" "$@"
    images+=("$OUT/${label}_row_${m}.png")
  done
  [ "${#images[@]}" -gt 0 ] && "$PY" "$ROOT/paper_figures/montage.py" "$OUT/${label}_comparison.png" --columns 3 \
    "$title (under each: volume change, new self-intersections, flipped faces)$SUBST" "${images[@]}"
  return 0
}
