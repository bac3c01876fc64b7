#pragma once
/// \file command.h
/// The shape of one `vfsd` subcommand and the exit-code policy of docs/design.md: 0 success, 1 a failure
/// of the work, 2 bad usage or bad input; one line on stderr naming the file, key or value at fault.

#include <CLI/CLI.hpp>
#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace vfsd::app {

enum ExitCode : int { kOk = 0, kWorkFailed = 1, kBadInput = 2 };

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;  ///< returns the exit code; exceptions are mapped by run_guarded
};

/// Runs `body`, mapping InvalidInput/IoError (on input) and CLI errors to 2, everything else to 1,
/// printing "vfsd <command>: <message>" on stderr.
int run_guarded(const std::string& command, const std::function<int()>& body);

/// `--ply-quantities` (deform, metrics, regions): \throw InvalidInput naming `option` unless `path` is
/// empty or ends in .ply (any case).
void require_ply_extension(const std::string& path, const std::string& option);
/// `--export-vdb` (deform, metrics): \throw InvalidInput naming `option` unless `path` is empty or ends in
/// .vdb (any case) and this build has OpenVDB.
void require_vdb_export(const std::string& path, const std::string& option);
/// A file named by an option: (option, path); an empty path is no file.
using NamedPath = std::pair<std::string, std::string>;
/// \throw InvalidInput unless every output names another file than every input and every other output
/// (compared as absolute, normalised paths, through symbolic links where they exist): writing the deformed
/// mesh over the rest mesh, or the report over the mesh, would lose a file and exit 0. "builtin:..." inputs
/// are no files.
void require_distinct_paths(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs);
/// `->check(non_negative())` for an option that must be >= 0 (threads, steps, a voxel size): "must be
/// >= 0, got -1". CLI11's NonNegativeNumber names its range up to DBL_MAX in full (some 300 digits).
CLI::Validator non_negative();
/// The summary line after writing a quantities PLY: its path and the quantities left out, with why.
void print_ply_quantities_line(std::ostream& os, const std::string& path, const std::vector<std::string>& left_out);

Command add_deform_command(CLI::App& root);
Command add_regions_command(CLI::App& root);
Command add_info_command(CLI::App& root);

}  // namespace vfsd::app
