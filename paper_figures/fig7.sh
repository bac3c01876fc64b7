# Fig. 7: "'Wrinkles' can be produced by translating the handle across the surface. Although they
# appear to be rather strong, no self-intersections of the surface occur." The head
# (fig7_head_wrinkles): rest, translated parallel to the surface, and the displacement heat map.
# Output: fig7_rest.png, fig7_wrinkles.png, fig7_displacement.png, fig7_row_<method>.png, fig7_comparison.png.
scene fig7_head_wrinkles substitute_fig7_box_slide.json
deform fig7
render fig7_rest.png --fit moving --view 1,0,-0.3 --up 0,1,0 --color labels --title "Fig. 7: head at rest$SUBST"
render fig7_wrinkles.png --fit moving --view 1,0,-0.3 --up 0,1,0 --deformed "$WORK/fig7.off" --color none --title "Fig. 7: handle slid across the cheek$SUBST" \
  --caption "new self-intersections: $(metric "$WORK/fig7.json" self_intersections_new)"
render fig7_displacement.png --fit moving --view 1,0,-0.3 --up 0,1,0 --deformed "$WORK/fig7.off" --color displacement --no-boundaries \
  --title "Fig. 7: displacement"
# VFSD with flow-adaptive refinement (vfsd-refined, docs/method.md §4k) beside VFSD and the baselines.
method_row fig7 "Fig. 7: wrinkles - VFSD, VFSD refined (eps 1e-3) and baselines" --view 1,0,-0.3 --up 0,1,0
