#pragma once
/// \file self_intersections.h
/// Intersecting face pairs of the rest and deformed meshes with CGAL's
/// PMP::self_intersections<Sequential_tag> (box-intersection filter + exact EPICK predicates), the
/// strict count of pairs sharing no vertex, and the pairs that are new in the deformed mesh.

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "mesh/mesh.h"

namespace vfsd {

struct SelfIntersectionSettings {
  /// Stop collecting after this many pairs per mesh (CGAL's maximum_number); a capped count is a lower
  /// bound and is flagged in the result. Default 1,000,000 (bounds memory and time on a shredded mesh).
  long long max_pairs = 1'000'000;
  /// Keep the deformed mesh's pair list in the result (for export). Default false.
  bool keep_pairs = false;
  /// \throw InvalidInput naming the field for max_pairs < 1.
  void validate() const;
};

/// One face pair (f < g) reported by CGAL.
using FacePair = std::pair<int, int>;

struct SelfIntersectionMetrics {
  bool available = false;   ///< false when the connectivity cannot be a CGAL Surface_mesh
  std::string null_reason;
  long long rest_pairs = 0;          ///< PMP pairs f ≠ g of the rest mesh (includes folds across an edge
                                     ///< and pairs meeting beyond a shared vertex)
  long long rest_strict = 0;         ///< rest pairs sharing no vertex
  long long deformed_pairs = 0;      ///< PMP pairs f ≠ g of the deformed mesh
  long long deformed_strict = 0;     ///< deformed pairs sharing no vertex
  long long new_pairs = 0;           ///< deformed pairs that are not rest pairs
  long long new_strict = 0;          ///< new pairs sharing no vertex
  long long rest_degenerate = 0;     ///< faces CGAL reports as (f, f): collinear corners
  long long deformed_degenerate = 0;
  bool capped = false;               ///< a count hit max_pairs (counts are lower bounds)
  std::vector<FacePair> deformed_pair_list;  ///< only with keep_pairs: all deformed pairs f < g (f ≠ g)
  std::vector<unsigned char> deformed_pair_is_new;  ///< parallel to deformed_pair_list
  std::vector<FacePair> rest_pair_list;      ///< only with keep_pairs: all rest pairs f ≤ g (degenerate (f, f) too)
};

/// Intersecting pairs of one mesh, f < g, sorted; degenerate (f, f) entries included.
/// \param capped set when the search stopped at max_pairs. \pre F is valid over V.
/// \throw InvalidInput when the connectivity is non-manifold (CGAL Surface_mesh refuses a face).
std::vector<FacePair> self_intersecting_pairs(const Positions& V, const Faces& F, long long max_pairs, bool* capped);

/// Rest and deformed pairs and their difference. Never throws for a non-manifold mesh: the result is
/// then unavailable with a reason. \pre deformed.rows() == rest.V.rows(), finite.
/// \param face_origin for a refined mesh (Problem::face_origin): the unrefined face of every face. A
///        deformed pair is then new only if the unrefined faces it lies in did not intersect at rest
///        (some rest pair lies in the same two unrefined faces): an intersection present at rest that
///        moves across the small faces of a refined mesh is the same intersection, as on the unrefined
///        mesh (docs/method.md §4k). Null or empty: faces compared as they are.
SelfIntersectionMetrics evaluate_self_intersections(const Mesh& rest, const Positions& deformed,
                                                    const SelfIntersectionSettings& settings = {},
                                                    const std::vector<int>* face_origin = nullptr);

/// A mesh for inspecting intersections: the deformed mesh with vertices split per face (3·#F vertices)
/// so each face carries its own colour: new pairs red (230,30,30), pairs present at rest orange
/// (240,160,20), other faces light grey (200,200,200). Feed it to write_colored_ply.
/// \pre `metrics` was computed with keep_pairs = true.
struct ColoredMesh {
  Mesh mesh;
  std::vector<std::array<unsigned char, 3>> vertex_colors;
};
ColoredMesh intersection_highlight_mesh(const Faces& F, const Positions& deformed, const SelfIntersectionMetrics& metrics);

}  // namespace vfsd
