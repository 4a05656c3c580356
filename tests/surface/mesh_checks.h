// Test helpers: topology and geometry of an indexed triangle mesh, and particle lattices.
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

namespace wcsph::surface::test {

struct Topology {
  bool edges_manifold = true;  // every undirected edge in exactly two triangles
  bool oriented = true;        // ... once in each direction
  bool all_vertices_used = true;
  bool degenerate_index = false;  // a triangle repeating a vertex index
  long V = 0, E = 0, F = 0;
  int components = 0;
  long euler() const { return V - E + F; }
  bool closed() const {
    return edges_manifold && oriented && all_vertices_used && !degenerate_index;
  }
};

inline Topology topology(const Mesh& m) {
  Topology t;
  t.V = static_cast<long>(m.vertices.size());
  t.F = static_cast<long>(m.triangles.size());
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  std::vector<int> used(m.vertices.size(), 0);
  std::vector<std::uint32_t> parent(m.vertices.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto root = [&](std::uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (const auto& tri : m.triangles) {
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) t.degenerate_index = true;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = tri[k], b = tri[(k + 1) % 3];
      ++directed[{a, b}];
      used[a] = 1;
      parent[root(a)] = root(b);
    }
  }
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> undirected;
  for (const auto& [e, c] : directed) {
    if (c != 1) t.oriented = false;
    const auto rev = directed.find({e.second, e.first});
    if (rev == directed.end() || rev->second != c) t.oriented = false;
    undirected[{std::min(e.first, e.second), std::max(e.first, e.second)}] += c;
  }
  for (const auto& [e, c] : undirected)
    if (c != 2) t.edges_manifold = false;
  t.E = static_cast<long>(undirected.size());
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    if (!used[v]) t.all_vertices_used = false;
    if (root(static_cast<std::uint32_t>(v)) == v && used[v]) ++t.components;
  }
  return t;
}

// Signed volume (positive when wound counter-clockwise seen from outside).
inline double volume(const Mesh& m) {
  double v = 0.0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]].cast<double>(), b = m.vertices[t[1]].cast<double>(),
                          c = m.vertices[t[2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

inline double area(const Mesh& m) {
  double s = 0.0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]].cast<double>(), b = m.vertices[t[1]].cast<double>(),
                          c = m.vertices[t[2]].cast<double>();
    s += 0.5 * (b - a).cross(c - a).norm();
  }
  return s;
}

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

// Cubic lattice points p * dx (integer p) with |p + offset| < radius (in dx), centred at origin.
inline std::vector<Eigen::Vector3f> lattice_ball(double radius, float dx,
                                                 const Eigen::Vector3d& offset = {0.25, 0.1, 0.4}) {
  std::vector<Eigen::Vector3f> x;
  const int m = static_cast<int>(std::ceil(radius)) + 1;
  for (int k = -m; k <= m; ++k)
    for (int j = -m; j <= m; ++j)
      for (int i = -m; i <= m; ++i) {
        const Eigen::Vector3d p = Eigen::Vector3d(i, j, k) + offset;
        if (p.norm() < radius) x.push_back((p * dx).cast<float>());
      }
  return x;
}

// nx * ny * nz particles at (i + 0.5) dx + origin: the water fills [origin, origin + n dx].
inline std::vector<Eigen::Vector3f> lattice_box(int nx, int ny, int nz, float dx,
                                                const Eigen::Vector3f& origin = {0, 0, 0}) {
  std::vector<Eigen::Vector3f> x;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        x.push_back(origin + Eigen::Vector3f(i + 0.5f, j + 0.5f, k + 0.5f) * dx);
  return x;
}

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
