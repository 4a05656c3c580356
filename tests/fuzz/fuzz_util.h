// Shared by the libFuzzer targets: each input goes through a real file, as the readers see it.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace wcsph::fuzz {

// One input file per fuzzing process, in $WCSPH_FUZZ_TMP (.ci/fuzz.sh: a folder in /dev/shm),
// else the temporary folder; removed at exit. `name` tells the targets' files apart.
inline const std::filesystem::path& input_path(const std::string& name) {
  static const std::filesystem::path path = [&] {
    const char* env = std::getenv("WCSPH_FUZZ_TMP");
    const std::filesystem::path dir =
        env && *env ? std::filesystem::path(env) : std::filesystem::temp_directory_path();
    std::filesystem::create_directories(dir);
    return dir / (std::to_string(::getpid()) + "_" + name);
  }();
  static const bool cleanup = [] {
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove(path, ec);
    });
    return true;
  }();
  (void)cleanup;
  return path;
}

[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::abort();
}

// Writes `bytes` to the target's input file and returns its path.
inline const std::filesystem::path& write_input(const std::string& name, std::string_view bytes) {
  const std::filesystem::path& path = input_path(name);
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!file) finding("cannot write " + path.string());
  return path;
}

// With $WCSPH_FUZZ_SEED_OUT set, a target writes a valid input there and exits (.ci/fuzz.sh
// makes its seeds so, from the writers of the same build, so they always match the format).
template <class Write>
void write_seed_if_asked(Write&& write) {
  const char* out = std::getenv("WCSPH_FUZZ_SEED_OUT");
  if (!out || !*out) return;
  write(std::filesystem::path(out));
  std::exit(0);
}

}  // namespace wcsph::fuzz
