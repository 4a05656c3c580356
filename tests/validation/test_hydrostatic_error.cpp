// Hydrostatic pressure error of synthetic columns whose error is known by construction.
#include <gtest/gtest.h>

#include <stdexcept>

#include "validation/hydrostatic_error.h"

namespace wcsph::validation {
namespace {

constexpr double kRho0 = 1000.0, kG = 9.81, kDx = 0.01;

// A column of 20 particle layers standing on y = bottom, pressure exactly hydrostatic plus
// `offset` (Pa); the top two layers get a wrong pressure that must be ignored.
sim::Snapshot column(double bottom, double offset) {
  sim::Snapshot s;
  const double surface = bottom + 20 * kDx;
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 4; ++i) {
      const double y = bottom + (j + 0.5) * kDx;
      s.x.push_back(static_cast<float>(i * kDx));
      s.y.push_back(static_cast<float>(y));
      s.z.push_back(0.0f);
      const bool top = j >= 18;
      s.pressure.push_back(top ? 1e6f : static_cast<float>(kRho0 * kG * (surface - y) + offset));
    }
  return s;
}

StillWater water(double bottom) {
  return {bottom, 20 * kDx, kRho0, kG, kHydrostaticSkipLayers * kDx};
}

TEST(HydrostaticError, ExactHydrostaticsIsZeroBelowTheTopLayers) {
  const HydrostaticError e = hydrostatic_error(column(0.0, 0.0), water(0.0));
  EXPECT_EQ(e.particles, 18u * 4u);
  EXPECT_NEAR(e.mean_abs, 0.0, 1e-6);
  EXPECT_NEAR(e.mean_signed, 0.0, 1e-6);
}

TEST(HydrostaticError, AnOffsetIsItsOwnErrorOverRho0GH) {
  const double H = 20 * kDx, offset = -0.05 * kRho0 * kG * H;  // 5 % low
  const HydrostaticError e = hydrostatic_error(column(0.3, offset), water(0.3));
  EXPECT_NEAR(e.mean_abs, 0.05, 1e-5);
  EXPECT_NEAR(e.mean_signed, -0.05, 1e-5);
}

TEST(HydrostaticError, NoParticleBelowTheTopLayersIsAnError) {
  StillWater w = water(0.0);
  w.skip_depth = 1.0;  // deeper than the column
  EXPECT_THROW(hydrostatic_error(column(0.0, 0.0), w), std::runtime_error);
}

}  // namespace
}  // namespace wcsph::validation
