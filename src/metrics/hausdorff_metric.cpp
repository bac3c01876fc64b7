// CGAL translation unit of the "hausdorff" metric (AABB trees of triangles); see hausdorff_metric.h.
#include "metrics/hausdorff_metric.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>

#include "mesh/validate.h"
#include "metrics/metric.h"

namespace vfsd {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Point point(const Positions& V, int i) { return {V(i, 0), V(i, 1), V(i, 2)}; }

/// Max distance of the vertices of the selected faces of `from` to the selected triangles of `to`.
double one_sided(const Positions& from, const Positions& to, const Faces& F, const std::vector<int>& faces) {
  std::vector<Triangle> triangles;
  triangles.reserve(faces.size());
  for (int f : faces) triangles.emplace_back(point(to, F(f, 0)), point(to, F(f, 1)), point(to, F(f, 2)));
  Tree tree(triangles.begin(), triangles.end());
  tree.accelerate_distance_queries();
  std::vector<unsigned char> seen(static_cast<std::size_t>(from.rows()), 0);
  double worst = 0.0;
  for (int f : faces)
    for (int k = 0; k < 3; ++k) {
      const int v = F(f, k);
      if (seen[v]) continue;
      seen[v] = 1;
      worst = std::max(worst, std::sqrt(CGAL::to_double(tree.squared_distance(point(from, v)))));
    }
  return worst;
}

}  // namespace

HausdorffDistance vertex_hausdorff(const Mesh& rest, const Positions& deformed,
                                   const std::vector<unsigned char>& face_selected) {
  std::vector<int> faces;
  for (int f = 0; f < rest.num_faces(); ++f)
    if (face_selected.empty() || face_selected[f]) faces.push_back(f);
  HausdorffDistance h;
  h.faces = static_cast<int>(faces.size());
  if (faces.empty()) return h;
  h.deformed_to_rest = one_sided(deformed, rest.V, rest.F, faces);
  h.rest_to_deformed = one_sided(rest.V, deformed, rest.F, faces);
  return h;
}

namespace {

void compute_hausdorff(const MetricInput& in, const MetricOptions&, nlohmann::json& m) {
  std::vector<unsigned char> outside = in.support_faces();  // empty without regions: every face
  for (auto& f : outside) f = !f;
  const HausdorffDistance h = vertex_hausdorff(*in.rest, *in.deformed, outside);
  m["hausdorff_outside_support"] = nullptr;
  if (h.faces == 0) {
    m["hausdorff_null_reason"] = "every face touches the support";
    return;
  }
  const double d = bounding_box_diagonal(in.rest->V);
  const double diag = d > 0.0 ? d : 1.0;
  m["hausdorff_outside_support"] = {{"max_relative", h.max() / diag},
                                    {"deformed_to_rest", h.deformed_to_rest / diag},
                                    {"rest_to_deformed", h.rest_to_deformed / diag},
                                    {"faces", h.faces},
                                    {"whole_mesh", in.regions == nullptr}};
}

std::string summarize_hausdorff(const nlohmann::json& m) {
  namespace fmt = metric_format;
  return "  hausdorff       " + fmt::value(m, "hausdorff_outside_support.max_relative") +
         " x bbox diagonal outside the support (" + fmt::value(m, "hausdorff_outside_support.faces") + " faces)" +
         fmt::reason(m, "hausdorff_null_reason") + "\n";
}

}  // namespace

Metric hausdorff_metric() {
  Metric m;
  m.name = "hausdorff";
  m.summary = "vertex-sampled symmetric Hausdorff distance to the rest mesh over the faces outside the support";
  m.default_on = false;
  m.keys = {"hausdorff_outside_support"};
  m.null_reason_key = "hausdorff_null_reason";
  m.compute = compute_hausdorff;
  m.columns = {{"hausdorff_outside_support", "hausdorff_outside_support.max_relative"}};
  m.summarize = summarize_hausdorff;
  return m;
}

}  // namespace vfsd
