// CGAL translation unit 4 of the metrics module (volume.cpp, self_intersections.cpp, hausdorff_metric.cpp):
// the AABB tree of the static part and the first-contact search (static_contact.h, docs/method.md §6.14).
#include "metrics/static_contact.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>

#include "core/errors.h"
#include "core/progress.h"
#include "core/timer.h"

namespace vfsd {

void ContactSettings::validate() const {
  VFSD_CHECK(std::isfinite(step) && step > 0.0 && step <= 1.0, "ContactSettings: step must be in (0, 1], got ", step);
  VFSD_CHECK(bisections >= 0 && bisections <= 60, "ContactSettings: bisections must be in [0, 60], got ", bisections);
  VFSD_CHECK(std::isfinite(margin) && margin >= 0.0 && margin < 1.0, "ContactSettings: margin must be in [0, 1), got ",
             margin);
}

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Triangle = K::Triangle_3;
using TriangleIt = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, TriangleIt>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

Point point_of(const Positions& V, int v) { return Point(V(v, 0), V(v, 1), V(v, 2)); }

std::uint64_t key(int f, int g) { return (static_cast<std::uint64_t>(f) << 32) | static_cast<std::uint32_t>(g); }

bool share_vertex(const Faces& F, int f, int g) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (F(f, i) == F(g, j)) return true;
  return false;
}

/// A point of the intersection of two intersecting triangles (the centroid of what CGAL constructs).
struct CentroidOf : boost::static_visitor<Eigen::Vector3d> {
  CentroidOf() = default;
  static Eigen::Vector3d v(const Point& p) { return {p.x(), p.y(), p.z()}; }
  Eigen::Vector3d operator()(const Point& p) const { return v(p); }
  Eigen::Vector3d operator()(const K::Segment_3& s) const { return 0.5 * (v(s.source()) + v(s.target())); }
  Eigen::Vector3d operator()(const Triangle& t) const { return (v(t[0]) + v(t[1]) + v(t[2])) / 3.0; }
  Eigen::Vector3d operator()(const std::vector<Point>& ps) const {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : ps) c += v(p);
    return ps.empty() ? c : Eigen::Vector3d(c / static_cast<double>(ps.size()));
  }
};

Eigen::Vector3d intersection_point(const Triangle& a, const Triangle& b) {
  const auto r = CGAL::intersection(a, b);
  if (r) return boost::apply_visitor(CentroidOf(), *r);
  return (CentroidOf::v(a[0]) + CentroidOf::v(a[1]) + CentroidOf::v(a[2])) / 3.0;  // predicate/construction disagree
}

}  // namespace

struct StaticContactChecker::Impl {
  Faces F;
  Eigen::Index nv = 0;
  std::vector<std::string> labels_of_face;
  std::vector<int> moving;                 ///< moving face indices
  std::vector<int> static_faces;           ///< static face index of each tree triangle
  std::vector<Triangle> static_triangles;  ///< rest positions (the static part never moves)
  Tree tree;
  std::vector<std::uint64_t> rest_pairs;   ///< sorted keys (moving, static) intersecting at rest

  /// Intersecting (moving, static) pairs at `P` without a shared vertex, sorted; rest pairs excluded
  /// unless `include_rest`.
  std::vector<ContactPair> query(const Positions& P, bool include_rest) const {
    tbb::combinable<std::vector<ContactPair>> found;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, moving.size(), 256), [&](const auto& range) {
      std::vector<Primitive::Id> hits;
      auto& local = found.local();
      for (std::size_t i = range.begin(); i != range.end(); ++i) {
        const int f = moving[i];
        const Triangle t(point_of(P, F(f, 0)), point_of(P, F(f, 1)), point_of(P, F(f, 2)));
        if (t.is_degenerate()) continue;
        hits.clear();
        tree.all_intersected_primitives(t, std::back_inserter(hits));
        for (const auto& id : hits) {
          const int g = static_faces[static_cast<std::size_t>(id - static_triangles.begin())];
          if (share_vertex(F, f, g)) continue;
          if (!include_rest && std::binary_search(rest_pairs.begin(), rest_pairs.end(), key(f, g))) continue;
          local.push_back({f, g, intersection_point(t, *id)});
        }
      }
    });
    std::vector<ContactPair> out;
    found.combine_each([&](const std::vector<ContactPair>& v) { out.insert(out.end(), v.begin(), v.end()); });
    std::sort(out.begin(), out.end(), [](const ContactPair& a, const ContactPair& b) {
      return a.moving_face != b.moving_face ? a.moving_face < b.moving_face : a.static_face < b.static_face;
    });
    return out;
  }
};

StaticContactChecker::StaticContactChecker(const Mesh& rest, const Regions& regions) : impl_(std::make_unique<Impl>()) {
  VFSD_CHECK(static_cast<Eigen::Index>(regions.labels.size()) == rest.V.rows(), "static contact: ",
             regions.labels.size(), " region labels for ", rest.V.rows(), " vertices");
  Impl& m = *impl_;
  m.F = rest.F;
  m.nv = rest.V.rows();
  const int nf = rest.num_faces();
  m.labels_of_face.resize(static_cast<std::size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    bool any_moving = false;
    unsigned mask = 0;
    for (int k = 0; k < 3; ++k) {
      const Region r = regions.labels[rest.F(f, k)];
      mask |= 1u << static_cast<int>(r);
      any_moving |= r == Region::Handle || r == Region::InnerBand || r == Region::Support;
    }
    std::string name;
    for (int r = 0; r < 5; ++r)
      if (mask & (1u << r)) {
        if (!name.empty()) name += '+';
        name += region_name(static_cast<Region>(r));
      }
    m.labels_of_face[f] = name;
    if (any_moving) {
      m.moving.push_back(f);
      continue;
    }
    const Triangle t(point_of(rest.V, rest.F(f, 0)), point_of(rest.V, rest.F(f, 1)), point_of(rest.V, rest.F(f, 2)));
    if (t.is_degenerate()) continue;
    m.static_faces.push_back(f);
    m.static_triangles.push_back(t);
  }
  m.tree.insert(m.static_triangles.cbegin(), m.static_triangles.cend());
  m.tree.build();
  if (!m.static_triangles.empty() && !m.moving.empty())
    for (const ContactPair& p : m.query(rest.V, true)) m.rest_pairs.push_back(key(p.moving_face, p.static_face));
  std::sort(m.rest_pairs.begin(), m.rest_pairs.end());
}

StaticContactChecker::~StaticContactChecker() = default;

std::vector<ContactPair> StaticContactChecker::contacts(const Positions& positions, std::size_t max_pairs) const {
  VFSD_CHECK(positions.rows() == impl_->nv, "static contact: ", positions.rows(), " positions for ", impl_->nv,
             " vertices");
  if (impl_->static_triangles.empty() || impl_->moving.empty()) return {};
  std::vector<ContactPair> out = impl_->query(positions, false);
  if (max_pairs > 0 && out.size() > max_pairs) out.resize(max_pairs);
  return out;
}

int StaticContactChecker::moving_faces() const { return static_cast<int>(impl_->moving.size()); }
int StaticContactChecker::static_faces() const { return static_cast<int>(impl_->static_faces.size()); }
long long StaticContactChecker::rest_contacts() const { return static_cast<long long>(impl_->rest_pairs.size()); }
std::string StaticContactChecker::face_regions(int f) const {
  return f >= 0 && f < static_cast<int>(impl_->labels_of_face.size()) ? impl_->labels_of_face[f] : "";
}

ContactSearch search_first_contact(const StaticContactChecker& checker, const PositionsAt& positions_at, double amount,
                                   const ContactSettings& settings) {
  settings.validate();
  VFSD_CHECK(std::isfinite(amount), "static contact: the amount must be finite, got ", amount);
  ContactSearch out;
  out.amount = amount;
  out.lambda_star = out.lambda_safe = amount;
  if (amount == 0.0) return out;
  // The contacts at fraction s of the amount.
  const auto at = [&](double s) {
    Stopwatch w;
    const Positions P = positions_at(s * amount);
    out.deform_ms += w.elapsed_ms();
    ++out.evaluations;
    w.restart();
    auto c = checker.contacts(P);
    out.check_ms += w.elapsed_ms();
    progress_advance(1);
    return c;
  };
  const int n = std::max(1, static_cast<int>(std::ceil(1.0 / settings.step - 1e-9)));
  const ProgressPhase phase("contact check", n);  // samples (bisections count past n); core/progress.h
  double clean = 0.0;
  for (int i = 1; i <= n; ++i) {
    const double s = std::min(1.0, i * settings.step);
    std::vector<ContactPair> c = at(s);
    if (i == n || s >= 1.0) out.pairs_at_amount = static_cast<long long>(c.size());
    if (c.empty()) {
      clean = s;
      if (s >= 1.0) break;
      continue;
    }
    // Bisect (clean, s]: the contact side keeps its pairs.
    double hi = s;
    for (int b = 0; b < settings.bisections; ++b) {
      const double mid = 0.5 * (clean + hi);
      std::vector<ContactPair> cm = at(mid);
      if (cm.empty()) {
        clean = mid;
      } else {
        hi = mid;
        c = std::move(cm);
      }
    }
    out.contact = true;
    out.lambda_star = hi * amount;
    out.lambda_safe = clean * amount;
    out.first = c.front();
    out.pairs = static_cast<long long>(c.size());
    if (s < 1.0) out.pairs_at_amount = -1;  // not evaluated: the search stops at the first contact
    return out;
  }
  return out;
}

std::string describe_contact(const StaticContactChecker& checker, const ContactSearch& s) {
  std::ostringstream os;
  os.precision(6);
  if (!s.contact) {
    os << "no contact between the moving and the static part up to amount " << s.amount;
    return os.str();
  }
  const Eigen::Vector3d& p = s.first.point;
  os << "contact with the static part at amount " << s.lambda_star << " (clean up to " << s.lambda_safe
     << "): moving face " << s.first.moving_face << " (" << checker.face_regions(s.first.moving_face)
     << ") meets static face " << s.first.static_face << " (" << checker.face_regions(s.first.static_face) << ") at ("
     << p.x() << ", " << p.y() << ", " << p.z() << "); " << s.pairs << " face pair" << (s.pairs == 1 ? "" : "s");
  return os.str();
}

nlohmann::json contact_json(const StaticContactChecker& checker, const ContactSearch& s) {
  using nlohmann::json;
  json j;
  j["contact"] = s.contact;
  j["amount_searched"] = s.amount;
  j["lambda_star"] = s.contact ? json(s.lambda_star) : json(nullptr);
  j["lambda_safe"] = s.contact ? json(s.lambda_safe) : json(nullptr);
  j["point"] = s.contact ? json::array({s.first.point.x(), s.first.point.y(), s.first.point.z()}) : json(nullptr);
  j["faces"] = s.contact ? json::array({s.first.moving_face, s.first.static_face}) : json(nullptr);
  j["regions"] = s.contact ? json::array({checker.face_regions(s.first.moving_face),
                                          checker.face_regions(s.first.static_face)})
                           : json(nullptr);
  j["pairs"] = s.pairs;
  j["pairs_at_amount"] = s.pairs_at_amount >= 0 ? json(s.pairs_at_amount) : json(nullptr);
  j["rest_contacts"] = checker.rest_contacts();
  j["evaluations"] = s.evaluations;
  j["deform_ms"] = s.deform_ms;
  j["check_ms"] = s.check_ms;
  return j;
}

}  // namespace vfsd
