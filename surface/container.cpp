#include "surface/container.h"

#include <algorithm>
#include <limits>

namespace wcsph::surface {

float Container::clearance(const Eigen::Vector3f& x) const {
  float d = std::numeric_limits<float>::infinity();
  if (tank) {
    for (int a = 0; a < 3; ++a) {
      d = std::min(d, x[a] - tank->min[a]);
      if (a != 1) d = std::min(d, tank->max[a] - x[a]);  // open top
    }
  }
  for (const AlignedBox& b : obstacles) {
    float out = -std::numeric_limits<float>::infinity();
    for (int a = 0; a < 3; ++a) out = std::max({out, b.min[a] - x[a], x[a] - b.max[a]});
    d = std::min(d, out);
  }
  return d;
}

}  // namespace wcsph::surface
