// `wcsph study`: the Pareto marking, bad input, and a reduced study (smaller than --quick: a/dx
// 10 and 20, sound factor 5 and 20 at a/dx 10, a 0.2 s tank, a ball of radius 5 dx) whose CSV
// must have every column and finite values, with the physical trends: finer resolution lowers the
// front error, a larger sound factor lowers the compression and costs more steps. The measures
// themselves are tested in tests/validation.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "scenes/study.h"

namespace wcsph::scenes {
namespace {

namespace fs = std::filesystem;

const std::string kData = std::string(WCSPH_TEST_DATA_DIR) + "/martin_moyce_1952_square_front.csv";

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  std::string x;
  while (std::getline(ss, x, ',')) f.push_back(x);
  return f;
}

TEST(Study, ParetoFrontIsTheNonDominatedRuns) {
  std::vector<StudyRow> rows(5);
  const double t[5] = {1, 2, 3, 4, 2.5}, e[5] = {0.5, 0.3, 0.35, 0.1, 0.3};
  for (int i = 0; i < 5; ++i) {
    rows[i].study = "a";
    rows[i].wall_seconds = t[i];
    rows[i].error = e[i];
  }
  StudyRow other;  // another study never dominates
  other.study = "b";
  other.wall_seconds = 0.1;
  other.error = 0.01;
  rows.push_back(other);
  mark_pareto(rows);
  EXPECT_EQ(rows[0].pareto, 1);
  EXPECT_EQ(rows[1].pareto, 1);
  EXPECT_EQ(rows[2].pareto, 0);  // slower and worse than run 1
  EXPECT_EQ(rows[3].pareto, 1);
  EXPECT_EQ(rows[4].pareto, 0);  // same error as run 1, slower
  EXPECT_EQ(rows[5].pareto, 1);
}

TEST(Study, AMissingReferenceTableIsBadInput) {
  std::ostringstream log;
  StudyArgs args;
  args.reference = kData + ".missing";
  args.out_dir = std::string(WCSPH_TEST_WORK_DIR) + "/study_bad";
  EXPECT_EQ(run_study(args, log), 2);
  EXPECT_NE(log.str().find(".missing"), std::string::npos) << log.str();
}

TEST(Study, ReducedStudyWritesFiniteCsvWithSaneTrends) {
  StudyPlan p;
  p.dam_resolution = 10;
  p.dam_resolutions = {10, 20};
  p.dam_sound_factors = {5, 20};
  p.dam_cfls = {};
  p.dam_kernels = p.dam_densities = false;
  p.dam3d_resolutions = {};
  p.tank_resolution = 10;
  p.tank_resolutions = {10};
  p.tank_sound_factors = {};
  p.tank_cfls = {};
  p.tank_kernels = p.tank_densities = false;
  p.tank_settle = 0.2;
  p.ball_radius = 5.0;
  p.cell_ratios = {1.0, 0.5};
  p.surface_repeats = 1;
  std::ostringstream log;
  const StudyResult res =
      run_study_plan(p, WCSPH_SCENES_DIR, validation::read_front_table(kData), log);
  std::printf("%s", log.str().c_str());
  ASSERT_TRUE(res.failures.empty()) << res.failures.front().message;

  const fs::path dir = fs::path(WCSPH_TEST_WORK_DIR) / "study";
  fs::create_directories(dir);
  const std::string csv = (dir / "study.csv").string();
  write_study_csv(res.rows, csv);

  // every column, every value finite
  std::ifstream in(csv);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  const auto header = split(line);
  ASSERT_EQ(header, study_columns());
  const std::vector<std::string> text{"study", "knob", "value", "error_metric"};
  std::map<std::string, std::map<std::string, std::string>> cell;  // "study/knob=value" -> col
  int n = 0;
  while (std::getline(in, line)) {
    const auto f = split(line);
    ASSERT_EQ(f.size(), header.size()) << line;
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (std::find(text.begin(), text.end(), header[i]) != text.end()) {
        EXPECT_FALSE(f[i].empty()) << header[i];
        continue;
      }
      std::size_t used = 0;
      const double v = std::stod(f[i], &used);
      EXPECT_EQ(used, f[i].size()) << header[i] << " = " << f[i];
      EXPECT_TRUE(std::isfinite(v)) << header[i] << " = " << f[i];
    }
    std::map<std::string, std::string> r;
    for (std::size_t i = 0; i < f.size(); ++i) r[header[i]] = f[i];
    cell[f[0] + "/" + f[1] + "=" + f[2]] = r;
    ++n;
  }
  // 2 resolutions + 2 sound factors, 1 tank, 2 x 2 surface
  EXPECT_EQ(n, 9);
  auto d = [&](const std::string& run, const std::string& col) {
    EXPECT_TRUE(cell.count(run)) << run;
    return std::stod(cell[run][col]);
  };
  // finer resolution lowers the front error
  EXPECT_LT(d("dam_break_2d/resolution=20", "error"), d("dam_break_2d/resolution=10", "error"));
  EXPECT_LT(d("dam_break_2d/resolution=20", "error"), 0.15);
  // a larger sound factor lowers the compression and costs more steps
  EXPECT_LT(d("dam_break_2d/sound_factor=20", "max_compression"),
            d("dam_break_2d/sound_factor=5", "max_compression"));
  EXPECT_GT(d("dam_break_2d/sound_factor=20", "steps"),
            2.0 * d("dam_break_2d/sound_factor=5", "steps"));
  EXPECT_GT(d("dam_break_2d/sound_factor=20", "speed_of_sound"),
            3.9 * d("dam_break_2d/sound_factor=5", "speed_of_sound"));
  // |mean| <= RMS for the front; the volume error is the magnitude of the signed one
  EXPECT_LE(std::abs(d("dam_break_2d/resolution=20", "error_signed")),
            d("dam_break_2d/resolution=20", "error"));
  EXPECT_DOUBLE_EQ(std::abs(d("surface_isotropic/cell_ratio=1", "error_signed")),
                   d("surface_isotropic/cell_ratio=1", "error"));
  // the mesh of a ball of 5 dx is within 15 % of its volume
  EXPECT_LT(d("surface_isotropic/cell_ratio=0.5", "error"), 0.15);
  EXPECT_GT(d("hydrostatic_2d/resolution=10", "particles"), 100.0);

  // figures (gnuplot is a Debian package the study needs; without it the study says so)
  try {
    const auto pngs = write_study_figures(res.rows, dir.string());
    EXPECT_EQ(pngs.size(), 4u);  // dam break front, dam break compression, tank, surface
    for (const auto& png : pngs) {
      std::ifstream f(png, std::ios::binary);
      char sig[8] = {};
      f.read(sig, 8);
      EXPECT_EQ(std::string(sig + 1, 3), "PNG") << png;
    }
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).find("could not be started") != std::string::npos)
      GTEST_SKIP() << e.what();
    throw;
  }
}

}  // namespace
}  // namespace wcsph::scenes
