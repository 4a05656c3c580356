// 2D dam break against Martin & Moyce 1952 (square column, surge front Z = x/a over
// T = t sqrt(g/a)), and the reader of the published front data.
#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>

#include "sim_test_util.h"

namespace wcsph::sim {
namespace {

TEST(DamBreak2D, FrontMatchesMartinMoyce) {
  const auto data =
      test::read_tz_csv(std::string(WCSPH_TEST_DATA_DIR) + "/martin_moyce_1952_square_front.csv");
  ASSERT_GE(data.size(), 15u);
  auto sim = Simulation::create(test::dam_break_2d(40));
  const test::FrontFit fit = test::martin_moyce_fit(*sim, data);
  ASSERT_GE(fit.points, 15);
  EXPECT_EQ(fit.clamped, 0u);
  EXPECT_LE(fit.rms, 0.10);
}

// The same with the lattice walls (WallModel::kAdamiLattice: the fluid lattice continued into the
// walls, Adami 2012 wall pressure).
TEST(DamBreak2D, FrontMatchesMartinMoyceWithLatticeWalls) {
  const auto data =
      test::read_tz_csv(std::string(WCSPH_TEST_DATA_DIR) + "/martin_moyce_1952_square_front.csv");
  ASSERT_GE(data.size(), 15u);
  Config c = test::dam_break_2d(40);
  c.wall_model = WallModel::kAdamiLattice;
  auto sim = Simulation::create(c);
  const test::FrontFit fit = test::martin_moyce_fit(*sim, data);
  ASSERT_GE(fit.points, 15);
  EXPECT_EQ(fit.clamped, 0u);
  EXPECT_LE(fit.rms, 0.10);
}

// The front data reader (shared with `wcsph study`): comments and the header are skipped; a
// malformed row, a Z <= 0 or no row at all is an error naming the source.
TEST(DamBreak2D, FrontDataReaderIsStrict) {
  std::istringstream good("# source\nT,Z\n0.41,1.11\n# note\n0.84,1.44\n");
  const auto rows = parse_front_rows(good, "good.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1], std::make_pair(0.84, 1.44));
  for (const char* bad : {"T,Z\n0.41;1.11\n", "T,Z\n0.41,-1\n", "T,Z\n0.41,nan\n", "T,Z\n"}) {
    std::istringstream in(bad);
    try {
      parse_front_rows(in, "bad.csv");
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("bad.csv"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace wcsph::sim
