// Fluid filled from shapes on the lattice (fill_inside, winding number >= 1/2): a sphere and a
// torus to within 2 % of volume / dx^3, a box exactly, still so with a hole of a few triangles or
// flipped triangles; an open mesh refused naming its open edges; the same points on 1 and 2
// threads; a polygon to within 2 % of area / dx^2.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "sim/shapes.h"
#include "test_meshes.h"

namespace wcsph::sim {
namespace {

// filled count / (volume / dx^3) - 1, and the refusal (empty: accepted)
std::pair<double, std::string> fill_error(const TriangleMesh& m, double dx, double volume) {
  const MeshBvh bvh(m);
  const FillResult<3> f = fill_inside(bvh, Eigen::Vector3d(0.013, -0.007, 0.021), dx);
  return {static_cast<double>(f.points.size()) * dx * dx * dx / volume - 1.0,
          fill_refusal(inspect(m), f)};
}

TEST(FillInside, SphereAndTorusToTwoPercentOfTheirVolume) {
  const double dx = 0.05;
  const TriangleMesh sphere = test::icosphere(4);
  const TriangleMesh torus = test::torus(1.0, 0.4, 96, 48);
  for (const auto& [name, m] : {std::pair{"sphere", sphere}, std::pair{"torus", torus}}) {
    const auto [err, refusal] = fill_error(m, dx, signed_volume(m));
    std::printf("%s: filled count / (volume / dx^3) - 1 = %.4f\n", name, err);
    EXPECT_LT(std::abs(err), 0.02) << name;
    EXPECT_EQ(refusal, "") << name;
  }
  // the meshes are close to the smooth shapes: 4/3 pi and 2 pi^2 R r^2 within 1 %
  EXPECT_NEAR(signed_volume(sphere) / (4.0 / 3.0 * std::numbers::pi), 1.0, 0.01);
  EXPECT_NEAR(signed_volume(torus) / test::torus_volume(1.0, 0.4), 1.0, 0.01);
}

TEST(FillInside, BoxOnTheLatticeExactly) {
  const MeshBvh bvh(test::box_mesh({0, 0, 0}, {1.0, 0.5, 0.3}));
  const FillResult<3> f = fill_inside(bvh, Eigen::Vector3d::Zero(), 0.1);
  EXPECT_EQ(f.points.size(), 10u * 5u * 3u);
  EXPECT_EQ(f.ambiguous, 0u);
  EXPECT_NEAR(f.points.front().x(), 0.05, 1e-12);  // lattice order, x fastest
  EXPECT_NEAR(f.points[1].x(), 0.15, 1e-12);
}

TEST(FillInside, HoleOrFlippedTrianglesStillFill) {
  const double dx = 0.05;
  TriangleMesh holed = test::icosphere(4);
  std::erase_if(holed.triangles, [](const auto& t) { return t[0] == 0 || t[1] == 0 || t[2] == 0; });
  TriangleMesh flipped = test::icosphere(4);
  for (std::size_t t = 0; t < flipped.size(); t += 37)
    std::swap(flipped.triangles[t][1], flipped.triangles[t][2]);
  const double volume = signed_volume(test::icosphere(4));
  for (const auto& [name, m] : {std::pair{"holed", holed}, std::pair{"flipped", flipped}}) {
    const auto [err, refusal] = fill_error(m, dx, volume);
    std::printf("%s sphere: filled count / (volume / dx^3) - 1 = %.4f\n", name, err);
    EXPECT_LT(std::abs(err), 0.02) << name;
    EXPECT_EQ(refusal, "") << name;
  }
}

TEST(FillInside, OpenMeshIsRefusedNamingItsOpenEdges) {
  TriangleMesh bowl = test::icosphere(4);  // the lower half only
  std::erase_if(bowl.triangles, [&](const auto& t) {
    return bowl.vertices[t[0]].y() + bowl.vertices[t[1]].y() + bowl.vertices[t[2]].y() > 0.0;
  });
  const auto [err, refusal] = fill_error(bowl, 0.05, 2.0);
  EXPECT_NE(refusal.find("open edges"), std::string::npos) << refusal;
  EXPECT_NE(refusal.find("not closed enough"), std::string::npos) << refusal;
  const MeshBvh none(TriangleMesh{});
  const FillResult<3> f = fill_inside(none, Eigen::Vector3d::Zero(), 0.1);
  EXPECT_NE(fill_refusal(MeshReport{}, f).find("encloses no lattice point"), std::string::npos);
}

TEST(FillInside, SamePointsOnOneAndTwoThreads) {
  const MeshBvh bvh(test::torus(1.0, 0.4, 48, 24));
  auto run = [&](int threads) {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
    return fill_inside(bvh, Eigen::Vector3d::Zero(), 0.05).points;
  };
  EXPECT_EQ(run(1), run(2));
}

TEST(FillInside, PolygonToTwoPercentOfItsArea) {
  Polygon circle;
  for (int k = 0; k < 200; ++k) {
    const double a = 2 * std::numbers::pi * k / 200;
    circle.points.emplace_back(std::cos(a), std::sin(a));
  }
  const double dx = 0.02;
  const FillResult<2> f = fill_inside(circle, Eigen::Vector2d(0.003, 0.007), dx);
  EXPECT_NEAR(static_cast<double>(f.points.size()) * dx * dx / signed_area(circle), 1.0, 0.02);
  EXPECT_EQ(f.ambiguous, 0u);
}

}  // namespace
}  // namespace wcsph::sim
