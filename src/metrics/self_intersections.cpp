// CGAL translation unit 2 of 2 of the metrics module (the other is volume.cpp).
#include "metrics/self_intersections.h"

#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include <algorithm>
#include <iterator>

#include "core/errors.h"
#include "metrics/detail/cgal_mesh.h"

namespace vfsd {

void SelfIntersectionSettings::validate() const {
  VFSD_CHECK(max_pairs >= 1, "SelfIntersectionSettings: max_pairs must be >= 1, got ", max_pairs);
}

std::vector<FacePair> self_intersecting_pairs(const Positions& V, const Faces& F, long long max_pairs, bool* capped) {
  std::string why;
  auto m = detail::to_cgal_mesh(V, F, why);
  VFSD_CHECK(m.has_value(), "self_intersections: ", why);
  namespace PMP = CGAL::Polygon_mesh_processing;
  using FD = detail::CgalMesh::Face_index;
  std::vector<std::pair<FD, FD>> raw;
  PMP::self_intersections<CGAL::Sequential_tag>(faces(*m), *m, std::back_inserter(raw),
                                                 CGAL::parameters::maximum_number(static_cast<unsigned>(
                                                     std::min<long long>(max_pairs, 0xffffffffLL))));
  if (capped) *capped = static_cast<long long>(raw.size()) >= max_pairs;
  std::vector<FacePair> out;
  out.reserve(raw.size());
  for (const auto& [a, b] : raw) {
    const int fa = static_cast<int>(a.idx()), fb = static_cast<int>(b.idx());
    out.emplace_back(std::min(fa, fb), std::max(fa, fb));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

namespace {

bool share_vertex(const Faces& F, int f, int g) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (F(f, i) == F(g, j)) return true;
  return false;
}

}  // namespace

SelfIntersectionMetrics evaluate_self_intersections(const Mesh& rest, const Positions& deformed,
                                                    const SelfIntersectionSettings& settings,
                                                    const std::vector<int>* face_origin) {
  settings.validate();
  VFSD_CHECK(deformed.rows() == rest.V.rows(), "evaluate_self_intersections: ", deformed.rows(),
             " deformed positions for ", rest.V.rows(), " rest vertices");
  SelfIntersectionMetrics out;
  std::vector<FacePair> rest_pairs, def_pairs;
  bool capped_rest = false, capped_def = false;
  try {
    rest_pairs = self_intersecting_pairs(rest.V, rest.F, settings.max_pairs, &capped_rest);
    def_pairs = self_intersecting_pairs(deformed, rest.F, settings.max_pairs, &capped_def);
  } catch (const InvalidInput& e) {
    out.null_reason = e.what();
    return out;
  }
  out.available = true;
  out.capped = capped_rest || capped_def;
  if (settings.keep_pairs) out.rest_pair_list = rest_pairs;
  for (const auto& [f, g] : rest_pairs) {
    if (f == g) {
      ++out.rest_degenerate;
      continue;
    }
    ++out.rest_pairs;
    if (!share_vertex(rest.F, f, g)) ++out.rest_strict;
  }
  const bool by_origin = face_origin != nullptr && !face_origin->empty();
  VFSD_CHECK(!by_origin || static_cast<Eigen::Index>(face_origin->size()) == rest.F.rows(),
             "evaluate_self_intersections: ", face_origin ? face_origin->size() : 0, " face origins for ",
             rest.F.rows(), " faces");
  const auto origin_pair = [&](int f, int g) {
    const int a = (*face_origin)[static_cast<std::size_t>(f)], b = (*face_origin)[static_cast<std::size_t>(g)];
    return a < b ? FacePair{a, b} : FacePair{b, a};
  };
  std::vector<FacePair> rest_origin_pairs;
  if (by_origin) {
    for (const auto& [f, g] : rest_pairs)
      if (f != g) rest_origin_pairs.push_back(origin_pair(f, g));
    std::sort(rest_origin_pairs.begin(), rest_origin_pairs.end());
  }
  for (const auto& [f, g] : def_pairs) {
    if (f == g) {
      ++out.deformed_degenerate;
      continue;
    }
    const bool strict = !share_vertex(rest.F, f, g);
    const bool is_new =
        by_origin ? !std::binary_search(rest_origin_pairs.begin(), rest_origin_pairs.end(), origin_pair(f, g))
                  : !std::binary_search(rest_pairs.begin(), rest_pairs.end(), FacePair{f, g});
    ++out.deformed_pairs;
    out.deformed_strict += strict;
    out.new_pairs += is_new;
    out.new_strict += is_new && strict;
    if (settings.keep_pairs) {
      out.deformed_pair_list.emplace_back(f, g);
      out.deformed_pair_is_new.push_back(is_new);
    }
  }
  return out;
}

ColoredMesh intersection_highlight_mesh(const Faces& F, const Positions& deformed, const SelfIntersectionMetrics& metrics) {
  // 0 = clean, 1 = intersecting at rest too, 2 = new.
  std::vector<unsigned char> state(static_cast<std::size_t>(F.rows()), 0);
  for (std::size_t k = 0; k < metrics.deformed_pair_list.size(); ++k) {
    const unsigned char s = metrics.deformed_pair_is_new[k] ? 2 : 1;
    for (int f : {metrics.deformed_pair_list[k].first, metrics.deformed_pair_list[k].second})
      state[f] = std::max(state[f], s);
  }
  ColoredMesh out;
  out.mesh.V.resize(3 * F.rows(), 3);
  out.mesh.F.resize(F.rows(), 3);
  out.vertex_colors.resize(static_cast<std::size_t>(3 * F.rows()));
  const std::array<unsigned char, 3> palette[3] = {{200, 200, 200}, {240, 160, 20}, {230, 30, 30}};
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      out.mesh.V.row(3 * f + k) = deformed.row(F(f, k));
      out.mesh.F(f, k) = static_cast<int>(3 * f + k);
      out.vertex_colors[3 * f + k] = palette[state[f]];
    }
  return out;
}

}  // namespace vfsd
