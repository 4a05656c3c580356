// Small helpers between the Config's 3D boxes and the solver's D-dimensional vectors.
#pragma once

#include <Eigen/Core>

#include "sim/neighbor_grid.h"
#include "sim/simulation.h"

namespace wcsph::sim {

template <int D>
VecD<D> to_vec(const Eigen::Vector3d& v) {
  return v.head<D>();
}

// strictly inside b
template <int D>
bool inside_box(const VecD<D>& p, const Box& b) {
  for (int d = 0; d < D; ++d)
    if (!(p[d] > b.min[d] && p[d] < b.max[d])) return false;
  return true;
}

}  // namespace wcsph::sim
