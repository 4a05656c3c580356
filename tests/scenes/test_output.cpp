// Output files: particle PLY round trip and a disk that fills up during a run (the atomic write
// itself is tested in tests/io).
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <filesystem>

#include "cli_util.h"
#include "scenes/output.h"

namespace fs = std::filesystem;
using namespace wcsph::testing;

TEST(ParticlePly, RoundTripIsExact) {
  const fs::path dir = fresh_dir("ply_roundtrip");
  wcsph::sim::Snapshot s;
  s.time = 0.125;
  for (int i = 0; i < 1000; ++i) {
    const float f = static_cast<float>(i);
    s.x.push_back(f * 0.001f);
    s.y.push_back(-f);
    s.z.push_back(0.0f);
    s.vx.push_back(f * 1e-7f);
    s.vy.push_back(1.0f / (f + 1.0f));
    s.vz.push_back(-0.0f);
    s.density.push_back(1000.0f + f * 1e-3f);
    s.pressure.push_back(f * 12.5f);
  }
  wcsph::scenes::write_particles_ply(dir / "p.ply", s);
  EXPECT_FALSE(fs::exists(dir / "p.ply.tmp"));
  // Header + 8 floats per particle, nothing else.
  const std::string bytes = read_text(dir / "p.ply");
  const auto header_end = bytes.find("end_header\n") + 11;
  EXPECT_EQ(bytes.size() - header_end, 1000u * 8u * 4u);
  EXPECT_NE(bytes.find("format binary_little_endian 1.0"), std::string::npos);
  const wcsph::sim::Snapshot r = wcsph::scenes::read_particles_ply(dir / "p.ply");
  EXPECT_EQ(r.time, 0.125);
  EXPECT_EQ(r.x, s.x);
  EXPECT_EQ(r.y, s.y);
  EXPECT_EQ(r.vy, s.vy);
  EXPECT_EQ(r.density, s.density);
  EXPECT_EQ(r.pressure, s.pressure);
}

TEST(ParticlePly, TruncatedFileIsAnError) {
  const fs::path dir = fresh_dir("ply_truncated");
  wcsph::sim::Snapshot s;
  for (int i = 0; i < 10; ++i)
    for (auto* v : {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.density, &s.pressure})
      v->push_back(1.0f);
  wcsph::scenes::write_particles_ply(dir / "p.ply", s);
  const std::string bytes = read_text(dir / "p.ply");
  write_text(dir / "cut.ply", bytes.substr(0, bytes.size() - 5));
  try {
    wcsph::scenes::read_particles_ply(dir / "cut.ply");
    FAIL() << "a truncated file must not load";
  } catch (const wcsph::scenes::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
}

// A disk that fills up mid-run (a 96 kB tmpfs): exit 1 with a message naming the file, and every
// file already written is complete. Needs root to mount; skipped (with the reason) otherwise.
TEST(FullDisk, RunStopsCleanlyAndKeepsCompleteFiles) {
  const fs::path dir = fresh_dir("full_disk");
  write_text(dir / "scene.json", R"({
    "name": "full", "dimension": 2, "particle_spacing": 0.005,
    "tank": {"min": [0, 0], "max": [0.4, 0.4]},
    "fluid_blocks": [{"min": [0, 0], "max": [0.1, 0.1]}],
    "time": {"end": 0.4, "fps": 50}, "render": {"renderer": "none"}, "output": {"movie": false}})");
  const fs::path out = dir / "small_disk";
  fs::create_directories(out);
  if (::geteuid() != 0 || ::mount("tmpfs", out.c_str(), "tmpfs", 0, "size=96k") != 0)
    GTEST_SKIP() << "mounting a small tmpfs needs root";
  // Unmounted however the test ends, so no mount outlives it.
  struct Unmount {
    fs::path dir;
    ~Unmount() { ::umount(dir.c_str()); }
  } unmount{out};
  // 400 fluid particles * 32 bytes = 12.8 kB per frame: 96 kB fill up after about 7 of 21 frames.
  const CommandResult r =
      run_wcsph({"run", (dir / "scene.json").string(), "--out", out.string(), "--quiet"});
  int complete = 0;
  bool temporary_left = false;
  ASSERT_TRUE(fs::is_directory(out / "particles")) << r.output;
  for (const auto& entry : fs::directory_iterator(out / "particles")) {
    if (entry.path().extension() != ".ply") {
      temporary_left = true;
      continue;
    }
    EXPECT_NO_THROW(wcsph::scenes::read_particles_ply(entry.path())) << entry.path();
    ++complete;
  }
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("write failed"), std::string::npos) << r.output;
  EXPECT_FALSE(temporary_left) << "a temporary file was left behind";
  EXPECT_GE(complete, 1);
  EXPECT_LT(complete, 21) << "the small disk should have stopped the run early";
}
