#include "apps/extra_commands.h"

namespace vfsd::app {

// Optional subcommands; each is compiled in when its module is (see src/apps/CMakeLists.txt).
#ifdef VFSD_HAVE_METRICS
Command add_metrics_command(CLI::App& root);
#endif
#ifdef VFSD_HAVE_BASELINES
Command add_compare_command(CLI::App& root);
#endif
#ifdef VFSD_HAVE_EXPERIMENTS
Command add_experiment_command(CLI::App& root);
#endif
#ifdef VFSD_HAVE_RENDER
Command add_render_command(CLI::App& root);
#endif

void add_extra_commands(CLI::App& root, std::vector<Command>& commands) {
#ifdef VFSD_HAVE_METRICS
  commands.push_back(add_metrics_command(root));
#endif
#ifdef VFSD_HAVE_BASELINES
  commands.push_back(add_compare_command(root));
#endif
#ifdef VFSD_HAVE_EXPERIMENTS
  commands.push_back(add_experiment_command(root));
#endif
#ifdef VFSD_HAVE_RENDER
  commands.push_back(add_render_command(root));
#endif
  (void)root;
  (void)commands;
}

}  // namespace vfsd::app
