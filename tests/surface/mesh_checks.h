// Test helpers of the surface tests: normals and flatness of a mesh, jittered lattices. The
// measures shared with `wcsph study` (volume, topology, lattice shapes) are in validation/.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

#include "mesh/mesh.h"
#include "validation/lattice_shapes.h"
#include "validation/mesh_topology.h"
#include "validation/mesh_volume.h"

namespace wcsph::surface::test {

// Fraction of triangles whose geometric normal agrees with the mean of their vertex normals.
inline double normals_agree(const Mesh& m) {
  long ok = 0, total = 0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3f a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
    const Eigen::Vector3f fn = (b - a).cross(c - a);
    if (fn.norm() < 1e-12f) continue;
    ++total;
    if (fn.dot(m.normals[t[0]] + m.normals[t[1]] + m.normals[t[2]]) > 0.0f) ++ok;
  }
  return total ? double(ok) / total : 0.0;
}

// Lattice offset (in dx) that puts no particle on a symmetry plane of the marching-cubes grid,
// so a test does not pass by a lucky alignment.
inline const Eigen::Vector3d kOffGrid{0.25, 0.1, 0.4};

inline void jitter(std::vector<Eigen::Vector3f>& x, float amount, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-amount, amount);
  for (auto& p : x) p += Eigen::Vector3f(u(rng), u(rng), u(rng));
}

}  // namespace wcsph::surface::test

namespace wcsph::surface::test {

// RMS angle (radians) between triangle normals and +y, over triangles whose centroid lies above
// y_min and inside the (x, z) rectangle [lo, hi] (the interior of a flat top face), area-weighted.
inline double rms_angle_to_up(const Mesh& m, float y_min, const Eigen::Vector2f& lo,
                              const Eigen::Vector2f& hi) {
  double sum = 0.0, wsum = 0.0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3f a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
    const Eigen::Vector3f g = (a + b + c) / 3.0f;
    if (g.y() < y_min || g.x() < lo.x() || g.x() > hi.x() || g.z() < lo.y() || g.z() > hi.y())
      continue;
    const Eigen::Vector3f n = (b - a).cross(c - a);
    const double w = n.norm();
    if (w <= 0.0) continue;
    const double ang = std::acos(std::clamp(double(n.y()) / w, -1.0, 1.0));
    sum += 0.5 * w * ang * ang;
    wsum += 0.5 * w;
  }
  return wsum > 0.0 ? std::sqrt(sum / wsum) : -1.0;
}

// Largest |y - y0| of vertices with (x, z) inside [lo, hi].
inline double half_thickness(const Mesh& m, float y0, const Eigen::Vector2f& lo,
                             const Eigen::Vector2f& hi) {
  double t = 0.0;
  for (const auto& v : m.vertices)
    if (v.x() >= lo.x() && v.x() <= hi.x() && v.z() >= lo.y() && v.z() <= hi.y())
      t = std::max(t, std::abs(double(v.y()) - y0));
  return t;
}

}  // namespace wcsph::surface::test
