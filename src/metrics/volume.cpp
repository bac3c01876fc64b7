// CGAL translation unit 1 of 2 of the metrics module (the other is self_intersections.cpp).
#include "metrics/volume.h"

#include <CGAL/Polygon_mesh_processing/measure.h>

#include <unordered_map>

#include "core/errors.h"
#include "metrics/detail/cgal_mesh.h"

namespace vfsd {

namespace {
std::uint64_t edge_key(int a, int b) { return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b); }
}  // namespace

std::string volume_precondition_failure(const Positions& V, const Faces& F) {
  if (F.rows() == 0) return "the mesh has no faces";
  // Directed edge -> occurrences. Closed + edge-manifold + consistently oriented <=> each directed
  // edge exactly once and its twin exactly once.
  std::unordered_map<std::uint64_t, int> count;
  count.reserve(static_cast<std::size_t>(3 * F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++count[edge_key(F(f, k), F(f, (k + 1) % 3))];
  int boundary = 0, duplicated = 0;
  std::string first;
  for (const auto& [key, n] : count) {
    const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
    if (n > 1) {
      if (duplicated++ == 0 && first.empty())
        first = "directed edge (" + std::to_string(a) + ", " + std::to_string(b) + ") is used by " + std::to_string(n) +
                " faces (non-manifold or inconsistently oriented)";
      continue;
    }
    if (count.find(edge_key(b, a)) == count.end()) {
      if (boundary++ == 0 && first.empty())
        first = "edge (" + std::to_string(a) + ", " + std::to_string(b) + ") has no opposite half-edge";
    }
  }
  if (boundary > 0)
    return "the mesh is not closed (" + std::to_string(boundary) + " boundary or inconsistently oriented half-edges; " + first + ")";
  if (duplicated > 0)
    return "the mesh is not a consistently oriented 2-manifold (" + std::to_string(duplicated) + " repeated directed edges; " + first + ")";
  const double vol = signed_volume(V, F);
  if (!(vol > 0.0))
    return "the mesh is inside-out or flat (signed volume " + detail::concat(vol) + " <= 0; faces must be counter-clockwise seen from outside)";
  return {};
}

double cgal_volume(const Positions& V, const Faces& F) {
  std::string why;
  auto m = detail::to_cgal_mesh(V, F, why);
  VFSD_CHECK(m.has_value(), "cgal_volume: ", why);
  return CGAL::to_double(CGAL::Polygon_mesh_processing::volume(*m));
}

VolumeMetrics evaluate_volume(const Mesh& rest, const Positions& deformed) {
  VFSD_CHECK(deformed.rows() == rest.V.rows(), "evaluate_volume: ", deformed.rows(), " deformed positions for ",
             rest.V.rows(), " rest vertices");
  VolumeMetrics out;
  out.null_reason = volume_precondition_failure(rest.V, rest.F);
  if (!out.null_reason.empty()) return out;
  std::string why;
  auto m = detail::to_cgal_mesh(rest.V, rest.F, why);
  if (!m) {
    out.null_reason = why;
    return out;
  }
  namespace PMP = CGAL::Polygon_mesh_processing;
  const double v0 = CGAL::to_double(PMP::volume(*m));
  // Same connectivity, deformed points: overwrite the point property in place (vertex i = row i).
  for (auto v : m->vertices()) {
    const auto i = static_cast<Eigen::Index>(v.idx());
    m->point(v) = detail::CgalPoint(deformed(i, 0), deformed(i, 1), deformed(i, 2));
  }
  const double v1 = CGAL::to_double(PMP::volume(*m));
  out.rest = v0;
  out.deformed = v1;
  out.change_pct = 100.0 * (v1 - v0) / v0;
  return out;
}

}  // namespace vfsd
