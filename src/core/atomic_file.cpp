#include "core/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>
#include <unistd.h>

#include "core/errors.h"

namespace vfsd {

std::filesystem::path temporary_path_for(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  std::filesystem::path tmp = path;
  tmp += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  // Keep the final extension last so that extension-driven writers pick the right format.
  return tmp.parent_path() / (tmp.filename().string() + path.extension().string());
}

void commit_temporary(const std::filesystem::path& tmp, const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    VFSD_THROW(IoError, path.string(), ": cannot write (rename failed: ", ec.message(), ")");
  }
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
