// libFuzzer target for the PNG reader (render/image.h read_png), the path `wcsph compare` takes
// for every baseline and candidate. Input: the file's bytes (seeds: tests/scenes/png_kinds.py).
// Expected outcomes: an image of consistent size, or a std::runtime_error naming the file (exit 2
// in the CLI). Findings: a crash, a sanitizer report, any other exception, an allocation beyond
// -rss_limit_mb, or an image whose buffer does not match its size.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>
#include <typeinfo>

#include "fuzz_util.h"
#include "render/image.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& path = wcsph::fuzz::write_input(
      "image.png", std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    const wcsph::render::Image8 image = wcsph::render::read_png(path.string());
    if (image.width <= 0 || image.height <= 0 ||
        image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3)
      wcsph::fuzz::finding("an image whose buffer does not match its size");
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).find(path.string()) == std::string::npos)
      wcsph::fuzz::finding(std::string("the message does not name the file: ") + e.what());
  } catch (const std::exception& e) {
    wcsph::fuzz::finding(std::string("uncaught exception: ") + typeid(e).name() + ": " + e.what());
  }
  return 0;
}
