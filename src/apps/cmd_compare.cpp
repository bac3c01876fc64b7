#include "apps/command.h"
namespace vfsd::app {
Command add_compare_command(CLI::App& root) { return {root.add_subcommand("compare", "stub"), [] { return 0; }}; }
}
