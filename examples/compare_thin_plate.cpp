// Compares VFSD with the thin-plate baseline (Δ²d = 0 on the support, docs/baselines.md) on the same
// problem at four amounts of the motion: volume change and new self-intersections per method.
#include <cstdio>
#include <exception>
#include <iostream>

#include "methods/method_registry.h"
#include "sweep/deformation_report.h"
#include "two_polygons_problem.h"

int main() {
  try {
    auto problem = example::two_polygons_problem();
    std::printf("%-12s %7s %14s %18s\n", "method", "amount", "volume_change%", "new_intersections");
    for (const char* method : {"vfsd", "thin-plate"}) {
      auto deformer = vfsd::make_deformer(method, vfsd::MethodOptions{});
      deformer->prepare(problem);  // once per problem: factorisations, field set-up
      for (double amount : {0.25, 0.5, 0.75, 1.0}) {
        const vfsd::DeformResult result = deformer->deform(amount);
        const auto report =
            vfsd::measured_report(*problem, *deformer, amount, result, {"volume", "self_intersections"});
        const auto& m = report.at("metrics");
        std::printf("%-12s %7.2f %14.4f %18lld\n", method, amount, m.at("volume_change_pct").get<double>(),
                    m.at("self_intersections_new").get<long long>());
      }
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "compare_thin_plate: " << e.what() << "\n";
    return 1;
  }
}
