# Fig. 3: "Left: an implicit boundary defined by a few points. Right: the corresponding vertices
# marked." The inner boundary of the bust scene as a tube through its control points, and the
# vertices inside its tube (the inner band, d(x) <= t) marked, without the tubes.
# Output: fig3_boundary_tube.png, fig3_marked_vertices.png.
scene fig2_bunny_bust_rotation substitute_fig2_cylinder_bust.json
render fig3_boundary_tube.png --color none --control-points --zoom 1.3 --title "Fig. 3 left: implicit boundaries from a few points (the bust of Fig. 2, to be $(motion_text))$SUBST"
render fig3_marked_vertices.png --color labels --no-boundaries --mark-bands --zoom 1.3 \
  --title "Fig. 3 right: vertices in the tubes marked$SUBST"
