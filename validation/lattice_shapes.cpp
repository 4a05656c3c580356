#include "validation/lattice_shapes.h"

#include <cmath>

namespace wcsph::validation {

std::vector<Eigen::Vector3f> lattice_ball(double radius, double dx, const Eigen::Vector3d& offset) {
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

std::vector<Eigen::Vector3f> lattice_box(int nx, int ny, int nz, float dx,
                                         const Eigen::Vector3f& origin) {
  std::vector<Eigen::Vector3f> x;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        x.push_back(origin + Eigen::Vector3f(i + 0.5f, j + 0.5f, k + 0.5f) * dx);
  return x;
}

}  // namespace wcsph::validation
