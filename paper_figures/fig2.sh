# Fig. 2: "By drawing boundaries onto the surface, the user can define a support region (here the
# body) and a handle region (head)." The bust (bunny00 from CGAL's data, datasets_gen's
# fig2_bunny_bust_rotation): the inner (red) and outer (blue) boundary tubes, the knob (yellow
# stick) and the joint (white sphere); regions coloured; then the head rotated (35° about the vertical
# axis, as the spec and the paper's figure).
# Output: fig2_boundaries.png, fig2_regions.png, fig2_deformed.png.
scene fig2_bunny_bust_rotation substitute_fig2_cylinder_bust.json
deform fig2
render fig2_boundaries.png --color none --title "Fig. 2: boundaries on the bust$SUBST"
render fig2_regions.png --color labels --title "Fig. 2: handle (orange), support (green), fixed (grey)$SUBST"
render fig2_deformed.png --deformed "$WORK/fig2.off" --color labels --title "Fig. 2: head $(motion_text)$SUBST" \
  --caption "dV/V = $(metric "$WORK/fig2.json" volume_change_pct) %"
