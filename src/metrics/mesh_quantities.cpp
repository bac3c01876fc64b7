#include "metrics/mesh_quantities.h"

#include <tbb/parallel_for.h>

#include <cmath>

#include "core/errors.h"
#include "metrics/self_intersections.h"
#include "metrics/surface_distortion.h"
#include "metrics/vfsd_space_map.h"
#include "mesh/mesh.h"

namespace vfsd {

namespace {

using Element = MeshQuantity::Element;

std::size_t vertex_count(const QuantityContext& c) { return static_cast<std::size_t>(c.input().rest->num_vertices()); }

/// Rest-area-weighted mean over the faces around each vertex of a per-face value (`fallback` for a
/// vertex whose faces are all degenerate at rest, or that has none).
std::vector<double> face_to_vertex(const Mesh& rest, const std::vector<double>& face_value,
                                   const std::vector<double>& weight, double fallback) {
  const auto nv = static_cast<std::size_t>(rest.num_vertices());
  std::vector<double> sum(nv, 0.0), wsum(nv, 0.0);
  for (int f = 0; f < rest.num_faces(); ++f) {
    const auto fi = static_cast<std::size_t>(f);
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<std::size_t>(rest.F(f, k));
      sum[v] += weight[fi] * face_value[fi];
      wsum[v] += weight[fi];
    }
  }
  for (std::size_t v = 0; v < nv; ++v) sum[v] = wsum[v] > 0.0 ? sum[v] / wsum[v] : fallback;
  return sum;
}

std::vector<double> region_labels(QuantityContext& c) {
  const auto& labels = c.input().problem->regions.labels;
  std::vector<double> out(labels.size());
  for (std::size_t v = 0; v < labels.size(); ++v) out[v] = static_cast<int>(labels[v]);  // 0..4, deform/regions.h
  return out;
}

std::vector<double> displacement(QuantityContext& c) {
  const Mesh& rest = *c.input().rest;
  std::vector<double> d(vertex_count(c));
  for (std::size_t v = 0; v < d.size(); ++v)
    d[v] = (c.input().deformed->row(static_cast<Eigen::Index>(v)) - rest.V.row(static_cast<Eigen::Index>(v))).norm();
  return d;
}

/// |det ∂φ/∂X − 1| of VFSD's flow at each rest vertex (variational equation, vfsd_space_map.h). The
/// handle moves by the closed-form rigid T_λ and the fixed part stays (docs/method.md §5), both det 1
/// exactly, so those vertices are 0; the flow is integrated for the bands and the support.
std::vector<double> det_f_error(QuantityContext& c) {
  const Problem& problem = *c.input().problem;
  const SpaceMap map = make_vfsd_space_map(problem, *c.input().amount);
  std::vector<double> e(vertex_count(c), 0.0);
  const auto& labels = problem.regions.labels;
  tbb::parallel_for(std::size_t{0}, e.size(), [&](std::size_t v) {
    if (labels[v] == Region::Handle || labels[v] == Region::Fixed) return;
    Eigen::Matrix3d F;
    map.with_jacobian(problem.rest.V.row(static_cast<Eigen::Index>(v)).transpose(), F);
    e[v] = std::abs(F.determinant() - 1.0);
  });
  return e;
}

std::vector<double> area_distortion(QuantityContext& c) {
  const auto& f = c.surface_faces();
  return face_to_vertex(*c.input().rest, f.area_log, f.rest_area, 0.0);
}

std::vector<double> conformal_distortion(QuantityContext& c) {
  const auto& f = c.surface_faces();
  return face_to_vertex(*c.input().rest, f.conformal, f.rest_area, 1.0);
}

std::vector<double> new_self_intersection(QuantityContext& c) {
  const auto& flags = c.new_intersection_faces();
  return {flags.begin(), flags.end()};
}

std::vector<double> flipped(QuantityContext& c) {
  const auto& flags = c.surface_faces().flipped;
  return {flags.begin(), flags.end()};
}

}  // namespace

const std::vector<MeshQuantity>& mesh_quantity_registry() {
  // One entry per quantity, in PLY property order (docs/design.md "PLY quantities").
  static const std::vector<MeshQuantity> table = {
      {"region", Element::Vertex, PlyType::Int, kNeedsRegions,
       "region label: 0 handle, 1 inner band, 2 support, 3 outer band, 4 fixed", region_labels},
      {"displacement", Element::Vertex, PlyType::Float, kNeedsDeformation, "|x' - x| in mesh units", displacement},
      {"det_f_error", Element::Vertex, PlyType::Float, kNeedsDeformation | kNeedsSpaceMap,
       "|det F - 1| of VFSD's flow at the vertex (variational equation); space deformations only", det_f_error},
      {"area_distortion", Element::Vertex, PlyType::Float, kNeedsDeformation,
       "rest-area-weighted mean |ln(A'/A)| of the incident faces (0 = area kept)", area_distortion},
      {"conformal_distortion", Element::Vertex, PlyType::Float, kNeedsDeformation,
       "rest-area-weighted mean sigma1/sigma2 of the incident faces (1 = conformal)", conformal_distortion},
      {"new_self_intersection", Element::Face, PlyType::UChar, kNeedsDeformation,
       "1 if the face is in a deformed self-intersection pair that was not one at rest", new_self_intersection},
      {"flipped", Element::Face, PlyType::UChar, kNeedsDeformation,
       "1 if the face's normal turned > 90 degrees against the locally rigidly aligned rest normal", flipped},
  };
  return table;
}

QuantityContext::QuantityContext(const QuantityInput& input) : input_(input) {}
QuantityContext::~QuantityContext() = default;

const SurfaceDistortionFaces& QuantityContext::surface_faces() {
  if (!faces_) {
    faces_ = std::make_unique<SurfaceDistortionFaces>();
    evaluate_surface_distortion(*input_.rest, *input_.deformed, nullptr, faces_.get());
  }
  return *faces_;
}

const std::vector<unsigned char>& QuantityContext::new_intersection_faces() {
  if (!new_faces_) {
    SelfIntersectionSettings keep;
    keep.keep_pairs = true;
    const SelfIntersectionMetrics si = evaluate_self_intersections(
        *input_.rest, *input_.deformed, keep,
        input_.problem && !input_.problem->face_origin.empty() ? &input_.problem->face_origin : nullptr);
    new_faces_.emplace();
    if (si.available) {
      new_faces_->assign(static_cast<std::size_t>(input_.rest->num_faces()), 0);
      for (std::size_t k = 0; k < si.deformed_pair_list.size(); ++k) {
        if (!si.deformed_pair_is_new[k]) continue;
        (*new_faces_)[static_cast<std::size_t>(si.deformed_pair_list[k].first)] = 1;
        (*new_faces_)[static_cast<std::size_t>(si.deformed_pair_list[k].second)] = 1;
      }
    } else {
      unavailable_reason = "self-intersections unavailable: " + si.null_reason;
    }
  }
  return *new_faces_;
}

MeshQuantities compute_mesh_quantities(const QuantityInput& input) {
  VFSD_CHECK(input.rest != nullptr && input.rest->num_vertices() > 0, "mesh quantities: no rest mesh");
  if (input.deformed) {
    VFSD_CHECK(input.deformed->rows() == input.rest->V.rows(), "mesh quantities: ", input.deformed->rows(),
               " deformed positions for ", input.rest->num_vertices(), " rest vertices");
    for (Eigen::Index v = 0; v < input.deformed->rows(); ++v)
      VFSD_CHECK(input.deformed->row(v).allFinite(), "mesh quantities: deformed vertex ", v,
                 " has a non-finite coordinate");
  }
  if (input.problem)
    VFSD_CHECK(input.problem->regions.labels.size() == static_cast<std::size_t>(input.rest->num_vertices()),
               "mesh quantities: ", input.problem->regions.labels.size(), " region labels for ",
               input.rest->num_vertices(), " vertices");
  QuantityContext context(input);
  MeshQuantities out;
  for (const MeshQuantity& q : mesh_quantity_registry()) {
    std::string missing;
    if ((q.needs & kNeedsDeformation) && !input.deformed) missing = "no deformation";
    else if ((q.needs & kNeedsRegions) && !input.problem) missing = "no scenario";
    else if ((q.needs & kNeedsSpaceMap) && !(input.problem && input.amount && input.space_deformation))
      missing = "needs a space deformation (vfsd) with its scenario and amount";
    if (!missing.empty()) {
      out.left_out.push_back(q.name + " (" + missing + ")");
      continue;
    }
    context.unavailable_reason.clear();
    std::vector<double> values = q.compute(context);
    if (values.empty()) {
      out.left_out.push_back(q.name + " (" + context.unavailable_reason + ")");
      continue;
    }
    (q.element == Element::Vertex ? out.vertex : out.face).push_back({q.name, q.type, std::move(values)});
  }
  return out;
}

std::vector<std::string> write_quantities_ply(const std::filesystem::path& path, const QuantityInput& input) {
  MeshQuantities q = compute_mesh_quantities(input);
  const Mesh mesh{input.deformed ? *input.deformed : input.rest->V, input.rest->F};
  write_ply_with_properties(path, mesh, q.vertex, q.face);
  return q.left_out;
}

}  // namespace vfsd
