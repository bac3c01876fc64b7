# Fig. 4: "Popular application scenarios for boundary constraint modeling": box, dragon, leg 1,
# leg 2, finger (the paper's five scenes, on the Table 1 scenarios: the paper's box, CGAL's dragon,
# armadillo leg bent two ways and hand's thumb, each refined to the paper's size), each at rest (with boundaries, knob, joint) and deformed by VFSD (conformal distortion
# heat map with colour bar), and a comparison row per scene: VFSD and the baselines of `vfsd
# compare` side by side with the volume change and the new self-intersection count under each.
# Output (scene ∈ box, dragon, leg1, leg2, finger): fig4_<scene>_rest.png, fig4_<scene>_vfsd.png, fig4_<scene>_distortion.png,
# fig4_<scene>_row_<method>.png, fig4_<scene>_comparison.png (the row), fig4_overview.png.
fig4_scene() {  # NAME SUBSTITUTE LABEL VIEW UP [FIT]  (FIT: moving = zoom on the non-fixed part)
  local name="$1" sub="$2" label="$3" view="$4" up="$5" fit="${6:-}"
  local fitargs=() rowfit=(--fit-mesh "$WORK/compare_$label/vfsd_1.off")
  if [ -n "$fit" ]; then fitargs=(--fit "$fit" --zoom 0.6); rowfit=(--fit "$fit"); fi
  scene "$name" "$sub"
  local cmp="$WORK/compare_$label"
  rm -rf "$cmp"  # compare refuses a folder that holds its records (the runner's rule)
  "$VFSD" compare "$SCEN" --amounts 1 -o "$cmp" > "$cmp.log" 2>&1 || echo "  compare $label: some methods failed (see $cmp.log)"
  render "fig4_${label}_rest.png" --color labels --view="$view" --up="$up" "${fitargs[@]}" --title "Fig. 4 $label: rest$SUBST" \
    --caption "to be $(motion_text)"
  if [ -f "$cmp/vfsd_1.off" ]; then
    render "fig4_${label}_vfsd.png" --deformed "$cmp/vfsd_1.off" --color labels --view="$view" --up="$up" \
      "${fitargs[@]}" --title "Fig. 4 $label: VFSD$SUBST" --caption "$(motion_text)"
    render "fig4_${label}_distortion.png" --deformed "$cmp/vfsd_1.off" --color distortion --no-boundaries \
      --view="$view" --up="$up" "${fitargs[@]}" --title "Fig. 4 $label: VFSD conformal distortion"
  fi
  local methods
  methods=$(tail -n +2 "$cmp/cells.csv" 2>/dev/null | cut -d, -f4 | sort -u)  # the method column
  for m in $methods; do
    [ -f "$cmp/${m}_1.off" ] || continue
    local caption
    caption=$("$PY" "$ROOT/paper_figures/caption.py" "$cmp/cells.csv" "$m")
    method_panel "fig4_${label}_row_${m}.png" "$cmp" "$m" --view="$view" --up="$up" "${rowfit[@]}" --zoom 0.9 \
      --title "$m" --caption "$caption"
  done
  "$PY" "$ROOT/paper_figures/montage.py" "$OUT/fig4_${label}_comparison.png" --columns 5 \
    "Fig. 4 $label: VFSD vs baselines (under each: volume change, new self-intersections)$SUBST" \
    $(for m in vfsd $methods; do [ -f "$OUT/fig4_${label}_row_${m}.png" ] && echo "$OUT/fig4_${label}_row_${m}.png"; done | awk '!seen[$0]++')
}
fig4_scene fig4_box_bend substitute_box_bend90.json box 1,0.35,-0.25 0,0,1
fig4_scene table1_dragon substitute_dragon_cylinder.json dragon 1,0.2,-0.4 0,1,0
fig4_scene table1_leg1 substitute_leg_cylinder.json leg1 1,0.2,0.3 0,1,0 moving
fig4_scene table1_leg2 substitute_leg2_cylinder.json leg2 0.3,0.2,1 0,1,0 moving
fig4_scene table1_finger substitute_finger_cylinder.json finger -0.4,-0.3,-1 0,1,0 moving
"$PY" "$ROOT/paper_figures/montage.py" "$OUT/fig4_overview.png" "Fig. 4: box, dragon, leg 1, leg 2, finger (rest above, VFSD below)" \
  --columns 5 "$OUT"/fig4_{box,dragon,leg1,leg2,finger}_rest.png "$OUT"/fig4_{box,dragon,leg1,leg2,finger}_vfsd.png
