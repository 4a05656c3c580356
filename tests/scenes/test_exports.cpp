// The exports reach other tools: the .vtp/.pvd files read back by VTK's own readers
// (python3-vtk9) hold the particle count, velocity, density and pressure the PLY of the same frame
// holds and the frame times; output.up_axis z turns every file by (x, y, z) -> (x, -z, y) and the
// render stage turns it back; the movie is fast-start with BT.709 tags (ffprobe).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli_util.h"
#include "scenes/output.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace wcsph::testing;

namespace {

constexpr int kFrames = 3;     // frames 0, 1, 2
constexpr double kFps = 10.0;  // frame f at f / 10 s

// The shipped dam break, coarse and short; the caller adds --set overrides.
std::vector<std::string> small_scene(const std::string& command, const fs::path& out,
                                     std::vector<std::string> extra) {
  std::vector<std::string> args = {
      command,
      (fs::path(WCSPH_SOURCE_DIR) / "scenes" / "dam_break_3d.json").string(),
      "--out",
      out.string(),
      "--quiet",
      "--set",
      "particle_spacing=0.045",
      "--set",
      "time.end=0.2",
      "--set",
      "time.fps=10",
      "--set",
      "surface.method=isotropic",
      "--set",
      "render.width=96",
      "--set",
      "render.height=54",
      "--set",
      "render.samples=1"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

// Runs `command` and returns its standard output (standard error goes to the test's log).
std::string capture(const std::string& command, int& status) {
  std::string out;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return out;
  char buf[65536];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof(buf), pipe)) > 0) out.append(buf, n);
  const int s = ::pclose(pipe);
  status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  return out;
}

// What VTK reads from a .pvd and its .vtp files (and from mesh PLYs): tests/scenes/vtk_read.py.
json vtk_read(const fs::path& pvd, const std::vector<fs::path>& plys = {}) {
  std::string cmd = "/usr/bin/python3";
  std::vector<std::string> args = {
      (fs::path(WCSPH_SOURCE_DIR) / "tests" / "scenes" / "vtk_read.py").string(), pvd.string()};
  for (const auto& p : plys) args.push_back(p.string());
  for (const auto& a : args) cmd.append(" ").append(shell_quote(a));
  int status = -1;
  const std::string text = capture(cmd, status);
  EXPECT_EQ(status, 0) << "VTK could not read " << pvd
                       << " (python3-vtk9 missing? .ci/setup.sh installs it)";
  if (status != 0) return json::object();
  return json::parse(text);
}

std::string frame(int f, const std::string& ext) {
  char name[32];
  std::snprintf(name, sizeof(name), "frame_%04d.%s", f, ext.c_str());
  return name;
}

// The frame time a PLY header carries ("comment time <s>").
double ply_time(const fs::path& path) {
  const std::string text = read_text(path);
  const auto at = text.find("comment time ");
  EXPECT_NE(at, std::string::npos) << path;
  EXPECT_LT(at, text.find("end_header")) << path;
  return at == std::string::npos ? -1.0 : std::stod(text.substr(at + 13));
}

// The raw float rows of a wcsph PLY (the header skipped), as the file has them.
std::vector<float> raw_rows(const fs::path& path) {
  const std::string text = read_text(path);
  const std::string end = "end_header\n";
  const auto at = text.find(end);
  if (at == std::string::npos) return {};
  std::vector<float> v((text.size() - at - end.size()) / sizeof(float));
  std::memcpy(v.data(), text.data() + at + end.size(), v.size() * sizeof(float));
  return v;
}

std::vector<float> floats(const json& values) {
  return values.get<std::vector<float>>();
}

}  // namespace

TEST(Exports, VtpAndPvdReadBackByVtkHoldWhatThePlyHolds) {
  const fs::path out = fresh_dir("exports_vtp");
  const CommandResult r =
      run_wcsph(small_scene("run", out,
                            {"--set", "render.renderer=none", "--set", "output.movie=false",
                             "--set", "output.meshes=true", "--set", "output.particle_format=both",
                             "--set", "output.mesh_format=both"}));
  ASSERT_EQ(r.exit_code, 0) << r.output;

  const json particles = vtk_read(out / "particles.pvd");
  ASSERT_EQ(particles["collection"].size(), static_cast<size_t>(kFrames));
  for (int f = 0; f < kFrames; ++f) {
    SCOPED_TRACE(frame(f, "vtp"));
    const json& entry = particles["collection"][f];
    const auto ply = wcsph::scenes::read_particles_ply(out / "particles" / frame(f, "ply"));
    const size_t n = ply.size();
    ASSERT_GT(n, 0u);
    EXPECT_EQ(entry["file"], "particles/" + frame(f, "vtp"));
    EXPECT_EQ(entry["time"].get<double>(), f / kFps) << "the pvd time is the frame time";
    EXPECT_EQ(entry["time"].get<double>(), ply.time) << "the pvd time is the PLY's time";
    const json& d = entry["data"];
    const std::vector<float> points = floats(d["points"]);
    ASSERT_EQ(points.size(), 3 * n) << "the particle count";
    EXPECT_EQ(d["verts"]["count"].get<size_t>(), n) << "a vertex cell per particle";
    EXPECT_EQ(d["verts"]["connectivity"][n - 1].get<size_t>(), n - 1);
    const json& a = d["arrays"];
    ASSERT_TRUE(a.contains("velocity") && a.contains("density") && a.contains("pressure")) << a;
    EXPECT_EQ(a["velocity"]["components"], 3);
    EXPECT_EQ(a["density"]["components"], 1);
    EXPECT_EQ(a["pressure"]["components"], 1);
    const std::vector<float> v = floats(a["velocity"]["values"]);
    const std::vector<float> rho = floats(a["density"]["values"]);
    const std::vector<float> p = floats(a["pressure"]["values"]);
    ASSERT_EQ(v.size(), 3 * n);
    ASSERT_EQ(rho.size(), n);
    ASSERT_EQ(p.size(), n);
    size_t differ = 0;
    for (size_t i = 0; i < n; ++i) {
      differ += points[3 * i] != ply.x[i] || points[3 * i + 1] != ply.y[i] ||
                points[3 * i + 2] != ply.z[i];
      differ += v[3 * i] != ply.vx[i] || v[3 * i + 1] != ply.vy[i] || v[3 * i + 2] != ply.vz[i];
      differ += rho[i] != ply.density[i] || p[i] != ply.pressure[i];
    }
    EXPECT_EQ(differ, 0u) << "every value as the solver wrote it into the PLY";
    if (f > 0) {
      EXPECT_GT(*std::max_element(p.begin(), p.end()), 0.0f) << "real pressures, not zeros";
      EXPECT_GT(*std::max_element(v.begin(), v.end()), 0.0f);
    }
  }

  std::vector<fs::path> mesh_plys;
  for (int f = 0; f < kFrames; ++f) mesh_plys.push_back(out / "meshes" / frame(f, "ply"));
  const json meshes = vtk_read(out / "meshes.pvd", mesh_plys);
  ASSERT_EQ(meshes["collection"].size(), static_cast<size_t>(kFrames));
  for (int f = 0; f < kFrames; ++f) {
    SCOPED_TRACE("mesh " + frame(f, "vtp"));
    const json& entry = meshes["collection"][f];
    const json& vtp = entry["data"];
    const json& ply = meshes["ply"][mesh_plys[f].string()];
    EXPECT_EQ(entry["time"].get<double>(), f / kFps);
    EXPECT_EQ(vtp["field"]["TimeValue"][0].get<double>(), f / kFps);
    EXPECT_EQ(ply_time(mesh_plys[f]), f / kFps) << "the mesh PLY carries its frame time";
    ASSERT_GT(vtp["polys"]["count"].get<size_t>(), 100u);
    EXPECT_EQ(vtp["polys"]["count"], ply["polys"]["count"]);
    EXPECT_EQ(vtp["polys"]["connectivity"], ply["polys"]["connectivity"]);
    EXPECT_EQ(vtp["points"], ply["points"]);
    ASSERT_TRUE(vtp["arrays"].contains("normals"));
    EXPECT_EQ(vtp["arrays"]["normals"]["components"], 3);
    EXPECT_EQ(vtp["arrays"]["normals"]["values"], ply["arrays"]["Normals"]["values"]);
  }
}

TEST(Exports, UpAxisZTurnsEveryFileAndTheReaderTurnsItBack) {
  const std::vector<std::string> files = {
      "--set", "render.renderer=none",   "--set", "output.movie=false",
      "--set", "output.meshes=true",     "--set", "output.particle_format=both",
      "--set", "output.mesh_format=both"};
  const fs::path y_out = fresh_dir("exports_y_up"), z_out = fresh_dir("exports_z_up");
  ASSERT_EQ(run_wcsph(small_scene("run", y_out, files)).exit_code, 0);
  auto z_args = small_scene("run", z_out, files);
  z_args.insert(z_args.end(), {"--set", "output.up_axis=z"});
  const CommandResult r = run_wcsph(z_args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(json::parse(read_text(z_out / "run.json"))["output"]["up_axis"], "z");

  const int f = kFrames - 1;
  const fs::path name = fs::path("particles") / frame(f, "ply");
  const auto y = wcsph::scenes::read_particles_ply(y_out / name);
  const std::vector<float> raw = raw_rows(z_out / name);
  ASSERT_EQ(raw.size(), 8 * y.size());
  size_t wrong = 0;
  for (size_t i = 0; i < y.size(); ++i) {
    const float* row = &raw[8 * i];
    wrong += row[0] != y.x[i] || row[1] != -y.z[i] || row[2] != y.y[i];
    wrong += row[3] != y.vx[i] || row[4] != -y.vz[i] || row[5] != y.vy[i];
    wrong += row[6] != y.density[i] || row[7] != y.pressure[i];
  }
  EXPECT_EQ(wrong, 0u) << "z-up PLY: height y at z, (x, y, z) -> (x, -z, y), velocities too";
  const auto back = wcsph::scenes::read_particles_ply(z_out / name);
  EXPECT_TRUE(back.x == y.x && back.y == y.y && back.z == y.z && back.vx == y.vx &&
              back.vy == y.vy && back.vz == y.vz && back.pressure == y.pressure)
      << "the reader undoes the axis";

  // VTP particles, mesh VTP and mesh PLY, read by VTK.
  const json yp = vtk_read(y_out / "particles.pvd"), zp = vtk_read(z_out / "particles.pvd");
  const fs::path ymesh = y_out / "meshes" / frame(f, "ply"),
                 zmesh = z_out / "meshes" / frame(f, "ply");
  const json ym = vtk_read(y_out / "meshes.pvd", {ymesh}),
             zm = vtk_read(z_out / "meshes.pvd", {zmesh});
  ASSERT_FALSE(yp.empty() || zp.empty() || ym.empty() || zm.empty());
  auto turned = [](const json& yv, const json& zv) {
    const std::vector<float> a = floats(yv), b = floats(zv);
    if (a.size() != b.size() || a.empty()) return false;
    for (size_t i = 0; i < a.size(); i += 3)
      if (b[i] != a[i] || b[i + 1] != -a[i + 2] || b[i + 2] != a[i + 1]) return false;
    return true;
  };
  const json& ypd = yp["collection"][f]["data"];
  const json& zpd = zp["collection"][f]["data"];
  EXPECT_TRUE(turned(ypd["points"], zpd["points"])) << "VTP particle positions";
  EXPECT_TRUE(turned(ypd["arrays"]["velocity"]["values"], zpd["arrays"]["velocity"]["values"]))
      << "VTP velocities";
  EXPECT_EQ(ypd["arrays"]["pressure"], zpd["arrays"]["pressure"]);
  const json& ymd = ym["collection"][f]["data"];
  const json& zmd = zm["collection"][f]["data"];
  EXPECT_TRUE(turned(ymd["points"], zmd["points"])) << "VTP mesh vertices";
  EXPECT_TRUE(turned(ymd["arrays"]["normals"]["values"], zmd["arrays"]["normals"]["values"]))
      << "VTP mesh normals";
  EXPECT_EQ(ymd["polys"], zmd["polys"]) << "a proper rotation keeps the winding";
  const json& yply = ym["ply"][ymesh.string()];
  const json& zply = zm["ply"][zmesh.string()];
  EXPECT_TRUE(turned(yply["points"], zply["points"])) << "PLY mesh vertices";
  EXPECT_TRUE(turned(yply["arrays"]["Normals"]["values"], zply["arrays"]["Normals"]["values"]))
      << "PLY mesh normals";
}

TEST(Exports, RenderStageOfZUpParticlesDrawsTheSameFrames) {
  const fs::path whole = fresh_dir("exports_render_y"), staged = fresh_dir("exports_render_z");
  const CommandResult r = run_wcsph(small_scene("run", whole, {"--set", "output.movie=false"}));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<std::string> z = {"--set", "output.up_axis=z"};
  ASSERT_EQ(run_wcsph(small_scene("simulate", staged, z)).exit_code, 0);
  const CommandResult rr = run_wcsph(small_scene("render", staged, z));
  ASSERT_EQ(rr.exit_code, 0) << rr.output;
  for (int f = 0; f < kFrames; ++f) {
    SCOPED_TRACE(frame(f, "png"));
    ASSERT_TRUE(fs::exists(whole / "frames" / frame(f, "png")));
    EXPECT_EQ(read_text(whole / "frames" / frame(f, "png")),
              read_text(staged / "frames" / frame(f, "png")));
    EXPECT_NE(read_text(whole / "particles" / frame(f, "ply")),
              read_text(staged / "particles" / frame(f, "ply")))
        << "the z-up particle file differs, the drawn frame does not";
  }
}

TEST(Exports, RenderStageNeedsParticlePly) {
  const fs::path out = fresh_dir("exports_vtp_only");
  const CommandResult r =
      run_wcsph(small_scene("simulate", out, {"--set", "output.particle_format=vtp"}));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("output.particle_format: the render stage reads particle PLY files"),
            std::string::npos)
      << r.output;
}

// ffprobe (from the ffmpeg package) sees the index (moov) before the media data (mdat), so a web
// page plays while it downloads, and BT.709 primaries, transfer, matrix and limited range.
TEST(Exports, MovieIsFastStartWithBt709Tags) {
  const fs::path out = fresh_dir("exports_movie");
  const CommandResult r = run_wcsph(small_scene("run", out, {"--set", "render.renderer=splat"}));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path movie = out / "dam_break_3d.mp4";
  ASSERT_TRUE(fs::exists(movie)) << r.output;
  int status = -1;
  const std::string tags = capture(
      "ffprobe -v error -select_streams v:0 -show_entries "
      "stream=color_space,color_transfer,color_primaries,color_range "
      "-of default=noprint_wrappers=1 " +
          shell_quote(movie.string()),
      status);
  ASSERT_EQ(status, 0) << "ffprobe failed";
  for (const char* tag :
       {"color_range=tv", "color_space=bt709", "color_transfer=bt709", "color_primaries=bt709"})
    EXPECT_NE(tags.find(tag), std::string::npos) << tag << " in\n" << tags;
  const std::string atoms =
      capture("ffprobe -v trace " + shell_quote(movie.string()) + " 2>&1", status);
  const auto moov = atoms.find("type:'moov' parent:'root'");
  const auto mdat = atoms.find("type:'mdat' parent:'root'");
  ASSERT_NE(moov, std::string::npos);
  ASSERT_NE(mdat, std::string::npos);
  EXPECT_LT(moov, mdat) << "moov before mdat (-movflags +faststart)";
  const std::string png = read_text(out / "frames" / frame(0, "png"));
  EXPECT_NE(png.find("sRGB"), std::string::npos) << "the frames keep their sRGB chunk";
  EXPECT_LT(png.find("sRGB"), png.find("IDAT"));
}

// A run stopped by SIGTERM and resumed leaves the same .pvd and .vtp files as an uninterrupted
// one: the collection keeps the frames written before the stop.
TEST(Exports, InterruptedAndResumedRunListsEveryFrame) {
  const fs::path dir = fresh_dir("exports_resume");
  json doc = json::parse(R"({
    "name": "resume", "dimension": 2, "particle_spacing": 0.005,
    "tank": {"min": [0, 0], "max": [0.4, 0.4]},
    "fluid_blocks": [{"min": [0, 0], "max": [0.1, 0.2]}],
    "time": {"end": 0.6, "fps": 50}, "render": {"renderer": "none"},
    "output": {"movie": false, "particle_format": "vtp"}
  })");
  write_text(dir / "scene.json", doc.dump());
  const std::string scene = (dir / "scene.json").string();
  const fs::path ref = dir / "reference", out = dir / "interrupted";
  ASSERT_EQ(run_wcsph({"run", scene, "--out", ref.string(), "--threads", "1", "--quiet"}).exit_code,
            0);

  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int fd = ::open("/dev/null", O_WRONLY);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    const std::string out_s = out.string();
    ::execl(WCSPH_BINARY, WCSPH_BINARY, "run", scene.c_str(), "--out", out_s.c_str(), "--threads",
            "1", "--quiet", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(out / "particles" / frame(1, "vtp")) &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 130);
  const json partial = vtk_read(out / "particles.pvd");
  EXPECT_GE(partial["collection"].size(), 2u) << "the stopped run left a valid collection";
  EXPECT_LT(partial["collection"].size(), 31u) << "the run was not stopped early";

  const CommandResult resumed =
      run_wcsph({"run", scene, "--out", out.string(), "--threads", "1", "--quiet", "--resume"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_EQ(read_text(out / "particles.pvd"), read_text(ref / "particles.pvd"));
  EXPECT_EQ(vtk_read(out / "particles.pvd")["collection"].size(), 31u);
  for (int f = 0; f < 31; ++f)
    EXPECT_EQ(read_text(out / "particles" / frame(f, "vtp")),
              read_text(ref / "particles" / frame(f, "vtp")))
        << frame(f, "vtp");
}
