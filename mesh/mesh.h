// The hand-off type between surface reconstruction and rendering: an indexed triangle mesh. It
// lives apart from both, so render/ depends on the type and not on the surface library.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace wcsph {

struct Mesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3f> normals;  // unit, per vertex, pointing out of the water
  std::vector<std::array<std::uint32_t, 3>> triangles;  // counter-clockwise seen from outside

  bool empty() const { return triangles.empty(); }
};

}  // namespace wcsph
