// From scene to movie: the stages on their own give the same bytes as `wcsph run`, and
// the movie has one video frame per PNG.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_util.h"

namespace fs = std::filesystem;
using namespace wcsph::testing;

namespace {

// A coarse 3D dam break, ray traced at a small size: 6 frames.
std::vector<std::string> small_3d(const std::string& command, const fs::path& out,
                                  bool quiet = true) {
  std::vector<std::string> args = {
      command, (fs::path(WCSPH_SOURCE_DIR) / "scenes" / "dam_break_3d.json").string(),
      "--out", out.string(),
      "--set", "particle_spacing=0.045",
      "--set", "time.end=0.5",
      "--set", "time.fps=10",
      "--set", "render.width=96",
      "--set", "render.height=54",
      "--set", "render.samples=1",
      "--set", "output.meshes=true"};
  if (quiet) args.push_back("--quiet");
  return args;
}

}  // namespace

TEST(Pipeline, SimulateThenRenderRangesEqualsRun) {
  const fs::path whole = fresh_dir("pipeline_run");
  auto run = small_3d("run", whole);
  run.insert(run.end(), {"--set", "output.movie=false"});
  const CommandResult r = run_wcsph(run);
  ASSERT_EQ(r.exit_code, 0) << r.output;

  const fs::path staged = fresh_dir("pipeline_staged");
  ASSERT_EQ(run_wcsph(small_3d("simulate", staged)).exit_code, 0);
  EXPECT_FALSE(fs::exists(staged / "frames" / "frame_0000.png")) << "simulate draws nothing";
  auto first = small_3d("render", staged);
  first.insert(first.end(), {"--frames", "0:2"});
  auto second = small_3d("render", staged);
  second.insert(second.end(), {"--frames", "3:5"});
  ASSERT_EQ(run_wcsph(first).exit_code, 0);
  ASSERT_EQ(run_wcsph(second).exit_code, 0);

  for (int f = 0; f <= 5; ++f) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%04d", f);
    SCOPED_TRACE(name);
    const std::string png = std::string(name) + ".png", ply = std::string(name) + ".ply";
    ASSERT_TRUE(fs::exists(whole / "frames" / png));
    EXPECT_EQ(read_text(whole / "frames" / png), read_text(staged / "frames" / png));
    EXPECT_EQ(read_text(whole / "particles" / ply), read_text(staged / "particles" / ply));
    EXPECT_EQ(read_text(whole / "meshes" / ply), read_text(staged / "meshes" / ply));
  }
  EXPECT_FALSE(fs::exists(whole / "frames" / "frame_0006.png"));
}

TEST(Pipeline, RenderNeedsTheParticleFiles) {
  const fs::path dir = fresh_dir("pipeline_missing");
  auto render = small_3d("render", dir);
  render.insert(render.end(), {"--frames", "0:3"});
  const CommandResult r = run_wcsph(render);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("frame_0000.ply is missing"), std::string::npos) << r.output;
  auto bad_range = small_3d("render", dir);
  bad_range.insert(bad_range.end(), {"--frames", "4:99"});
  const CommandResult b = run_wcsph(bad_range);
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.output.find("the scene has frames 0:5"), std::string::npos) << b.output;
}

TEST(Pipeline, MovieHasOneVideoFramePerPng) {
  if (std::system("command -v ffmpeg >/dev/null 2>&1 && command -v ffprobe >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "ffmpeg/ffprobe not on the PATH";
  const fs::path out = fresh_dir("pipeline_movie");
  const CommandResult r = run_wcsph(small_3d("run", out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path movie = out / "dam_break_3d.mp4";
  ASSERT_TRUE(fs::exists(movie));
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(out / "frames"))
    pngs += e.path().extension() == ".png";
  const std::string probe =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames,width,height,pix_fmt -of csv=p=0 " +
      shell_quote(movie.string());
  FILE* pipe = ::popen(probe.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char buf[256] = {0};
  const size_t n = std::fread(buf, 1, sizeof(buf) - 1, pipe);
  ::pclose(pipe);
  const std::string line(buf, n);
  // width,height,pix_fmt,nb_read_frames; 96x54 is already even.
  EXPECT_EQ(line, "96,54,yuv420p," + std::to_string(pngs) + "\n");
  EXPECT_EQ(pngs, 6);
}

TEST(Pipeline, WithoutFfmpegSaysHowToMakeTheMovie) {
  const fs::path out = fresh_dir("pipeline_noffmpeg");
  std::string cmd = "PATH=/nonexistent " + shell_quote(WCSPH_BINARY);
  for (const auto& a : small_3d("run", out, false)) {
    cmd += ' ';
    cmd += shell_quote(a);
  }
  cmd += " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof(buf), pipe)) > 0) output.append(buf, n);
  const int status = ::pclose(pipe);
  EXPECT_EQ(WEXITSTATUS(status), 0) << output;
  EXPECT_NE(output.find("ffmpeg is not on the PATH"), std::string::npos) << output;
  EXPECT_NE(output.find("ffmpeg -framerate 10"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(out / "dam_break_3d.mp4"));
  EXPECT_TRUE(fs::exists(out / "frames" / "frame_0005.png"));
}
