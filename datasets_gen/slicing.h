#pragma once
/// \file slicing.h
/// Plane cross-sections of a rest mesh (CGAL::Polygon_mesh_slicer) and distances to the surface
/// (CGAL AABB tree). CGAL stays in slicing.cpp.

#include <Eigen/Core>
#include <vector>

#include "mesh/mesh.h"

namespace vfsd::datasets {

/// One connected component of a plane section. Every point lies on a mesh edge (or vertex), every
/// segment inside one triangle, so the whole polyline lies on the surface.
struct SectionCurve {
  std::vector<Eigen::Vector3d> points;  ///< for a closed loop the last point is NOT repeated
  bool closed = false;
};

/// All components of {x : n·(x − point) = 0} ∩ surface. \throw InvalidInput for a zero normal or a
/// non-manifold mesh.
std::vector<SectionCurve> slice_mesh(const Mesh& mesh, const Eigen::Vector3d& point, const Eigen::Vector3d& normal);

/// Largest distance from any of `points` to the surface (triangles) of `mesh`.
double max_distance_to_surface(const Mesh& mesh, const std::vector<Eigen::Vector3d>& points);

}  // namespace vfsd::datasets
