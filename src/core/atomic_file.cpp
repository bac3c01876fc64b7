#include "core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "core/errors.h"

namespace vfsd {

std::filesystem::path temporary_path_for(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  std::filesystem::path tmp = path;
  tmp += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  // Keep the final extension last so that extension-driven writers pick the right format.
  return tmp.parent_path() / (tmp.filename().string() + path.extension().string());
}

namespace {

/// fsync of a file or folder by name; false when it cannot be opened or synced.
bool fsync_path(const std::filesystem::path& p, int flags) {
  const int fd = ::open(p.empty() ? "." : p.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

}  // namespace

void commit_temporary(const std::filesystem::path& tmp, const std::filesystem::path& path) {
  std::error_code ec;
  // The content reaches the disk before the name does, so a crash leaves the old file or the new one.
  if (!fsync_path(tmp, O_RDONLY)) {
    const int err = errno;
    std::filesystem::remove(tmp, ec);
    VFSD_THROW(IoError, path.string(), ": cannot write (fsync failed: ", std::strerror(err), ")");
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    VFSD_THROW(IoError, path.string(), ": cannot write (rename failed: ", ec.message(), ")");
  }
  // The rename itself is durable once the folder is synced (best effort: some file systems refuse).
  fsync_path(path.has_parent_path() ? path.parent_path() : std::filesystem::path("."), O_RDONLY | O_DIRECTORY);
}

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& writer, bool binary) {
  const auto parent = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(parent))
    VFSD_THROW(IoError, path.string(), ": cannot write: folder '", parent.string(), "' does not exist");
  const auto tmp = temporary_path_for(path);
  try {
    {
      std::ofstream out(tmp, binary ? std::ios::out | std::ios::binary | std::ios::trunc
                                    : std::ios::out | std::ios::trunc);
      if (!out) VFSD_THROW(IoError, path.string(), ": cannot open for writing: ", std::strerror(errno));
      writer(out);
      out.flush();
      if (!out) VFSD_THROW(IoError, path.string(), ": write failed (disk full?)");
    }
    commit_temporary(tmp, path);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
}

void write_text_atomically(const std::filesystem::path& path, const std::string& text) {
  write_file_atomically(path, [&](std::ostream& os) { os << text; });
}

}  // namespace vfsd
