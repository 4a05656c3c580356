// Still water in a tank (Becker & Teschner 2007 eq. 6 Tait EOS, Akinci 2012 walls with the
// hydrostatic head of the wall pressure, see sim/solver.cpp WallLayer): after 2 s the water is at
// rest and no particle left the tank; the pressure follows rho0 g (H - y) within 5 % of rho0 g H
// (mean absolute error over the particles below the top two layers).
// 2D (H/dx = 40, alpha = 0.3): 2.5 % (3.2 % without the head term), max speed 0.4 %.
// 3D coarse (H/dx = 10): 4.9 % (9.2 % without), max speed 0.8 %: little margin. What is left is
// the second fluid row, which no wall sample reaches (the layer sits ~1.1 dx behind the face and
// the row 2.6 dx from it, beyond the 2.4 dx support): it misses the push of the fluid row that
// would lie 2 dx below it, about 2 p / (rho dx) x 0.03 (half of g at H/dx = 10), so it leans on
// the wall row, whose pressure ends ~10 % of rho0 g H high.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim_test_util.h"

namespace wcsph::sim {
namespace {

void check_hydrostatic(const Config& cfg, double settle) {
  auto sim = Simulation::create(cfg);
  const double H = cfg.fluid_blocks[0].max[1], g = 9.81, rho0 = cfg.rest_density;
  FrameStats st;
  std::size_t clamped = 0;
  for (int f = 1; f <= 20; ++f) {
    sim->advance_to(settle * f / 20.0, st);
    clamped += st.clamped;
  }
  const Snapshot s = sim->snapshot();
  double err = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.y[i] > H - 2.0 * cfg.spacing) continue;  // below the top two layers
    err += std::abs(s.pressure[i] - rho0 * g * (H - s.y[i]));
    ++n;
  }
  ASSERT_GT(n, static_cast<int>(s.size() / 2));
  const double rel = err / n / (rho0 * g * H);
  const double vref = std::sqrt(2.0 * g * H);
  std::printf(
      "dim %d: mean |p - rho0 g (H - y)| / rho0 g H = %.4f, max speed %.5f m/s (%.3f %%), "
      "mean density error %.4f, clamped %zu\n",
      cfg.dimension, rel, st.max_speed, 100.0 * st.max_speed / vref, st.mean_density_error,
      clamped);
  EXPECT_LT(rel, 0.05);
  EXPECT_LT(st.max_speed, 0.01 * vref);
  EXPECT_EQ(clamped, 0u);
  for (std::size_t i = 0; i < s.size(); ++i) {
    ASSERT_GE(s.x[i], cfg.tank.min[0]);
    ASSERT_LE(s.x[i], cfg.tank.max[0]);
    ASSERT_GE(s.y[i], cfg.tank.min[1]);
    ASSERT_LE(s.y[i], cfg.tank.max[1]);
    if (cfg.dimension == 3) {
      ASSERT_GE(s.z[i], cfg.tank.min[2]);
      ASSERT_LE(s.z[i], cfg.tank.max[2]);
    }
  }
}

TEST(Hydrostatic, Tank2DSettlesToHydrostaticPressure) {
  check_hydrostatic(test::hydrostatic_2d(), 2.0);
}

TEST(Hydrostatic, Tank3DCoarsePressureIsHydrostatic) {
  check_hydrostatic(test::hydrostatic_3d(), 2.0);
}

}  // namespace
}  // namespace wcsph::sim
