#pragma once
/// \file extra_commands.h
/// Subcommands contributed by optional modules (metrics, compare, experiment, render). Each module's
/// command registers itself here, so main.cpp stays a fixed list.

#include <vector>

#include "apps/command.h"

namespace vfsd::app {

/// Adds every optional subcommand that was built in.
void add_extra_commands(CLI::App& root, std::vector<Command>& commands);

}  // namespace vfsd::app
