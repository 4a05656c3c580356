// The closed cube [lo, lo + side]^3 as 12 triangles wound counter-clockwise seen from outside.
#pragma once

#include <cstdint>

#include "mesh/mesh.h"

namespace wcsph::validation::test {

inline Mesh cube_mesh(float lo = 1.0f, float side = 1.0f) {
  Mesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(lo + side * (i & 1), lo + side * ((i >> 1) & 1),
                            lo + side * ((i >> 2) & 1));
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[1]), std::uint32_t(q[2])});
    m.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[2]), std::uint32_t(q[3])});
  }
  return m;
}

}  // namespace wcsph::validation::test
