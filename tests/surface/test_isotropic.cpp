// Isotropic colour field + marching cubes: closed, oriented meshes whose volume and area
// match the analytic shapes, and results independent of the thread count.
#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>

#include "surface/reconstruct.h"
#include "tests/surface/mesh_checks.h"

namespace wcsph::surface {
namespace {

constexpr float kDx = 0.02f;
constexpr float kRho = 1000.0f;

Mesh run(const std::vector<Eigen::Vector3f>& x, const Params& p = {}) {
  ParticleInput in;
  in.positions = x;
  in.mass = kRho * kDx * kDx * kDx;
  in.rest_density = kRho;
  in.spacing = kDx;
  return reconstruct(in, p);
}

void expect_closed_sphere_topology(const Mesh& m) {
  const validation::Topology t = validation::mesh_topology(m);
  EXPECT_TRUE(t.edges_manifold);
  EXPECT_TRUE(t.oriented);
  EXPECT_TRUE(t.all_vertices_used);
  EXPECT_FALSE(t.degenerate_index);
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.euler(), 2);
}

TEST(Isotropic, MethodNoneAndNoParticlesGiveEmptyMesh) {
  Params p;
  p.method = Method::kNone;
  EXPECT_TRUE(run(validation::lattice_ball(3, kDx, test::kOffGrid), p).empty());
  EXPECT_TRUE(run({}).empty());
}

TEST(Isotropic, BallVolumeAreaAndTopology) {
  const double R = 20.0;
  const auto x = validation::lattice_ball(R, kDx, test::kOffGrid);
  const Mesh m = run(x);
  expect_closed_sphere_topology(m);
  const double r = R * kDx;
  const double v = validation::mesh_volume(m), a = validation::mesh_area(m);
  const double v0 = 4.0 / 3.0 * std::numbers::pi * r * r * r, a0 = 4.0 * std::numbers::pi * r * r;
  std::printf("ball: N %zu (N dx^3 / V %.4f)  V/V0 %.4f  A/A0 %.4f  tris %zu\n", x.size(),
              x.size() * double(kDx) * kDx * kDx / v0, v / v0, a / a0, m.triangles.size());
  EXPECT_NEAR(v / v0, 1.0, 0.03);
  EXPECT_NEAR(a / a0, 1.0, 0.05);
  // outward normals, outward winding
  EXPECT_GT(test::normals_agree(m), 0.999);
  double dot = 0.0, min_dot = 1.0;
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const double d = m.normals[i].dot(m.vertices[i].normalized());
    dot += d;
    min_dot = std::min(min_dot, d);
  }
  EXPECT_GT(dot / m.vertices.size(), 0.95);  // mean cosine to the radial direction
  EXPECT_GT(min_dot, 0.5);
  // no duplicate vertices
  std::set<std::tuple<float, float, float>> uniq;
  for (const auto& v3 : m.vertices) uniq.insert({v3.x(), v3.y(), v3.z()});
  EXPECT_EQ(uniq.size(), m.vertices.size());
}

TEST(Isotropic, BoxVolumeMatchesFluidVolume) {
  const int nx = 30, ny = 20, nz = 16;
  const auto x = validation::lattice_box(nx, ny, nz, kDx, {0.1f, -0.3f, 0.05f});
  const Mesh m = run(x);
  expect_closed_sphere_topology(m);
  const double v0 = double(x.size()) * kDx * kDx * kDx;
  std::printf("box: V/V0 %.4f\n", validation::mesh_volume(m) / v0);
  EXPECT_NEAR(validation::mesh_volume(m) / v0, 1.0, 0.03);
}

TEST(Isotropic, SingleParticleGivesSmallClosedMesh) {
  const Mesh m = run({Eigen::Vector3f(0.313f, -0.071f, 0.0237f)});
  expect_closed_sphere_topology(m);
  ASSERT_FALSE(m.empty());
  for (const auto& v : m.vertices)
    EXPECT_LT((v - Eigen::Vector3f(0.313f, -0.071f, 0.0237f)).norm(), 2.0f * kDx);
  EXPECT_GT(validation::mesh_volume(m), 0.0);
  std::printf("single: V / dx^3 %.4f, tris %zu\n", validation::mesh_volume(m) / (kDx * kDx * kDx),
              m.triangles.size());
}

TEST(Isotropic, TwoFarApartParticlesGiveTwoComponents) {
  const Mesh m = run({Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(10 * kDx, 3 * kDx, 0)});
  const validation::Topology t = validation::mesh_topology(m);
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.components, 2);
  EXPECT_EQ(t.euler(), 4);
}

TEST(Isotropic, IdenticalMeshesWithOneAndTwoThreads) {
  auto x = validation::lattice_ball(12, kDx, test::kOffGrid);
  test::jitter(x, 0.3f * kDx, 7);
  for (int i = 0; i < 200; ++i)
    x.push_back(Eigen::Vector3f(0.5f + 0.013f * i, 0.3f * std::sin(0.1f * i), 0.01f * (i % 17)));
  Mesh m1, m2;
  tbb::task_arena(1).execute([&] { m1 = run(x); });
  tbb::task_arena(2).execute([&] { m2 = run(x); });
  ASSERT_FALSE(m1.empty());
  EXPECT_TRUE(m1.vertices == m2.vertices);
  EXPECT_TRUE(m1.normals == m2.normals);
  EXPECT_TRUE(m1.triangles == m2.triangles);
  EXPECT_TRUE(validation::mesh_topology(m1).closed());
}

TEST(Isotropic, InputDensitiesWhenOwnDensityIsOff) {
  const auto x = validation::lattice_box(12, 10, 8, kDx);
  Params p;
  p.own_density = false;
  ParticleInput in;
  in.positions = x;
  in.mass = kRho * kDx * kDx * kDx;
  in.rest_density = kRho;
  in.spacing = kDx;
  const Mesh rest = reconstruct(in, p);  // no densities: rest density
  const std::vector<float> half(x.size(), 0.5f * kRho);
  in.densities = half;  // twice the volume per particle: a fatter field
  const Mesh fat = reconstruct(in, p);
  EXPECT_TRUE(validation::mesh_topology(rest).closed());
  EXPECT_TRUE(validation::mesh_topology(fat).closed());
  EXPECT_GT(validation::mesh_volume(fat), 1.05 * validation::mesh_volume(rest));
}

TEST(Isotropic, BadInputThrows) {
  const std::vector<Eigen::Vector3f> x{{0, 0, 0}, {kDx, 0, 0}};
  ParticleInput in;
  in.positions = x;
  in.mass = 1.0f;
  in.spacing = kDx;
  const std::vector<float> one(1, kRho);
  in.densities = one;  // wrong size
  EXPECT_THROW(reconstruct(in, Params{}), std::invalid_argument);
  in.densities = {};
  in.spacing = 0.0f;
  EXPECT_THROW(reconstruct(in, Params{}), std::invalid_argument);
  in.spacing = kDx;
  const std::vector<Eigen::Vector3f> bad{{0, std::nanf(""), 0}};
  in.positions = bad;
  EXPECT_THROW(reconstruct(in, Params{}), std::invalid_argument);
}

}  // namespace
}  // namespace wcsph::surface
