// Meshes the shape tests build (no committed binaries): outward-oriented, closed unless named so.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include "sim/triangle_mesh.h"

namespace wcsph::sim::test {

// Unit sphere by subdividing an icosahedron `levels` times (20 * 4^levels triangles), vertices
// projected onto the sphere.
inline TriangleMesh icosphere(int levels, double radius = 1.0) {
  TriangleMesh m;
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const double v[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                           {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                           {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (const auto& p : v) m.vertices.push_back(Eigen::Vector3d(p[0], p[1], p[2]).normalized());
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto [it, fresh] = mid.try_emplace(key, static_cast<std::uint32_t>(m.vertices.size()));
      if (fresh) m.vertices.push_back((m.vertices[a] + m.vertices[b]).normalized());
      return it->second;
    };
    std::vector<std::array<std::uint32_t, 3>> next;
    next.reserve(4 * m.triangles.size());
    for (const auto& tri : m.triangles) {
      const std::uint32_t a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]),
                          c = midpoint(tri[2], tri[0]);
      next.push_back({tri[0], a, c});
      next.push_back({tri[1], b, a});
      next.push_back({tri[2], c, b});
      next.push_back({a, b, c});
    }
    m.triangles = std::move(next);
  }
  for (auto& p : m.vertices) p *= radius;
  return m;
}

// Axis-aligned box [lo, hi] as 12 triangles.
inline TriangleMesh box_mesh(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k)
    m.vertices.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(),
                            k & 4 ? hi.z() : lo.z());
  // each face as a quad (counter-clockwise seen from outside)
  const std::uint32_t quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                     {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

// Torus about the y axis: ring radius R, tube radius r, n x k quads.
inline TriangleMesh torus(double R, double r, int n, int k) {
  TriangleMesh m;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) {
      const double u = 2 * std::numbers::pi * i / n, v = 2 * std::numbers::pi * j / k;
      const double rho = R + r * std::cos(v);
      m.vertices.emplace_back(rho * std::cos(u), r * std::sin(v), -rho * std::sin(u));
    }
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>((i % n) * k + (j % k)); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

// Volume of the torus mesh above as drawn (polygonal cross-section swept by a polygon): the exact
// enclosed volume is its signed_volume; the smooth torus has 2 pi^2 R r^2.
inline double torus_volume(double R, double r) {
  return 2.0 * std::numbers::pi * std::numbers::pi * R * r * r;
}

// A closed wedge (prism) whose two long faces meet at the x axis at `angle_deg`, seen from outside
// as a sharp concave V opening upwards when `trough` (the solid below and beside the V), else a
// sharp convex knife edge pointing up. Extends `len` along z.
inline TriangleMesh v_trough(double angle_deg, double depth, double width, double len) {
  // a block [-width, width] x [-depth - 1, 0] x [0, len] with a V cut from its top, apex at y =
  // -depth: profile (counter-clockwise, solid inside), then extruded
  const double half = std::tan(0.5 * angle_deg * std::numbers::pi / 180.0) * depth;
  const double prof[7][2] = {
      {-width, -depth - 0.5}, {width, -depth - 0.5}, {width, 0.0}, {half, 0.0},
      {0.0, -depth},          {-half, 0.0},          {-width, 0.0}};
  TriangleMesh m;
  const int np = 7;
  for (int e = 0; e < 2; ++e)
    for (const auto& p : prof) m.vertices.emplace_back(p[0], p[1], e * len);
  auto id = [](int i, int e) { return static_cast<std::uint32_t>(e * 7 + i % 7); };
  for (int i = 0; i < np; ++i) {  // sides: profile counter-clockwise in x-y seen from +z
    m.triangles.push_back({id(i, 0), id(i + 1, 0), id(i + 1, 1)});
    m.triangles.push_back({id(i, 0), id(i + 1, 1), id(i, 1)});
  }
  // caps: z = 0 seen from -z is clockwise in x-y; fan of the profile (star-shaped about the
  // bottom centre: the V and the two shoulders)
  m.vertices.emplace_back(0.0, -depth - 0.25, 0.0);
  m.vertices.emplace_back(0.0, -depth - 0.25, len);
  const std::uint32_t c0 = 14, c1 = 15;
  for (int i = 0; i < np; ++i) {
    m.triangles.push_back({c0, id(i + 1, 0), id(i, 0)});
    m.triangles.push_back({c1, id(i, 1), id(i + 1, 1)});
  }
  return m;
}

}  // namespace wcsph::sim::test
