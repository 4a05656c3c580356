// TriangleMesh: the scene keys' transform (order scale, rotate, translate; extrinsic x-y-z Euler
// angles) and the checks (degenerate triangles, open, non-manifold and misoriented edges, bounds).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "sim/triangle_mesh.h"
#include "test_meshes.h"

namespace wcsph::sim {
namespace {

TEST(MeshTransform, ScaleThenRotateThenTranslate) {
  MeshTransform t;
  t.scale = {2.0, 3.0, 4.0};
  t.rotate_deg = {0.0, 0.0, 90.0};  // about z: x -> y
  t.translate = {10.0, 20.0, 30.0};
  const Eigen::Vector3d p = t.apply({1.0, 1.0, 1.0});  // scaled (2, 3, 4), rotated (-3, 2, 4)
  EXPECT_NEAR(p.x(), 7.0, 1e-12);
  EXPECT_NEAR(p.y(), 22.0, 1e-12);
  EXPECT_NEAR(p.z(), 34.0, 1e-12);
}

TEST(MeshTransform, EulerAnglesTurnAboutFixedXThenYThenZ) {
  MeshTransform t;
  t.rotate_deg = {90.0, 0.0, 90.0};  // R = Rz(90) Rx(90)
  // x: Rx keeps it, Rz turns it to y; y: Rx turns it to z, Rz keeps it
  EXPECT_LT((t.apply({1, 0, 0}) - Eigen::Vector3d(0, 1, 0)).norm(), 1e-12);
  EXPECT_LT((t.apply({0, 1, 0}) - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
  t.rotate_deg = {0.0, 90.0, 0.0};  // about y: z -> x
  EXPECT_LT((t.apply({0, 0, 1}) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);
}

TEST(MeshTransform, MirroringKeepsTheNormalsOutward) {
  const TriangleMesh cube = test::box_mesh({0, 0, 0}, {1, 1, 1});
  MeshTransform t;
  t.scale = {-2.0, 1.0, 1.0};
  const TriangleMesh m = transformed(cube, t);
  EXPECT_NEAR(signed_volume(m), 2.0, 1e-12);
  t.scale = {-1.0, -1.0, 1.0};  // a rotation by 180 degrees: nothing to flip
  EXPECT_NEAR(signed_volume(transformed(cube, t)), 1.0, 1e-12);
  t.scale = {0.0, 1.0, 1.0};
  EXPECT_THROW(transformed(cube, t), std::invalid_argument);
  t.scale = {1.0, 1.0, 1.0};
  t.rotate_deg.x() = std::nan("");
  EXPECT_THROW(transformed(cube, t), std::invalid_argument);
}

TEST(MeshReport, ClosedSphereAndCube) {
  const MeshReport s = inspect(test::icosphere(3));
  EXPECT_EQ(s.triangles, 1280u);
  EXPECT_EQ(s.edges, 1920u);  // 3 F / 2
  EXPECT_TRUE(s.closed());
  EXPECT_EQ(s.misoriented_edges, 0u);
  EXPECT_EQ(s.degenerate, 0u);
  EXPECT_NEAR(s.lo.minCoeff(), -1.0, 1e-12);
  EXPECT_NEAR(s.hi.maxCoeff(), 1.0, 1e-12);
  const MeshReport c = inspect(test::box_mesh({0, 0, 0}, {1, 2, 3}));
  EXPECT_EQ(c.edges, 18u);
  EXPECT_TRUE(c.closed());
  EXPECT_EQ(c.hi, Eigen::Vector3d(1, 2, 3));
}

TEST(MeshReport, CountsHolesFlipsNonManifoldAndDegenerateTriangles) {
  TriangleMesh m = test::icosphere(2);
  m.triangles.erase(m.triangles.begin());             // a hole of one triangle: its 3 edges open
  std::swap(m.triangles[10][1], m.triangles[10][2]);  // a flipped triangle
  m.vertices.push_back({0.0, 5.0, 0.0});  // a fin on an edge: two free edges, one shared by 3
  m.triangles.push_back(
      {m.triangles[40][0], m.triangles[40][1], static_cast<std::uint32_t>(m.vertices.size() - 1)});
  m.vertices.push_back(m.vertices[5]);
  m.triangles.push_back({5, 5, 7});  // degenerate (a repeated corner)
  m.triangles.push_back({static_cast<std::uint32_t>(m.vertices.size() - 1), 5, 7});  // zero area
  const MeshReport r = inspect(m);
  EXPECT_EQ(r.degenerate, 2u);
  EXPECT_EQ(r.open_edges, 5u);  // the hole's rim, and the fin's free edges
  EXPECT_EQ(r.non_manifold_edges, 1u);
  EXPECT_EQ(r.misoriented_edges, 3u);
  EXPECT_FALSE(r.closed());
  EXPECT_NE(r.summary().find("open edges"), std::string::npos);
  EXPECT_EQ(without_degenerate(m).size(), m.size() - 2);
}

TEST(MeshReport, RefusesIndicesOutOfRangeAndNonFiniteVertices) {
  TriangleMesh m = test::box_mesh({0, 0, 0}, {1, 1, 1});
  m.triangles.push_back({0, 1, 8});
  EXPECT_THROW(inspect(m), std::invalid_argument);
  m.triangles.pop_back();
  m.vertices[3].x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(inspect(m), std::invalid_argument);
}

TEST(MeshReport, InsideOutMeshIsTurnedOutward) {
  TriangleMesh m = test::icosphere(2);
  for (auto& t : m.triangles) std::swap(t[0], t[1]);
  EXPECT_LT(signed_volume(m), 0.0);
  EXPECT_GT(signed_volume(oriented_outward(m)), 4.0);  // 4.19 less the facets
}

}  // namespace
}  // namespace wcsph::sim
