#include "metrics/fold_attribution.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "core/errors.h"
#include "deform/tube_fatness.h"
#include "metrics/metric.h"
#include "metrics/surface_distortion.h"
#include "metrics/vfsd_space_map.h"

namespace vfsd {

AttributionInput attribution_input(const MetricInput& in) {
  AttributionInput ai;
  ai.rest = in.rest;
  ai.deformed = in.deformed;
  ai.regions = in.regions;
  ai.problem = in.problem;
  ai.amount = in.amount;
  ai.space_deformation = in.space_deformation;
  return ai;
}

void AttributionSettings::validate() const {
  VFSD_CHECK(std::isfinite(chord_epsilon) && chord_epsilon > 0.0,
             "AttributionSettings: chord_epsilon must be finite and > 0, got ", chord_epsilon);
  VFSD_CHECK(max_listed >= 0, "AttributionSettings: max_listed must be >= 0, got ", max_listed);
}

const char* fold_cause_name(FoldCause c) {
  switch (c) {
    case FoldCause::RestAdjacent: return "rest_adjacent";
    case FoldCause::Collision: return "collision";
    case FoldCause::Discretisation: return "discretisation";
    case FoldCause::Other: return "other";
    case FoldCause::Piecewise: return "piecewise";
  }
  return "other";
}

namespace {

bool is_moving(Region r) { return r == Region::Handle || r == Region::InnerBand || r == Region::Support; }

class Attributor {
 public:
  Attributor(const AttributionInput& in, const AttributionSettings& s) : in_(in), s_(s) {
    const Mesh& rest = *in.rest;
    diag_ = bounding_box_diagonal(rest.V);
    touches_rest_vertex_.assign(static_cast<std::size_t>(rest.num_vertices()), 0);
    const Problem* p = in.problem;
    if (p && !p->face_origin.empty() && p->origin_faces.rows() > 0 &&
        static_cast<Eigen::Index>(p->face_origin.size()) == rest.F.rows()) {
      // A refined mesh (Problem::face_origin): adjacency as on the unrefined mesh. An unrefined face that
      // holds a rest pair marks its unrefined corners, and a face touches the rest pairs when the
      // unrefined face it lies in has a marked corner, so the touching zone does not shrink with the faces.
      origin_ = &p->face_origin;
      origin_faces_ = &p->origin_faces;
      for (const auto& [f, g] : *in.rest_pairs)
        for (int h : {f, g})
          for (int k = 0; k < 3; ++k) touches_rest_vertex_[(*origin_faces_)((*origin_)[h], k)] = 1;
    } else {
      for (const auto& [f, g] : *in.rest_pairs)
        for (int h : {f, g})
          for (int k = 0; k < 3; ++k) touches_rest_vertex_[rest.F(h, k)] = 1;
    }
    if (in.problem && in.space_deformation && in.amount) {
      map_ = make_vfsd_space_map(*in.problem, *in.amount);
      motion_ = in.problem->motion.scaled(*in.amount);
    } else if (!in.space_deformation) {
      chord_null_reason_ = "no map of space: a surface solve, or no space-deformation method given";
    } else {
      chord_null_reason_ = "no problem or amount given";
    }
    if (in.problem) {
      const Boundaries& b = in.problem->boundaries;
      fat_inner_ = tube_fatness(b.inner, b.params.t_inner);
      fat_outer_ = tube_fatness(b.outer, b.params.t_outer);
    }
  }

  const std::string& chord_null_reason() const { return chord_null_reason_; }

  AttributedFold attribute(int f, int g) {
    const Faces& F = in_.rest->F;
    AttributedFold a;
    a.f = f;
    a.g = g;
    std::vector<int> faces = {f};
    if (g >= 0) faces.push_back(g);
    for (int h : faces)
      for (int k = 0; k < 3; ++k)
        a.touches_rest |= touches_rest_vertex_[origin_ ? (*origin_faces_)((*origin_)[h], k) : F(h, k)] != 0;
    if (g >= 0)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) a.shares_vertex |= F(f, i) == F(g, j);
    if (in_.regions) {
      a.regions_f = face_regions(f);
      if (g >= 0) {
        a.regions_g = face_regions(g);
        const bool mf = face_moves(f), mg = face_moves(g);
        a.static_pair = mf != mg && !a.shares_vertex;
      }
    }
    if (in_.problem) {
      const Boundaries& b = in_.problem->boundaries;
      double di = INFINITY, d_o = INFINITY;
      for (int h : faces)
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector3d x = in_.rest->V.row(F(h, k)).transpose();
          di = std::min(di, b.inner.true_distance(x));
          d_o = std::min(d_o, b.outer.true_distance(x));
        }
      a.dist_inner = di;
      a.dist_outer = d_o;
      const double fat = di <= d_o ? fat_inner_ : fat_outer_;
      if (std::isfinite(fat)) a.fatness = fat;
    }
    if (map_.map) {
      double worst = 0.0;
      bool ok = true;
      for (int h : faces)
        for (int k = 0; k < 3; ++k) {
          const auto d = chord(F(h, k), F(h, (k + 1) % 3));
          if (!d) ok = false;
          else worst = std::max(worst, *d);
        }
      if (ok) a.chord_deviation = worst / diag_;
    }
    if (map_.map && in_.regions && g >= 0 && !a.shares_vertex) {
      const bool fh = has(f, Region::Handle), gh = has(g, Region::Handle);
      const bool fs = has(f, Region::Support), gs = has(g, Region::Support);
      if ((fh && gs) || (gh && fs)) {
        double gap = 0.0;
        bool ok = true;
        for (int h : {fh && gs ? f : -1, gh && fs ? g : -1}) {
          if (h < 0) continue;
          for (int k = 0; k < 3; ++k) {
            const int v = F(h, k);
            if (in_.regions->labels[v] != Region::Handle) continue;
            const Eigen::Vector3d x = in_.rest->V.row(v).transpose();
            try {
              gap = std::max(gap, (map_(x) - motion_.apply(x)).norm());
            } catch (const SolverFailure&) {
              ok = false;
            }
          }
        }
        if (ok) a.handle_flow_gap = gap / diag_;
      }
    }
    if (a.touches_rest)
      a.cause = FoldCause::RestAdjacent;
    else if (a.static_pair)
      a.cause = FoldCause::Collision;
    else if (a.handle_flow_gap && *a.handle_flow_gap > s_.chord_epsilon)
      a.cause = FoldCause::Piecewise;
    else if (a.chord_deviation && *a.chord_deviation > s_.chord_epsilon)
      a.cause = FoldCause::Discretisation;
    else
      a.cause = FoldCause::Other;
    return a;
  }

 private:
  std::string face_regions(int f) const {
    unsigned mask = 0;
    for (int k = 0; k < 3; ++k) mask |= 1u << static_cast<int>(in_.regions->labels[in_.rest->F(f, k)]);
    std::string name;
    for (int r = 0; r < 5; ++r)
      if (mask & (1u << r)) {
        if (!name.empty()) name += '+';
        name += region_name(static_cast<Region>(r));
      }
    return name;
  }
  bool has(int f, Region r) const {
    for (int k = 0; k < 3; ++k)
      if (in_.regions->labels[in_.rest->F(f, k)] == r) return true;
    return false;
  }
  bool face_moves(int f) const {
    for (int k = 0; k < 3; ++k)
      if (is_moving(in_.regions->labels[in_.rest->F(f, k)])) return true;
    return false;
  }
  /// Chord deviation of edge (a, b) in mesh units; empty where the flow could not be integrated.
  std::optional<double> chord(int a, int b) {
    const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint32_t>(std::max(a, b));
    if (auto it = cache_.find(key); it != cache_.end()) return it->second;
    const Regions& R = in_.problem->regions;
    const Eigen::Vector3d mid = 0.5 * (in_.rest->V.row(a) + in_.rest->V.row(b)).transpose();
    const Eigen::Vector3d chord_mid = 0.5 * (in_.deformed->row(a) + in_.deformed->row(b)).transpose();
    std::optional<double> d;
    const bool support = R.labels[a] == Region::Support || R.labels[b] == Region::Support;
    if (!support && R.is_rigid(a) && R.is_rigid(b)) {
      d = (motion_.apply(mid) - chord_mid).norm();  // T_λ is affine: 0 up to rounding
    } else if (!support && !R.is_rigid(a) && !R.is_rigid(b)) {
      d = (mid - chord_mid).norm();  // static: 0
    } else {
      try {
        d = (map_(mid) - chord_mid).norm();
      } catch (const SolverFailure&) {
        d.reset();
      }
    }
    cache_[key] = d;
    return d;
  }

  const AttributionInput& in_;
  const AttributionSettings& s_;
  double diag_ = 1.0;
  std::vector<unsigned char> touches_rest_vertex_;
  const std::vector<int>* origin_ = nullptr;  ///< Problem::face_origin of a refined mesh
  const Faces* origin_faces_ = nullptr;       ///< Problem::origin_faces
  SpaceMap map_;
  RigidMotion motion_;
  std::string chord_null_reason_;
  double fat_inner_ = NAN, fat_outer_ = NAN;
  std::unordered_map<std::uint64_t, std::optional<double>> cache_;
};

nlohmann::json optional_json(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

nlohmann::json fold_json(const AttributedFold& a) {
  using nlohmann::json;
  json j;
  j["kind"] = a.g >= 0 ? "pair" : "flipped";
  j["faces"] = a.g >= 0 ? json::array({a.f, a.g}) : json::array({a.f});
  j["regions"] = a.g >= 0 ? json::array({a.regions_f, a.regions_g}) : json::array({a.regions_f});
  j["touches_rest"] = a.touches_rest;
  j["shares_vertex"] = a.shares_vertex;
  j["static_pair"] = a.static_pair;
  j["dist_inner"] = optional_json(a.dist_inner);
  j["dist_outer"] = optional_json(a.dist_outer);
  j["fatness"] = optional_json(a.fatness);
  j["chord_deviation"] = optional_json(a.chord_deviation);
  j["handle_flow_gap"] = optional_json(a.handle_flow_gap);
  j["cause"] = fold_cause_name(a.cause);
  return j;
}

nlohmann::json counts_json(const std::array<long long, kFoldCauses>& c, bool pairs) {
  nlohmann::json j;
  long long total = 0;
  for (int k = 0; k < kFoldCauses; ++k) {
    const FoldCause cause = static_cast<FoldCause>(k);
    if (!pairs && (cause == FoldCause::Collision || cause == FoldCause::Piecewise)) continue;
    j[fold_cause_name(static_cast<FoldCause>(k))] = c[k];
    total += c[k];
  }
  j["total"] = total;
  return j;
}

}  // namespace

FoldAttribution attribute_folds(const AttributionInput& in, const AttributionSettings& settings) {
  settings.validate();
  VFSD_CHECK(in.rest && in.deformed && in.rest_pairs && in.new_pairs && in.flipped_faces,
             "attribute_folds: missing input (rest mesh, deformed positions, pair or flipped lists)");
  VFSD_CHECK(in.deformed->rows() == in.rest->V.rows(), "attribute_folds: ", in.deformed->rows(),
             " deformed positions for ", in.rest->V.rows(), " rest vertices");
  Attributor at(in, settings);
  FoldAttribution out;
  out.chord_null_reason = at.chord_null_reason();
  for (const auto& [f, g] : *in.new_pairs) {
    AttributedFold a = at.attribute(f, g);
    ++out.pair_counts[static_cast<int>(a.cause)];
    if (in.regions) {
      const auto& [lo, hi] = std::minmax(a.regions_f, a.regions_g);
      ++out.pairs_by_regions[lo + "|" + hi];
    }
    out.pairs.push_back(std::move(a));
  }
  for (int f : *in.flipped_faces) {
    AttributedFold a = at.attribute(f, -1);
    ++out.flipped_counts[static_cast<int>(a.cause)];
    out.flipped.push_back(std::move(a));
  }
  return out;
}

FoldAttribution attribute_folds(const SelfIntersectionMetrics& si, AttributionInput in,
                                const AttributionSettings& settings) {
  VFSD_CHECK(si.available, "attribute_folds: self-intersections unavailable: ", si.null_reason);
  VFSD_CHECK(si.deformed_pair_list.size() == si.deformed_pair_is_new.size() &&
                 (si.deformed_pairs == 0 || !si.deformed_pair_list.empty()) &&
                 (si.rest_pairs + si.rest_degenerate == 0 || !si.rest_pair_list.empty()),
             "attribute_folds: the self-intersections were computed without keep_pairs");
  VFSD_CHECK(in.rest && in.deformed, "attribute_folds: no rest mesh or no deformed positions given");
  std::vector<FacePair> new_pairs;
  for (std::size_t k = 0; k < si.deformed_pair_list.size(); ++k)
    if (si.deformed_pair_is_new[k]) new_pairs.push_back(si.deformed_pair_list[k]);
  const SurfaceDistortion sd = evaluate_surface_distortion(*in.rest, *in.deformed);
  in.rest_pairs = &si.rest_pair_list;
  in.new_pairs = &new_pairs;
  in.flipped_faces = &sd.flipped_face_list;
  return attribute_folds(in, settings);
}

nlohmann::json attribution_json(const FoldAttribution& a, const AttributionSettings& settings) {
  using nlohmann::json;
  json j;
  j["attribution_pairs"] = counts_json(a.pair_counts, true);
  j["attribution_flipped"] = counts_json(a.flipped_counts, false);
  j["attribution_pairs_by_regions"] = json::object();
  for (const auto& [k, n] : a.pairs_by_regions) j["attribution_pairs_by_regions"][k] = n;
  json list = json::array();
  for (const auto* v : {&a.pairs, &a.flipped})
    for (const AttributedFold& f : *v)
      if (static_cast<int>(list.size()) < settings.max_listed) list.push_back(fold_json(f));
  j["attribution_list"] = list;
  j["attribution_chord_epsilon"] = settings.chord_epsilon;
  j["attribution_chord_null_reason"] = a.chord_null_reason.empty() ? json(nullptr) : json(a.chord_null_reason);
  return j;
}

ColoredMesh attribution_highlight_mesh(const Faces& F, const Positions& deformed, const FoldAttribution& a,
                                       const std::vector<FacePair>& rest_pairs) {
  // Rank: 0 clean, 1 at rest only, then other, rest_adjacent, discretisation, piecewise, collision (higher wins).
  std::vector<unsigned char> rank(static_cast<std::size_t>(F.rows()), 0);
  const auto raise = [&](int f, unsigned char r) {
    if (f >= 0 && f < F.rows()) rank[f] = std::max(rank[f], r);
  };
  for (const auto& [f, g] : rest_pairs) raise(f, 1), raise(g, 1);
  const auto rank_of = [](FoldCause c) -> unsigned char {
    switch (c) {
      case FoldCause::Other: return 2;
      case FoldCause::RestAdjacent: return 3;
      case FoldCause::Discretisation: return 4;
      case FoldCause::Piecewise: return 5;
      case FoldCause::Collision: return 6;
    }
    return 2;
  };
  for (const auto* v : {&a.pairs, &a.flipped})
    for (const AttributedFold& x : *v) raise(x.f, rank_of(x.cause)), raise(x.g, rank_of(x.cause));
  const std::array<unsigned char, 3> palette[7] = {{200, 200, 200}, {235, 215, 110}, {200, 40, 200}, {240, 160, 20},
                                                   {40, 90, 230},   {140, 20, 60},   {230, 30, 30}};
  ColoredMesh out;
  out.mesh.V.resize(3 * F.rows(), 3);
  out.mesh.F.resize(F.rows(), 3);
  out.vertex_colors.resize(static_cast<std::size_t>(3 * F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      out.mesh.V.row(3 * f + k) = deformed.row(F(f, k));
      out.mesh.F(f, k) = static_cast<int>(3 * f + k);
      out.vertex_colors[3 * f + k] = palette[rank[f]];
    }
  return out;
}

std::vector<int> refinable_fold_faces(const Mesh& rest, const Positions& deformed, const std::vector<int>& face_origin,
                                      const std::vector<Region>& labels) {
  const SelfIntersectionMetrics m =
      evaluate_self_intersections(rest, deformed, {.max_pairs = 100000, .keep_pairs = true}, &face_origin);
  const auto moves_with_flow = [&](int f) {
    bool rigid = true, fixed = true;
    for (int c = 0; c < 3; ++c) {
      const Region r = labels[static_cast<std::size_t>(rest.F(f, c))];
      rigid = rigid && moves_rigidly(r);
      fixed = fixed && stays_fixed(r);
    }
    return !rigid && !fixed;
  };
  std::vector<int> faces;
  for (std::size_t i = 0; i < m.deformed_pair_list.size(); ++i) {
    const auto [f, g] = m.deformed_pair_list[i];
    if (!m.deformed_pair_is_new[i] || !moves_with_flow(f) || !moves_with_flow(g)) continue;
    faces.push_back(f);
    faces.push_back(g);
  }
  return faces;
}

}  // namespace vfsd
