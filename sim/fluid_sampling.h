// The fluid blocks filled with the start lattice.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "sim/box_geometry.h"

namespace wcsph::sim {

// A block side holds floor(side / dx + kLatticeSlack) rows: a side of a whole number of dx
// written in decimal (0.3 / 0.01 = 29.999...) still gets all its rows.
inline constexpr double kLatticeSlack = 1e-6;

// Lattice inside each fluid block, first particle dx/2 from the block's min corner; x fastest.
template <int D, class F>
void generate_fluid(const Config& c, F&& emit) {
  const double dx = c.spacing;
  for (const Box& b : c.fluid_blocks) {
    std::array<long, 3> n{1, 1, 1};
    for (int d = 0; d < D; ++d)
      n[d] =
          std::max(0L, static_cast<long>(std::floor((b.max[d] - b.min[d]) / dx + kLatticeSlack)));
    for (long k = 0; k < n[2]; ++k)
      for (long j = 0; j < n[1]; ++j)
        for (long i = 0; i < n[0]; ++i) {
          VecD<D> p;
          const long idx[3] = {i, j, k};
          for (int d = 0; d < D; ++d) p[d] = b.min[d] + (static_cast<double>(idx[d]) + 0.5) * dx;
          bool blocked = false;
          for (const Box& o : c.obstacles) blocked = blocked || inside_box<D>(p, o);
          if (!blocked) emit(p, b);
        }
  }
}

}  // namespace wcsph::sim
