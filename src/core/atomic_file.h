#pragma once
/// \file atomic_file.h
/// Atomic, durable file writes (the one implementation every module uses): content goes to a temporary
/// file beside the target, which is fsync'ed and renamed over the target only once it is complete, and
/// the folder is fsync'ed after the rename, so neither an interrupted run nor a crash of the machine
/// leaves a truncated result.

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>

namespace vfsd {

/// Writes `path` atomically: `writer` fills a stream on a temporary file in the same folder, which is
/// flushed, closed, fsync'ed and renamed onto `path`. On any failure (writer throws, disk full) the temporary
/// file is removed, `path` keeps its old content, and IoError (or the writer's exception) propagates.
/// \param binary open the stream in binary mode.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& writer, bool binary = false);

/// Convenience: writes a whole string atomically.
void write_text_atomically(const std::filesystem::path& path, const std::string& text);

/// A temporary path beside `path` (same folder, unique name) for tools that can only write to a
/// file name; pair it with commit_temporary().
std::filesystem::path temporary_path_for(const std::filesystem::path& path);

/// fsyncs `tmp`, renames it onto `path` (atomic on POSIX) and fsyncs the folder; removes `tmp` and
/// throws IoError on failure.
void commit_temporary(const std::filesystem::path& tmp, const std::filesystem::path& path);

}  // namespace vfsd
