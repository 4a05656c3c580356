// Continuity density (Monaghan 1992 eq. 3.3) with the delta-SPH diffusion (Molteni & Colagrossi
// 2009 eq. 9, hydrostatic part removed as Fourtakas et al. 2019 eq. 18): the 2D Martin & Moyce
// dam break at a/dx = 40 (which blew up at t = 0.049 s when the rate lagged the drift velocity by
// a step and had no diffusion), a hydrostatic tank, and what the scheme conserves exactly.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "sim/solver.h"
#include "sim_test_util.h"

namespace wcsph::sim {
namespace {

Config continuity(Config c) {
  c.density = DensityMethod::kContinuity;
  return c;
}

TEST(Continuity, DamBreak2DRunsToT3AndItsFrontMatchesMartinMoyce) {
  const auto data =
      test::read_tz_csv(std::string(WCSPH_TEST_DATA_DIR) + "/martin_moyce_1952_square_front.csv");
  ASSERT_GE(data.size(), 15u);
  const Config cfg = continuity(test::dam_break_2d(40));
  auto sim = Simulation::create(cfg);
  const double a = test::kMartinMoyceA, g = 9.81;
  const double tscale = std::sqrt(a / g);
  double sum2 = 0.0, max_err = 0.0;
  int n = 0;
  FrameStats st;
  for (const auto& [T, Z] : data) {
    if (T < 0.4 || T > 3.0) continue;
    ASSERT_NO_THROW(sim->advance_to(T * tscale, st)) << "at T = " << T;
    const double z = test::front_x(sim->snapshot(), 2.0 * sim->smoothing_length()) / a;
    const double rel = (z - Z) / Z;
    std::printf("T %.2f  Z exp %.3f  sim %.3f  rel %+.3f  (clamped %zu, max rho err %.4f)\n", T, Z,
                z, rel, st.clamped, st.max_density_error);
    sum2 += rel * rel;
    ++n;
    max_err = std::max(max_err, st.max_density_error);
    EXPECT_EQ(st.clamped, 0u);
  }
  ASSERT_NO_THROW(sim->advance_to(3.0 * tscale, st)) << "the guard stopped the run before T = 3";
  max_err = std::max(max_err, st.max_density_error);
  ASSERT_GE(n, 15);
  const double rms = std::sqrt(sum2 / n);
  std::printf("RMS relative front error %.4f over %d points, max |rho/rho0 - 1| %.4f\n", rms, n,
              max_err);
  EXPECT_LE(rms, 0.10);
  // sound factor 10: ~1 % compression by design; without the diffusion the noise reaches 50 %
  EXPECT_LT(max_err, 0.05);
}

void check_hydrostatic(const Config& cfg) {
  auto sim = Simulation::create(cfg);
  const double H = cfg.fluid_blocks[0].max[1], g = 9.81, rho0 = cfg.rest_density;
  FrameStats st;
  std::size_t clamped = 0;
  for (int f = 1; f <= 20; ++f) {
    ASSERT_NO_THROW(sim->advance_to(2.0 * f / 20.0, st));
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
  const double rel = err / n / (rho0 * g * H), vref = std::sqrt(2.0 * g * H);
  std::printf(
      "dim %d: mean |p - rho0 g (H - y)| / rho0 g H = %.4f, max speed %.5f m/s (%.3f %%), "
      "mean / max density error %.4f / %.4f\n",
      cfg.dimension, rel, st.max_speed, 100.0 * st.max_speed / vref, st.mean_density_error,
      st.max_density_error);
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

TEST(Continuity, HydrostaticTank2DSettles) {
  check_hydrostatic(continuity(test::hydrostatic_2d()));
}

// The coarse 3D tank (H/dx = 10) whose summation-density pressure is 9.2 % high (the DISABLED_
// test in test_hydrostatic.cpp): the continuity density holds it within the same 5 %.
TEST(Continuity, HydrostaticTank3DCoarseSettles) {
  check_hydrostatic(continuity(test::hydrostatic_3d()));
}

// The diffusion is a sum of pairwise fluxes V_a V_b (rho_a - rho_b - rho0 g.x_ab/c^2) F_ab,
// antisymmetric in a, b, and none through the walls: sum_a V_a (d rho_a/dt)_diff = 0, i.e.
// d/dt sum_a m ln rho_a gets nothing from it. At rest (v = 0, right after construction) the rate is
// the diffusion alone; the hydrostatic start is not its fixed point at the free surface and walls.
TEST(Continuity, DiffusionFluxesAreAntisymmetric) {
  const Config cfg = continuity(test::hydrostatic_2d(0.2, 0.01));
  Solver<2> sim(cfg);
  const auto& rho = sim.densities();
  const auto& rate = sim.density_rates();
  ASSERT_EQ(rate.size(), rho.size());
  double net = 0.0, gross = 0.0, max_rate = 0.0;
  for (std::size_t i = 0; i < rho.size(); ++i) {
    const double v = sim.particle_mass() / rho[i];
    net += v * rate[i];
    gross += std::abs(v * rate[i]);
    max_rate = std::max(max_rate, std::abs(rate[i]));
  }
  std::printf("sum V d rho/dt = %.3e of sum |V d rho/dt| = %.3e; max |d rho/dt| = %.3e kg/m^3/s\n",
              net, gross, max_rate);
  ASSERT_GT(max_rate, 0.1);  // the diffusion does act (~0.1 % of rho0 per second here)
  EXPECT_LT(std::abs(net), 1e-12 * gross);
}

// Momentum: pressure, viscosity and cohesion act in antisymmetric pairs for any density field, so
// without walls total momentum changes only by gravity, P(t) = M g t, to round-off. (Without
// gravity a continuity run at rest never moves: its density starts at rho0 everywhere.) The
// column falls freely and its hydrostatic start compression pushes it apart.
TEST(Continuity, MomentumChangesOnlyByGravityWithoutWalls) {
  Config cfg;
  cfg.dimension = 2;
  cfg.density = DensityMethod::kContinuity;
  cfg.spacing = 0.01;
  cfg.speed_of_sound = 5.0;
  cfg.clamp_negative_pressure = false;
  cfg.tank = test::box2(0, 0, 1, 1);
  cfg.fluid_blocks = {test::box2(0.40, 0.60, 0.50, 0.70), test::box2(0.503, 0.62, 0.563, 0.67)};
  cfg.viscosity = ViscosityParams{0.1};
  cfg.surface_tension = SurfaceTensionParams{0.05};
  Solver<2> sim(cfg);
  const double t = 0.1;
  FrameStats st;
  sim.advance_to(t, st);
  EXPECT_EQ(st.clamped, 0u);
  const auto& v = sim.velocities();
  const double n = static_cast<double>(v.size());
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  for (const auto& vi : v) p += vi;
  const Eigen::Vector2d mean = p / n, expect(0.0, -9.81 * t);
  double spread = 0.0;  // internal motion
  for (const auto& vi : v) spread += (vi - mean).norm();
  spread /= n;
  std::printf("mean v = (%.3e, %.6f), g t = %.6f, internal speed %.4f m/s, |mean v - g t| %.3e\n",
              mean.x(), mean.y(), expect.y(), spread, (mean - expect).norm());
  ASSERT_GT(spread, 1e-3);  // the column does deform
  // round-off: ~1e-16 per term; a force that is not antisymmetric leaves ~spread
  EXPECT_LT((mean - expect).norm(), 1e-12 * (spread + 9.81 * t));
}

Snapshot run_with_threads(const Config& cfg, int threads, double t) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  auto sim = Simulation::create(cfg);
  FrameStats st;
  sim->advance_to(t, st);
  return sim->snapshot();
}

TEST(Continuity, DamBreakIsBitwiseIdenticalForOneAndTwoThreads) {
  const Config cfg = continuity(test::dam_break_2d(20));
  const double t = 1.5 * std::sqrt(test::kMartinMoyceA / 9.81);
  const Snapshot s1 = run_with_threads(cfg, 1, t), s2 = run_with_threads(cfg, 2, t);
  ASSERT_EQ(s1.size(), s2.size());
  bool same = true;
  for (auto f : {&Snapshot::x, &Snapshot::y, &Snapshot::vx, &Snapshot::vy, &Snapshot::density,
                 &Snapshot::pressure})
    same = same && std::memcmp((s1.*f).data(), (s2.*f).data(), s1.size() * sizeof(float)) == 0;
  EXPECT_TRUE(same);
}

}  // namespace
}  // namespace wcsph::sim
