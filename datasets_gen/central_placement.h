#pragma once
/// \file central_placement.h
/// Automatic placement of a central boundary halfway between the inner and the outer one
/// (docs/method.md §4j), by the plane slicing the scenario generator places boundaries with:
/// the plane through the midpoint of the two polygons' barycentres, normal the mean of their
/// (consistently oriented) plane normals; the section loop nearest that midpoint, resampled to as many
/// points as the larger of the two polygons; threshold the smaller of their thresholds. Eigen only
/// (the slicer's CGAL stays in slicing.cpp).

#include "mesh/mesh.h"
#include "scenario/scenario.h"

namespace vfsd::datasets {

/// \throw InvalidInput "central boundary: ..." when the polygons coincide, the plane misses the mesh, or no
///        closed section loop lies within the distance of the two barycentres.
BoundarySpec place_central_boundary(const Mesh& mesh, const BoundarySpec& inner, const BoundarySpec& outer);

}  // namespace vfsd::datasets
