// 2D dam break against Martin & Moyce 1952 (square column, surge front Z = x/a over
// T = t sqrt(g/a)).
#include <gtest/gtest.h>

#include <string>

#include "sim_test_util.h"

namespace wcsph::sim {
namespace {

TEST(DamBreak2D, FrontMatchesMartinMoyce) {
  const auto data = validation::read_front_table(std::string(WCSPH_TEST_DATA_DIR) +
                                                 "/martin_moyce_1952_square_front.csv");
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
  const auto data = validation::read_front_table(std::string(WCSPH_TEST_DATA_DIR) +
                                                 "/martin_moyce_1952_square_front.csv");
  ASSERT_GE(data.size(), 15u);
  Config c = test::dam_break_2d(40);
  c.wall_model = WallModel::kAdamiLattice;
  auto sim = Simulation::create(c);
  const test::FrontFit fit = test::martin_moyce_fit(*sim, data);
  ASSERT_GE(fit.points, 15);
  EXPECT_EQ(fit.clamped, 0u);
  EXPECT_LE(fit.rms, 0.10);
}

}  // namespace
}  // namespace wcsph::sim
