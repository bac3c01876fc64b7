# Fig. 8: "When the boundaries move close to each other, the shape is distorted." The box bent
# strongly (fig8_box_boundaries_approach): the boundaries approach, the centre distorts (volume
# still preserved). Half and full bend, and the conformal distortion at the full bend.
# Output: fig8_half.png, fig8_full.png, fig8_distortion.png, fig8_row_<method>.png, fig8_comparison.png.
scene fig8_box_boundaries_approach substitute_fig8_box_close.json
deform fig8_half --amount 0.5
deform fig8_full
render fig8_half.png --deformed "$WORK/fig8_half.off" --amount 0.5 --color labels --view 1,0.35,-0.25 --up 0,0,1 \
  --fit-mesh "$WORK/fig8_full.off" --title "Fig. 8: half bend$SUBST"
render fig8_full.png --deformed "$WORK/fig8_full.off" --color labels --view 1,0.35,-0.25 --up 0,0,1 \
  --title "Fig. 8: full bend, boundaries close$SUBST" --caption "dV/V = $(metric "$WORK/fig8_full.json" volume_change_pct) %"
render fig8_distortion.png --deformed "$WORK/fig8_full.off" --color distortion --no-boundaries --view 1,0.35,-0.25 --up 0,0,1 \
  --title "Fig. 8: conformal distortion at the centre"

# VFSD with flow-adaptive refinement (vfsd-refined, docs/method.md §4k) beside VFSD and the baselines, on
# this scene (before SCEN names the central-boundary scene below).
method_row fig8 "Fig. 8: boundaries approaching - VFSD, VFSD refined (eps 1e-3) and baselines" --view 1,0.35,-0.25 --up 0,0,1

# Past today's refusal (docs/method.md §4j): the same box bent 85°, which the pre-flight refuses with two
# boundaries (refused from about 78°: the inner tube would reach the outer one); a central boundary placed
# halfway by plane slicing (--central auto) splits the bend into two stages whose tubes stay apart. The
# squeezed support then meets the static outer band from about 77° on (static_contact) and folds on the
# compressed side (new pairs in the caption): the figure shows what the split does, not a clean result.
# Output: fig8_central.png (and $WORK/fig8_central_refused.txt, the refusal without it).
SCEN="$ROOT/paper_figures/scenes/fig8_box_central.json"
if "$VFSD" deform "$SCEN" -q --no-contact-check 2>"$WORK/fig8_central_refused.txt"; then
  echo "fig8: the 85 deg bend was expected to be refused without a central boundary" >&2
  exit 1
fi
deform fig8_central --central auto --no-contact-check --metrics volume,self_intersections,static_contact
render fig8_central.png --deformed "$WORK/fig8_central.off" --color labels --view 1,0.35,-0.25 --up 0,0,1 \
  --title "Fig. 8 past the pre-flight: 85 deg with a central boundary" \
  --caption "dV/V = $(metric "$WORK/fig8_central.json" volume_change_pct) %, new pairs $(metric "$WORK/fig8_central.json" self_intersections_new), static contact from amount $(metric "$WORK/fig8_central.json" contact_lambda)"
