# Fig. 5: "Local details are slightly distorted in strongly deformed areas (left) and never
# intersect with each other (right)." The comb (datasets_gen's fig5_comb_bend) bent by VFSD:
# regions at rest, the deformed comb, and its conformal distortion heat map.
# Output: fig5_rest.png, fig5_deformed.png, fig5_distortion.png.
scene fig5_comb_bend substitute_fig2_cylinder_bust.json
deform fig5
render fig5_rest.png --color labels --title "Fig. 5: comb at rest$SUBST"
render fig5_deformed.png --deformed "$WORK/fig5.off" --color labels \
  --title "Fig. 5: teeth bent, no contact$SUBST" --caption "new self-intersections: $(metric "$WORK/fig5.json" self_intersections_new)"
render fig5_distortion.png --deformed "$WORK/fig5.off" --color distortion --no-boundaries \
  --title "Fig. 5: conformal distortion of the teeth"
