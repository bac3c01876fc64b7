# Fig. 5: "Local details are slightly distorted in strongly deformed areas (left) and never
# intersect with each other (right)." The comb (datasets_gen's fig5_comb_bend) bent 60° in its
# plane towards its teeth, which presses them together: a rigid tooth spacing would close at about
# 63° of uniform bend, and the Laplacian baselines (and ARAP) make the teeth intersect at this
# amount. Regions at rest, VFSD's comb with the smallest gap between neighbouring teeth
# (tooth_gap.py) and its new self-intersections, its conformal distortion, and a comparison row with
# every baseline of `vfsd compare` (volume change and new self-intersections under each).
# Output: fig5_rest.png, fig5_deformed.png, fig5_distortion.png, fig5_row_<method>.png,
# fig5_comparison.png.
scene fig5_comb_bend substitute_fig2_cylinder_bust.json
deform fig5
gap_caption="new SI $(metric "$WORK/fig5.json" self_intersections_new)"
rest_mesh=$("$PY" -c 'import json, os, sys; m = json.load(open(sys.argv[1]))["mesh"]; print("" if m.startswith("builtin:") else os.path.join(os.path.dirname(sys.argv[1]), m))' "$SCEN")
if [ -n "$rest_mesh" ] && [ -f "$rest_mesh" ] && gaps=$("$PY" "$ROOT/paper_figures/tooth_gap.py" "$rest_mesh" "$WORK/fig5.off"); then
  set -- $gaps
  gap_caption="min tooth gap $2 (rest $1), $gap_caption"
  echo "fig5: VFSD min tooth gap $2 (rest $1)" >> "$WORK/fig5_gap.txt"
fi
render fig5_rest.png --color labels --title "Fig. 5: comb at rest$SUBST" --caption "to be $(motion_text)"
render fig5_deformed.png --deformed "$WORK/fig5.off" --color labels \
  --title "Fig. 5: teeth pressed together by VFSD$SUBST" --caption "$gap_caption"
render fig5_distortion.png --deformed "$WORK/fig5.off" --color distortion --no-boundaries \
  --title "Fig. 5: conformal distortion of the teeth"
if "$VFSD" compare --help > /dev/null 2>&1 && [ "${FIGURES_SKIP_COMPARE:-0}" != 1 ]; then
  cmp="$WORK/compare_fig5"
  rm -rf "$cmp"  # compare refuses a folder that holds its records (the runner's rule)
  "$VFSD" compare "$SCEN" --amounts 1 --metrics volume,self_intersections -o "$cmp" > "$cmp.log" 2>&1 \
    || echo "  compare fig5: some methods failed (see $cmp.log)"
  methods=$(tail -n +2 "$cmp/cells.csv" 2>/dev/null | cut -d, -f4 | sort -u)
  for m in $methods; do
    [ -f "$cmp/${m}_1.off" ] || continue
    method_panel "fig5_row_${m}.png" "$cmp" "$m" --zoom 0.9 \
      --title "$m" --caption "$("$PY" "$ROOT/paper_figures/caption.py" "$cmp/cells.csv" "$m")"
  done
  "$PY" "$ROOT/paper_figures/montage.py" "$OUT/fig5_comparison.png" --columns 5 \
    "Fig. 5: the comb $(motion_text) - VFSD ($gap_caption) vs baselines (under each: volume change, new self-intersections)$SUBST" \
    $(for m in vfsd $methods; do [ -f "$OUT/fig5_row_${m}.png" ] && echo "$OUT/fig5_row_${m}.png"; done | awk '!seen[$0]++')
fi
