# Fig. 6: "By translating the horse head, the neck deforms in a natural manner." (No horse in the
# free data sets: datasets_gen pulls the camel's head, fig6_camel_head_pull.) Rest, pulled, and the
# area change A'/A (the neck thins at constant volume).
# Output: fig6_rest.png, fig6_pulled.png, fig6_area.png.
scene fig6_camel_head_pull substitute_fig6_cylinder_pull.json
deform fig6
render fig6_rest.png --fit moving --color labels --title "Fig. 6: camel (horse stand-in) at rest$SUBST"
render fig6_pulled.png --fit moving --deformed "$WORK/fig6.off" --color labels \
  --title "Fig. 6: head pulled$SUBST" --caption "dV/V = $(metric "$WORK/fig6.json" volume_change_pct) %"
render fig6_area.png --fit moving --deformed "$WORK/fig6.off" --color area --no-boundaries \
  --title "Fig. 6: area change of the neck"
