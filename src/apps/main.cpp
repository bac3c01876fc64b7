// vfsd: the command-line tool of the testbed (docs/design.md "Command-line tool").
#include <cstdio>
#include <iostream>
#include <vector>

#include "apps/command.h"
#include "apps/extra_commands.h"
#include "core/process_environment.h"

int main(int argc, char** argv) {
  vfsd::start_with_process_environment(argv);  // before any output
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // keep output when piped and interrupted
  CLI::App root{"vfsd: volume-preserving shape deformation with implicit boundaries (testbed)"};
  root.require_subcommand(1);
  root.set_version_flag("--version", "vfsd 0.1.0");
  std::vector<vfsd::app::Command> commands = {
      vfsd::app::add_deform_command(root),
      vfsd::app::add_regions_command(root),
      vfsd::app::add_info_command(root),
  };
  vfsd::app::add_extra_commands(root, commands);
  try {
    root.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return root.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return root.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return root.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string where = "vfsd";
    for (auto* sub : root.get_subcommands()) where += " " + sub->get_name();
    std::cerr << where << ": " << e.what() << " (see " << where << " --help)\n";
    return vfsd::app::kBadInput;
  }
  for (auto& c : commands)
    if (c.app->parsed()) return vfsd::app::run_guarded(c.app->get_name(), c.run);
  return vfsd::app::kBadInput;
}
