// libFuzzer target for the checkpoint reader (scenes/checkpoint.h read_checkpoint and the
// solver's load_state), the path `wcsph run --resume` takes. Input: checkpoint.bin's bytes for a
// fixed tiny 2D scene (seed: a real checkpoint of it, written with WCSPH_FUZZ_SEED_OUT).
// Expected outcomes: IoError (damaged, exit 1), SceneError (another scene, exit 2), or a loaded
// state that then advances one frame or stops with a SimulationError. Findings: a crash, a
// sanitizer report, any other exception, a hang or an allocation beyond -rss_limit_mb.
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string_view>
#include <typeinfo>

#include "fuzz_util.h"
#include "scenes/checkpoint.h"

namespace {

using namespace wcsph;

const scenes::Scene& tiny_scene() {
  static const scenes::Scene scene = scenes::parse_scene(nlohmann::json::parse(R"({
    "name": "fuzz_checkpoint", "dimension": 2, "particle_spacing": 0.04,
    "tank": {"min": [0, 0], "max": [0.4, 0.4]},
    "fluid_blocks": [{"min": [0, 0], "max": [0.12, 0.2]}],
    "time": {"end": 0.1, "fps": 50}, "render": {"renderer": "none"}})"),
                                                         "fuzz.json", "fuzz");
  return scene;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::write_seed_if_asked([](const std::filesystem::path& out) {
    const auto sim = sim::Simulation::create(tiny_scene().sim);
    std::vector<scenes::StatsRow> rows(2);
    rows[0].sim = sim->current_stats();
    rows[1].frame = 1;
    sim->advance_to(tiny_scene().frame_time(1), rows[1].sim);
    rows[1].time = sim->time();
    std::ofstream(out, std::ios::binary)
        << scenes::checkpoint_bytes(scenes::scene_identity(tiny_scene()), 2, rows, *sim);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& path = fuzz::write_input("checkpoint.bin",
                                       std::string_view(reinterpret_cast<const char*>(data), size));
  const scenes::Scene& scene = tiny_scene();
  const auto simulation = sim::Simulation::create(scene.sim);
  std::vector<scenes::StatsRow> rows;
  try {
    const int next = scenes::read_checkpoint(path, scene, *simulation, rows);
    sim::FrameStats stats;
    simulation->advance_to(scene.frame_time(next), stats);
  } catch (const scenes::IoError&) {
  } catch (const scenes::SceneError&) {
  } catch (const sim::SimulationError&) {
  } catch (const std::exception& e) {
    fuzz::finding(std::string("uncaught exception: ") + typeid(e).name() + ": " + e.what());
  }
  return 0;
}
