#include "deform/regions.h"

#include <cmath>
#include <deque>
#include <limits>

#include "core/errors.h"

namespace vfsd {

const char* region_name(Region r) {
  switch (r) {
    case Region::Handle: return "handle";
    case Region::InnerBand: return "inner_band";
    case Region::Support: return "support";
    case Region::OuterBand: return "outer_band";
    case Region::Fixed: return "fixed";
  }
  return "?";
}

std::vector<int> Regions::vertices(Region r) const {
  std::vector<int> out;
  out.reserve(count(r));
  for (size_t v = 0; v < labels.size(); ++v)
    if (labels[v] == r) out.push_back(static_cast<int>(v));
  return out;
}

namespace {

std::string where(const Mesh& mesh, int v) {
  const auto p = mesh.V.row(v);
  return detail::concat("vertex ", v, " at (", p.x(), ", ", p.y(), ", ", p.z(), ")");
}

// An edge with both ends outside the tube {d ≤ t} that passes through it lets the BFS jump the band.
// d ≥ n^(−1/k) · true distance, so an edge farther than n^(1/k)·t from the polygon cannot touch it.
void check_band_leaks(const Mesh& mesh, const std::vector<std::vector<int>>& adjacency,
                      const std::vector<unsigned char>& in_band, const PolygonDistance& poly, double t,
                      const char* band) {
  const double reach = std::pow(static_cast<double>(poly.segments().size()), 1.0 / poly.k()) * t;
  for (int u = 0; u < mesh.num_vertices(); ++u) {
    if (in_band[u]) continue;
    for (int v : adjacency[u]) {
      if (v < u || in_band[v]) continue;
      const Eigen::Vector3d a = mesh.V.row(u), b = mesh.V.row(v);
      const double len = (b - a).norm();
      if (poly.true_distance(0.5 * (a + b)) - 0.5 * len > reach) continue;
      const int samples = std::max(2, static_cast<int>(std::ceil(len / (0.25 * t))));
      for (int s = 1; s < samples; ++s) {
        const Eigen::Vector3d x = a + (b - a) * (static_cast<double>(s) / samples);
        if (poly.value(x) <= t) {
          VFSD_THROW(InvalidInput, "band leak: the edge from ", where(mesh, u), " to ", where(mesh, v),
                     " crosses the ", band, " tube (threshold ", t, ") with neither end inside it; ",
                     "the edge (length ", len, ") is longer than the band is wide: raise the ", band,
                     " threshold or refine the mesh near the boundary");
        }
      }
    }
  }
}

}  // namespace

Regions classify_regions(const Mesh& mesh, const std::vector<std::vector<int>>& adjacency,
                         const BoundaryTubes& tubes, const Eigen::Vector3d& knob) {
  VFSD_ASSERT(tubes.inner && tubes.outer);
  const int n = mesh.num_vertices();
  VFSD_CHECK(n > 0, "classification: the mesh has no vertices");
  VFSD_CHECK(knob.allFinite(), "classification: the knob position is not finite");
  std::vector<unsigned char> inner(n), outer(n);
  int n_inner = 0, n_outer = 0;
  for (int v = 0; v < n; ++v) {
    const Eigen::Vector3d x = mesh.V.row(v);
    inner[v] = tubes.inner->value(x) <= tubes.t_inner;
    outer[v] = tubes.outer->value(x) <= tubes.t_outer;
    n_inner += inner[v];
    n_outer += outer[v];
    if (inner[v] && outer[v])
      VFSD_THROW(InvalidInput, "overlapping bands: ", where(mesh, v),
                 " lies in both the inner and the outer tube; move the boundaries apart or thin the tubes");
  }
  VFSD_CHECK(n_inner > 0, "empty inner band: no vertex lies within the inner threshold ", tubes.t_inner,
             " of the inner polygon (is the polygon on the surface? is the threshold too small?)");
  VFSD_CHECK(n_outer > 0, "empty outer band: no vertex lies within the outer threshold ", tubes.t_outer,
             " of the outer polygon (is the polygon on the surface? is the threshold too small?)");

  Regions regions;
  regions.labels.assign(n, Region::Fixed);
  int knob_vertex = 0;
  double best = std::numeric_limits<double>::infinity();
  for (int v = 0; v < n; ++v) {
    const double d2 = (mesh.V.row(v).transpose() - knob).squaredNorm();
    if (d2 < best) { best = d2; knob_vertex = v; }
  }
  regions.knob_vertex = knob_vertex;
  if (inner[knob_vertex] || outer[knob_vertex])
    VFSD_THROW(InvalidInput, "knob on a band: the knob's nearest ", where(mesh, knob_vertex), " lies in the ",
               inner[knob_vertex] ? "inner" : "outer", " band; place the knob on the handle, beyond the inner boundary");

  // Band leaks first: a leak makes the BFS below fail with a less helpful message.
  check_band_leaks(mesh, adjacency, inner, *tubes.inner, tubes.t_inner, "inner");
  check_band_leaks(mesh, adjacency, outer, *tubes.outer, tubes.t_outer, "outer");

  constexpr unsigned char kUnlabeled = 255;
  std::vector<unsigned char> label(n, kUnlabeled);
  for (int v = 0; v < n; ++v) {
    if (inner[v]) label[v] = static_cast<unsigned char>(Region::InnerBand);
    if (outer[v]) label[v] = static_cast<unsigned char>(Region::OuterBand);
  }
  // H: BFS from the knob vertex, never entering a band.
  std::deque<int> queue{knob_vertex};
  label[knob_vertex] = static_cast<unsigned char>(Region::Handle);
  while (!queue.empty()) {
    const int u = queue.front();
    queue.pop_front();
    for (int v : adjacency[u]) {
      if (outer[v])
        VFSD_THROW(InvalidInput, "the inner band does not separate: the handle region grown from the knob ",
                   where(mesh, knob_vertex), " reaches the outer band at ", where(mesh, v),
                   "; the inner polygon must cut the surface into two parts, with the knob on the far side");
      if (label[v] != kUnlabeled) continue;
      label[v] = static_cast<unsigned char>(Region::Handle);
      queue.push_back(v);
    }
  }
  // S: BFS from the inner band into unlabeled vertices, never entering O or H.
  for (int v = 0; v < n; ++v)
    if (inner[v]) queue.push_back(v);
  while (!queue.empty()) {
    const int u = queue.front();
    queue.pop_front();
    for (int v : adjacency[u]) {
      if (label[v] != kUnlabeled) continue;
      label[v] = static_cast<unsigned char>(Region::Support);
      queue.push_back(v);
    }
  }
  for (int v = 0; v < n; ++v) {
    regions.labels[v] = label[v] == kUnlabeled ? Region::Fixed : static_cast<Region>(label[v]);
    ++regions.counts[static_cast<int>(regions.labels[v])];
  }
  // Defensive: no triangle may join regions that a band should separate.
  for (int f = 0; f < mesh.num_faces(); ++f) {
    bool has[5] = {false, false, false, false, false};
    for (int c = 0; c < 3; ++c) has[static_cast<int>(regions.labels[mesh.F(f, c)])] = true;
    const bool hs = has[0] && has[2], sf = has[2] && has[4], hf = has[0] && has[4];
    if (hs || sf || hf)
      VFSD_THROW(InvalidInput, "band leak: face ", f, " joins the ", hs ? "handle and support" : sf ? "support and fixed" : "handle and fixed",
                 " regions without a band vertex between them");
  }
  return regions;
}

}  // namespace vfsd
