// vfsd_datasets: builds the testbed's datasets (docs/design.md, "Data").
//   vfsd_datasets shapes    -o ROOT            paper shapes → ROOT/meshes/{paper_box,comb,leg,finger}.off
//   vfsd_datasets import    SRC -o ROOT        CGAL data meshes SRC/NAME.off → ROOT/meshes/ + report.{md,json}
//   vfsd_datasets scaling   -o ROOT            Loop-subdivision series → ROOT/scaling/
//   vfsd_datasets scenarios SPEC... -o ROOT    generator specs → ROOT/scenarios/NAME.json (+ refined meshes)
//   vfsd_datasets index     -o ROOT            ROOT/scenarios/index.md from ROOT/reports/NAME.json
//   vfsd_datasets probe     MESH --point x,y,z --normal x,y,z   list the section loops (for writing specs)
// Exit codes: 0 ok, 2 bad input (one line on stderr naming the spec/file and why), 1 other failures.
#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "datasets_gen/boundary_placement.h"
#include "datasets_gen/generator_spec.h"
#include "datasets_gen/slicing.h"
#include "datasets_gen/real_meshes.h"
#include "datasets_gen/scaling_series.h"
#include "datasets_gen/scenario_generator.h"
#include "datasets_gen/shapes.h"
#include "mesh/builtin.h"
#include "mesh/io.h"

namespace fs = std::filesystem;
using namespace vfsd;
using namespace vfsd::datasets;

namespace {

int cmd_shapes(const fs::path& root) {
  fs::create_directories(root / "meshes");
  for (const auto& s : paper_shapes()) {
    write_mesh(root / "meshes" / (s.name + ".off"), s.mesh);
    std::cout << "shapes: " << s.name << ": " << s.mesh.num_vertices() << " vertices, " << s.mesh.num_faces()
              << " faces (" << s.builtin << ")\n";
  }
  return 0;
}

int cmd_import(const fs::path& src, const fs::path& root) {
  std::vector<ImportedMesh> all;
  for (const auto& name : cgal_demo_mesh_names()) {
    if (!fs::exists(src / (name + ".off"))) {
      std::cerr << "import: " << (src / (name + ".off")).string() << ": missing, skipped\n";
      continue;
    }
    all.push_back(import_mesh(src, name, root / "meshes"));
    const auto& c = all.back().rest;
    std::cout << "import: " << name << ": " << c.vertices << " v, " << c.faces << " f, closed " << c.closed
              << ", outward " << (c.outward ? (*c.outward ? "yes" : "no") : "n/a") << (all.back().flipped ? " (flipped)" : "")
              << ", self-intersection pairs " << c.self_intersection_pairs << "\n";
  }
  write_mesh_report(all, root / "meshes");
  return 0;
}

int cmd_scaling(const fs::path& root, int levels) {
  for (const auto& l : write_capsule_series(root / "scaling", levels))
    std::cout << "scaling: " << l.file << ": " << l.vertices << " vertices\n";
  return 0;
}

int cmd_scenarios(const std::vector<std::string>& specs, const fs::path& root) {
  const fs::path sdir = root / "scenarios";
  fs::create_directories(sdir);
  nlohmann::json summary = nlohmann::json::array();
  const fs::path summary_path = sdir / "generated.json";
  if (fs::exists(summary_path)) {  // keep entries of specs not regenerated now
    std::ifstream in(summary_path);
    try {
      summary = nlohmann::json::parse(in);
    } catch (...) {
      summary = nlohmann::json::array();
    }
  }
  for (const auto& sp : specs) {
    const GeneratorSpec spec = load_generator_spec(sp);
    Mesh rest;
    std::string field;
    if (is_builtin_spec(spec.mesh)) {
      rest = make_builtin_mesh(spec.mesh);
      field = spec.mesh;
    } else {
      const fs::path mp = root / spec.mesh;
      VFSD_CHECK(fs::exists(mp), spec.label(), ": key 'mesh': ", mp.string(), " does not exist (run shapes/import first)");
      rest = read_mesh(mp);
      field = fs::relative(mp, sdir).generic_string();
    }
    const std::string refined_field = "../meshes/refined/" + spec.name + ".off";
    GeneratedScenario g = generate_scenario(spec, rest, field, refined_field);
    if (g.refined) fs::create_directories(root / "meshes" / "refined");
    if (g.refined) write_mesh(root / "meshes" / "refined" / (spec.name + ".off"), g.mesh);
    write_text_atomically(sdir / (spec.name + ".json"), g.json);
    nlohmann::json s = nlohmann::json::parse(g.summary_json());
    s["figure"] = spec.figure;
    s["description"] = spec.description;
    s["spec"] = fs::path(sp).filename().string();
    for (auto it = summary.begin(); it != summary.end();)
      it = (*it).value("name", "") == spec.name ? summary.erase(it) : it + 1;
    summary.push_back(s);
    std::cout << "scenarios: " << spec.name << ": " << g.mesh.num_vertices() << " vertices"
              << (g.refined ? " (refined from " + std::to_string(g.rest_vertices) + ")" : std::string())
              << ", t_i " << g.inner.threshold << " (" << g.inner.fatness << " R), t_o " << g.outer.threshold << " ("
              << g.outer.fatness << " R), support " << g.region_counts[2] << "\n";
  }
  write_text_atomically(summary_path, summary.dump(2) + "\n");
  return 0;
}

int cmd_index(const fs::path& root) {
  const fs::path sdir = root / "scenarios";
  std::ifstream in(sdir / "generated.json");
  VFSD_CHECK(in.good(), (sdir / "generated.json").string(), ": missing (run scenarios first)");
  const nlohmann::json summary = nlohmann::json::parse(in);
  std::ostringstream md;
  md << "# Generated scenarios and their `vfsd deform` outcome (method vfsd, cpu, amount 1)\n\n"
     << "Numbers come from the reports in ../reports/ written by scripts/datasets.sh on this machine.\n"
     << "t/R = threshold / loop radius (inner, outer); refined = the rest mesh was split near a boundary.\n\n"
     << "| scenario | figure | vertices | refined | t/R inner, outer | support | band violations | dV/V | time ms | "
        "outcome |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : summary) {
    const std::string name = s["name"];
    md << "| " << name << " | " << s.value("figure", "") << " | " << s["vertices"].get<int>() << " | "
       << (s["refined"].get<bool>() ? "yes (from " + std::to_string(s["rest_vertices"].get<int>()) + ")" : std::string("no"))
       << " | ";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3f, %.3f", s["inner"]["fatness"].get<double>(), s["outer"]["fatness"].get<double>());
    md << buf << " | ";
    const fs::path rp = root / "reports" / (name + ".json");
    std::ifstream rin(rp);
    if (!rin) {
      md << s["regions"]["support"].get<int>() << " | - | - | - | not run (no report) |\n";
      continue;
    }
    const nlohmann::json r = nlohmann::json::parse(rin);
    const auto& m = r["metrics"];
    std::string dv = "n/a (open mesh)";
    if (m.contains("volume_change_pct") && !m["volume_change_pct"].is_null()) {
      std::snprintf(buf, sizeof buf, "%.3e", m["volume_change_pct"].get<double>() / 100.0);
      dv = buf;
    }
    const int bv = r.contains("integration") ? r["integration"].value("band_violations", -1) : -1;
    std::snprintf(buf, sizeof buf, "%.0f", r["timing_ms"]["total"].get<double>());
    md << r["regions"]["support"].get<int>() << " | " << bv << " | " << dv << " | " << buf << " | "
       << (bv == 0 ? "ok (exit 0)" : "FAILED") << " |\n";
  }
  write_text_atomically(sdir / "index.md", md.str());
  std::cout << "index: " << (sdir / "index.md").string() << "\n";
  return 0;
}

int cmd_probe(const std::string& mesh_ref, const std::vector<double>& p, const std::vector<double>& n) {
  VFSD_CHECK(p.size() == 3 && n.size() == 3, "probe: --point and --normal need 3 numbers");
  const Mesh m = is_builtin_spec(mesh_ref) ? make_builtin_mesh(mesh_ref) : read_mesh(mesh_ref);
  const Eigen::Vector3d pt(p[0], p[1], p[2]), nn(n[0], n[1], n[2]);
  const auto curves = slice_mesh(m, pt, nn);
  const auto adj = vertex_adjacency(m.F, m.num_vertices());
  std::cout << "probe: " << m.num_vertices() << " vertices, bbox diagonal " << bounding_box_diagonal(m.V) << ", "
            << curves.size() << " section curve(s)\n";
  for (const auto& c : curves) {
    Eigen::Vector3d ctr = Eigen::Vector3d::Zero();
    for (const auto& x : c.points) ctr += x;
    ctr /= double(c.points.size());
    const double h = c.closed ? local_edge_length(m, adj, pt, nn, c.points) : 0.0;
    std::cout << "  " << (c.closed ? "loop" : "open") << " points " << c.points.size() << " centroid "
              << ctr.transpose() << " radius " << points_radius(c.points) << " edge " << h << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vfsd_datasets: the testbed's meshes, size series and scenarios"};
  app.require_subcommand(1);
  std::string root = "datasets";
  std::string src;
  std::vector<std::string> specs;
  int levels = 4;
  auto* shapes = app.add_subcommand("shapes", "write the paper's procedural shapes to ROOT/meshes/");
  shapes->add_option("-o,--output", root, "datasets root")->capture_default_str();
  auto* import = app.add_subcommand("import", "import CGAL's data meshes from SRC (data/meshes)");
  import->add_option("src", src, "folder with NAME.off")->required();
  import->add_option("-o,--output", root, "datasets root")->capture_default_str();
  auto* scaling = app.add_subcommand("scaling", "write the Loop-subdivision size series to ROOT/scaling/");
  scaling->add_option("-o,--output", root, "datasets root")->capture_default_str();
  scaling->add_option("--levels", levels, "subdivision levels")->capture_default_str();
  auto* scen = app.add_subcommand("scenarios", "generate scenarios from specs into ROOT/scenarios/");
  scen->add_option("specs", specs, "generator spec JSON files")->required();
  scen->add_option("-o,--output", root, "datasets root")->capture_default_str();
  auto* index = app.add_subcommand("index", "write ROOT/scenarios/index.md from ROOT/reports/");
  index->add_option("-o,--output", root, "datasets root")->capture_default_str();
  std::string probe_mesh;
  std::vector<double> probe_point, probe_normal;
  auto* probe = app.add_subcommand("probe", "list the plane-section loops of a mesh (to write specs)");
  probe->add_option("mesh", probe_mesh, "mesh file or builtin: spec")->required();
  probe->add_option("--point", probe_point, "plane point x y z")->expected(3)->delimiter(',')->required();
  probe->add_option("--normal", probe_normal, "plane normal x y z")->expected(3)->delimiter(',')->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (*shapes) return cmd_shapes(root);
    if (*import) return cmd_import(src, root);
    if (*scaling) return cmd_scaling(root, levels);
    if (*scen) return cmd_scenarios(specs, root);
    if (*index) return cmd_index(root);
    if (*probe) return cmd_probe(probe_mesh, probe_point, probe_normal);
  } catch (const InvalidInput& e) {
    std::cerr << "vfsd_datasets: " << e.what() << "\n";
    return 2;
  } catch (const IoError& e) {
    std::cerr << "vfsd_datasets: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "vfsd_datasets: " << e.what() << "\n";
    return 1;
  }
  return 2;
}
