// libFuzzer target for the scene loader, the path `wcsph run SCENE --set ...` takes:
// bytes -> scene file -> read_scene_document -> apply_override... -> parse_scene.
// Input: the scene file's text, optionally followed by NUL-separated "--set" assignments
// (key.path=value); NUL never occurs in JSON text, so the split is unambiguous.
// Expected outcomes: a Scene or a SceneError (which the CLI reports with exit 2).
// Findings: a crash, a sanitizer report, any other exception, a hang, or a loaded scene that does
// not load back from its own to_json (the contract of scenes/scene.h).
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

#include "fuzz_util.h"
#include "scenes/scene.h"

namespace {

using nlohmann::json;
using wcsph::fuzz::finding;
using wcsph::scenes::SceneError;

constexpr std::size_t kMaxOverrides = 4;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (parts.size() <= kMaxOverrides) {
    const std::size_t nul = input.find('\0', start);
    parts.push_back(input.substr(start, nul == std::string_view::npos ? nul : nul - start));
    if (nul == std::string_view::npos) break;
    start = nul + 1;
  }

  const auto& scene_path = wcsph::fuzz::write_input("scene.json", parts[0]);

  try {
    json document = wcsph::scenes::read_scene_document(scene_path);
    for (std::size_t i = 1; i < parts.size(); ++i)
      wcsph::scenes::apply_override(document, std::string(parts[i]));
    const wcsph::scenes::Scene scene = wcsph::scenes::parse_scene(document, "fuzz.json", "fuzz");
    // A loaded scene must load back from its filled-in form (what run.json holds), as text too.
    const json filled = wcsph::scenes::to_json(scene);
    const std::string text = filled.dump();
    wcsph::scenes::Scene again;
    try {
      again = wcsph::scenes::parse_scene(json::parse(text), "run.json", "run");
    } catch (const SceneError& e) {
      finding(std::string("to_json(scene) does not load back: ") + e.what() + "\n" + text);
    }
    if (wcsph::scenes::to_json(again).dump() != text)
      finding("to_json(parse_scene(to_json(scene))) differs from to_json(scene):\n" + text + "\n" +
              wcsph::scenes::to_json(again).dump());
  } catch (const SceneError&) {
    return 0;  // bad input, reported with a message: the expected outcome
  } catch (const std::exception& e) {
    finding(std::string("uncaught exception (not a SceneError): ") + typeid(e).name() + ": " +
            e.what());
  }
  return 0;
}
