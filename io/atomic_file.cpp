#include "io/atomic_file.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

namespace wcsph::io {

namespace fs = std::filesystem;

fs::path temporary_path(const fs::path& path) {
  return path.string() + ".tmp";
}

void discard_temporary(const fs::path& path) {
  std::error_code ec;
  fs::remove(temporary_path(path), ec);
}

void write_atomic(const fs::path& path, const std::function<void(std::ostream&)>& fill) {
  const fs::path tmp = temporary_path(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(tmp.string() + ": cannot open for writing: " + std::strerror(errno));
    try {
      fill(out);
    } catch (...) {
      out.close();
      discard_temporary(path);
      throw;
    }
    out.flush();
    if (!out) {
      const std::string err = std::strerror(errno);
      out.close();
      discard_temporary(path);
      throw IoError(path.string() + ": write failed (" + err + "); the previous file is kept");
    }
    out.close();
    if (out.fail()) {
      discard_temporary(path);
      throw IoError(path.string() + ": write failed on close; the previous file is kept");
    }
  }
  commit_temporary(path);
}

void commit_temporary(const fs::path& path) {
  std::error_code ec;
  fs::rename(temporary_path(path), path, ec);
  if (ec) {
    discard_temporary(path);
    throw IoError(path.string() + ": cannot rename into place: " + ec.message());
  }
}

}  // namespace wcsph::io
