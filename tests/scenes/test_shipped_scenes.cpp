// The shipped scenes are the configurations the solver tests validate: scenes/dam_break_2d.json is
// the Martin & Moyce column that tests/sim/test_dam_break.cpp checks against the experiment.
#include <gtest/gtest.h>

#include <filesystem>

#include "../sim/sim_test_util.h"
#include "scenes/scene.h"

namespace fs = std::filesystem;

namespace {
void expect_same_box(const wcsph::sim::Box& a, const wcsph::sim::Box& b, int dim) {
  for (int i = 0; i < dim; ++i) {
    EXPECT_NEAR(a.min[i], b.min[i], 1e-9) << "axis " << i;
    EXPECT_NEAR(a.max[i], b.max[i], 1e-9) << "axis " << i;
  }
}
}  // namespace

TEST(ShippedScenes, DamBreak2dIsTheValidatedMartinMoyceColumn) {
  const auto scene =
      wcsph::scenes::load_scene(fs::path(WCSPH_SOURCE_DIR) / "scenes" / "dam_break_2d.json");
  const wcsph::sim::Config want = wcsph::sim::test::dam_break_2d(40);
  const wcsph::sim::Config& got = scene.sim;
  EXPECT_EQ(got.dimension, want.dimension);
  EXPECT_NEAR(got.spacing, want.spacing, 1e-12);
  expect_same_box(got.tank, want.tank, 2);
  ASSERT_EQ(got.fluid_blocks.size(), want.fluid_blocks.size());
  expect_same_box(got.fluid_blocks[0], want.fluid_blocks[0], 2);
  EXPECT_TRUE(got.obstacles.empty());
  EXPECT_EQ(got.rest_density, want.rest_density);
  EXPECT_EQ(got.gravity, want.gravity);
  ASSERT_TRUE(got.viscosity && want.viscosity);
  EXPECT_EQ(got.viscosity->alpha, want.viscosity->alpha);
  EXPECT_EQ(got.surface_tension.has_value(), want.surface_tension.has_value());
  EXPECT_EQ(got.density, want.density);
  EXPECT_EQ(got.kernel, want.kernel);
  EXPECT_EQ(got.integrator, want.integrator);
  EXPECT_EQ(got.wall_model, want.wall_model);
  EXPECT_EQ(got.smoothing_ratio, want.smoothing_ratio);
  EXPECT_EQ(got.sound_factor, want.sound_factor);
  EXPECT_EQ(got.speed_of_sound.has_value(), want.speed_of_sound.has_value());
  EXPECT_EQ(got.cfl, want.cfl);
  EXPECT_EQ(got.clamp_negative_pressure, want.clamp_negative_pressure);
  EXPECT_FALSE(got.fixed_dt.has_value());
  // Long enough for the front to reach 5a (T = 3.32 in the data).
  EXPECT_GE(scene.time.end * std::sqrt(9.81 / wcsph::sim::test::kMartinMoyceA), 3.32);
}
