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
# VFSD with flow-adaptive refinement (vfsd-refined, docs/method.md §4k) beside VFSD and the baselines.
method_row fig8 "Fig. 8: boundaries approaching - VFSD, VFSD refined (eps 1e-3) and baselines" --view 1,0.35,-0.25 --up 0,0,1
