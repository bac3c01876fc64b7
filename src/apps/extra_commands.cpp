#include "apps/extra_commands.h"

namespace vfsd::app {

// The subcommands beyond deform, regions and info; render is compiled in with its module (src/apps/CMakeLists.txt).
Command add_metrics_command(CLI::App& root);
Command add_compare_command(CLI::App& root);
Command add_experiment_command(CLI::App& root);
Command add_regress_command(CLI::App& root);
#ifdef VFSD_HAVE_RENDER
Command add_render_command(CLI::App& root);
#endif

void add_extra_commands(CLI::App& root, std::vector<Command>& commands) {
  commands.push_back(add_metrics_command(root));
  commands.push_back(add_compare_command(root));
  commands.push_back(add_experiment_command(root));
  commands.push_back(add_regress_command(root));
#ifdef VFSD_HAVE_RENDER
  commands.push_back(add_render_command(root));
#endif
  (void)root;
  (void)commands;
}

}  // namespace vfsd::app
