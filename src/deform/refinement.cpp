#include "deform/refinement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "core/errors.h"
#include "core/statistics.h"
#include "core/timer.h"
#include "deform/jacobian_normals.h"
#include "mesh/edge_bisection.h"

namespace vfsd {

void RefineSettings::validate() const {
  VFSD_CHECK(std::isfinite(epsilon) && epsilon > 0.0, "refine: epsilon must be > 0, got ", epsilon);
  VFSD_CHECK(max_vertices >= 0, "refine: max_vertices must be >= 0 (0: 8 x the vertices), got ", max_vertices);
  VFSD_CHECK(std::isfinite(relative) && relative >= 0.0, "refine: relative must be >= 0 (0: off), got ", relative);
  VFSD_CHECK(std::isfinite(normal_angle_deg) && normal_angle_deg >= 0.0 && normal_angle_deg < 180.0,
             "refine: normal_angle_deg must be in [0, 180) (0: off), got ", normal_angle_deg);
  VFSD_CHECK(std::isfinite(min_edge) && min_edge >= 0.0, "refine: min_edge must be >= 0, got ", min_edge);
  VFSD_CHECK(max_rounds >= 1, "refine: max_rounds must be >= 1, got ", max_rounds);
}

namespace {

bool is_band(Region r) { return r == Region::InnerBand || r == Region::OuterBand; }
bool is_rigid(Region r) { return r == Region::Handle || r == Region::InnerBand; }
bool is_static(Region r) { return r == Region::OuterBand || r == Region::Fixed; }
/// An edge whose chord can depart from the image: not rigid at both ends, not static at both ends.
bool is_candidate(Region a, Region b) { return !(is_rigid(a) && is_rigid(b)) && !(is_static(a) && is_static(b)); }

struct EdgeEval {
  double deviation = 0.0;  ///< |φ(m) − ½(φ(a) + φ(b))|
  double length = 0.0;     ///< |φ(a) − φ(b)|
  Region label = Region::Support;
  Eigen::Vector3d image = Eigen::Vector3d::Zero();  ///< φ(m)
};

class Refiner {
 public:
  Refiner(std::shared_ptr<const Problem> problem, const RefineSettings& s, const VfsdSettings& vfsd)
      : P_(std::move(problem)), s_(s), vfsd_(vfsd), motion_(P_->motion) {
    vfsd_.compute_normals = false;
    diag_ = P_->bbox_diagonal > 0.0 ? P_->bbox_diagonal : 1.0;
    mesh_ = P_->rest;
    labels_ = P_->regions.labels;
    s_.validate();
    if (s_.max_vertices == 0) s_.max_vertices = 8LL * mesh_.num_vertices();
  }

  Refinement run() {
    Stopwatch watch;
    report_.settings = s_;
    report_.vertices_before = mesh_.num_vertices();
    report_.faces_before = mesh_.num_faces();
    VfsdDeformer deformer(vfsd_);
    deformer.prepare(P_);
    X_ = deformer.deform(1.0).positions;
    report_.stop_reason = "converged";
    if (!motion_.is_identity()) {
      if (normals_on()) F_ = deformation_gradients(*P_, motion_, mesh_.V, labels_, vfsd_.threads);
      rounds();
    }
    Refinement out;
    auto Q = std::make_shared<Problem>(*P_);
    Q->rest = mesh_;
    Q->adjacency = vertex_adjacency(Q->rest.F, Q->rest.num_vertices());
    Q->regions.labels = labels_;
    Q->regions.counts = {};
    for (Region r : labels_) ++Q->regions.counts[static_cast<int>(r)];
    out.problem = std::move(Q);
    out.deformed = std::move(X_);
    report_.vertices_after = mesh_.num_vertices();
    report_.faces_after = mesh_.num_faces();
    report_.ms = watch.elapsed_ms();
    out.report = report_;
    return out;
  }

 private:
  bool normals_on() const { return s_.normal_angle_deg > 0.0; }

  void rounds() {
    for (int round = 0;; ++round) {
      const EdgeFaces edges = edge_faces(mesh_.F);
      RefineRound r;
      evaluate(edges, r);
      std::vector<std::pair<double, std::uint64_t>> marks;
      const bool too_short = mark(edges, r, marks);
      report_.epsilon_reached = r.max_deviation;
      if (marks.empty()) {
        report_.rounds.push_back(r);
        report_.stop_reason = too_short ? "min_edge" : "converged";
        return;
      }
      if (round >= s_.max_rounds) {
        report_.rounds.push_back(r);
        report_.stop_reason = "rounds";
        return;
      }
      const std::vector<std::uint64_t> closed = within_budget(edges, marks);
      if (closed.empty()) {
        report_.rounds.push_back(r);
        report_.stop_reason = "budget";
        return;
      }
      split(edges, closed);
      r.added = static_cast<long long>(closed.size());
      report_.rounds.push_back(r);
    }
  }

  /// The continuous region function at the rest midpoint of e (refinement.h).
  Region midpoint_label(const EdgeFaces& edges, MeshEdge e) const {
    const Eigen::Vector3d x = 0.5 * (mesh_.V.row(e.a) + mesh_.V.row(e.b)).transpose();
    const Boundaries& b = P_->boundaries;
    if (b.inner.value(x) <= b.params.t_inner) return Region::InnerBand;
    if (b.outer.value(x) <= b.params.t_outer) return Region::OuterBand;
    const Region la = labels_[e.a], lb = labels_[e.b];
    if (!is_band(la) && !is_band(lb)) return la == lb ? la : Region::Support;
    if (!is_band(la)) return la;
    if (!is_band(lb)) return lb;
    Region best = Region::Support;
    double best_d = std::numeric_limits<double>::infinity();
    const auto it = edges.find(e.key());
    if (it == edges.end()) return best;
    for (int f : it->second) {
      for (int c = 0; c < 3; ++c) {
        const int o = mesh_.F(f, c);
        if (o == e.a || o == e.b || is_band(labels_[o])) continue;
        const double d = (mesh_.V.row(o).transpose() - x).squaredNorm();
        if (d < best_d) {
          best_d = d;
          best = labels_[o];
        }
      }
    }
    return best;
  }

  /// φ at λ = 1 of points with their labels: T on H ∪ I, the identity on O ∪ Fx, path lines on S.
  Positions map_points(const Positions& pts, const std::vector<Region>& labels) {
    Positions out = pts;
    std::vector<int> rows;
    for (int i = 0; i < static_cast<int>(pts.rows()); ++i) {
      if (is_rigid(labels[i])) out.row(i) = motion_.apply(pts.row(i).transpose()).transpose();
      else if (labels[i] == Region::Support) rows.push_back(i);
    }
    if (!rows.empty()) {
      std::vector<PathStats> stats(rows.size());
      std::vector<unsigned char> violation(rows.size(), 0);
      try {
        integrate_vfsd_path_lines(*P_, motion_, pts, rows, out, stats, violation, vfsd_);
      } catch (const IntegrationFailure& e) {
        VFSD_THROW(SolverFailure, "vfsd refinement: ", e.what());
      }
      report_.path_lines += static_cast<long long>(rows.size());
    }
    return out;
  }

  /// Maps the midpoints of the candidate edges not yet evaluated.
  void evaluate(const EdgeFaces& edges, RefineRound& r) {
    std::vector<std::uint64_t> todo;
    for (const auto& [key, faces] : edges) {
      if (cache_.count(key)) continue;
      const MeshEdge e = MeshEdge::from_key(key);
      if (is_candidate(labels_[e.a], labels_[e.b])) todo.push_back(key);
    }
    std::sort(todo.begin(), todo.end());
    Positions pts(static_cast<Eigen::Index>(todo.size()), 3);
    std::vector<Region> lab(todo.size());
    for (std::size_t i = 0; i < todo.size(); ++i) {
      const MeshEdge e = MeshEdge::from_key(todo[i]);
      pts.row(static_cast<Eigen::Index>(i)) = 0.5 * (mesh_.V.row(e.a) + mesh_.V.row(e.b));
      lab[i] = midpoint_label(edges, e);
    }
    const Positions img = map_points(pts, lab);
    for (std::size_t i = 0; i < todo.size(); ++i) {
      const MeshEdge e = MeshEdge::from_key(todo[i]);
      EdgeEval ev;
      ev.image = img.row(static_cast<Eigen::Index>(i)).transpose();
      ev.label = lab[i];
      const Eigen::Vector3d xa = X_.row(e.a).transpose(), xb = X_.row(e.b).transpose();
      ev.deviation = (ev.image - 0.5 * (xa + xb)).norm();
      ev.length = (xa - xb).norm();
      cache_.emplace(todo[i], ev);
    }
    r.evaluated = static_cast<long long>(todo.size());
  }

  /// The edges over a criterion, with a priority (how far over); true when some were too short to split.
  bool mark(const EdgeFaces& edges, RefineRound& r, std::vector<std::pair<double, std::uint64_t>>& marks) {
    const double abs_tol = s_.epsilon * diag_, min_len = s_.min_edge * diag_;
    // The relative criterion only above the integration noise (100 × atol).
    const double floor = 100.0 * P_->integration.atol;
    const double theta = s_.normal_angle_deg * M_PI / 180.0;
    std::unordered_map<std::uint64_t, std::pair<double, int>> over;  // edge → (priority, criterion 1..3)
    const auto raise = [&](std::uint64_t key, double score, int kind) {
      auto [it, fresh] = over.try_emplace(key, score, kind);
      if (!fresh && score > it->second.first) it->second = {score, std::min(kind, it->second.second)};
    };
    for (const auto& [key, faces] : edges) {
      const auto it = cache_.find(key);
      if (it == cache_.end()) continue;  // not a candidate
      const EdgeEval& ev = it->second;
      r.max_deviation = std::max(r.max_deviation, ev.deviation / diag_);
      if (ev.deviation > abs_tol) raise(key, ev.deviation / abs_tol, 1);
      else if (s_.relative > 0.0 && ev.deviation > floor && ev.deviation > s_.relative * ev.length)
        raise(key, ev.deviation / (s_.relative * std::max(ev.length, 1e-300)), 2);
    }
    if (normals_on()) {
      // Vertices: the area-weighted mesh normal against the transported rest normal (jacobian_normals.h).
      const Positions jac = transport_normals(F_, vertex_normals(mesh_.V, mesh_.F));
      const std::vector<double> angle = normal_angles(jac, vertex_normals(X_, mesh_.F));
      std::vector<double> support_angles;
      double amax = 0.0;
      for (std::size_t v = 0; v < angle.size(); ++v) {
        amax = std::max(amax, angle[v]);
        if (labels_[v] == Region::Support) support_angles.push_back(angle[v]);
      }
      r.normal_angle_max_deg = amax * 180.0 / M_PI;
      report_.normal_angle_max_deg = r.normal_angle_max_deg;
      report_.normal_angle_p95_deg = percentile(support_angles, 0.95).value_or(0.0) * 180.0 / M_PI;
      for (const auto& [key, faces] : edges) {
        if (!cache_.count(key)) continue;
        const MeshEdge e = MeshEdge::from_key(key);
        const double a = std::max(angle[e.a], angle[e.b]);
        if (a > theta) raise(key, a / theta, 3);
      }
      // Faces: the deformed face normal against the rest face normal carried by the mean F of its corners;
      // catches a small triangle that flips although its chords stay within ε (all three edges are marked).
      for (int f = 0; f < mesh_.num_faces(); ++f) {
        const int i = mesh_.F(f, 0), j = mesh_.F(f, 1), k = mesh_.F(f, 2);
        if (!is_candidate(labels_[i], labels_[j]) && !is_candidate(labels_[j], labels_[k]) &&
            !is_candidate(labels_[k], labels_[i]))
          continue;
        const Eigen::Vector3d n0 = (mesh_.V.row(j) - mesh_.V.row(i)).cross(mesh_.V.row(k) - mesh_.V.row(i)).transpose();
        const Eigen::Vector3d n1 = (X_.row(j) - X_.row(i)).cross(X_.row(k) - X_.row(i)).transpose();
        if (n0.squaredNorm() == 0.0) continue;
        Positions nf(1, 3);
        nf.row(0) = n0.normalized().transpose();
        const Positions carried = transport_normals({(F_[i] + F_[j] + F_[k]) / 3.0}, nf);
        const Eigen::Vector3d cn = carried.row(0).transpose();
        const double a = n1.squaredNorm() > 0.0 ? std::atan2(cn.cross(n1).norm(), cn.dot(n1)) : M_PI;
        if (a <= theta) continue;
        ++r.faces_over_angle;
        for (int c = 0; c < 3; ++c) {
          const std::uint64_t key = MeshEdge::of(mesh_.F(f, c), mesh_.F(f, (c + 1) % 3)).key();
          if (cache_.count(key)) raise(key, a / theta, 3);
        }
      }
    }
    bool too_short = false;
    for (const auto& [key, sk] : over) {
      const MeshEdge e = MeshEdge::from_key(key);
      if ((mesh_.V.row(e.a) - mesh_.V.row(e.b)).norm() < min_len) {
        too_short = true;
        continue;
      }
      (sk.second == 1 ? r.marked_chord : sk.second == 2 ? r.marked_relative : r.marked_normal) += 1;
      marks.emplace_back(sk.first, key);
    }
    std::sort(marks.begin(), marks.end(), [](const auto& x, const auto& y) {
      return x.first != y.first ? x.first > y.first : x.second < y.second;
    });
    return too_short;
  }

  /// The closure of the highest-priority marks that fits the vertex budget (empty: none fits).
  std::vector<std::uint64_t> within_budget(const EdgeFaces& edges,
                                           const std::vector<std::pair<double, std::uint64_t>>& marks) const {
    const long long room = s_.max_vertices - mesh_.num_vertices();
    if (room <= 0) return {};
    const auto closure_of = [&](std::size_t k) {
      std::vector<std::uint64_t> keys;
      keys.reserve(k);
      for (std::size_t i = 0; i < k; ++i) keys.push_back(marks[i].second);
      return longest_edge_closure(mesh_.V, mesh_.F, edges, std::move(keys));
    };
    std::vector<std::uint64_t> all = closure_of(marks.size());
    if (static_cast<long long>(all.size()) <= room) return all;
    std::size_t lo = 0, hi = marks.size();  // closure(lo) fits, closure(hi) does not
    std::vector<std::uint64_t> best;
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      std::vector<std::uint64_t> c = closure_of(mid);
      if (static_cast<long long>(c.size()) <= room) {
        lo = mid;
        best = std::move(c);
      } else {
        hi = mid;
      }
    }
    return best;
  }

  void split(const EdgeFaces& edges, const std::vector<std::uint64_t>& closed) {
    const int n = mesh_.num_vertices();
    const int m = static_cast<int>(closed.size());
    std::vector<Region> lab(m);
    Positions img(m, 3), pts(m, 3);
    std::vector<int> unmapped;
    for (int i = 0; i < m; ++i) {
      const MeshEdge e = MeshEdge::from_key(closed[i]);
      pts.row(i) = 0.5 * (mesh_.V.row(e.a) + mesh_.V.row(e.b));
      const auto it = cache_.find(closed[i]);
      if (it != cache_.end()) {
        lab[i] = it->second.label;
        img.row(i) = it->second.image.transpose();
        cache_.erase(it);
      } else {  // a closure edge that was no candidate (e.g. rigid at both ends)
        lab[i] = midpoint_label(edges, e);
        unmapped.push_back(i);
      }
    }
    if (!unmapped.empty()) {
      Positions up(static_cast<Eigen::Index>(unmapped.size()), 3);
      std::vector<Region> ul(unmapped.size());
      for (std::size_t k = 0; k < unmapped.size(); ++k) {
        up.row(static_cast<Eigen::Index>(k)) = pts.row(unmapped[k]);
        ul[k] = lab[unmapped[k]];
      }
      const Positions mapped = map_points(up, ul);
      for (std::size_t k = 0; k < unmapped.size(); ++k) img.row(unmapped[k]) = mapped.row(static_cast<Eigen::Index>(k));
    }
    Bisection b = bisect_edges(mesh_, closed);
    mesh_ = std::move(b.mesh);
    VFSD_ASSERT(mesh_.num_vertices() == n + m);
    Positions X(n + m, 3);
    X.topRows(n) = X_;
    X.bottomRows(m) = img;
    X_ = std::move(X);
    labels_.insert(labels_.end(), lab.begin(), lab.end());
    if (normals_on()) {
      const std::vector<Eigen::Matrix3d> Fn = deformation_gradients(*P_, motion_, pts, lab, vfsd_.threads);
      F_.insert(F_.end(), Fn.begin(), Fn.end());
    }
  }

  std::shared_ptr<const Problem> P_;
  RefineSettings s_;
  VfsdSettings vfsd_;
  RigidMotion motion_;
  double diag_ = 1.0;
  Mesh mesh_;
  std::vector<Region> labels_;
  Positions X_;
  std::vector<Eigen::Matrix3d> F_;
  std::unordered_map<std::uint64_t, EdgeEval> cache_;
  RefineReport report_;
};

}  // namespace

Refinement refine_problem(std::shared_ptr<const Problem> problem, const RefineSettings& settings,
                          const VfsdSettings& vfsd) {
  VFSD_CHECK(problem != nullptr, "refine: no problem given");
  return Refiner(std::move(problem), settings, vfsd).run();
}

}  // namespace vfsd
