// Untrusted input files (scenes, particle files, checkpoints, run.json): only a regular file is
// read, and its size is known before anything is allocated, so a FIFO, a device such as /dev/zero
// or a folder gives a clear refusal instead of a hang or an unbounded read.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace wcsph::scenes {

// Why `path` cannot be read as an input file of at most `max_bytes` (missing, not a regular
// file, too large), or nothing; `what` names the file in the message ("scene file");
// `size` receives its length in bytes.
std::optional<std::string> input_file_problem(const std::filesystem::path& path,
                                              const std::string& what, std::uintmax_t max_bytes,
                                              std::uintmax_t& size);

// The whole file, at most `size` bytes as input_file_problem measured it; nothing when it cannot
// be read.
std::optional<std::string> read_input_file(const std::filesystem::path& path, std::uintmax_t size);

}  // namespace wcsph::scenes
