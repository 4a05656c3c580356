// Mesh volume and area against shapes whose answer is known exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "tests/validation/cube_mesh.h"
#include "validation/mesh_volume.h"

namespace wcsph::validation {
namespace {

// Off the origin, so the divergence-theorem sum is not trivially 0 term by term.
TEST(MeshVolume, CubeHasItsVolumeAndArea) {
  const Mesh m = test::cube_mesh(1.0f, 2.0f);
  EXPECT_NEAR(mesh_volume(m), 8.0, 1e-12);
  EXPECT_NEAR(mesh_area(m), 24.0, 1e-12);
}

TEST(MeshVolume, InwardWindingGivesTheNegativeVolume) {
  Mesh m = test::cube_mesh();
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  EXPECT_NEAR(mesh_volume(m), -1.0, 1e-12);
  EXPECT_NEAR(mesh_area(m), 6.0, 1e-12);
}

// The corner tetrahedron of the unit cube: volume 1/6, area 3/2 + sqrt(3)/2.
TEST(MeshVolume, Tetrahedron) {
  Mesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  EXPECT_NEAR(mesh_volume(m), 1.0 / 6.0, 1e-12);
  EXPECT_NEAR(mesh_area(m), 1.5 + 0.5 * std::sqrt(3.0), 1e-7);
}

TEST(MeshVolume, EmptyMeshIsZero) {
  EXPECT_EQ(mesh_volume(Mesh{}), 0.0);
  EXPECT_EQ(mesh_area(Mesh{}), 0.0);
}

}  // namespace
}  // namespace wcsph::validation
