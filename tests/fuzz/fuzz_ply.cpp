// libFuzzer target for the particle PLY reader (scenes/output.h read_particles_ply), the path
// `wcsph render` takes for every saved frame. Input: the file's bytes.
// Expected outcomes: a snapshot whose columns all have the header's count and hold finite
// values, or an IoError (exit 1 in the CLI). Findings: a crash, a sanitizer report, any other
// exception, an allocation beyond -rss_limit_mb, or a snapshot breaking those properties.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <typeinfo>

#include "fuzz_util.h"
#include "scenes/output.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  wcsph::fuzz::write_seed_if_asked([](const std::filesystem::path& out) {
    wcsph::sim::Snapshot s;
    s.time = 0.25;
    for (int i = 0; i < 3; ++i)
      for (auto* c : {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.density, &s.pressure})
        c->push_back(0.1f * static_cast<float>(i + 1));
    wcsph::scenes::write_particles_ply(out, s);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& path = wcsph::fuzz::write_input(
      "frame.ply", std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    const wcsph::sim::Snapshot s = wcsph::scenes::read_particles_ply(path);
    for (const auto* c : {&s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.density, &s.pressure}) {
      if (c->size() != s.size()) wcsph::fuzz::finding("columns of different lengths");
      for (float v : *c)
        if (!std::isfinite(v)) wcsph::fuzz::finding("a non-finite value was accepted");
    }
    if (s.size() * 32 > size) wcsph::fuzz::finding("more particles than the file holds");
  } catch (const wcsph::scenes::IoError&) {
    return 0;
  } catch (const std::exception& e) {
    wcsph::fuzz::finding(std::string("uncaught exception (not an IoError): ") + typeid(e).name() +
                         ": " + e.what());
  }
  return 0;
}
