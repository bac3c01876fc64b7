# Fig. 1: "Blending the deformation" - the 2-D construction. A linear field (translation along its
# isolines), the blending function b of two implicit polygonal boundaries (Eq. 6 + Eq. 7), the
# blended field p = b*e and the divergence-free field v = (-dp/dy, dp/dx), with streamlines.
# Output: fig1_construction.png (all four) and fig1_{linear_field,blending_function,blended_field,
# divergence_free_field}.png.
"$PY" "$ROOT/paper_figures/fig1_construction.py" "$OUT"
