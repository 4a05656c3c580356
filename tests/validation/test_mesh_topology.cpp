// Mesh topology: a closed cube, and each defect the checks exist to catch.
#include <gtest/gtest.h>

#include <cstdint>
#include <utility>

#include "tests/validation/cube_mesh.h"
#include "validation/mesh_topology.h"

namespace wcsph::validation {
namespace {

TEST(MeshTopology, CubeIsAClosedSphere) {
  const Topology t = mesh_topology(test::cube_mesh());
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.V, 8);
  EXPECT_EQ(t.E, 18);
  EXPECT_EQ(t.F, 12);
  EXPECT_EQ(t.euler(), 2);
  EXPECT_EQ(t.components, 1);
}

TEST(MeshTopology, TwoCubesAreTwoComponents) {
  Mesh m = test::cube_mesh(0.0f);
  const Mesh b = test::cube_mesh(5.0f);
  const auto offset = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto t : b.triangles) m.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  const Topology t = mesh_topology(m);
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.components, 2);
  EXPECT_EQ(t.euler(), 4);
}

TEST(MeshTopology, AHoleIsNotManifold) {
  Mesh m = test::cube_mesh();
  m.triangles.pop_back();
  const Topology t = mesh_topology(m);
  EXPECT_FALSE(t.edges_manifold);
  EXPECT_FALSE(t.closed());
  EXPECT_EQ(t.euler(), 1);  // a disc
}

TEST(MeshTopology, AFlippedTriangleIsNotOriented) {
  Mesh m = test::cube_mesh();
  std::swap(m.triangles[3][1], m.triangles[3][2]);
  const Topology t = mesh_topology(m);
  EXPECT_TRUE(t.edges_manifold);
  EXPECT_FALSE(t.oriented);
  EXPECT_FALSE(t.closed());
}

TEST(MeshTopology, UnusedVertexAndRepeatedIndexAreCaught) {
  Mesh m = test::cube_mesh();
  m.vertices.emplace_back(9.0f, 9.0f, 9.0f);
  EXPECT_FALSE(mesh_topology(m).all_vertices_used);
  EXPECT_FALSE(mesh_topology(m).closed());
  Mesh d = test::cube_mesh();
  d.triangles.push_back({0, 0, 1});
  EXPECT_TRUE(mesh_topology(d).degenerate_index);
  EXPECT_FALSE(mesh_topology(d).closed());
}

}  // namespace
}  // namespace wcsph::validation
