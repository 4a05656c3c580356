#include "validation/mesh_volume.h"

#include <Eigen/Geometry>

namespace wcsph::validation {

namespace {
// Calls f(a, b, c) with each triangle's corners in double precision, in triangle order.
template <class F>
void for_each_triangle(const Mesh& mesh, F&& f) {
  for (const auto& t : mesh.triangles)
    f(mesh.vertices[t[0]].cast<double>().eval(), mesh.vertices[t[1]].cast<double>().eval(),
      mesh.vertices[t[2]].cast<double>().eval());
}
}  // namespace

double mesh_volume(const Mesh& mesh) {
  double v = 0.0;
  for_each_triangle(mesh, [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                              const Eigen::Vector3d& c) { v += a.dot(b.cross(c)); });
  return v / 6.0;
}

double mesh_area(const Mesh& mesh) {
  double s = 0.0;
  for_each_triangle(
      mesh, [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
        s += 0.5 * (b - a).cross(c - a).norm();
      });
  return s;
}

}  // namespace wcsph::validation
