#include "scenes/input_file.h"

#include <fstream>

namespace wcsph::scenes {

namespace fs = std::filesystem;

std::optional<std::string> input_file_problem(const fs::path& path, const std::string& what,
                                              std::uintmax_t max_bytes, std::uintmax_t& size) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) return "cannot open the " + what + " (missing or unreadable)";
  if (fs::is_directory(status)) return "the " + what + " is a folder, not a file";
  if (!fs::is_regular_file(status))
    return "the " + what + " is not a regular file (a FIFO, socket or device is never read)";
  size = fs::file_size(path, ec);
  if (ec) return "cannot read the size of the " + what + ": " + ec.message();
  if (size > max_bytes)
    return "the " + what + " is " + std::to_string(size) + " bytes, more than the " +
           std::to_string(max_bytes) + " it may hold";
  return std::nullopt;
}

std::optional<std::string> read_input_file(const fs::path& path, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  text.resize(static_cast<std::size_t>(in.gcount()));  // a file that shrank meanwhile
  return text;
}

}  // namespace wcsph::scenes
