// The mesh clipped to the container: water pressed against the tank's walls gives a mesh
// with no vertex outside the walls (the open top excepted) or inside an obstacle by more than
// 0.1 dx, still closed and oriented, with vertex normals agreeing with the winding; without the
// container the same particles' mesh crosses the walls (so the check can fail).
#include <gtest/gtest.h>

#include <algorithm>

#include "surface/reconstruct.h"
#include "tests/surface/mesh_checks.h"

namespace wcsph::surface {
namespace {

constexpr float kDx = 0.02f;
constexpr float kRho = 1000.0f;

// Water in the tank's -x, -z corner, the outer layer pressed to 0.1 dx from the walls, as
// particles are in the solver, up to y = 0.3 above the tank's top at 0.2 (the open top).
std::vector<Eigen::Vector3f> pressed_block() {
  std::vector<Eigen::Vector3f> x = validation::lattice_box(10, 15, 10, kDx);
  for (auto& p : x)
    for (int a : {0, 2})
      if (p[a] < kDx) p[a] = 0.1f * kDx;
  test::jitter(x, 0.1f * kDx, 7);
  return x;
}

Container tank_with_obstacle() {
  Container c;
  c.tank = AlignedBox{{0, 0, 0}, {0.4f, 0.2f, 0.4f}};
  c.obstacles.push_back(AlignedBox{{0.15f, 0.0f, 0.05f}, {0.3f, 0.1f, 0.15f}});
  return c;
}

Mesh run(const std::vector<Eigen::Vector3f>& x, const Container& c, Method method) {
  ParticleInput in;
  in.positions = x;
  in.mass = kRho * kDx * kDx * kDx;
  in.rest_density = kRho;
  in.spacing = kDx;
  in.container = c;
  Params p;
  p.method = method;
  return reconstruct(in, p);
}

// Largest distance of a vertex beyond a side wall or the floor, or into an obstacle.
float worst_intrusion(const Mesh& m, const Container& c) {
  float worst = 0.0f;
  for (const auto& v : m.vertices) {
    for (int a = 0; a < 3; ++a) {
      worst = std::max(worst, c.tank->min[a] - v[a]);
      if (a != 1) worst = std::max(worst, v[a] - c.tank->max[a]);
    }
    for (const AlignedBox& b : c.obstacles) {
      float depth = std::numeric_limits<float>::infinity();
      for (int a = 0; a < 3; ++a) depth = std::min({depth, v[a] - b.min[a], b.max[a] - v[a]});
      worst = std::max(worst, depth);
    }
  }
  return worst;
}

void expect_clipped(Method method) {
  const auto x = pressed_block();
  const Container c = tank_with_obstacle();
  const Mesh free = run(x, Container{}, method);
  EXPECT_GT(worst_intrusion(free, c), 0.1f * kDx) << "unclipped, the mesh crosses the walls";
  const Mesh m = run(x, c, method);
  ASSERT_FALSE(m.empty());
  EXPECT_LE(worst_intrusion(m, c), 0.1f * kDx);
  const auto top = std::max_element(m.vertices.begin(), m.vertices.end(),
                                    [](const auto& a, const auto& b) { return a.y() < b.y(); });
  EXPECT_GT(top->y(), c.tank->max.y()) << "above the open top the water may rise";
  const validation::Topology t = validation::mesh_topology(m);
  EXPECT_TRUE(t.closed()) << "clipping the field keeps the mesh watertight";
  EXPECT_EQ(test::normals_agree(m), 1.0) << "every face's normal agrees with its winding";
  EXPECT_GT(validation::mesh_volume(m), 0.0);
}

TEST(Container, IsotropicMeshStaysInsideTheWallsAndOutOfObstacles) {
  expect_clipped(Method::kIsotropic);
}

TEST(Container, AnisotropicMeshStaysInsideTheWallsAndOutOfObstacles) {
  expect_clipped(Method::kAnisotropic);
}

}  // namespace
}  // namespace wcsph::surface
