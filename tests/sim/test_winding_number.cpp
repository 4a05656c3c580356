// Generalised winding numbers (MeshBvh, Jacobson et al. 2013 with the far-field dipoles of Barill
// et al. 2018) and the polygon winding number: 1 inside and 0 outside closed shapes, against the
// exact sum over all triangles, still on the right side of 1/2 with a hole of a few triangles or
// with flipped triangles; the ray query against the analytic sphere.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sim/mesh_bvh.h"
#include "sim/shapes.h"
#include "test_meshes.h"

namespace wcsph::sim {
namespace {

// Points uniformly in the ball of radius r_hi less the ball of r_lo (fixed seed).
std::vector<Eigen::Vector3d> shell_points(double r_lo, double r_hi, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  while (static_cast<int>(out.size()) < n) {
    const Eigen::Vector3d p(u(rng) * r_hi, u(rng) * r_hi, u(rng) * r_hi);
    if (p.norm() >= r_lo && p.norm() <= r_hi) out.push_back(p);
  }
  return out;
}

// The far field's truncation (all three orders at Barill's beta = 2)
constexpr double kFarFieldError = 0.01;

TEST(WindingNumber, OneInsideZeroOutsideAClosedSphere) {
  const TriangleMesh m = test::icosphere(4);  // 5120 triangles, faceted to r >= 0.995
  const MeshBvh bvh(m);
  for (const auto& p : shell_points(0.0, 0.98, 400, 1)) {
    EXPECT_NEAR(bvh.winding_number_exact(p), 1.0, 1e-9);
    EXPECT_NEAR(bvh.winding_number(p), 1.0, kFarFieldError) << p.transpose();
  }
  for (const auto& p : shell_points(1.02, 3.0, 400, 2)) {
    EXPECT_NEAR(bvh.winding_number_exact(p), 0.0, 1e-9);
    EXPECT_NEAR(bvh.winding_number(p), 0.0, kFarFieldError) << p.transpose();
  }
}

TEST(WindingNumber, FarFieldMatchesTheExactSum) {
  const TriangleMesh m = test::torus(1.0, 0.4, 64, 32);
  const MeshBvh bvh(m);
  double worst = 0.0;
  for (const auto& p : shell_points(0.0, 2.0, 2000, 3))
    worst = std::max(worst, std::abs(bvh.winding_number(p) - bvh.winding_number_exact(p)));
  EXPECT_LT(worst, kFarFieldError);
}

TEST(WindingNumber, HoleOfAFewTrianglesStillSeparatesInsideFromOutside) {
  TriangleMesh m = test::icosphere(4);
  // the 6 triangles around vertex 0 (a hole ~0.07 wide)
  std::erase_if(m.triangles, [](const auto& t) { return t[0] == 0 || t[1] == 0 || t[2] == 0; });
  ASSERT_EQ(inspect(m).open_edges, 5u);
  const MeshBvh bvh(m);
  for (const auto& p : shell_points(0.0, 0.9, 400, 4)) EXPECT_GT(bvh.winding_number(p), 0.9);
  for (const auto& p : shell_points(1.1, 3.0, 400, 5)) EXPECT_LT(bvh.winding_number(p), 0.1);
}

TEST(WindingNumber, FlippedTrianglesStillSeparateInsideFromOutside) {
  TriangleMesh m = test::icosphere(4);
  // one triangle in 37 flipped: w = 1 - 2 Omega_flipped / 4 pi, ~0.95 on average, lower beside
  // a flipped triangle, never near 1/2 at a tenth of the radius from the surface
  for (std::size_t t = 0; t < m.size(); t += 37) std::swap(m.triangles[t][1], m.triangles[t][2]);
  ASSERT_GT(inspect(m).misoriented_edges, 300u);
  const MeshBvh bvh(m);
  for (const auto& p : shell_points(0.0, 0.9, 400, 6)) EXPECT_GT(bvh.winding_number(p), 0.75);
  for (const auto& p : shell_points(1.1, 3.0, 400, 7)) EXPECT_LT(bvh.winding_number(p), 0.25);
}

TEST(WindingNumber, RayDistanceToTheSphere) {
  const TriangleMesh m = test::icosphere(5);
  const MeshBvh bvh(m);
  // from inside every ray leaves through the faceted sphere at 0.998..1 of the radius
  for (const auto& p : shell_points(0.0, 0.5, 100, 8)) {
    const Eigen::Vector3d d = Eigen::Vector3d(p.y(), -p.z(), p.x() + 0.3).normalized();
    const double b = p.dot(d), t = -b + std::sqrt(b * b - p.squaredNorm() + 1.0);  // exact sphere
    EXPECT_NEAR(bvh.ray_distance(p, d), t, 3e-3);
  }
  EXPECT_EQ(bvh.ray_distance({0, 0, 2}, {0, 0, 1}), std::numeric_limits<double>::infinity());
  EXPECT_EQ(bvh.ray_distance({0, 0, 0}, {0, 0, 1}, 0.5), std::numeric_limits<double>::infinity());
}

TEST(WindingNumber, PolygonOneInsideZeroOutsideAndOrientation) {
  Polygon L{{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}};  // an L, counter-clockwise
  check_polygon(L);
  EXPECT_DOUBLE_EQ(signed_area(L), 3.0);
  EXPECT_NEAR(winding_number(L, {0.5, 0.5}), 1.0, 1e-12);
  EXPECT_NEAR(winding_number(L, {0.5, 1.5}), 1.0, 1e-12);
  EXPECT_NEAR(winding_number(L, {1.5, 1.5}), 0.0, 1e-12);  // the notch
  EXPECT_NEAR(winding_number(L, {-1.0, 0.5}), 0.0, 1e-12);
  Polygon cw = L;
  std::reverse(cw.points.begin(), cw.points.end());
  EXPECT_NEAR(winding_number(cw, {0.5, 0.5}), -1.0, 1e-12);
  EXPECT_NEAR(winding_number(oriented_outward(cw), {0.5, 0.5}), 1.0, 1e-12);
  EXPECT_THROW(check_polygon(Polygon{{{0, 0}, {1, 0}}}), std::invalid_argument);
  EXPECT_THROW(check_polygon(Polygon{{{0, 0}, {1, 0}, {1, 0}, {0, 1}}}), std::invalid_argument);
  EXPECT_THROW(check_polygon(Polygon{{{0, 0}, {1, 1}, {2, 2}}}), std::invalid_argument);
}

}  // namespace
}  // namespace wcsph::sim
