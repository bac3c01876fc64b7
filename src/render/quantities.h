#pragma once
/// \file quantities.h
/// Per-vertex quantities for heat maps, from a rest and a deformed mesh with the same connectivity:
/// conformal distortion σ₁/σ₂ and area ratio A'/A (per triangle, averaged onto vertices with rest
/// area weights) and displacement |x' − x|.

#include <string>
#include <vector>

#include "mesh/mesh.h"

namespace vfsd::render {

enum class Quantity { Distortion, Area, Displacement };

/// "distortion", "area", "displacement".
const char* quantity_name(Quantity q);

/// Per-vertex values. Distortion: area-weighted mean over incident faces of σ₁/σ₂ (1 = conformal;
/// collapsed faces capped at 100). Area: Σ A'_f / Σ A_f over incident faces (1 = preserved).
/// Displacement: |x'_v − x_v|. Isolated vertices get 1, 1, 0.
/// \pre deformed.rows() == rest.V.rows().
std::vector<double> vertex_quantity(const Mesh& rest, const Positions& deformed, Quantity q);

}  // namespace vfsd::render
