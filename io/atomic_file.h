// Files written whole or not at all: the bytes go to "<path>.tmp" in the same folder, which is
// renamed onto the path only once every byte has reached the disk, so a killed run or a full
// disk never leaves a truncated file and never damages the previous version.
#pragma once

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <stdexcept>

namespace wcsph::io {

// A file that could not be read or written; the message names the path.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where the bytes of `path` are written before the rename: "<path>.tmp".
std::filesystem::path temporary_path(const std::filesystem::path& path);

// Writes through `fill` into temporary_path(path), checks that every byte was written, then
// renames it onto `path`. A failed write, or an exception thrown by `fill`, removes the
// temporary file; the failure is thrown as IoError (fill's own exception is rethrown).
void write_atomic(const std::filesystem::path& path,
                  const std::function<void(std::ostream&)>& fill);

// For a file another program wrote to temporary_path(path) (ffmpeg's movie): renames it onto
// `path`, or removes it and throws IoError naming the path.
void commit_temporary(const std::filesystem::path& path);

// Removes temporary_path(path), if any, ignoring errors (the failure being reported is another).
void discard_temporary(const std::filesystem::path& path);

}  // namespace wcsph::io
