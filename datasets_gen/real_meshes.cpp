#include "datasets_gen/real_meshes.h"

#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.h"
#include "mesh/io.h"

namespace vfsd::datasets {

const std::vector<std::string>& cgal_demo_mesh_names() {
  static const std::vector<std::string> names = {"ChineseDragon-10kv", "armadillo", "bunny00", "hand",
                                                 "head", "camel", "elephant", "man", "cactus"};
  return names;
}

std::filesystem::path cgal_demo_archive() {
  const std::filesystem::path p = "/usr/share/doc/libcgal-demo/data.tar.gz";
  return std::filesystem::exists(p) ? p : std::filesystem::path();
}

ImportedMesh import_mesh(const std::filesystem::path& src_dir, const std::string& name,
                         const std::filesystem::path& out_dir) {
  ImportedMesh im;
  im.name = name;
  Mesh m = read_mesh(src_dir / (name + ".off"));
  im.rest = check_mesh(m);
  im.flipped = fix_orientation(m, im.rest);
  im.fixed = im.flipped ? check_mesh(m) : im.rest;
  std::filesystem::create_directories(out_dir);
  write_mesh(out_dir / (name + ".off"), m);
  return im;
}

namespace {
nlohmann::json check_json(const MeshCheck& c) {
  nlohmann::json j{{"vertices", c.vertices},
                   {"faces", c.faces},
                   {"components", c.components},
                   {"boundary_edges", c.boundary_edges},
                   {"closed", c.closed},
                   {"manifold", c.manifold},
                   {"outward_method", c.outward_method},
                   {"self_intersecting", c.self_intersecting},
                   {"self_intersection_pairs", c.self_intersection_pairs}};
  j["outward_oriented"] = c.outward ? nlohmann::json(*c.outward) : nlohmann::json(nullptr);
  return j;
}
const char* yn(bool b) { return b ? "yes" : "no"; }
}  // namespace

void write_mesh_report(const std::vector<ImportedMesh>& meshes, const std::filesystem::path& out_dir) {
  nlohmann::json all = nlohmann::json::array();
  std::ostringstream md;
  md << "# CGAL data meshes (libcgal-demo), as imported by vfsd_datasets\n\n"
     << "Checked with CGAL PMP: closed = no border edges; outward = PMP::is_outward_oriented (closed meshes) or the\n"
     << "sign of the area-weighted normal flux about the centroid (open meshes); self-intersections =\n"
     << "PMP::self_intersections pairs at rest. `fixed` = orientation reversed before writing.\n\n"
     << "| mesh | vertices | faces | components | border edges | closed | manifold | outward (as shipped) | fixed | "
        "self-intersecting | pairs |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& m : meshes) {
    nlohmann::json j{{"name", m.name}, {"rest", check_json(m.rest)}, {"flipped", m.flipped}, {"written", check_json(m.fixed)}};
    all.push_back(j);
    const auto& c = m.rest;
    md << "| " << m.name << " | " << c.vertices << " | " << c.faces << " | " << c.components << " | " << c.boundary_edges
       << " | " << yn(c.closed) << " | " << yn(c.manifold) << " | "
       << (c.outward ? yn(*c.outward) : "n/a") << (c.closed ? "" : " (heuristic)") << " | "
       << (m.flipped ? "flipped" : "-") << " | " << yn(c.self_intersecting) << " | " << c.self_intersection_pairs
       << " |\n";
  }
  std::filesystem::create_directories(out_dir);
  write_text_atomically(out_dir / "report.json", all.dump(2) + "\n");
  write_text_atomically(out_dir / "report.md", md.str());
}

}  // namespace vfsd::datasets
