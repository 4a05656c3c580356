// Lattice shapes: particle counts known in closed form, and the volume they stand for.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "validation/lattice_shapes.h"

namespace wcsph::validation {
namespace {

// Cell-centred points (+-1/2, ...) lie at sqrt(3)/2 = 0.87; the next shell (3/2, 1/2, 1/2) at
// sqrt(11)/2 = 1.66, then (3/2, 3/2, 1/2) at sqrt(19)/2 = 2.18.
TEST(LatticeShapes, SmallBallsHaveTheirCounts) {
  EXPECT_EQ(lattice_ball(0.8, 1.0).size(), 0u);
  EXPECT_EQ(lattice_ball(1.0, 1.0).size(), 8u);
  EXPECT_EQ(lattice_ball(2.0, 1.0).size(), 8u + 24u);
  EXPECT_EQ(lattice_ball(2.5, 1.0).size(), 8u + 24u + 24u);
}

TEST(LatticeShapes, BallPointsLieInsideTheRadiusAndScaleWithDx) {
  const double dx = 0.01, R = 6.0;
  const auto p = lattice_ball(R, dx);
  ASSERT_FALSE(p.empty());
  for (const auto& x : p) EXPECT_LT(x.cast<double>().norm(), R * dx * (1 + 1e-6));
  EXPECT_EQ(lattice_ball(R, 2 * dx).size(), p.size());
}

// N dx^3 tends to the sphere's volume: within 1 % at R = 14 dx.
TEST(LatticeShapes, BallVolumeApproachesTheSphere) {
  const double R = 14.0;
  const double n = static_cast<double>(lattice_ball(R, 1.0).size());
  EXPECT_NEAR(n / (4.0 / 3.0 * std::numbers::pi * R * R * R), 1.0, 0.01);
  const double shifted =
      static_cast<double>(lattice_ball(R, 1.0, Eigen::Vector3d(0.25, 0.1, 0.4)).size());
  EXPECT_NEAR(shifted / n, 1.0, 0.01);
}

TEST(LatticeShapes, BoxFillsItsBoundsOnCellCentres) {
  const float dx = 0.5f;
  const Eigen::Vector3f origin(1.0f, -2.0f, 0.25f);
  const auto p = lattice_box(3, 4, 5, dx, origin);
  ASSERT_EQ(p.size(), 60u);
  Eigen::Vector3f lo = p[0], hi = p[0], sum = Eigen::Vector3f::Zero();
  for (const auto& x : p) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
    sum += x;
  }
  EXPECT_TRUE(lo.isApprox(origin + Eigen::Vector3f::Constant(0.5f * dx)));
  EXPECT_TRUE(hi.isApprox(origin + Eigen::Vector3f(2.5f, 3.5f, 4.5f) * dx));
  EXPECT_TRUE((sum / 60.0f).isApprox(origin + Eigen::Vector3f(1.5f, 2.0f, 2.5f) * dx));
}

}  // namespace
}  // namespace wcsph::validation
