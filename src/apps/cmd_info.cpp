// vfsd info MESH: size, closedness, manifoldness and quality of a mesh file or builtin: spec.
#include <iostream>
#include <memory>

#include "apps/command.h"
#include "mesh/io.h"
#include "mesh/validate.h"

namespace vfsd::app {

Command add_info_command(CLI::App& root) {
  auto path = std::make_shared<std::string>();
  CLI::App* app = root.add_subcommand("info", "Print size and quality of a mesh (file or builtin:NAME?...)");
  app->add_option("mesh", *path, "mesh file (.off .ply .obj .stl) or builtin:cylinder / builtin:box")->required();
  return {app, [path] {
            const Mesh mesh = load_mesh(*path);
            const MeshReport r = analyze_mesh(mesh);
            const Eigen::Vector3d lo = mesh.V.colwise().minCoeff(), hi = mesh.V.colwise().maxCoeff();
            std::cout.precision(6);
            std::cout << *path << "\n"
                      << "  vertices              " << r.vertices << "\n"
                      << "  faces                 " << r.faces << "\n"
                      << "  bbox                  (" << lo.x() << ", " << lo.y() << ", " << lo.z() << ") - (" << hi.x()
                      << ", " << hi.y() << ", " << hi.z() << "), diagonal " << (hi - lo).norm() << "\n"
                      << "  mean edge length      " << mean_edge_length(mesh.V, mesh.F) << "\n"
                      << "  components            " << r.components << "\n"
                      << "  closed                " << (r.closed() ? "yes" : "no") << " (" << r.boundary_edges
                      << " boundary edges)\n"
                      << "  manifold              " << (r.manifold() ? "yes" : "no") << " (" << r.non_manifold_edges
                      << " non-manifold edges, " << r.non_manifold_vertices << " non-manifold vertices)\n"
                      << "  degenerate faces      " << r.degenerate_faces << "\n"
                      << "  isolated vertices     " << r.isolated_vertices << "\n";
            if (r.closed())
              std::cout << "  signed volume         " << signed_volume(mesh.V, mesh.F)
                        << (signed_volume(mesh.V, mesh.F) < 0 ? "  (negative: inside-out)" : "") << "\n";
            return static_cast<int>(kOk);
          }};
}

}  // namespace vfsd::app
