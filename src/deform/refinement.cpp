#include "deform/refinement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <unordered_set>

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
  VFSD_CHECK(std::isfinite(noise_factor) && noise_factor >= 0.0, "refine: noise_factor must be >= 0 (0: no floor), got ",
             noise_factor);
  VFSD_CHECK(std::isfinite(min_edge) && min_edge >= 0.0, "refine: min_edge must be >= 0, got ", min_edge);
  VFSD_CHECK(fold_rounds >= 0, "refine: fold_rounds must be >= 0 (0: off), got ", fold_rounds);
  VFSD_CHECK(coherent_steps >= -1, "refine: coherent_steps must be >= -1 (-1: auto, 0: never), got ", coherent_steps);
  VFSD_CHECK(max_rounds >= 1, "refine: max_rounds must be >= 1, got ", max_rounds);
}

namespace {

bool is_band(Region r) { return r == Region::InnerBand || r == Region::OuterBand; }
/// An edge whose chord can depart from the image: not rigid at both ends, not static at both ends.
bool is_candidate(Region a, Region b) {
  return !(moves_rigidly(a) && moves_rigidly(b)) && !(stays_fixed(a) && stays_fixed(b));
}

struct EdgeEval {
  double deviation = 0.0;  ///< |φ(m) − ½(φ(a) + φ(b))|
  double length = 0.0;     ///< |φ(a) − φ(b)|
  Region label = Region::Support;
  Eigen::Vector3d image = Eigen::Vector3d::Zero();  ///< φ(m)
  bool failed = false;  ///< φ(m) could not be integrated at the settings: the edge is unsplittable
};

/// The message of an IntegrationFailure without its " for vertex N" (N is a row of a batch of midpoints,
/// not a mesh vertex).
std::string without_vertex(std::string m) {
  const std::size_t at = m.find(" for vertex ");
  if (at == std::string::npos) return m;
  std::size_t end = at + 12;
  while (end < m.size() && m[end] >= '0' && m[end] <= '9') ++end;
  return m.erase(at, end - at);
}

class Refiner {
 public:
  Refiner(std::shared_ptr<const Problem> problem, const RefineSettings& s, const VfsdSettings& vfsd,
          const FoldFinder& folds)
      : P_(std::move(problem)), s_(s), vfsd_(vfsd), folds_(folds), motion_(P_->motion) {
    vfsd_.compute_normals = false;
    diag_ = P_->bbox_diagonal > 0.0 ? P_->bbox_diagonal : 1.0;
    mesh_ = P_->rest;
    labels_ = P_->regions.labels;
    origin_.resize(static_cast<std::size_t>(mesh_.num_faces()));
    for (int f = 0; f < mesh_.num_faces(); ++f)
      origin_[f] = P_->face_origin.empty() ? f : P_->face_origin[static_cast<std::size_t>(f)];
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
      if (normals_on()) append_gradients(mesh_.V, labels_);
      measure_noise();
      rounds();
    }
    Refinement out;
    auto Q = std::make_shared<Problem>(*P_);
    Q->rest = mesh_;
    Q->face_origin = origin_;
    if (P_->face_origin.empty()) Q->origin_faces = P_->rest.F;
    Q->adjacency = vertex_adjacency(Q->rest.F, Q->rest.num_vertices());
    Q->regions.labels = labels_;
    Q->regions.counts = {};
    for (Region r : labels_) ++Q->regions.counts[static_cast<int>(r)];
    out.problem = std::move(Q);
    out.deformed = std::move(X_);
    report_.unsplittable_edges = static_cast<long long>(unsplittable_.size());
    report_.vertices_after = mesh_.num_vertices();
    report_.faces_after = mesh_.num_faces();
    report_.ms = watch.elapsed_ms();
    out.report = report_;
    return out;
  }

  /// The error of RK4 with `steps` steps on the noise sample (× 1/diagonal), against the atol / 100
  /// reference of measure_noise; infinity where it fails or where no reference was measured.
  double rk4_sample_error(int steps) const {
    if (sample_.empty()) return std::numeric_limits<double>::infinity();
    Problem rk4 = *P_;
    rk4.integration.method = Integrator::Rk4;
    rk4.integration.rk4_steps = steps;
    try {
      return max_distance(sample_, integrate_rows(rk4, sample_), sample_reference_) / diag_;
    } catch (const IntegrationFailure&) {
      return std::numeric_limits<double>::infinity();
    }
  }

 private:
  bool normals_on() const { return s_.normal_angle_deg > 0.0; }
  /// The positions whose edge lengths pick a face's longest edge (RefineSettings::split_deformed).
  const Positions& split_lengths() const { return s_.split_deformed ? X_ : mesh_.V; }

  void rounds() {
    for (int round = 0;; ++round) {
      const EdgeFaces edges = edge_faces(mesh_.F);
      RefineRound r;
      evaluate(edges, r);
      std::vector<std::pair<double, std::uint64_t>> marks;
      const bool too_short = mark(edges, r, marks);
      report_.epsilon_reached = r.max_deviation;
      r.blocked = drop_blocked(edges, marks);
      report_.floored_edges = r.floored;
      if (marks.empty() && folds_ && report_.fold_rounds_run < s_.fold_rounds) {
        mark_folds(r, marks);
        if (!marks.empty()) ++report_.fold_rounds_run;
        r.blocked += drop_blocked(edges, marks);
      }
      if (marks.empty()) {
        report_.rounds.push_back(r);
        report_.blocked_edges += r.blocked;
        report_.stop_reason = r.blocked > 0       ? "unsplittable"
                              : too_short         ? "min_edge"
                              : r.floored > 0     ? "noise_floor"
                                                  : "converged";
        return;
      }
      if (round >= s_.max_rounds) {
        report_.rounds.push_back(r);
        report_.blocked_edges += r.blocked;
        report_.stop_reason = "rounds";
        return;
      }
      // The closure may need edges that were no candidates (e.g. between band vertices, a support
      // midpoint): map them first; one that fails is unsplittable too, and the marks are closed again.
      std::vector<std::uint64_t> closed;
      for (;;) {
        closed = within_budget(edges, marks);
        if (closed.empty() || map_closure(edges, closed, r)) break;
        r.blocked += drop_blocked(edges, marks);
        if (marks.empty()) {
          closed.clear();
          break;
        }
      }
      report_.blocked_edges += r.blocked;
      if (closed.empty()) {
        report_.rounds.push_back(r);
        report_.stop_reason = marks.empty() ? "unsplittable" : "budget";
        return;
      }
      split(closed);
      r.added = static_cast<long long>(closed.size());
      report_.rounds.push_back(r);
    }
  }

  /// The fold criterion (RefineSettings::fold_rounds): the candidate edges of the faces the finder reports.
  void mark_folds(RefineRound& r, std::vector<std::pair<double, std::uint64_t>>& marks) {
    const std::vector<int> faces = folds_(mesh_, X_, origin_, labels_);
    report_.fold_faces_left = static_cast<long long>(faces.size());
    const double min_len = s_.min_edge * diag_;
    std::unordered_set<std::uint64_t> seen;
    for (int f : faces)
      for (int c = 0; c < 3; ++c) {
        const MeshEdge e = MeshEdge::of(mesh_.F(f, c), mesh_.F(f, (c + 1) % 3));
        const auto it = cache_.find(e.key());
        if (it == cache_.end() || it->second.failed) continue;  // not a candidate, or unsplittable
        if ((mesh_.V.row(e.a) - mesh_.V.row(e.b)).norm() < min_len || !seen.insert(e.key()).second) continue;
        marks.emplace_back(1.0, e.key());
      }
    r.marked_fold = static_cast<long long>(marks.size());
  }

  /// Removes the marks that cannot be split: unsplittable edges and, by the longest-edge rule, every
  /// edge of a face whose longest edge cannot be split (the closure would have to split it). The closure
  /// of the remaining marks then contains no unsplittable edge: a face reached through an edge that is
  /// not blocked has a longest edge that is not blocked. Returns the number of marks removed.
  long long drop_blocked(const EdgeFaces& edges, std::vector<std::pair<double, std::uint64_t>>& marks) const {
    if (unsplittable_.empty()) return 0;
    std::unordered_set<std::uint64_t> blocked;
    std::vector<std::uint64_t> work;
    for (std::uint64_t k : unsplittable_)
      if (edges.count(k) && blocked.insert(k).second) work.push_back(k);
    while (!work.empty()) {
      const std::uint64_t k = work.back();
      work.pop_back();
      const auto it = edges.find(k);
      if (it == edges.end()) continue;
      for (int f : it->second) {
        const int c = longest_edge_corner(split_lengths(), mesh_.F, f);
        if (MeshEdge::of(mesh_.F(f, c), mesh_.F(f, (c + 1) % 3)).key() != k) continue;
        for (int o = 1; o < 3; ++o) {
          const std::uint64_t e = MeshEdge::of(mesh_.F(f, (c + o) % 3), mesh_.F(f, (c + o + 1) % 3)).key();
          if (blocked.insert(e).second) work.push_back(e);
        }
      }
    }
    const auto kept =
        std::remove_if(marks.begin(), marks.end(), [&](const auto& m) { return blocked.count(m.second) > 0; });
    const long long removed = static_cast<long long>(marks.end() - kept);
    marks.erase(kept, marks.end());
    return removed;
  }

  /// Maps the midpoints of the closure edges that are not cached yet (no candidates); false when one of
  /// them cannot be integrated (it joins the unsplittable edges).
  bool map_closure(const EdgeFaces& edges, const std::vector<std::uint64_t>& closed, RefineRound& r) {
    std::vector<std::uint64_t> todo;
    for (std::uint64_t k : closed)
      if (!cache_.count(k) && !extra_.count(k)) todo.push_back(k);
    if (todo.empty()) return true;
    std::vector<Region> lab;
    std::vector<unsigned char> failed;
    const Positions img = map_midpoints(edges, todo, lab, failed);
    bool ok = true;
    for (std::size_t i = 0; i < todo.size(); ++i) {
      if (failed[i]) {
        unsplittable_.insert(todo[i]);
        ++r.unsplittable;
        ok = false;
        continue;
      }
      EdgeEval ev;
      ev.image = img.row(static_cast<Eigen::Index>(i)).transpose();
      ev.label = lab[i];
      extra_.emplace(todo[i], ev);
    }
    return ok;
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

  /// φ at λ = 1 of the rest midpoints of the edges `keys`, with their labels (midpoint_label) in `lab`
  /// and the failures of map_points in `failed`.
  Positions map_midpoints(const EdgeFaces& edges, const std::vector<std::uint64_t>& keys, std::vector<Region>& lab,
                          std::vector<unsigned char>& failed) {
    Positions pts(static_cast<Eigen::Index>(keys.size()), 3);
    lab.resize(keys.size());
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const MeshEdge e = MeshEdge::from_key(keys[i]);
      pts.row(static_cast<Eigen::Index>(i)) = 0.5 * (mesh_.V.row(e.a) + mesh_.V.row(e.b));
      lab[i] = midpoint_label(edges, e);
    }
    return map_points(pts, lab, failed, keys);
  }

  /// φ at λ = 1 of points with their labels: T on H ∪ I, the identity on O ∪ Fx, path lines on S.
  /// failed[i] = 1 where point i's path line cannot be integrated at the settings or ends inside a tube
  /// (its row is then meaningless); keys[i] is its edge, named in the first failure's message.
  Positions map_points(const Positions& pts, const std::vector<Region>& labels, std::vector<unsigned char>& failed,
                       const std::vector<std::uint64_t>& keys) {
    Positions out = pts;
    failed.assign(static_cast<std::size_t>(pts.rows()), 0);
    std::vector<int> rows;
    for (int i = 0; i < static_cast<int>(pts.rows()); ++i) {
      if (moves_rigidly(labels[i])) out.row(i) = motion_.apply(pts.row(i).transpose()).transpose();
      else if (labels[i] == Region::Support) rows.push_back(i);
    }
    if (!rows.empty()) {
      integrate_rows(pts, rows, out, failed, keys);
      report_.path_lines += static_cast<long long>(rows.size());
    }
    return out;
  }

  /// The path lines of `rows` in one batch; when the batch fails, its halves, down to the single path
  /// lines that fail (each failing midpoint costs about two re-integrations of its batch, log₂ of it deep).
  void integrate_rows(const Positions& pts, const std::vector<int>& rows, Positions& out,
                      std::vector<unsigned char>& failed, const std::vector<std::uint64_t>& keys) {
    std::vector<PathStats> stats(rows.size());
    std::vector<unsigned char> violation(rows.size(), 0);
    std::string reason;
    try {
      integrate_vfsd_path_lines(*P_, motion_, pts, rows, out, stats, violation, vfsd_);
      for (std::size_t k = 0; k < rows.size(); ++k)
        if (violation[k]) fail(rows[k], failed, keys, pts, "its path line ends inside a tube at t = 1");
      return;
    } catch (const IntegrationFailure& e) {
      reason = without_vertex(e.what());
    }
    if (rows.size() == 1) {
      fail(rows[0], failed, keys, pts, reason);
      return;
    }
    const auto mid = rows.begin() + static_cast<std::ptrdiff_t>(rows.size() / 2);
    integrate_rows(pts, std::vector<int>(rows.begin(), mid), out, failed, keys);
    integrate_rows(pts, std::vector<int>(mid, rows.end()), out, failed, keys);
  }

  void fail(int i, std::vector<unsigned char>& failed, const std::vector<std::uint64_t>& keys, const Positions& pts,
            const std::string& why) {
    failed[i] = 1;
    if (!report_.unsplittable_reason.empty()) return;
    const MeshEdge e = MeshEdge::from_key(keys[i]);
    report_.unsplittable_reason = detail::concat("midpoint of edge ", e.a, "-", e.b, " at (", pts(i, 0), ", ",
                                                 pts(i, 1), ", ", pts(i, 2), "): ", why);
  }

  /// The integration error of X_ (RefineReport::integration_noise) and the noise floor of the relative and
  /// normal criteria. The path lines of neighbouring vertices take their own adaptive step sequences, so
  /// their errors are independent: an edge not much longer than the error has a meaningless direction.
  void measure_noise() {
    // RK4 integrates every path line with one step sequence: its errors are correlated, no floor.
    if (P_->integration.method == Integrator::Rk4) return;
    std::vector<int> support;
    for (int v = 0; v < static_cast<int>(labels_.size()); ++v)
      if (labels_[v] == Region::Support) support.push_back(v);
    if (support.empty()) return;
    const std::size_t stride = std::max<std::size_t>(1, support.size() / 256);
    std::vector<int> rows;
    for (std::size_t i = 0; i < support.size(); i += stride) rows.push_back(support[i]);
    Problem tight = *P_;
    tight.integration.atol /= 100.0;
    tight.integration.h_min /= 100.0;
    tight.integration.max_steps *= 10;
    double noise = 0.0;
    try {
      sample_reference_ = integrate_rows(tight, rows);
      noise = max_distance(rows, sample_reference_, X_);
      sample_ = rows;
    } catch (const IntegrationFailure&) {
      noise = 100.0 * P_->integration.atol;  // the tighter run fails: the old fixed floor
    }
    report_.path_lines += static_cast<long long>(rows.size());
    report_.integration_noise = noise / diag_;
    noise_floor_ = s_.noise_factor * noise;
    report_.noise_floor = noise_floor_ / diag_;
  }

  /// The λ = 1 path lines under `p` of the original vertices `rows` (the other rows keep their rest position).
  /// \throw IntegrationFailure as integrate_vfsd_path_lines.
  Positions integrate_rows(const Problem& p, const std::vector<int>& rows) const {
    Positions out = P_->rest.V;
    std::vector<PathStats> stats(rows.size());
    std::vector<unsigned char> violation(rows.size(), 0);
    integrate_vfsd_path_lines(p, motion_, P_->rest.V, rows, out, stats, violation, vfsd_);
    return out;
  }
  static double max_distance(const std::vector<int>& rows, const Positions& a, const Positions& b) {
    double d = 0.0;
    for (int v : rows) d = std::max(d, (a.row(v) - b.row(v)).norm());
    return d;
  }

  /// F of new vertices (normal criterion), appended to F_; a point whose F cannot be integrated even with
  /// the retry (deformation_gradients_or_fail) gets F_ok_ = 0 and is left out of the criterion.
  void append_gradients(const Positions& pts, const std::vector<Region>& lab) {
    GradientFailures gf;
    const std::vector<Eigen::Matrix3d> Fn = deformation_gradients_or_fail(*P_, motion_, pts, lab, vfsd_.threads, &gf);
    F_.insert(F_.end(), Fn.begin(), Fn.end());
    for (unsigned char f : gf.failed) F_ok_.push_back(f ? 0 : 1);
    report_.gradient_retried += gf.retried;
    report_.gradient_failed += gf.count;
    if (report_.gradient_reason.empty() && !gf.first_reason.empty()) report_.gradient_reason = gf.first_reason;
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
    std::vector<Region> lab;
    std::vector<unsigned char> failed;
    const Positions img = map_midpoints(edges, todo, lab, failed);
    for (std::size_t i = 0; i < todo.size(); ++i) {
      const MeshEdge e = MeshEdge::from_key(todo[i]);
      EdgeEval ev;
      ev.label = lab[i];
      if (failed[i]) {
        ev.failed = true;
        unsplittable_.insert(todo[i]);
        ++r.unsplittable;
        cache_.emplace(todo[i], ev);
        continue;
      }
      ev.image = img.row(static_cast<Eigen::Index>(i)).transpose();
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
    // The relative and normal criteria only above the noise floor (measure_noise), and the relative one
    // only for deviations above the integration noise (100 × atol) in any case.
    const double floor = std::max(noise_floor_, 100.0 * P_->integration.atol);
    std::unordered_set<std::uint64_t> floored;
    const auto above_floor = [&](std::uint64_t key, double length) {
      if (length >= noise_floor_) return true;
      floored.insert(key);
      return false;
    };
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
      if (ev.failed) continue;  // unsplittable: no deviation known
      r.max_deviation = std::max(r.max_deviation, ev.deviation / diag_);
      if (ev.deviation > abs_tol) raise(key, ev.deviation / abs_tol, 1);
      else if (s_.relative > 0.0 && ev.deviation > floor && ev.deviation > s_.relative * ev.length &&
               above_floor(key, ev.length))
        raise(key, ev.deviation / (s_.relative * std::max(ev.length, 1e-300)), 2);
    }
    if (normals_on()) {
      // Vertices: the area-weighted mesh normal against the transported rest normal (jacobian_normals.h).
      const Positions jac = transport_normals(F_, vertex_normals(mesh_.V, mesh_.F));
      const std::vector<double> angle = normal_angles(jac, vertex_normals(X_, mesh_.F));
      std::vector<double> support_angles;
      double amax = 0.0;
      for (std::size_t v = 0; v < angle.size(); ++v) {
        if (!F_ok_[v]) continue;  // no deformation gradient: left out of the criterion
        amax = std::max(amax, angle[v]);
        if (labels_[v] == Region::Support) support_angles.push_back(angle[v]);
      }
      r.normal_angle_max_deg = amax * 180.0 / M_PI;
      report_.normal_angle_max_deg = r.normal_angle_max_deg;
      report_.normal_angle_p95_deg = percentile(support_angles, 0.95).value_or(0.0) * 180.0 / M_PI;
      for (const auto& [key, faces] : edges) {
        if (!cache_.count(key)) continue;
        const MeshEdge e = MeshEdge::from_key(key);
        const double a = std::max(F_ok_[e.a] ? angle[e.a] : 0.0, F_ok_[e.b] ? angle[e.b] : 0.0);
        if (a > theta && above_floor(key, (X_.row(e.a) - X_.row(e.b)).norm())) raise(key, a / theta, 3);
      }
      // Faces: the deformed face normal against the rest face normal carried by the mean F of its corners;
      // catches a small triangle that flips although its chords stay within ε (all three edges are marked).
      for (int f = 0; f < mesh_.num_faces(); ++f) {
        const int i = mesh_.F(f, 0), j = mesh_.F(f, 1), k = mesh_.F(f, 2);
        if (!is_candidate(labels_[i], labels_[j]) && !is_candidate(labels_[j], labels_[k]) &&
            !is_candidate(labels_[k], labels_[i]))
          continue;
        if (!F_ok_[i] || !F_ok_[j] || !F_ok_[k]) continue;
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
          const int u = mesh_.F(f, c), v = mesh_.F(f, (c + 1) % 3);
          const std::uint64_t key = MeshEdge::of(u, v).key();
          if (cache_.count(key) && above_floor(key, (X_.row(u) - X_.row(v)).norm())) raise(key, a / theta, 3);
        }
      }
    }
    for (std::uint64_t key : floored)
      if (!over.count(key)) ++r.floored;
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
      return longest_edge_closure(split_lengths(), mesh_.F, edges, std::move(keys));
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

  /// Splits the closure `closed`, every midpoint of which is mapped (cache_ or extra_, map_closure).
  void split(const std::vector<std::uint64_t>& closed) {
    const int n = mesh_.num_vertices();
    const int m = static_cast<int>(closed.size());
    std::vector<Region> lab(m);
    Positions img(m, 3), pts(m, 3);
    for (int i = 0; i < m; ++i) {
      const MeshEdge e = MeshEdge::from_key(closed[i]);
      pts.row(i) = 0.5 * (mesh_.V.row(e.a) + mesh_.V.row(e.b));
      auto& map = cache_.count(closed[i]) ? cache_ : extra_;
      const auto it = map.find(closed[i]);
      VFSD_ASSERT(it != map.end() && !it->second.failed);
      lab[i] = it->second.label;
      img.row(i) = it->second.image.transpose();
      map.erase(it);
    }
    Bisection b = bisect_edges(mesh_, closed, &split_lengths());
    mesh_ = std::move(b.mesh);
    std::vector<int> origin(b.face_parents.size());
    for (std::size_t j = 0; j < origin.size(); ++j) origin[j] = origin_[static_cast<std::size_t>(b.face_parents[j])];
    origin_ = std::move(origin);
    VFSD_ASSERT(mesh_.num_vertices() == n + m);
    Positions X(n + m, 3);
    X.topRows(n) = X_;
    X.bottomRows(m) = img;
    X_ = std::move(X);
    labels_.insert(labels_.end(), lab.begin(), lab.end());
    if (normals_on()) append_gradients(pts, lab);
  }

  std::shared_ptr<const Problem> P_;
  RefineSettings s_;
  VfsdSettings vfsd_;
  const FoldFinder& folds_;
  RigidMotion motion_;
  double diag_ = 1.0;
  double noise_floor_ = 0.0;  ///< measure_noise: no relative or normal split below this deformed size
  std::vector<int> sample_;     ///< measure_noise: the support vertices of the noise sample
  Positions sample_reference_;  ///< their path lines at atol / 100 (rows of sample_), for rk4_sample_error
  Mesh mesh_;
  std::vector<Region> labels_;
  Positions X_;
  std::vector<Eigen::Matrix3d> F_;
  std::vector<int> origin_;          ///< per face of mesh_: the face of the unrefined rest mesh it lies in
  std::vector<unsigned char> F_ok_;  ///< per vertex: 1 where F_ was integrated
  std::unordered_map<std::uint64_t, EdgeEval> cache_;  ///< evaluated candidate edges (failed ones too)
  std::unordered_map<std::uint64_t, EdgeEval> extra_;  ///< mapped closure edges that are no candidates
  std::unordered_set<std::uint64_t> unsplittable_;     ///< edges whose midpoint cannot be integrated
  RefineReport report_;
};

}  // namespace

Refinement refine_problem(std::shared_ptr<const Problem> problem, const RefineSettings& settings,
                          const VfsdSettings& vfsd, const FoldFinder& folds) {
  VFSD_CHECK(problem != nullptr, "refine: no problem given");
  Refiner adaptive(problem, settings, vfsd, folds);
  Refinement out = adaptive.run();
  const RefineReport& a = out.report;
  if (settings.coherent_steps == 0 || a.stop_reason != "noise_floor" || problem->integration.method != Integrator::Dopri5)
    return out;
  // Noise-limited: run again on one step sequence for every path line (RefineSettings::coherent_steps).
  int steps = settings.coherent_steps;
  double error = 0.0;
  if (steps > 0) {
    error = adaptive.rk4_sample_error(steps);
  } else {
    steps = 0;
    for (int n : {25, 50, 100, 200, 400}) {
      error = adaptive.rk4_sample_error(n);
      if (error <= a.integration_noise) {
        steps = n;
        break;
      }
    }
    // No candidate as accurate as DOPRI5 (steep fields, e.g. approaching boundaries, need adaptive steps):
    // fewer folds from coherence would be bought with a less accurate map, so the adaptive result stays.
    if (steps == 0) {
      out.report.coherent_error = error;
      return out;
    }
  }
  auto coherent = std::make_shared<Problem>(*problem);
  coherent->integration.method = Integrator::Rk4;
  coherent->integration.rk4_steps = steps;
  Refinement c = Refiner(std::move(coherent), settings, vfsd, folds).run();
  c.report.coherent_rk4_steps = steps;
  c.report.coherent_error = error;
  c.report.integration_noise = a.integration_noise;
  c.report.adaptive_vertices = a.vertices_after;
  c.report.adaptive_floored_edges = a.floored_edges;
  c.report.adaptive_ms = a.ms;
  c.report.path_lines += a.path_lines;
  c.report.ms += a.ms;
  return c;
}

}  // namespace vfsd
