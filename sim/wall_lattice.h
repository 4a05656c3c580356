// The wall samples of the lattice walls (WallModel::kAdamiLattice): the fluid lattice continued
// into the walls.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "sim/box_geometry.h"

namespace wcsph::sim {

// At most this many wall rows (a support of 64 dx is far beyond any smoothing_ratio the config
// allows), and the slack that keeps a support of a whole number of rows from rounding up.
inline constexpr long kMaxWallRows = 64;
inline constexpr double kWallRowSlack = 1e-9;

// Wall samples of the lattice model (WallModel::kAdamiLattice): each body is cut into cells of
// spacing s_d = extent_d / round(extent_d / dx) (dx on a box that fits the lattice) and a sample
// sits at the centre of every cell within L cells of a wall face, L the rows the support reaches
// from a particle on the face (2 at h = 1.2 dx). The samples continue the fluid lattice (first
// fluid row dx/2 in front of the face, wall rows dx/2, 3dx/2 behind it) and fill edges and corners
// exactly, concave (tank) and convex (obstacle) alike, so each sample's volume is its cell's and a
// fluid particle on the start lattice sums the full lattice. The tank is the shell of L cells
// around its interior (open top; the side walls rise L cells above it, so a particle at the rim
// still sees a whole wall); an obstacle is the band of its
// cells within L of a face that is not on a tank wall, clipped to the tank and left out where an
// earlier obstacle already holds it (a point inside a box is at least L from the union's surface
// unless that box's own band holds it). emit(p, cell volume).
template <int D, class F>
void generate_wall_lattice(const Config& c, double support, F&& emit) {
  const double dx = c.spacing;
  const VecD<D> tlo = to_vec<D>(c.tank.min), thi = to_vec<D>(c.tank.max);
  auto cells = [&](const Box& b, std::array<long, 3>& n, std::array<double, 3>& sp) {
    double vol = 1.0;
    for (int d = 0; d < D; ++d) {
      n[d] = std::max(1L, std::lround((b.max[d] - b.min[d]) / dx));
      sp[d] = (b.max[d] - b.min[d]) / static_cast<double>(n[d]);
      vol *= sp[d];
    }
    return vol;
  };
  // rows (l + 1/2) s behind the face for l < L: all the support reaches from the face
  auto layers = [&](const std::array<double, 3>& sp) {
    double smin = sp[0];
    for (int d = 1; d < D; ++d) smin = std::min(smin, sp[d]);
    return std::clamp(static_cast<long>(std::ceil(support / smin - 0.5 - kWallRowSlack)), 1L,
                      kMaxWallRows);
  };
  {
    std::array<long, 3> n{1, 1, 1};
    std::array<double, 3> sp{0, 0, 0};
    const double vol = cells(c.tank, n, sp);
    const long L = layers(sp);
    std::array<long, 3> i0{0, 0, 0}, i1{0, 0, 0};
    for (int d = 0; d < D; ++d) {
      i0[d] = -L;
      i1[d] = n[d] + L - 1;
    }
    for (long k = i0[2]; k <= i1[2]; ++k)
      for (long j = i0[1]; j <= i1[1]; ++j)
        for (long i = i0[0]; i <= i1[0]; ++i) {
          const long idx[3] = {i, j, k};
          bool outside = false;
          VecD<D> p;
          for (int d = 0; d < D; ++d) {
            outside = outside || idx[d] < 0 || (d != 1 && idx[d] >= n[d]);  // no lid
            p[d] = c.tank.min[d] + (static_cast<double>(idx[d]) + 0.5) * sp[d];
          }
          if (outside) emit(p, vol);
        }
  }
  for (std::size_t o = 0; o < c.obstacles.size(); ++o) {
    const Box& b = c.obstacles[o];
    std::array<long, 3> n{1, 1, 1};
    std::array<double, 3> sp{0, 0, 0};
    const double vol = cells(b, n, sp);
    const long L = layers(sp);
    std::array<bool, 3> open_lo{true, true, true}, open_hi{true, true, true};
    for (int d = 0; d < D; ++d) {
      open_lo[d] = !(b.min[d] <= tlo[d]);  // a face on (or beyond) a tank wall is no face
      open_hi[d] = d == 1 || !(b.max[d] >= thi[d]);
    }
    for (long k = 0; k < n[2]; ++k)
      for (long j = 0; j < n[1]; ++j)
        for (long i = 0; i < n[0]; ++i) {
          const long idx[3] = {i, j, k};
          bool band = false, inside = true;
          VecD<D> p;
          for (int d = 0; d < D; ++d) {
            band = band || (open_lo[d] && idx[d] < L) || (open_hi[d] && idx[d] >= n[d] - L);
            p[d] = b.min[d] + (static_cast<double>(idx[d]) + 0.5) * sp[d];
            inside = inside && p[d] > tlo[d] && (d == 1 || p[d] < thi[d]);
          }
          for (std::size_t q = 0; q < o && band && inside; ++q)  // sampled by an earlier box
            inside = !inside_box<D>(p, c.obstacles[q]);
          if (band && inside) emit(p, vol);
        }
  }
}

}  // namespace wcsph::sim
