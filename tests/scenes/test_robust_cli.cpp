// Hard cases and bad input through the wcsph executable, as a user meets them: a forced time step
// far above the stability limit, numbers that overflow a double, and an interrupted run resumed to
// the same bytes as an uninterrupted one. Tiny 2D scenes, --threads 1, renderer "none", no movie.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>
#include <thread>

#include "cli_util.h"
#include "scenes/output.h"
#include "scenes/scene.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace wcsph::testing;

namespace {

json tiny_scene(const std::string& name) {
  json doc = json::parse(R"({
    "dimension": 2,
    "particle_spacing": 0.02,
    "tank": {"min": [0, 0], "max": [0.4, 0.4]},
    "fluid_blocks": [{"min": [0, 0], "max": [0.1, 0.2]}],
    "time": {"end": 0.1, "fps": 50},
    "render": {"renderer": "none"},
    "output": {"movie": false}
  })");
  doc["name"] = name;
  return doc;
}

// Every particle file under `dir`, by name.
std::set<std::string> particle_files(const fs::path& dir) {
  std::set<std::string> names;
  if (!fs::is_directory(dir / "particles")) return names;
  for (const auto& e : fs::directory_iterator(dir / "particles"))
    names.insert(e.path().filename().string());
  return names;
}

// Number of regular files anywhere under `dir`.
int regular_files(const fs::path& dir) {
  int n = 0;
  if (!fs::exists(dir)) return 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) n += e.is_regular_file();
  return n;
}

// Reads every particle file and returns the number of non-finite values in them.
long non_finite_values(const fs::path& dir) {
  long bad = 0;
  for (const auto& name : particle_files(dir)) {
    const wcsph::sim::Snapshot s = wcsph::scenes::read_particles_ply(dir / "particles" / name);
    for (const auto* f : {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.density, &s.pressure})
      for (float v : *f) bad += !std::isfinite(v);
  }
  return bad;
}

}  // namespace

// solver.fixed_dt = 10x the CFL limit 0.4 h / c: detected at once, the message names the limit,
// and no particle file ever holds a NaN. Refusing it before the run (exit 2, bad input, nothing
// written) and stopping the run (exit 1) are both acceptable answers.
TEST(RobustCli, FixedDtTenTimesTheStabilityLimit) {
  const fs::path dir = fresh_dir("robust_fixed_dt");
  json doc = tiny_scene("fixed_dt");
  // The limit as the solver computes it at rest: cfl h / c, c = sound_factor sqrt(2 g H).
  const auto scene = wcsph::scenes::parse_scene(doc, "x.json", "x");
  const auto sim = wcsph::sim::Simulation::create(scene.sim);
  const double limit = scene.sim.cfl * sim->smoothing_length() / sim->speed_of_sound();
  doc["solver"] = {{"fixed_dt", 10.0 * limit}};
  write_text(dir / "scene.json", doc.dump());
  const fs::path out = dir / "out";

  const CommandResult r = run_wcsph(
      {"run", (dir / "scene.json").string(), "--out", out.string(), "--threads", "1", "--quiet"});
  EXPECT_TRUE(r.exit_code == 1 || r.exit_code == 2) << "exit " << r.exit_code << ": " << r.output;
  EXPECT_NE(r.output.find("stability limit"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("fixed_dt"), std::string::npos) << r.output;
  EXPECT_EQ(non_finite_values(out), 0) << "a particle file holds NaN or infinity";
  if (r.exit_code == 2) {
    EXPECT_EQ(regular_files(out), 0) << "refused as bad input, yet files were written";
    EXPECT_FALSE(fs::exists(out)) << "refused as bad input, yet the output folder was made";
  } else {
    // Stopped at once: at most the initial frame and the one being advanced.
    EXPECT_LE(particle_files(out).size(), 1u) << "the run went on past the first step";
  }
}

// JSON has no NaN or Infinity, but 1e400 overflows a double: bad input (exit 2) naming the key,
// with nothing written, whether it comes from the scene file or from --set.
// 1e400 is valid JSON but no double: nlohmann throws out_of_range (406), which the loader turns
// into a message at the key path.
TEST(RobustCli, OverflowingNumberInTheSceneFileNamesTheKey) {
  const fs::path dir = fresh_dir("robust_overflow_file");
  std::string text = tiny_scene("overflow").dump();
  const std::string key = "\"particle_spacing\":0.02";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), "\"particle_spacing\":1e400");
  write_text(dir / "scene.json", text);
  const fs::path out = dir / "out";
  const CommandResult r = run_wcsph(
      {"run", (dir / "scene.json").string(), "--out", out.string(), "--threads", "1", "--quiet"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("particle_spacing"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("scene.json"), std::string::npos) << "the message names the file";
  EXPECT_FALSE(fs::exists(out)) << "bad input must write nothing";
}

TEST(RobustCli, OverflowingNumberInAnOverrideNamesTheKey) {
  const fs::path dir = fresh_dir("robust_overflow_set");
  write_text(dir / "scene.json", tiny_scene("overflow").dump());
  for (const std::string value : {"1e400", "-1e400", "[0, -1e400]"}) {
    const std::string key = value[0] == '[' ? "fluid.gravity" : "solver.fixed_dt";
    SCOPED_TRACE(key + "=" + value);
    const fs::path out = dir / "out";
    const CommandResult r = run_wcsph({"run", (dir / "scene.json").string(), "--out", out.string(),
                                       "--threads", "1", "--quiet", "--set", key + "=" + value});
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(key), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << "bad input must write nothing";
  }
}

// SIGTERM once the first stepped frame is on disk: exit 130 with a checkpoint; --resume then
// finishes, and every particle file and frame equals the uninterrupted run's byte for byte.
TEST(RobustCli, InterruptedRunResumesToTheSameBytes) {
  const fs::path dir = fresh_dir("robust_resume");
  json doc = tiny_scene("resume");
  doc["particle_spacing"] = 0.005;  // 800 particles, long enough a run to interrupt
  doc["time"] = {{"end", 0.6}, {"fps", 50}};
  // Frames too (a resume must give identical PNG and PLY files): the splat renderer, small.
  doc["render"] = {{"renderer", "splat"}, {"width", 64}, {"height", 48}, {"samples", 1}};
  write_text(dir / "scene.json", doc.dump());
  const std::string scene = (dir / "scene.json").string();
  const fs::path ref = dir / "reference", out = dir / "interrupted";

  const CommandResult whole =
      run_wcsph({"run", scene, "--out", ref.string(), "--threads", "1", "--quiet"});
  ASSERT_EQ(whole.exit_code, 0) << whole.output;

  // The interrupted run: started directly, so that the test can signal it.
  const fs::path log = dir / "interrupted.log";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    const std::string out_s = out.string();
    ::execl(WCSPH_BINARY, WCSPH_BINARY, "run", scene.c_str(), "--out", out_s.c_str(), "--threads",
            "1", "--quiet", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(out / "particles" / wcsph::scenes::frame_name(1, "ply")) &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const std::string interrupted_log = read_text(log);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal: " << interrupted_log;
  ASSERT_EQ(WEXITSTATUS(status), 130) << interrupted_log;
  EXPECT_TRUE(fs::exists(out / "checkpoint.bin")) << interrupted_log;
  const auto before = particle_files(out);
  EXPECT_LT(before.size(), particle_files(ref).size()) << "the run was not interrupted early";

  const CommandResult resumed =
      run_wcsph({"run", scene, "--out", out.string(), "--threads", "1", "--quiet", "--resume"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;

  const auto names = particle_files(ref);
  ASSERT_EQ(names.size(), 31u);
  EXPECT_EQ(particle_files(out), names);
  int differ = 0;
  for (const auto& name : names)
    if (read_text(out / "particles" / name) != read_text(ref / "particles" / name)) {
      if (differ++ == 0) ADD_FAILURE() << name << " differs from the uninterrupted run";
    }
  EXPECT_EQ(differ, 0) << differ << " of " << names.size() << " particle files differ";
  int frames_differ = 0;
  for (int f = 0; f < 31; ++f) {
    const std::string png = wcsph::scenes::frame_name(f, "png");
    ASSERT_TRUE(fs::exists(ref / "frames" / png)) << png;
    if (read_text(out / "frames" / png) != read_text(ref / "frames" / png)) {
      if (frames_differ++ == 0) ADD_FAILURE() << png << " differs from the uninterrupted run";
    }
  }
  EXPECT_EQ(frames_differ, 0) << frames_differ << " of 31 frames differ";
}

// The guard on every step. The 2D Martin & Moyce column (a/dx = 40) with a speed of sound of
// 0.05 m/s instead of 10.6 m/s: the flow reaches 0.8 m/s, Mach 15 where the weakly compressible
// model assumes Mach 0.1, and the continuity density of a particle falls through zero within the
// first tenth of a second (summation density would keep the column bounded and run on). The
// run must stop with exit 1 naming the step, the time and the particle, and every frame and
// checkpoint written before stays complete and finite.
TEST(RobustCli, GuardStopsAnUnstableRunAndKeepsTheLastGoodFrame) {
  const fs::path dir = fresh_dir("robust_guard");
  const fs::path out = dir / "out";
  const CommandResult r = run_wcsph(
      {"run", (fs::path(WCSPH_SOURCE_DIR) / "scenes" / "dam_break_2d.json").string(), "--out",
       out.string(), "--threads", "2", "--quiet", "--set", "solver.density=continuity", "--set",
       "solver.speed_of_sound=0.05", "--set", "render.renderer=none", "--set",
       "output.checkpoint_every=1", "--set", "time.end=0.1"});
  ASSERT_EQ(r.exit_code, 1) << r.output;
  for (const char* word : {"at step", ", t = ", "particle"})
    EXPECT_NE(r.output.find(word), std::string::npos)
        << "message lacks '" << word << "': " << r.output;
  const auto files = particle_files(out);
  ASSERT_GE(files.size(), 2u);
  EXPECT_LT(files.size(), 11u) << "the run should have stopped before its end";
  EXPECT_EQ(non_finite_values(out), 0) << "a particle file holds NaN or infinity";
  for (const auto& name : files)
    EXPECT_NO_THROW(wcsph::scenes::read_particles_ply(out / "particles" / name)) << name;
  EXPECT_TRUE(fs::exists(out / "checkpoint.bin"));
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_NE(e.path().extension(), ".tmp") << "temporary file left: " << e.path();
}
