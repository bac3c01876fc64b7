// Deforms a cylinder with two polygons given in code by VFSD and prints the report's volume change.
// Usage: deform_two_polygons [OUT.off|ply|obj|stl]   (writes the deformed mesh when given)
#include <exception>
#include <iostream>

#include "methods/method_registry.h"
#include "mesh/io.h"
#include "sweep/deformation_report.h"
#include "two_polygons_problem.h"

int main(int argc, char** argv) {
  try {
    auto problem = example::two_polygons_problem();
    auto deformer = vfsd::make_deformer("vfsd", vfsd::MethodOptions{});
    deformer->prepare(problem);
    const vfsd::DeformResult result = deformer->deform(1.0);
    const std::string failure = vfsd::result_failure(result, deformer->method());
    if (!failure.empty()) {
      std::cerr << "deform_two_polygons: " << failure << "\n";
      return 1;
    }
    const auto report = vfsd::measured_report(*problem, *deformer, 1.0, result, {"volume", "distortion"});
    std::cout << vfsd::summarize_report(report);
    if (argc > 1) vfsd::write_mesh(argv[1], vfsd::Mesh{result.positions, problem->rest.F});
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "deform_two_polygons: " << e.what() << "\n";
    return 1;
  }
}
