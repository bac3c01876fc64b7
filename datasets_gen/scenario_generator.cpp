#include "datasets_gen/scenario_generator.h"

#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "datasets_gen/boundary_placement.h"
#include "datasets_gen/mesh_checks.h"
#include "datasets_gen/refine_to_size.h"
#include "datasets_gen/slicing.h"
#include "deform/preflight.h"
#include "scenario/problem_builder.h"
#include "scenario/scenario.h"

namespace vfsd::datasets {

using nlohmann::json;

namespace {

json to_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

struct Placed {
  std::vector<Eigen::Vector3d> curve;
  GeneratedBoundary b;
};

Placed place(const PlacementSpec& p, const Mesh& mesh, double diag, double max_seed, const std::string& what) {
  Placed out;
  const auto curves = slice_mesh(mesh, p.plane_point, p.plane_normal);
  out.curve = pick_loop(curves, p.seed.value_or(p.plane_point), max_seed, what, &out.b.seed_distance);
  out.b.section_points = static_cast<int>(out.curve.size());
  out.b.points = resample_loop(out.curve, p.points);
  out.b.radius = points_radius(out.b.points);
  out.b.sag = polygon_sag(out.b.points, out.curve);
  (void)diag;
  return out;
}

// Chooses t for one boundary, refining `mesh` near the loop when needed.
void choose(const GeneratorSpec& spec, const PlacementSpec& p, Placed& pl, Mesh& mesh,
            std::vector<std::vector<int>>& adj, const std::string& what) {
  ThresholdRule rule;
  rule.factor = spec.threshold_factor;
  rule.max_ratio = spec.max_ratio;
  rule.min_ratio = spec.min_ratio;
  rule.ratio = p.threshold_ratio;
  double h = local_edge_length(mesh, adj, p.plane_point, p.plane_normal, pl.curve);
  VFSD_CHECK(h > 0, what, ": no mesh edge crosses the chosen loop");
  pl.b.edge_length_rest = h;
  ThresholdChoice c = choose_threshold(h, pl.b.radius, rule);
  const bool ok = rule.ratio ? c.separating : c.thin;  // an explicit ratio may be fat (deform warns)
  if (!ok) {
    if (!spec.refine) {
      if (!c.separating)
        VFSD_THROW(InvalidInput, what, ": band too thin for the mesh resolution: t = ", c.threshold,
                   " but 2t must exceed ", spec.threshold_factor, " x local edge length ", h, " (t >= ", c.edge_bound,
                   "); enable refine or raise threshold_ratio");
      VFSD_THROW(InvalidInput, what, ": mesh too coarse for a band both thin and separating: t >= ", c.edge_bound,
                 " (", spec.threshold_factor, " x edge ", h, " / 2) but t <= ", c.thin_bound, " (", spec.max_ratio,
                 " x loop radius ", pl.b.radius, "); enable refine");
    }
    const double t_goal = rule.ratio ? c.threshold : 0.8 * c.thin_bound;
    const double max_len = 0.95 * 2.0 * t_goal / spec.threshold_factor;
    // split_long_edges leaves some long edges of the re-triangulated faces: repeat a few passes.
    const double h0 = h;
    for (int pass = 0; pass < 8; ++pass) {
      const auto near = vertices_near_curve(mesh, pl.curve, 3.0 * t_goal + h0);
      mesh = split_long_edges_near(mesh, near, max_len);
      adj = vertex_adjacency(mesh.F, mesh.num_vertices());
      h = local_edge_length(mesh, adj, p.plane_point, p.plane_normal, pl.curve);
      c = choose_threshold(h, pl.b.radius, rule);
      if (c.separating && (rule.ratio || c.thin)) break;
    }
    pl.b.refined = true;
    VFSD_CHECK(c.separating && (rule.ratio || c.thin), what, ": still too coarse after refinement (local edge ", h,
               ", needs t >= ", c.edge_bound, " and t <= ", c.thin_bound, ")");
  }
  pl.b.edge_length = h;
  pl.b.threshold = c.threshold;
  pl.b.fatness = c.threshold / pl.b.radius;
}

Eigen::Vector3d centroid(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : pts) c += p;
  return c / static_cast<double>(pts.size());
}

}  // namespace

GeneratedScenario generate_scenario(const GeneratorSpec& spec, const Mesh& input, const std::string& mesh_field,
                                    const std::string& refined_mesh_field) {
  const std::string label = spec.label();
  GeneratedScenario g;
  g.name = spec.name;
  g.rest_vertices = input.num_vertices();
  try {
    // The mesh at the spec's size first (shape kept), then placement and local refinement on it.
    const bool sized = spec.refine_to_vertices > 0 && spec.refine_to_vertices > input.num_vertices();
    const Mesh rest = sized ? refine_to_size(input, spec.refine_to_vertices).mesh : input;
    const double diag = bounding_box_diagonal(rest.V);
    const double max_seed = spec.max_seed_distance * diag;
    Placed in = place(spec.inner, rest, diag, max_seed, label + ": inner boundary");
    Placed out = place(spec.outer, rest, diag, max_seed, label + ": outer boundary");
    Mesh mesh = rest;
    auto adj = vertex_adjacency(mesh.F, mesh.num_vertices());
    choose(spec, spec.inner, in, mesh, adj, label + ": inner boundary");
    choose(spec, spec.outer, out, mesh, adj, label + ": outer boundary");
    if (out.b.refined)  // the inner loop's neighbourhood may have changed too
      in.b.edge_length = local_edge_length(mesh, adj, spec.inner.plane_point, spec.inner.plane_normal, in.curve);
    g.refined = in.b.refined || out.b.refined || rest.num_vertices() != input.num_vertices();

    if (spec.knob) {
      g.knob = *spec.knob;
    } else {
      const int kv = farthest_handle_vertex(mesh, adj, spec.inner.plane_point, spec.inner.plane_normal, in.curve);
      VFSD_CHECK(kv >= 0, label, ": no vertex on the handle side of the inner plane (its normal must point to the handle)");
      g.knob = mesh.V.row(kv).transpose();
    }
    const Eigen::Vector3d ci = centroid(in.b.points), co = centroid(out.b.points);
    switch (spec.joint_mode) {
      case JointMode::InnerCentroid: g.joint = ci; break;
      case JointMode::Between: g.joint = co + spec.joint_fraction * (ci - co); break;
      case JointMode::Point: g.joint = spec.joint_point; break;
    }
    g.joint += spec.joint_offset;

    json sc;
    sc["name"] = spec.name;
    sc["mesh"] = g.refined ? refined_mesh_field : mesh_field;
    const auto boundary = [](const GeneratedBoundary& b, double weight) {
      json pts = json::array();
      for (const auto& p : b.points) pts.push_back(to_json(p));
      return json{{"points", pts}, {"threshold", b.threshold}, {"weight", weight}};
    };
    sc["boundaries"] = {{"k", 2}, {"inner", boundary(in.b, spec.inner.weight)}, {"outer", boundary(out.b, spec.outer.weight)}};
    sc["handle"] = {{"knob", to_json(g.knob)}, {"joint", to_json(g.joint)}};
    sc["motion"] = json::parse(spec.motion_json);
    sc["integration"] = json::parse(spec.integration_json);
    g.json = sc.dump(2) + "\n";

    // Validate exactly what vfsd will read: parse, classify, pre-flight.
    const Scenario scenario = parse_scenario(g.json, std::filesystem::path("scenarios") / (spec.name + ".json"));
    auto problem = build_problem(scenario, mesh);
    g.region_counts = problem->regions.counts;
    const PreflightReport pf = preflight_tubes(problem->boundaries.inner, in.b.threshold, problem->boundaries.outer,
                                               out.b.threshold, problem->motion);
    VFSD_CHECK(pf.ok, label, ": the tubes touch during the motion: ", pf.message);
    g.preflight_gap = pf.min_gap;
    g.inner = in.b;
    g.outer = out.b;
    g.mesh = std::move(mesh);
  } catch (const InvalidInput& e) {
    const std::string what = e.what();
    if (what.rfind(label, 0) == 0) throw;
    throw InvalidInput(label + ": " + what);
  }
  return g;
}

std::string GeneratedScenario::summary_json() const {
  const auto b = [](const GeneratedBoundary& x) {
    return nlohmann::json{{"points", x.points.size()},      {"section_points", x.section_points}, {"seed_distance", x.seed_distance},
                {"loop_radius", x.radius},        {"edge_length", x.edge_length},       {"edge_length_rest", x.edge_length_rest},
                {"threshold", x.threshold},       {"fatness", x.fatness},               {"sag", x.sag},
                {"refined", x.refined}};
  };
  nlohmann::json j{{"name", name},
         {"rest_vertices", rest_vertices},
         {"vertices", mesh.num_vertices()},
         {"refined", refined},
         {"inner", b(inner)},
         {"outer", b(outer)},
         {"knob", to_json(knob)},
         {"joint", to_json(joint)},
         {"regions", {{"handle", region_counts[0]}, {"inner_band", region_counts[1]}, {"support", region_counts[2]},
                      {"outer_band", region_counts[3]}, {"fixed", region_counts[4]}}},
         {"preflight_min_gap", preflight_gap}};
  return j.dump();
}

}  // namespace vfsd::datasets
