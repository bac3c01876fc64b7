// vfsd regions SCENARIO -o LABELS.(csv|ply) [--ply-quantities Q.ply]: the per-vertex classification of a
// scenario.
#include <array>
#include <iostream>
#include <memory>

#include "apps/command.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "deform/region_palette.h"
#include "mesh/io.h"
#include "metrics/mesh_quantities.h"
#include "scenario/problem_builder.h"

namespace vfsd::app {

namespace {
struct RegionsOptions {
  std::string scenario;
  std::string output;
  std::string ply_quantities;
};

}  // namespace

Command add_regions_command(CLI::App& root) {
  auto opt = std::make_shared<RegionsOptions>();
  CLI::App* app = root.add_subcommand("regions", "Classify a scenario's vertices into handle, bands, support, fixed");
  app->add_option("scenario", opt->scenario, "scenario JSON file")->required();
  app->add_option("--output,-o", opt->output, "labels as CSV (vertex,label) or coloured PLY")->required();
  app->add_option("--ply-quantities", opt->ply_quantities,
                  "rest mesh as binary PLY with the integer per-vertex property `region` (docs/design.md, PLY quantities)");
  return {app, [opt] {
            require_ply_extension(opt->ply_quantities, "--ply-quantities");
            const std::filesystem::path out(opt->output);
            std::string ext = out.extension().string();
            for (auto& c : ext) c = static_cast<char>(std::tolower(c));
            VFSD_CHECK(ext == ".csv" || ext == ".ply", "--output '", opt->output, "': use .csv or .ply");
            const auto problem = build_problem(load_scenario(opt->scenario));
            const auto& labels = problem->regions.labels;
            if (ext == ".csv") {
              write_file_atomically(out, [&](std::ostream& os) {
                os << "vertex,label\n";
                for (size_t v = 0; v < labels.size(); ++v) os << v << ',' << region_name(labels[v]) << '\n';
              });
            } else {
              std::vector<std::array<unsigned char, 3>> colors(labels.size());
              for (size_t v = 0; v < labels.size(); ++v) colors[v] = region_rgb8(labels[v]);
              write_colored_ply(out, problem->rest, colors);
            }
            if (!opt->ply_quantities.empty()) {
              QuantityInput qi;
              qi.rest = &problem->rest;
              qi.problem = problem.get();
              write_quantities_ply(opt->ply_quantities, qi);  // no deformation: the region label only
            }
            const auto& R = problem->regions;
            std::cout << "handle " << R.count(Region::Handle) << ", inner_band " << R.count(Region::InnerBand)
                      << ", support " << R.count(Region::Support) << ", outer_band " << R.count(Region::OuterBand)
                      << ", fixed " << R.count(Region::Fixed) << " (knob vertex " << R.knob_vertex << ")\n";
            return static_cast<int>(kOk);
          }};
}

}  // namespace vfsd::app
