// Axes of exported files. The solver is y-up; Blender and Houdini scenes are z-up and their PLY
// importers have no axis option, so exports can be turned by the proper rotation of +90 degrees
// about x, (x, y, z) -> (x, -z, y): height y lands on z and handedness is kept, so triangle
// winding and normals stay outward.
#pragma once

#include <Eigen/Core>

namespace wcsph::scenes {

enum class UpAxis { kY, kZ };

inline Eigen::Vector3f to_file_axes(const Eigen::Vector3f& v, UpAxis up) {
  return up == UpAxis::kY ? v : Eigen::Vector3f(v.x(), -v.z(), v.y());
}

inline Eigen::Vector3f from_file_axes(const Eigen::Vector3f& v, UpAxis up) {
  return up == UpAxis::kY ? v : Eigen::Vector3f(v.x(), v.z(), -v.y());
}

inline const char* up_axis_name(UpAxis up) {
  return up == UpAxis::kY ? "y" : "z";
}

}  // namespace wcsph::scenes
