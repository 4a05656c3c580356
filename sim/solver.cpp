// Solver<D> implementation, Simulation::create and estimate. See solver.h for the equations.
#include "sim/solver.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <istream>
#include <limits>
#include <ostream>
#include <sstream>
#include <type_traits>

#include "sim/candidates.h"

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace wcsph::sim {
namespace {

constexpr std::size_t kChunk = 256;       // fixed work unit: results never depend on threads
constexpr std::size_t kSearchBlock = 32;  // particles searched before their densities
static_assert(kChunk % kSearchBlock == 0);
constexpr std::uint32_t kBlock = 32;  // neighbours per block of the pair loops
constexpr std::uint32_t kLanes = 8;   // partial sums of the pair loops (one AVX-512 register)
static_assert(kBlock % kLanes == 0);
constexpr double kFixedDtFactor = 2.5;  // fixed_dt above this many limits is refused
constexpr double kClampOffset = 0.25;   // put-back distance inside walls [dx]
constexpr char kMagic[8] = {'W', 'C', 'S', 'P', 'H', 'S', '0', '1'};

template <int D>
VecD<D> to_vec(const Eigen::Vector3d& v) {
  return v.head<D>();
}

// f(chunk, begin, end) over fixed chunks of kChunk indices, in parallel.
template <class F>
void for_chunks(std::size_t n, F&& f) {
  const std::size_t nc = (n + kChunk - 1) / kChunk;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nc), [&](const auto& r) {
    for (std::size_t c = r.begin(); c != r.end(); ++c)
      f(c, c * kChunk, std::min(n, (c + 1) * kChunk));
  });
}

// Sum of f(i) with fixed chunks combined in index order (bitwise independent of threads).
template <class F>
double chunked_sum(std::size_t n, F&& f) {
  std::vector<double> part((n + kChunk - 1) / kChunk, 0.0);
  for_chunks(n, [&](std::size_t c, std::size_t b, std::size_t e) {
    double s = 0.0;
    for (std::size_t i = b; i < e; ++i) s += f(i);
    part[c] = s;
  });
  double s = 0.0;
  for (double p : part) s += p;
  return s;
}

template <class F>
double chunked_max(std::size_t n, F&& f) {
  std::vector<double> part((n + kChunk - 1) / kChunk, 0.0);
  for_chunks(n, [&](std::size_t c, std::size_t b, std::size_t e) {
    double s = 0.0;
    for (std::size_t i = b; i < e; ++i) s = std::max(s, f(i));
    part[c] = s;
  });
  double s = 0.0;
  for (double p : part) s = std::max(s, p);
  return s;
}

bool finite_box(const Box& b, int dim) {
  for (int d = 0; d < dim; ++d)
    if (!std::isfinite(b.min[d]) || !std::isfinite(b.max[d])) return false;
  return true;
}

std::string box_str(const Box& b, int dim) {
  std::ostringstream s;
  s << "[";
  for (int d = 0; d < dim; ++d) s << (d ? ", " : "") << b.min[d];
  s << "]-[";
  for (int d = 0; d < dim; ++d) s << (d ? ", " : "") << b.max[d];
  s << "]";
  return s.str();
}

void validate(const Config& c) {
  auto bad = [](const std::string& m) { throw std::invalid_argument("sim config: " + m); };
  if (c.dimension != 2 && c.dimension != 3) bad("dimension must be 2 or 3");
  const int dim = c.dimension;
  if (!(c.spacing > 0.0) || !std::isfinite(c.spacing)) bad("spacing must be > 0");
  if (!(c.rest_density > 0.0) || !std::isfinite(c.rest_density)) bad("rest_density must be > 0");
  if (!(c.smoothing_ratio >= 0.5 && c.smoothing_ratio <= 4.0))
    bad("smoothing_ratio must be in [0.5, 4]");
  if (!(c.cfl > 0.0 && c.cfl <= 1.0)) bad("cfl must be in (0, 1]");
  if (!(c.sound_factor > 0.0) || !std::isfinite(c.sound_factor)) bad("sound_factor must be > 0");
  if (c.speed_of_sound && (!(*c.speed_of_sound > 0.0) || !std::isfinite(*c.speed_of_sound)))
    bad("speed_of_sound must be > 0");
  if (c.fixed_dt && (!(*c.fixed_dt > 0.0) || !std::isfinite(*c.fixed_dt)))
    bad("fixed_dt must be > 0");
  if (c.viscosity && (!(c.viscosity->alpha >= 0.0) || !std::isfinite(c.viscosity->alpha)))
    bad("viscosity.alpha must be >= 0");
  if (c.surface_tension &&
      (!(c.surface_tension->kappa >= 0.0) || !std::isfinite(c.surface_tension->kappa)))
    bad("surface_tension.kappa must be >= 0");
  for (int d = 0; d < dim; ++d)
    if (!std::isfinite(c.gravity[d])) bad("gravity must be finite");
  if (!finite_box(c.tank, dim)) bad("tank must be finite");
  for (int d = 0; d < dim; ++d)
    if (!(c.tank.max[d] > c.tank.min[d])) bad("tank must have max > min on every axis");
  if (c.fluid_blocks.empty()) bad("at least one fluid block is required");
  double extent = 0.0;  // a plain loop: Eigen's dynamic head() trips GCC 12 (see gravity_norm)
  for (int d = 0; d < dim; ++d) extent = std::max(extent, c.tank.max[d] - c.tank.min[d]);
  const double tol = 1e-9 * extent;
  for (std::size_t b = 0; b < c.fluid_blocks.size(); ++b) {
    const Box& f = c.fluid_blocks[b];
    if (!finite_box(f, dim)) bad("fluid block " + std::to_string(b) + " must be finite");
    for (int d = 0; d < dim; ++d) {
      if (!(f.max[d] > f.min[d]))
        bad("fluid block " + std::to_string(b) + " must have max > min on every axis");
      if (f.min[d] < c.tank.min[d] - tol || f.max[d] > c.tank.max[d] + tol)
        bad("fluid block " + std::to_string(b) + " " + box_str(f, dim) + " lies outside the tank " +
            box_str(c.tank, dim));
    }
  }
  for (std::size_t b = 0; b < c.obstacles.size(); ++b) {
    const Box& o = c.obstacles[b];
    if (!finite_box(o, dim)) bad("obstacle " + std::to_string(b) + " must be finite");
    for (int d = 0; d < dim; ++d)
      if (!(o.max[d] > o.min[d]))
        bad("obstacle " + std::to_string(b) + " must have max > min on every axis");
  }
}

template <int D>
bool inside_box(const VecD<D>& p, const Box& b) {
  for (int d = 0; d < D; ++d)
    if (!(p[d] > b.min[d] && p[d] < b.max[d])) return false;
  return true;
}

// Lattice inside each fluid block, first particle dx/2 from the block's min corner; x fastest.
// Overlapping blocks fill their union once: a point strictly inside an earlier block is left to
// that block. Per row, the x ranges of the earlier blocks that hold the row are merged into
// disjoint open intervals and walked with x, so the cost stays linear in the points.
template <int D, class F>
void generate_fluid(const Config& c, F&& emit) {
  const double dx = c.spacing;
  std::vector<std::pair<double, double>> taken;
  for (std::size_t bi = 0; bi < c.fluid_blocks.size(); ++bi) {
    const Box& b = c.fluid_blocks[bi];
    std::array<long, 3> n{1, 1, 1};
    for (int d = 0; d < D; ++d)
      n[d] = std::max(0L, static_cast<long>(std::floor((b.max[d] - b.min[d]) / dx + 1e-6)));
    for (long k = 0; k < n[2]; ++k)
      for (long j = 0; j < n[1]; ++j) {
        VecD<D> p;
        const long idx[3] = {0, j, k};
        for (int d = 1; d < D; ++d) p[d] = b.min[d] + (static_cast<double>(idx[d]) + 0.5) * dx;
        taken.clear();
        for (std::size_t e = 0; e < bi; ++e) {
          const Box& o = c.fluid_blocks[e];
          bool holds_row = true;
          for (int d = 1; d < D; ++d) holds_row = holds_row && p[d] > o.min[d] && p[d] < o.max[d];
          if (holds_row) taken.emplace_back(o.min[0], o.max[0]);
        }
        std::sort(taken.begin(), taken.end());
        std::size_t merged = 0;
        for (std::size_t r = 1; r < taken.size(); ++r) {
          if (taken[r].first < taken[merged].second)
            taken[merged].second = std::max(taken[merged].second, taken[r].second);
          else
            taken[++merged] = taken[r];
        }
        if (!taken.empty()) taken.resize(merged + 1);
        std::size_t t = 0;
        for (long i = 0; i < n[0]; ++i) {
          p[0] = b.min[0] + (static_cast<double>(i) + 0.5) * dx;
          while (t < taken.size() && taken[t].second <= p[0]) ++t;
          if (t < taken.size() && taken[t].first < p[0]) continue;
          bool blocked = false;
          for (const Box& o : c.obstacles) blocked = blocked || inside_box<D>(p, o);
          if (!blocked) emit(p, b);
        }
      }
  }
}

// Samples of a box surface at spacing ~dx, each lattice point once. With open_top the face at
// max y is left out (the tank). emit(p, side): side[d] = -1 / +1 if p lies on the min / max face
// of axis d, else 0 (an edge or corner sample lies on several faces).
using Side = std::array<int, 3>;
template <int D, class F>
void sample_box(const Box& b, double dx, bool open_top, F&& emit) {
  std::array<long, 3> n{0, 0, 0};
  std::array<double, 3> s{0, 0, 0};
  for (int d = 0; d < D; ++d) {
    n[d] = std::max(1L, std::lround((b.max[d] - b.min[d]) / dx));
    s[d] = (b.max[d] - b.min[d]) / static_cast<double>(n[d]);
  }
  auto at = [&](long i, long j, long k) {
    VecD<D> p;
    const long idx[3] = {i, j, k};
    Side side{0, 0, 0};
    for (int d = 0; d < D; ++d) {
      p[d] = idx[d] == n[d] ? b.max[d] : b.min[d] + static_cast<double>(idx[d]) * s[d];
      side[d] = idx[d] == 0 ? -1 : (idx[d] == n[d] ? 1 : 0);
    }
    if (open_top && side[1] == 1) side[1] = 0;  // the open top is no face
    emit(p, side);
  };
  const long top_j = open_top ? n[1] : n[1] - 1;  // last j of the side walls
  if constexpr (D == 2) {
    for (long i = 0; i <= n[0]; ++i) at(i, 0, 0);
    if (!open_top)
      for (long i = 0; i <= n[0]; ++i) at(i, n[1], 0);
    for (long j = 1; j <= top_j; ++j) {
      at(0, j, 0);
      at(n[0], j, 0);
    }
  } else {
    for (long k = 0; k <= n[2]; ++k)
      for (long i = 0; i <= n[0]; ++i) at(i, 0, k);
    if (!open_top)
      for (long k = 0; k <= n[2]; ++k)
        for (long i = 0; i <= n[0]; ++i) at(i, n[1], k);
    for (long j = 1; j <= top_j; ++j) {
      for (long k = 0; k <= n[2]; ++k) {
        at(0, j, k);
        at(n[0], j, k);
      }
      for (long i = 1; i < n[0]; ++i) {
        at(i, j, 0);
        at(i, j, n[2]);
      }
    }
  }
}

// Boundary samples: the tank (floor + side walls, open top) and every obstacle surface, clipped
// to the tank grown by the kernel support. The layer sits `offset` behind each wall face (see
// wall_layer), so the tank samples lie outside the tank and obstacle samples inside the box.
// A convex edge or corner of an obstacle would be rounded off by the offset layer (its edge
// samples lie offset sqrt(2) behind the sharp edge, and fast flow around it cuts into the box):
// each edge / corner sample gets a twin on the diagonal, `offset` behind the sharp edge / corner,
// so the box's standoff is as thick there as on a face. A face of the box on a tank wall (a box
// standing on the floor) is not sampled and the box's other faces run down to the wall's layer.
// emit(p, side) as sample_box.
template <int D, class F>
void generate_boundary(const Config& c, double support, double offset, F&& emit) {
  const VecD<D> lo = to_vec<D>(c.tank.min).array() - support;
  const VecD<D> hi = to_vec<D>(c.tank.max).array() + support;
  Box tank = c.tank;
  for (int d = 0; d < D; ++d) {
    tank.min[d] -= offset;
    if (d != 1) tank.max[d] += offset;
  }
  sample_box<D>(tank, c.spacing, true, emit);
  const VecD<D> tlo = to_vec<D>(c.tank.min), thi = to_vec<D>(c.tank.max);
  for (const Box& orig : c.obstacles) {
    Box o = orig;
    Side open{0, 0, 0};  // faces on (or beyond) a tank wall: else fluid creeps under the face
                         // layer, which would end `offset` above the floor
    for (int d = 0; d < D; ++d) {
      const double mid = 0.5 * (o.min[d] + o.max[d]);
      o.min[d] = std::min(o.min[d] + offset, mid);
      o.max[d] = std::max(o.max[d] - offset, mid);
      if (orig.min[d] <= tlo[d]) o.min[d] = tlo[d] - offset, open[d] = -1;
      if (d != 1 && orig.max[d] >= thi[d]) o.max[d] = thi[d] + offset, open[d] = 1;
    }
    auto keep = [&](const VecD<D>& p) {
      return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
    };
    sample_box<D>(o, c.spacing, false, [&](const VecD<D>& p, const Side& side) {
      if (!keep(p)) return;
      for (int d = 0; d < D; ++d)
        if (open[d] != 0 && side[d] == open[d]) return;
      emit(p, side);
      int faces = 0;
      for (int d = 0; d < D; ++d) faces += side[d] != 0;
      if (faces < 2) return;
      // twin on the diagonal; none where the sharp edge lies on or outside a tank wall
      const double in = offset / std::sqrt(static_cast<double>(faces));
      VecD<D> q = p;
      for (int d = 0; d < D; ++d) {
        if (side[d] == 0) continue;
        const double edge = side[d] < 0 ? orig.min[d] : orig.max[d];
        if (!(edge > tlo[d] && edge < thi[d])) return;
        q[d] = edge - side[d] * in;
      }
      if (keep(q)) emit(q, side);
    });
  }
}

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
    return std::clamp(static_cast<long>(std::ceil(support / smin - 0.5 - 1e-9)), 1L, 64L);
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

// Placement and weight of the single boundary layer (Akinci 2012 eq. 4 volumes times beta, layer
// `offset` behind each wall face), solved on a flat wall for the initial lattice (first fluid row
// dx/2 from the face) so that the wall row is at rest at rest density:
//   density: fluid half-lattice sum + beta sum_k psi_k W_ik = full-lattice sum (Akinci eq. 6);
//   force:   at uniform pressure the fluid push 2 m sum_j grad W_ij . n balances the wall term
//            beta sum_k psi_k grad W_ik . n of Akinci eq. 10.
// With the layer on the face (beta = 1) the wall row starts 57 % over-dense (h = 1.2 dx); with
// only the density matched the wall row must compress ~50 % more than hydrostatic to hold the
// column. Cubic spline, h = 1.2 dx: the layer sits ~1.1 dx behind the face, beta ~ 3.5 (2D), 4
// (3D).
struct WallLayer {
  double offset = 0.0, beta = 1.0;
};

template <int D, class K>
WallLayer wall_layer(const K& kernel, double dx) {
  const int n = static_cast<int>(std::ceil(kernel.support() / dx)) + 1;
  const double vol = std::pow(dx, D);
  auto W = [&](double a, double b, double c) {
    return kernel.W(std::sqrt(a * a + b * b + c * c) * dx);
  };
  auto Gn = [&](double a, double b, double c) {  // d W / d y_i * dx for separation x_i - x_j
    return kernel.grad_factor(std::sqrt(a * a + b * b + c * c) * dx) * b * dx * dx;
  };
  const int kn = D == 3 ? n : 0;
  double full = 0.0, half = 0.0, gf = 0.0, plane0 = 0.0;
  for (int i = -n; i <= n; ++i)
    for (int k = -kn; k <= kn; ++k) {
      plane0 += W(i, 0, k);
      for (int j = -n; j <= n; ++j) {
        full += W(i, j, k) * vol;  // in units of rho0 (m = rho0 dx^D)
        if (j >= 0) {
          half += W(i, j, k) * vol;
          gf += Gn(i, -j, k) * vol;
        }
      }
    }
  const double zoff = D == 3 ? 0.5 : 0.0;
  auto wall = [&](double z, bool grad) {  // sum_k psi_k W (or grad W . n) / rho0, layer at z [dx]
    double s = 0.0;
    for (int i = -n - 1; i <= n; ++i)
      for (int k = (D == 3 ? -kn - 1 : 0); k <= kn; ++k)
        s += grad ? -Gn(i + 0.5, z, k + zoff) : W(i + 0.5, z, k + zoff);
    return s / plane0;
  };
  const double missing = full - half;
  const double target = missing / (2.0 * gf);  // B(z) / |G_b(z)| at the balance
  double lo = 0.5, hi = 0.98 * kernel.support() / dx;
  if (!(missing > 0.0) || !(gf > 0.0)) return {};
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (wall(mid, false) / wall(mid, true) > target ? lo : hi) = mid;
  }
  const double z = 0.5 * (lo + hi);
  return {(z - 0.5) * dx, missing / wall(z, false)};
}

template <int D>
WallLayer wall_layer(const Config& c) {
  const double h = c.smoothing_ratio * c.spacing;
  return c.kernel == KernelType::kCubicSpline ? wall_layer<D>(CubicSplineKernel<D>(h), c.spacing)
                                              : wall_layer<D>(WendlandC2Kernel<D>(h), c.spacing);
}

double gravity_norm(const Config& c) {
  // a plain loop: Eigen's dynamic head().norm() trips GCC 12's -Wmaybe-uninitialized in the AVX-512
  // intrinsics (GCC bug 105593)
  double s = 0.0;
  for (int d = 0; d < c.dimension; ++d) s += c.gravity[d] * c.gravity[d];
  return std::sqrt(s);
}

double water_height(const Config& c) {
  double top = c.tank.min[1];
  for (const Box& b : c.fluid_blocks) top = std::max(top, b.max[1]);
  return top - c.tank.min[1];
}

double sound_speed(const Config& c) {
  if (c.speed_of_sound) return *c.speed_of_sound;
  const double v = std::sqrt(2.0 * gravity_norm(c) * water_height(c));
  if (!(v > 0.0))
    throw std::invalid_argument(
        "sim config: speed of sound is zero (no gravity or no water height): set speed_of_sound");
  return c.sound_factor * v;
}

// Neighbour-grid cell: half the support (rows of the 5^D cells around a particle trimmed to the
// support ball: 147 candidates for 60 neighbours in 3D, 373 with 3^D cells of the support; see
// UniformGrid::for_each_range), or the support when the finer grid would hold more than 2^26
// cells (a tank far larger than its water). Along x the cells are cut kGridXSplit times finer:
// a row of cells along x stays one contiguous run of particles, and its ends come nearer the
// ball (bench_sim's 3D dam break: 155 -> 133 candidates per particle in 21.5 rows, 27.8 -> 26.7
// eight-wide tests, 1.01-1.02x; 4 would need the general query, its reach past the table's 7
// cells). In 2D, whose 5 rows are long, the split measured 0.97x: none.
template <int D>
constexpr int kGridXSplit = D == 3 ? 2 : 1;
template <int D>
double grid_cell(const Config& c) {
  const double support = 2.0 * c.smoothing_ratio * c.spacing;
  double cells = kGridXSplit<D>;
  for (int d = 0; d < D; ++d)
    cells *= std::ceil((c.tank.max[d] - c.tank.min[d] + 2 * support) / (0.5 * support));
  return cells <= static_cast<double>(1u << 26) ? 0.5 * support : support;
}

template <int D>
double mean_neighbours_estimate(const Config& c) {
  const double r = 2.0 * c.smoothing_ratio;  // support in units of dx
  return D == 2 ? std::numbers::pi * r * r : 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

// Per-particle bytes of the fluid arrays (matches Solver::memory_bytes up to vector slack).
template <int D>
std::size_t fluid_bytes(const Config& c) {
  std::size_t b = 3 * sizeof(VecD<D>)             // x, v, a
                  + (2 * D + 2) * sizeof(double)  // FluidState (x, p / rho^2, v, rho)
                  + 3 * sizeof(double)            // rho, p, p / rho^2
                  + 5 * sizeof(std::uint32_t)     // id, list begin / count (fluid, boundary)
                  + 2 * sizeof(std::uint32_t)     // grid order + cell of
                  + sizeof(VecD<D>) + sizeof(double) + sizeof(std::uint32_t);  // reorder scratch
  if (c.density == DensityMethod::kContinuity) b += sizeof(double);
  b += static_cast<std::size_t>(1.5 * mean_neighbours_estimate<D>(c)) * sizeof(std::uint32_t);
  return b;
}

template <int D>
ParticleEstimate estimate_d(const Config& c) {
  ParticleEstimate e;
  generate_fluid<D>(c, [&](const VecD<D>&, const Box&) { ++e.fluid; });
  const double support = 2.0 * c.smoothing_ratio * c.spacing;
  if (c.wall_model == WallModel::kAdamiLattice)
    generate_wall_lattice<D>(c, support, [&](const VecD<D>&, double) { ++e.boundary; });
  else
    generate_boundary<D>(c, support, wall_layer<D>(c).offset,
                         [&](const VecD<D>&, const Side&) { ++e.boundary; });
  const double cell = grid_cell<D>(c);
  double cells = kGridXSplit<D>;
  for (int d = 0; d < D; ++d)
    cells *= std::ceil((c.tank.max[d] - c.tank.min[d] + 2 * support) / cell);
  e.bytes = e.fluid * fluid_bytes<D>(c) +
            e.boundary * (2 * sizeof(VecD<D>) + 2 * sizeof(double) + 2 * sizeof(std::uint32_t) +
                          (c.wall_model == WallModel::kAdamiLattice
                               ? sizeof(double) + 1 + sizeof(std::uint32_t)  // p_w, flag, active
                               : 0)) +
            static_cast<std::size_t>(cells) * (4 * sizeof(std::uint32_t) + 1);
  return e;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

template <int D>
double Solver<D>::StepLimits::min() const {
  return std::min({cfl, force, viscous});
}

template <int D>
Solver<D>::Solver(const Config& config)
    : cfg_(config),
      dx_(config.spacing),
      h_(config.smoothing_ratio * config.spacing),
      mass_(config.rest_density * std::pow(config.spacing, D)),
      rho0_(config.rest_density),
      c_(sound_speed(config)),
      B_(config.rest_density * c_ * c_ / 7.0),
      support2_(4.0 * h_ * h_),
      cubic_(h_),
      wendland_(h_) {
  g_ = to_vec<D>(cfg_.gravity);
  tank_lo_ = to_vec<D>(cfg_.tank.min);
  tank_hi_ = to_vec<D>(cfg_.tank.max);
  if constexpr (D == 2)
    tie_dir_ = Vec(0.6, 0.8);
  else
    tie_dir_ = Vec(0.48, 0.6, 0.64);
  for (const Box& o : cfg_.obstacles) {
    obst_lo_.push_back(to_vec<D>(o.min));
    obst_hi_.push_back(to_vec<D>(o.max));
  }
  if (cfg_.viscosity) visc_coef_ = 2.0 * cfg_.viscosity->alpha * h_ * c_;
  if (cfg_.surface_tension) kappa_ = cfg_.surface_tension->kappa;

  const double support = 2.0 * h_;
  const Vec glo = tank_lo_.array() - support, ghi = tank_hi_.array() + support;
  const double cell = grid_cell<D>(cfg_);
  grid_ = UniformGrid<D>(glo, ghi, cell, kGridXSplit<D>);
  bgrid_ = UniformGrid<D>(glo, ghi, cell, kGridXSplit<D>);
  grid_.prepare_ball(support);
  bgrid_.prepare_ball(support);

  // fluid lattice
  const ParticleEstimate est = estimate_d<D>(cfg_);
  if (est.fluid == 0) throw std::invalid_argument("sim config: the fluid blocks hold no particle");
  if (est.fluid + est.boundary >= (1ull << 31))
    throw std::invalid_argument("sim config: too many particles");
  x_.reserve(est.fluid);
  // hydrostatic start: each layer of a column is compressed to the density the Tait equation gives
  // at its depth, rho(d) = rho0 (1 + 7 g d / c^2)^(1/7); mass conservation moves the layer at depth
  // d to depth ((1 + k d)^(6/7) - 1) / (6 k / 7), k = 7 g / c^2 (no initial acoustic wave)
  const double gy = -g_[1];
  const double k_hyd = 7.0 * gy / (c_ * c_);
  std::vector<double> rho_init;
  rho_init.reserve(est.fluid);
  generate_fluid<D>(cfg_, [&](Vec p, const Box& b) {
    double rho = rho0_;
    if (k_hyd > 0.0) {
      auto depth = [&](double d) {
        return (std::pow(1.0 + k_hyd * d, 6.0 / 7.0) - 1.0) / (6.0 * k_hyd / 7.0);
      };
      const double d = b.max[1] - p[1];
      p[1] = b.min[1] + depth(b.max[1] - b.min[1]) - depth(d);  // the floor stays, the top sinks
      rho = rho0_ * std::pow(1.0 + k_hyd * d, 1.0 / 7.0);
    }
    x_.push_back(p);
    rho_init.push_back(rho);
  });
  const std::size_t n = x_.size();
  v_.assign(n, Vec::Zero());
  a_.assign(n, Vec::Zero());
  rho_.swap(rho_init);
  p_.assign(n, 0.0);
  pr_.assign(n, 0.0);
  if (cfg_.density == DensityMethod::kContinuity) drho_.assign(n, 0.0);
  id_.resize(n);
  for (std::size_t i = 0; i < n; ++i) id_[i] = static_cast<std::uint32_t>(i);
  state_.resize(n);
  chunks_.resize((n + kChunk - 1) / kChunk);
  fbeg_.resize(n);
  fcnt_.resize(n);
  bbeg_.resize(n);
  bcnt_.resize(n);

  // boundary samples in cell order
  std::vector<Vec> raw;
  std::vector<double> raw_vol;
  raw.reserve(est.boundary);
  const bool lattice = cfg_.wall_model == WallModel::kAdamiLattice;
  const WallLayer layer = lattice ? WallLayer{} : wall_layer<D>(cfg_);
  if (lattice) {
    raw_vol.reserve(est.boundary);
    generate_wall_lattice<D>(cfg_, support, [&](const Vec& p, double vol) {
      raw.push_back(p);
      raw_vol.push_back(vol);
    });
  } else {
    generate_boundary<D>(cfg_, support, layer.offset,
                         [&](const Vec& p, const Side&) { raw.push_back(p); });
  }
  bgrid_.build(raw.data(), raw.size());
  bx_.resize(raw.size());
  std::vector<double> bvol(lattice ? raw.size() : 0);
  for (std::size_t k = 0; k < raw.size(); ++k) {
    const std::uint32_t o = bgrid_.order()[k];
    bx_[k] = raw[o];
    if (lattice) bvol[k] = raw_vol[o];
  }
  bgrid_.set_order_identity();
  bpsi_.assign(bx_.size(), 0.0);
  dispatch([&](const auto& kernel, auto, auto, auto) {
    for_chunks(bx_.size(), [&](std::size_t, std::size_t b, std::size_t e) {
      for (std::size_t k = b; k < e; ++k) {
        const Vec xk = bx_[k];
        if (lattice) {
          bpsi_[k] = rho0_ * bvol[k];  // the cell volume
          continue;
        }
        double sum = 0.0;
        bgrid_.for_each_range(xk, support, [&](std::uint32_t lb, std::uint32_t le) {
          for (std::uint32_t l = lb; l < le; ++l) {
            const double r2 = (xk - bx_[l]).squaredNorm();
            if (r2 < support2_) sum += kernel.W(std::sqrt(r2));
          }
        });
        bpsi_[k] = layer.beta * rho0_ / sum;
      }
    });
  });
  if (lattice) {
    bpr_.assign(bx_.size(), 0.0);
    bflag_.assign(bx_.size(), 0);
  }
  bnd_.resize(bx_.size());
  for (std::size_t k = 0; k < bx_.size(); ++k) bnd_[k] = {bx_[k], bpsi_[k]};
  for (int d = 0; d < D; ++d) {
    bc_[d].resize(bx_.size());
    for (std::size_t k = 0; k < bx_.size(); ++k) bc_[d][k] = bx_[k][d];
  }
  bnear_ = bgrid_.cells_near(bx_.data(), bx_.size(), support);

  // forces of the initial state
  dispatch([&](const auto& kernel, auto V, auto S, auto C) {
    this->template evaluate<std::decay_t<decltype(kernel)>, decltype(V)::value, decltype(S)::value,
                            decltype(C)::value>(kernel);
  });
  // continuity: the density rate of the state at rest (the diffusion alone)
  if (cfg_.density == DensityMethod::kContinuity)
    dispatch([&](const auto& kernel, auto, auto, auto) { continuity_rate(kernel); });
  update_extrema();
  check_finite();

  if (cfg_.fixed_dt) {
    const StepLimits lim = step_limits();
    if (*cfg_.fixed_dt > kFixedDtFactor * lim.min()) {
      std::ostringstream m;
      m << "sim config: fixed_dt = " << *cfg_.fixed_dt << " s exceeds the stability limit "
        << lim.min() << " s (CFL " << cfg_.cfl << " h/(c + v_max) = " << lim.cfl
        << " s, force 0.25 sqrt(h/a_max) = " << lim.force << " s) by more than " << kFixedDtFactor
        << "x";
      throw std::invalid_argument(m.str());
    }
  }
}

template <int D>
template <class F>
void Solver<D>::dispatch(F&& f) const {
  auto b2t = [](bool b, auto&& g) {
    if (b)
      g(std::true_type{});
    else
      g(std::false_type{});
  };
  auto with_kernel = [&](const auto& k) {
    b2t(cfg_.viscosity.has_value(), [&](auto V) {
      b2t(cfg_.surface_tension.has_value(), [&](auto S) {
        b2t(cfg_.density == DensityMethod::kContinuity, [&](auto C) { f(k, V, S, C); });
      });
    });
  };
  if (cfg_.kernel == KernelType::kCubicSpline)
    with_kernel(cubic_);
  else
    with_kernel(wendland_);
}

#if defined(__AVX512F__) && defined(__AVX512DQ__)
#define WCSPH_GATHER_AVX512 1
// Eight doubles with the scalar operators, so the kernels (kernels.h) and the pair formulas below
// run on a register with the same operations in the same order as on one double (same bits).
struct V8 {
  __m512d v;
};
inline V8 operator+(V8 a, V8 b) {
  return {_mm512_add_pd(a.v, b.v)};
}
inline V8 operator-(V8 a, V8 b) {
  return {_mm512_sub_pd(a.v, b.v)};
}
inline V8 operator*(V8 a, V8 b) {
  return {_mm512_mul_pd(a.v, b.v)};
}
inline V8 operator/(V8 a, V8 b) {
  return {_mm512_div_pd(a.v, b.v)};
}
inline V8 operator+(double a, V8 b) {
  return {_mm512_add_pd(_mm512_set1_pd(a), b.v)};
}
inline V8 operator-(double a, V8 b) {
  return {_mm512_sub_pd(_mm512_set1_pd(a), b.v)};
}
inline V8 operator*(double a, V8 b) {
  return {_mm512_mul_pd(_mm512_set1_pd(a), b.v)};
}
inline V8 operator/(double a, V8 b) {
  return {_mm512_div_pd(_mm512_set1_pd(a), b.v)};
}
inline V8 operator+(V8 a, double b) {
  return {_mm512_add_pd(a.v, _mm512_set1_pd(b))};
}
inline V8 operator*(V8 a, double b) {
  return {_mm512_mul_pd(a.v, _mm512_set1_pd(b))};
}
// -x flips the sign bit
inline V8 operator-(V8 a) {
  return {_mm512_xor_pd(a.v, _mm512_set1_pd(-0.0))};
}
inline V8 abs(V8 a) {
  return {_mm512_abs_pd(a.v)};
}
// the zero-masked form with a full mask: the plain one trips GCC 12's -Wmaybe-uninitialized
inline V8 sqrt(V8 a) {
  return {_mm512_maskz_sqrt_pd(0xFF, a.v)};
}
inline V8 positive_part(V8 a) {
  return 0.5 * (a + abs(a));
}
inline V8 negative_part(V8 a) {
  return 0.5 * (a - abs(a));
}

// The force loop's gather of eight 3D neighbours: their 64-byte records {x, p/rho^2, v, rho} as
// eight registers, transposed to one register per field; the pair quantities x_ij, |x_ij|^2 (as
// (x^2 + y^2) + z^2), p_j/rho_j^2, (v_i - v_j) . x_ij and rho_j by the scalar loop's operations
// (same bits). False if a pair is closer than sqrt(tiny2) (the scalar loop gives such pairs their
// fixed direction).
struct Gathered8 {
  V8 dx, dy, dz, r2, pr, vx, rho;
};
template <bool kVisc>
inline bool gather8_avx512(const double* base, const std::uint32_t* nb, const double* xi,
                           const double* vi, double tiny2, Gathered8& g) {
  __m512d r[8];
  for (int k = 0; k < 8; ++k) r[k] = _mm512_load_pd(base + 8 * static_cast<std::size_t>(nb[k]));
  __m512d t[8], u[8];
  // the zero-masked forms with a full mask: the plain ones trip GCC 12's -Wmaybe-uninitialized
  const __mmask8 all = 0xFF;
  for (int k = 0; k < 4; ++k) {
    t[2 * k] = _mm512_maskz_unpacklo_pd(all, r[2 * k], r[2 * k + 1]);
    t[2 * k + 1] = _mm512_maskz_unpackhi_pd(all, r[2 * k], r[2 * k + 1]);
  }
  const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
  const __m512i hi = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  for (int h = 0; h < 2; ++h)  // records 0-3 (h = 0) and 4-7 (h = 1)
    for (int k = 0; k < 2; ++k) {
      u[4 * h + k] = _mm512_permutex2var_pd(t[4 * h + k], lo, t[4 * h + 2 + k]);
      u[4 * h + 2 + k] = _mm512_permutex2var_pd(t[4 * h + k], hi, t[4 * h + 2 + k]);
    }
  // field f of the eight records: u[f % 4] (records 0-3) and u[4 + f % 4] (4-7), 256-bit half f / 4
  __m512d f[8];
  for (int k = 0; k < 4; ++k) {
    f[k] = _mm512_maskz_shuffle_f64x2(all, u[k], u[4 + k], 0x44);
    f[4 + k] = _mm512_maskz_shuffle_f64x2(all, u[k], u[4 + k], 0xEE);
  }
  g.dx = {_mm512_sub_pd(_mm512_set1_pd(xi[0]), f[0])};
  g.dy = {_mm512_sub_pd(_mm512_set1_pd(xi[1]), f[1])};
  g.dz = {_mm512_sub_pd(_mm512_set1_pd(xi[2]), f[2])};
  g.r2 = g.dx * g.dx + g.dy * g.dy + g.dz * g.dz;
  if (_mm512_cmp_pd_mask(g.r2.v, _mm512_set1_pd(tiny2), _CMP_LT_OQ)) return false;
  g.pr = {f[3]};
  if constexpr (kVisc) {
    const V8 ux{_mm512_sub_pd(_mm512_set1_pd(vi[0]), f[4])};
    const V8 uy{_mm512_sub_pd(_mm512_set1_pd(vi[1]), f[5])};
    const V8 uz{_mm512_sub_pd(_mm512_set1_pd(vi[2]), f[6])};
    g.vx = ux * g.dx + uy * g.dy + uz * g.dz;
    g.rho = {f[7]};
  }
  return true;
}
#endif

// The fluid pair loops (density sum, force) add into kLanes partial sums, lane l taking the
// neighbours l, l + kLanes, ... of the list (a block's tail adds zeros), then the lanes in this
// fixed tree. The order is the source's, so every build (any vector width) and any thread count
// gives the same bits, and a sum is not one chain of dependent additions.
inline double lane_sum(const double* p) {
  return ((p[0] + p[1]) + (p[2] + p[3])) + ((p[4] + p[5]) + (p[6] + p[7]));
}
inline std::uint32_t lane_round(std::uint32_t n) {
  return (n + kLanes - 1) & ~(kLanes - 1);
}

// Counting sort by cell and reordering of the fluid arrays into that order, every step (the
// gather loops then walk neighbours nearly in memory order). Pressures, density rates and (in a
// step) accelerations are recomputed in the new order before anything reads them; after
// load_state the next kick reads the loaded accelerations, so that call permutes them too.
template <int D>
void Solver<D>::sort_by_cell(bool accelerations) {
  const std::size_t n = x_.size();
  auto& cells = grid_.cells();  // the cells in parallel, the counting sort serial
  cells.resize(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const auto& r) {
    for (std::size_t k = r.begin(); k != r.end(); ++k) cells[k] = grid_.linear(grid_.coords(x_[k]));
  });
  grid_.build_from_cells();
  const auto& ord = grid_.order();
  scratch_vec_.resize(n);
  scratch_d_.resize(n);
  scratch_id_.resize(n);
  auto perm_vec = [&](std::vector<Vec>& f) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const auto& r) {
      for (std::size_t k = r.begin(); k != r.end(); ++k) scratch_vec_[k] = f[ord[k]];
    });
    f.swap(scratch_vec_);
  };
  perm_vec(x_);
  perm_vec(v_);
  if (accelerations) perm_vec(a_);
  for (int d = 0; d < D; ++d) xc_[d].resize(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const auto& r) {
    for (std::size_t k = r.begin(); k != r.end(); ++k) {
      scratch_d_[k] = rho_[ord[k]];
      scratch_id_[k] = id_[ord[k]];
      for (int d = 0; d < D; ++d) xc_[d][k] = x_[k][d];
    }
  });
  rho_.swap(scratch_d_);
  id_.swap(scratch_id_);
  grid_.set_order_identity();
}

// The distances of up to kSearchBlock particles' lists, as far as they fit: where a particle's
// did not (a compressed region), its *_at entry is kNone and the density sum computes them.
template <int D>
struct Solver<D>::DistanceBuffer {
  static constexpr std::size_t kCapacity = 4096;  // 32 KB: 128 neighbours per particle
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  alignas(64) double d2[kCapacity];
  std::size_t used = 0;
  std::array<std::uint32_t, kSearchBlock> fluid_at, boundary_at;
};

// Neighbour lists of the particles [b, e) of chunk c (appended; a chunk's first block starts
// them): every fluid and boundary particle closer than the support, in memory order. The rows of
// cells the support ball crosses are collected first, then the candidates tested (candidates.h);
// with d2, their squared distances are kept for the density sum.
template <int D>
void Solver<D>::search_chunk(std::size_t c, std::size_t b, std::size_t e, DistanceBuffer* d2) {
  ChunkLists& L = chunks_[c];
  if (b == c * kChunk) {
    L.fluid.clear();
    L.boundary.clear();
  }
  if (d2) d2->used = 0;
  const double R = 2.0 * h_, s2 = support2_;
  std::array<IndexRange, 128> rows;  // (2 ceil(R / cell) + 1)^(D-1) <= 25 rows with cell = R / 2
  // appends xi's neighbours to out; returns where their distances start in d2 (or kNone)
  auto scan = [&](const UniformGrid<D>& grid, const std::array<const double*, D>& coords,
                  const Vec& xi, std::uint32_t self, ListVec<std::uint32_t>& out) {
    std::size_t nrows = 0, cand = 0;
    grid.for_each_range(xi, R, [&](std::uint32_t kb, std::uint32_t ke) {
      if (kb != ke) rows[nrows++] = {kb, ke};
      cand += ke - kb;
    });
    const std::size_t cnt = out.size();
    out.resize(cnt + cand + kSelectSlack);
    const bool keep =
        d2 && d2->used + cand + kSelectSlack <= std::min(DistanceBuffer::kCapacity, d2_limit_);
    const std::uint32_t at = keep ? static_cast<std::uint32_t>(d2->used) : DistanceBuffer::kNone;
    const std::size_t end = select_within<D>(coords, xi.data(), rows.data(), nrows, s2, self,
                                             out.data(), keep ? d2->d2 + at : nullptr, cnt);
    out.resize(end);
    if (keep) d2->used += end - cnt;
    return at;
  };
  std::array<const double*, D> fc, bc;
  for (int d = 0; d < D; ++d) fc[d] = xc_[d].data(), bc[d] = bc_[d].data();
  const std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  for (std::size_t i = b; i < e; ++i) {
    const Vec xi = x_[i];
    fbeg_[i] = static_cast<std::uint32_t>(L.fluid.size());
    const std::uint32_t fat = scan(grid_, fc, xi, static_cast<std::uint32_t>(i), L.fluid);
    fcnt_[i] = static_cast<std::uint32_t>(L.fluid.size()) - fbeg_[i];
    bbeg_[i] = static_cast<std::uint32_t>(L.boundary.size());
    std::uint32_t bat = 0;
    if (bnear_[bgrid_.linear(bgrid_.coords(xi))]) bat = scan(bgrid_, bc, xi, none, L.boundary);
    bcnt_[i] = static_cast<std::uint32_t>(L.boundary.size()) - bbeg_[i];
    if (d2) {
      d2->fluid_at[i - b] = fat;
      d2->boundary_at[i - b] = bat;
    }
  }
}

// One step's particle work in two passes over the neighbours, chunk by chunk:
//   1. sort by cell; per chunk the neighbour lists, then the density (summation), the equation
//      of state and the FluidState the force loop reads;
//   2. every active term in one fused loop.
// (The continuity density's rate is a pass of its own, continuity_rate, between kick and drift.)
template <int D>
template <class K, bool kVisc, bool kSurf, bool kCont>
void Solver<D>::evaluate(const K& kernel) {
  using clock = std::chrono::steady_clock;
  const auto t_begin = clock::now();
  sort_by_cell(false);
  const std::size_t n = x_.size();
  const std::size_t nchunks = chunks_.size();
  chunk_search_s_.assign(nchunks, 0.0);
  chunk_total_s_.assign(nchunks, 0.0);
  const double B = B_, inv_rho0 = 1.0 / rho0_, m = mass_, w0 = kernel.W(0.0);
  const bool clamp = cfg_.clamp_negative_pressure;
  auto eos = [&](std::size_t i) {
    const double rho = rho_[i];
    const double r = rho * inv_rho0, r2 = r * r, r4 = r2 * r2;
    double p = B * (r4 * r2 * r - 1.0);
    if (clamp) p = std::max(p, 0.0);
    p_[i] = p;
    pr_[i] = p / (rho * rho);
    state_[i] = {x_[i], pr_[i], v_[i], rho};
  };

  // pass 1: lists, density, equation of state
  for_chunks(n, [&](std::size_t c, std::size_t b, std::size_t e) {
    const auto t0 = clock::now();
    DistanceBuffer d2;
    double search_s = 0.0;
    const ChunkLists& L = chunks_[c];
    // in blocks of kSearchBlock particles: their lists (timed), then their densities; the
    // distances of one block only are held
    for (std::size_t i0 = b; i0 < e; i0 += kSearchBlock) {
      const std::size_t i1 = std::min(e, i0 + kSearchBlock);
      const auto ta = clock::now();
      search_chunk(c, i0, i1, kCont ? nullptr : &d2);
      search_s += std::chrono::duration<double>(clock::now() - ta).count();
      for (std::size_t i = i0; i < i1; ++i) {
        if constexpr (!kCont) {
          // the squared distances of the search (or, where they did not fit, of the positions,
          // by the same formula); kernel values and lane sums in vectorised loops
          const Vec xi = x_[i];
          auto dist2 = [&](const Vec& y) {
            const Vec r = xi - y;
            double q = r[0] * r[0] + r[1] * r[1];
            if constexpr (D == 3) q += r[2] * r[2];
            return q;
          };
          const std::uint32_t* nb = L.fluid.data() + fbeg_[i];
          const std::uint32_t fat = d2.fluid_at[i - i0], bat = d2.boundary_at[i - i0];
          const double* fd = fat == DistanceBuffer::kNone ? nullptr : d2.d2 + fat;
          alignas(64) double part[kLanes] = {};
#ifdef WCSPH_GATHER_AVX512
          const bool in_registers = fd != nullptr && vector_pairs_;
          if (in_registers) {
            // eight distances, their kernel values and the lane sums in registers (the same
            // operations as the loops below; the tail's lanes add zeros)
            __m512d acc = _mm512_setzero_pd();
            for (std::uint32_t t = 0, cnt = fcnt_[i]; t < cnt; t += kLanes) {
              const __mmask8 in = static_cast<__mmask8>(_bzhi_u32(0xFFu, cnt - t));
              const V8 w = kernel.W(sqrt(V8{_mm512_maskz_loadu_pd(in, fd + t)}));
              acc = _mm512_add_pd(acc, _mm512_maskz_mov_pd(in, w.v));
            }
            _mm512_store_pd(part, acc);
          }
#else
          constexpr bool in_registers = false;
#endif
          for (std::uint32_t tb = 0, cnt = in_registers ? 0 : fcnt_[i]; tb < cnt; tb += kBlock) {
            const std::uint32_t nt = std::min<std::uint32_t>(kBlock, cnt - tb), nl = lane_round(nt);
            alignas(64) double w[kBlock];
            if (fd)
              for (std::uint32_t t = 0; t < nt; ++t) w[t] = fd[tb + t];
            else
              for (std::uint32_t t = 0; t < nt; ++t) w[t] = dist2(x_[nb[tb + t]]);
            for (std::uint32_t t = 0; t < nt; ++t) w[t] = kernel.W(std::sqrt(w[t]));
            for (std::uint32_t t = nt; t < nl; ++t) w[t] = 0.0;
            for (std::uint32_t t = 0; t < nl; t += kLanes)
              for (std::uint32_t l = 0; l < kLanes; ++l) part[l] += w[t + l];
          }
          const double wf = w0 + lane_sum(part);
          double wb = 0.0;
          const std::uint32_t* bb = L.boundary.data() + bbeg_[i];
          const double* bd = bat == DistanceBuffer::kNone ? nullptr : d2.d2 + bat;
          for (std::uint32_t tb = 0, cnt = bcnt_[i]; tb < cnt; tb += kBlock) {
            const std::uint32_t nt = std::min<std::uint32_t>(kBlock, cnt - tb);
            alignas(64) double w[kBlock], psi[kBlock];
            for (std::uint32_t t = 0; t < nt; ++t) {
              const BoundarySample& bk = bnd_[bb[tb + t]];
              psi[t] = bk.psi;
              w[t] = bd ? bd[tb + t] : dist2(bk.x);
            }
            for (std::uint32_t t = 0; t < nt; ++t) w[t] = psi[t] * kernel.W(std::sqrt(w[t]));
            for (std::uint32_t t = 0; t < nt; ++t) wb += w[t];
          }
          rho_[i] = m * wf + wb;
          eos(i);
        } else {
          eos(i);
        }
      }
    }
    chunk_search_s_[c] = search_s;
    chunk_total_s_[c] = std::chrono::duration<double>(clock::now() - t0).count();
  });

  // lattice walls: the pressure of the wall samples near fluid
  if (!bpr_.empty()) wall_pressure(kernel);
  const double* const bpr = bpr_.empty() ? nullptr : bpr_.data();

  // pass 2: accelerations (+ density rate); a zero viscosity gives bitwise the result of none
  const double eps_h2 = 0.01 * h_ * h_, tiny = 1e-6 * h_, tiny2 = tiny * tiny;
  const double visc = visc_coef_, kappa = kappa_;
  const double core = kCoreStrength * c_ * c_ / dx_, inv_core = 1.0 / (kCoreRadius * dx_);
  for_chunks(n, [&](std::size_t c, std::size_t b, std::size_t e) {
    const auto t0 = clock::now();
    const ChunkLists& L = chunks_[c];
    for (std::size_t i = b; i < e; ++i) {
      const FluidState& si = state_[i];
      const Vec xi = si.x;
      [[maybe_unused]] const Vec vi = si.v;
      [[maybe_unused]] const double rhoi = si.rho;
      const double Pi = si.pr;
      // lane partial sums of the acceleration and the cohesion (see lane_sum)
#ifdef WCSPH_GATHER_AVX512
      __m512d pa[D], pc[D];
      for (int d = 0; d < D; ++d) pa[d] = pc[d] = _mm512_setzero_pd();
#else
      alignas(64) double pa[D][kLanes] = {}, pc[D][kLanes] = {};
#endif
      const std::uint32_t* nb = L.fluid.data() + fbeg_[i];
      // blocks of kBlock neighbours: with AVX-512 (3D) groups of eight gathered, evaluated and
      // summed in registers; the rest gathered into structure-of-arrays (coincident pairs get a
      // fixed antisymmetric direction), the pair scalars in a loop without gathers or sums that
      // the compiler vectorises, then the lane sums
      for (std::uint32_t tb = 0, cnt = fcnt_[i]; tb < cnt; tb += kBlock) {
        const std::uint32_t nt = std::min<std::uint32_t>(kBlock, cnt - tb);
        alignas(64) double dx[D][kBlock], r2[kBlock], prj[kBlock], coef[kBlock];
        [[maybe_unused]] alignas(64) double vx[kBlock], rhoj[kBlock], w[kBlock];
        std::uint32_t t0 = 0;
#ifdef WCSPH_GATHER_AVX512
        // groups of eight in registers: gathered, the pair scalars of the loops below (the same
        // operations), summed into the lanes
        if constexpr (D == 3) {
          const double* base = reinterpret_cast<const double*>(state_.data());
          Gathered8 g;
          for (; vector_pairs_ && t0 + 8 <= nt; t0 += 8) {
            if (!gather8_avx512<kVisc>(base, nb + tb + t0, xi.data(), vi.data(), tiny2, g))
              break;  // a coincident pair: this block and the rest by the loops below
            const V8 r = sqrt(g.r2);
            const V8 F = kernel.grad_factor(r, 1.0 / r);
            V8 s = -(Pi + g.pr);
            if constexpr (kVisc)
              s = s + visc * negative_part(g.vx) / ((rhoi + g.rho) * (g.r2 + eps_h2));
            const V8 cf = s * F;
            const V8 x[3] = {g.dx, g.dy, g.dz};
            [[maybe_unused]] V8 wr;
            if constexpr (kSurf) wr = kernel.W(r);
            for (int d = 0; d < D; ++d) {
              pa[d] = _mm512_add_pd(pa[d], (cf * x[d]).v);
              if constexpr (kSurf) pc[d] = _mm512_sub_pd(pc[d], (wr * x[d]).v);
            }
          }
        }
#endif
        for (std::uint32_t t = t0; t < nt; ++t) {
          const std::uint32_t j = nb[tb + t];
          const FluidState& sj = state_[j];
          Vec xij = xi - sj.x;
          double q2 = xij.squaredNorm();
          if (q2 < tiny2) [[unlikely]] {
            xij = (i < j ? tiny : -tiny) * tie_dir_;
            q2 = tiny2;
          }
          for (int d = 0; d < D; ++d) dx[d][t] = xij[d];
          r2[t] = q2;
          prj[t] = sj.pr;
          if constexpr (kVisc) vx[t] = (vi - sj.v).dot(xij);
          if constexpr (kVisc) rhoj[t] = sj.rho;
        }
        for (std::uint32_t t = t0; t < nt; ++t) {
          const double r = std::sqrt(r2[t]);
          const double F = kernel.grad_factor(r, 1.0 / r);
          double s = -(Pi + prj[t]);
          if constexpr (kVisc)
            s += visc * negative_part(vx[t]) / ((rhoi + rhoj[t]) * (r2[t] + eps_h2));
          coef[t] = s * F;
          if constexpr (kSurf) w[t] = kernel.W(r);
        }
        // the tail to whole lanes with zero terms, then the lane sums
        const std::uint32_t nl = lane_round(nt);
        for (std::uint32_t t = nt; t < nl; ++t) {
          coef[t] = 0.0;
          if constexpr (kSurf) w[t] = 0.0;
          for (int d = 0; d < D; ++d) dx[d][t] = 0.0;
        }
#ifdef WCSPH_GATHER_AVX512
        for (std::uint32_t t = t0; t < nl; t += kLanes) {
          const __m512d cf = _mm512_load_pd(coef + t);
          for (int d = 0; d < D; ++d) {
            const __m512d x = _mm512_load_pd(dx[d] + t);
            pa[d] = _mm512_add_pd(pa[d], _mm512_mul_pd(cf, x));
            if constexpr (kSurf)
              pc[d] = _mm512_sub_pd(pc[d], _mm512_mul_pd(_mm512_load_pd(w + t), x));
          }
        }
#else
        for (std::uint32_t t = t0; t < nl; t += kLanes)
          for (int d = 0; d < D; ++d)
            for (std::uint32_t l = 0; l < kLanes; ++l) {
              pa[d][l] += coef[t + l] * dx[d][t + l];
              if constexpr (kSurf) pc[d][l] -= w[t + l] * dx[d][t + l];
            }
#endif
      }
      Vec acc, coh;
      for (int d = 0; d < D; ++d) {
#ifdef WCSPH_GATHER_AVX512
        alignas(64) double la[kLanes], lc[kLanes];
        _mm512_store_pd(la, pa[d]);
        _mm512_store_pd(lc, pc[d]);
        acc[d] = lane_sum(la);
        coh[d] = lane_sum(lc);
#else
        acc[d] = lane_sum(pa[d]);
        coh[d] = lane_sum(pc[d]);
#endif
      }
      acc *= m;
      if constexpr (kSurf) acc += kappa * coh;
      const std::uint32_t* bb = L.boundary.data() + bbeg_[i];
      Vec accb = Vec::Zero();
      [[maybe_unused]] const double visc_b = visc / (2.0 * rhoi);
      if (!bpr) {
        // the single layer: wall samples in blocks as the fluid neighbours (gather, vectorised
        // scalars, sums in list order: the bits of a plain loop)
        for (std::uint32_t tb = 0, cnt = bcnt_[i]; tb < cnt; tb += kBlock) {
          const std::uint32_t nt = std::min<std::uint32_t>(kBlock, cnt - tb);
          alignas(64) double dx[D][kBlock], r2[kBlock], psi[kBlock], coef[kBlock];
          [[maybe_unused]] alignas(64) double vx[kBlock];
          for (std::uint32_t t = 0; t < nt; ++t) {
            const BoundarySample& bk = bnd_[bb[tb + t]];
            const Vec xik = xi - bk.x;
            for (int d = 0; d < D; ++d) dx[d][t] = xik[d];
            r2[t] = std::max(xik.squaredNorm(), tiny2);
            psi[t] = bk.psi;
            if constexpr (kVisc) vx[t] = vi.dot(xik);
          }
          for (std::uint32_t t = 0; t < nt; ++t) {
            const double r = std::sqrt(r2[t]);
            const double F = kernel.grad_factor(r, 1.0 / r);
            // Akinci 2012 eq. 10: the energy-consistent wall term (no mirror factor)
            double s = -Pi;
            if constexpr (kVisc) s += visc_b * negative_part(vx[t]) / (r2[t] + eps_h2);
            coef[t] = psi[t] * s * F;
          }
          for (std::uint32_t t = 0; t < nt; ++t)
            for (int d = 0; d < D; ++d) accb[d] += coef[t] * dx[d][t];
        }
      } else {
        for (std::uint32_t t = 0, cnt = bcnt_[i]; t < cnt; ++t) {
          const BoundarySample& bk = bnd_[bb[t]];
          const Vec xik = xi - bk.x;
          const double r2 = std::max(xik.squaredNorm(), tiny2);
          const double r = std::sqrt(r2);
          const double F = kernel.grad_factor(r, 1.0 / r);
          // lattice walls: Adami 2012 eq. 29 with p_w / rho_w^2 of the sample, and the core
          // repulsion of a particle pushed into the first wall row (see wall_pressure)
          double s = -Pi - bpr[bb[t]];
          const double q = positive_part(1.0 - r * inv_core);
          accb += (core * q * q / r) * xik;
          if constexpr (kVisc) s += visc_b * negative_part(vi.dot(xik)) / (r2 + eps_h2);
          accb += (bk.psi * s * F) * xik;
        }
      }
      a_[i] = g_ + acc + accb;
    }
    chunk_total_s_[c] += std::chrono::duration<double>(clock::now() - t0).count();
  });
  // the search's share of the particle work, applied to this evaluation's wall time
  double search = 0.0, total = 0.0;
  for (std::size_t c = 0; c < nchunks; ++c) {
    search += chunk_search_s_[c];
    total += chunk_total_s_[c];
  }
  const double wall = std::chrono::duration<double>(clock::now() - t_begin).count();
  if (total > 0.0) neighbor_seconds_ += wall * search / total;
}

// Wall pressure of the lattice wall samples (Adami, Hu & Adams 2012, J. Comput. Phys. 231,
// eq. 27, static walls a_w = 0): the Shepard average of the fluid pressure around the sample plus
// the hydrostatic head to it,
//   p_w = (sum_f p_f W_wf + g . sum_f rho_f (x_w - x_f) W_wf) / sum_f W_wf,
// and rho_w from the inverse Tait equation (eq. 28); the force term of eq. 29 is then the symmetric
// -sum_w rho0 V_w (p_a / rho_a^2 + p_w / rho_w^2) grad W_aw. The lattice leaves the face itself
// unguarded: a particle in the hollow between the first wall row's samples on the face is 0.87 dx
// from the four nearest in 3D (0.71 dx in 2D), closer than a lattice neighbour but not by much, so
// a stagnating or grazing flow touched faces and convex corners (10 put-backs in the 2 m column,
// 52 at the box on the floor). A core repulsion of each sample closer than r_c = 0.9 dx,
//   a_a += 0.5 (c^2 / dx) (1 - r / r_c)^2 x_aw / r,
// guards it (a repulsive boundary force in the manner of Monaghan & Kajtar 2009, CPC 180, here
// only a backstop: the start lattice keeps dx, so a fluid at rest never feels it); it is the force
// of a static potential, conservative like the rest of the wall. Only the samples in some fluid
// particle's list this step (flags set by a gather over the lists, each to the same value), each
// a gather over the fluid grid summed in cell order: the same bits for any thread count.
template <int D>
template <class K>
void Solver<D>::wall_pressure(const K& kernel) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks_.size()), [&](const auto& r) {
    for (std::size_t c = r.begin(); c != r.end(); ++c)
      for (std::uint32_t k : chunks_[c].boundary)
        std::atomic_ref<std::uint8_t>(bflag_[k]).store(1, std::memory_order_relaxed);
  });
  bactive_.clear();
  for (std::size_t k = 0; k < bflag_.size(); ++k)
    if (bflag_[k]) {
      bactive_.push_back(static_cast<std::uint32_t>(k));
      bflag_[k] = 0;
    }
  const double R = 2.0 * h_, s2 = support2_, inv_B = 1.0 / B_;
  const bool clamp = cfg_.clamp_negative_pressure;
  for_chunks(bactive_.size(), [&](std::size_t, std::size_t b, std::size_t e) {
    for (std::size_t t = b; t < e; ++t) {
      const std::uint32_t w = bactive_[t];
      const Vec xw = bx_[w];
      double sw = 0.0, sp = 0.0;
      Vec sr = Vec::Zero();
      grid_.for_each_range(xw, R, [&](std::uint32_t lb, std::uint32_t le) {
        for (std::uint32_t l = lb; l < le; ++l) {
          const Vec r = xw - x_[l];
          const double r2 = r.squaredNorm();
          if (r2 < s2) {
            const double W = kernel.W(std::sqrt(r2));
            sw += W;
            sp += p_[l] * W;
            sr += (rho_[l] * W) * r;
          }
        }
      });
      double p = sw > 0.0 ? (sp + g_.dot(sr)) / sw : 0.0;
      if (clamp) p = std::max(p, 0.0);
      const double rho = rho0_ * std::pow(std::max(p * inv_B + 1.0, 1e-3), 1.0 / 7.0);
      bpr_[w] = p / (rho * rho);
    }
  });
}

// Continuity density rate (Monaghan 1992 eq. 3.3 with the Akinci 2012 wall term) plus the
// delta-SPH density diffusion (Molteni & Colagrossi 2009, Comput. Phys. Commun. 180) with the
// hydrostatic part of the density difference taken out (Fourtakas et al. 2019, Comput. Fluids 190,
// the DualSPHysics DDT; here with the linearised Tait rho^H_a - rho^H_b = rho0 g . x_ab / c^2):
//   d rho_a/dt = sum_b m_b v_ab . grad W_ab + sum_k psi_k v_a . grad W_ak
//              + delta h c sum_b V_b psi_ab . grad W_ab,
//   psi_ab = 2 (rho_a - rho_b - rho0 g . x_ab / c^2) x_ab / (|x_ab|^2 + 0.01 h^2), V_b = m_b/rho_b.
// Wall samples carry no density: no diffusion across the wall (a zero-flux wall), so the diffusion
// stays antisymmetric, sum_a V_a (d rho_a/dt)_diff = 0. Called between kick and drift at the
// positions and neighbour lists of the last evaluation: rho advances with the very velocities that
// move x (the rate of the previous evaluation lags the drift velocity by one step, which amplifies
// the acoustic mode at CFL 0.4 and blew the a/dx 40 dam break up within 0.05 s).
template <int D>
template <class K>
void Solver<D>::continuity_rate(const K& kernel) {
  const std::size_t n = x_.size();
  const double m = mass_, eps_h2 = 0.01 * h_ * h_, tiny2 = 1e-12 * h_ * h_;
  const double diff = 2.0 * kDelta * h_ * c_ * m, hyd = rho0_ / (c_ * c_);
  const Vec gh = hyd * g_;
#ifdef WCSPH_GATHER_AVX512
  // the records the gather reads, with the velocities of this kick
  const bool gather = D == 3 && vector_pairs_;
  if (gather)
    for_chunks(n, [&](std::size_t, std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) state_[i] = {x_[i], pr_[i], v_[i], rho_[i]};
    });
#endif
  for_chunks(n, [&](std::size_t c, std::size_t b, std::size_t e) {
    const ChunkLists& L = chunks_[c];
    for (std::size_t i = b; i < e; ++i) {
      const Vec xi = x_[i], vi = v_[i];
      const double rhoi = rho_[i];
      // lane partial sums (see lane_sum) of the convective and the diffusive rate
      alignas(64) double pc[kLanes] = {}, pd[kLanes] = {};
      const std::uint32_t* nb = L.fluid.data() + fbeg_[i];
      const std::uint32_t cnt = fcnt_[i];
      std::uint32_t t = 0;
#ifdef WCSPH_GATHER_AVX512
      if constexpr (D == 3) {
        if (gather) {
          // groups of eight in registers, the operations of the loop below
          const double* base = reinterpret_cast<const double*>(state_.data());
          __m512d ac = _mm512_setzero_pd(), ad = _mm512_setzero_pd();
          Gathered8 g;
          for (; t + 8 <= cnt; t += 8) {
            if (!gather8_avx512<true>(base, nb + t, xi.data(), vi.data(), tiny2, g))
              break;  // a coincident pair: the rest by the loop below
            const V8 r = sqrt(g.r2);
            const V8 F = kernel.grad_factor(r, 1.0 / r);
            const V8 ghx = gh[0] * g.dx + gh[1] * g.dy + gh[2] * g.dz;
            ac = _mm512_add_pd(ac, (F * g.vx).v);
            ad = _mm512_add_pd(ad, (F * g.r2 / (g.r2 + eps_h2) * (rhoi - g.rho - ghx) / g.rho).v);
          }
          _mm512_store_pd(pc, ac);
          _mm512_store_pd(pd, ad);
        }
      }
#endif
      for (; t < cnt; ++t) {
        const std::uint32_t j = nb[t];
        const Vec xij = xi - x_[j];
        const double r2 = std::max(xij.squaredNorm(), tiny2);
        const double r = std::sqrt(r2);
        const double F = kernel.grad_factor(r, 1.0 / r);  // grad W_ij = F x_ij
        pc[t % kLanes] += F * (vi - v_[j]).dot(xij);
        pd[t % kLanes] += F * r2 / (r2 + eps_h2) * (rhoi - rho_[j] - gh.dot(xij)) / rho_[j];
      }
      const double conv = lane_sum(pc), dif = lane_sum(pd);
      double convb = 0.0;
      const std::uint32_t* bb = L.boundary.data() + bbeg_[i];
      for (std::uint32_t k = 0, nk = bcnt_[i]; k < nk; ++k) {
        const BoundarySample& bk = bnd_[bb[k]];
        const Vec xik = xi - bk.x;
        const double r2 = std::max(xik.squaredNorm(), tiny2);
        const double r = std::sqrt(r2);
        convb += bk.psi * kernel.grad_factor(r, 1.0 / r) * vi.dot(xik);
      }
      drho_[i] = m * conv + convb + diff * dif;
    }
  });
}

template <int D>
std::size_t Solver<D>::clamp_particle(Vec& x, Vec& v) const {
  std::size_t moved = 0;
  const double off = kClampOffset * dx_;
  for (int d = 0; d < D; ++d) {
    if (x[d] < tank_lo_[d]) {
      x[d] = tank_lo_[d] + off;
      v[d] = std::max(v[d], 0.0);
      moved = 1;
    } else if (x[d] > tank_hi_[d]) {
      x[d] = tank_hi_[d] - off;
      v[d] = std::min(v[d], 0.0);
      moved = 1;
    }
  }
  for (std::size_t o = 0; o < obst_lo_.size(); ++o) {
    const Vec& lo = obst_lo_[o];
    const Vec& hi = obst_hi_[o];
    if (!((x.array() > lo.array()).all() && (x.array() < hi.array()).all())) continue;
    int best = 0;
    bool to_hi = false;
    double depth = std::numeric_limits<double>::infinity();
    for (int d = 0; d < D; ++d) {
      if (x[d] - lo[d] < depth) depth = x[d] - lo[d], best = d, to_hi = false;
      if (hi[d] - x[d] < depth) depth = hi[d] - x[d], best = d, to_hi = true;
    }
    if (to_hi) {
      x[best] = hi[best] + off;
      v[best] = std::max(v[best], 0.0);
    } else {
      x[best] = lo[best] - off;
      v[best] = std::min(v[best], 0.0);
    }
    moved = 1;
  }
  return moved;
}

template <int D>
void Solver<D>::step(double dt) {
  const std::size_t n = x_.size();
  const bool leapfrog = cfg_.integrator == Integrator::kLeapfrog;
  const bool cont = cfg_.density == DensityMethod::kContinuity;
  const double kick = leapfrog ? 0.5 * dt : dt;
  std::vector<std::size_t> moved((n + kChunk - 1) / kChunk, 0);
  if (cont) {  // kick, then the density rate with the drift velocities
    for_chunks(n, [&](std::size_t, std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) v_[i] += kick * a_[i];
    });
    dispatch([&](const auto& kernel, auto, auto, auto) { continuity_rate(kernel); });
  }
  // kick, drift, put back
  for_chunks(n, [&](std::size_t c, std::size_t b, std::size_t e) {
    std::size_t cnt = 0;
    for (std::size_t i = b; i < e; ++i) {
      if (!cont) v_[i] += kick * a_[i];
      x_[i] += dt * v_[i];
      if (cont) rho_[i] += dt * drho_[i];
      cnt += clamp_particle(x_[i], v_[i]);
    }
    moved[c] = cnt;
  });
  clamped_in_step_ = 0;
  for (std::size_t c : moved) clamped_in_step_ += c;
  // forces at the new positions
  dispatch([&](const auto& kernel, auto V, auto S, auto C) {
    this->template evaluate<std::decay_t<decltype(kernel)>, decltype(V)::value, decltype(S)::value,
                            decltype(C)::value>(kernel);
  });
  // second half kick
  if (leapfrog) {
    for_chunks(n, [&](std::size_t, std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) v_[i] += (0.5 * dt) * a_[i];
    });
  }
  time_ += dt;
  ++step_;
  update_extrema();
  check_finite();
}

template <int D>
void Solver<D>::update_extrema() {
  const std::size_t n = x_.size();
  vmax_ = std::sqrt(chunked_max(n, [&](std::size_t i) { return v_[i].squaredNorm(); }));
  amax_ = std::sqrt(chunked_max(n, [&](std::size_t i) { return a_[i].squaredNorm(); }));
}

template <int D>
void Solver<D>::check_finite() const {
  const std::size_t n = x_.size();
  std::vector<std::size_t> first((n + kChunk - 1) / kChunk, n);
  for_chunks(n, [&](std::size_t c, std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      // Non-finite, compressed beyond kDensityLimit rho0 (the weakly compressible model has
      // broken down long before; coincident particles start at 2 rho0 and must be allowed to
      // separate), or a continuity density that is not positive.
      if (!(x_[i].allFinite() && v_[i].allFinite() && a_[i].allFinite() && std::isfinite(rho_[i]) &&
            std::isfinite(p_[i]) && rho_[i] < kDensityLimit * rho0_ && rho_[i] > 0.0)) {
        first[c] = i;
        return;
      }
    }
  });
  for (std::size_t i : first) {
    if (i == n) continue;
    std::ostringstream m;
    const bool finite_rho = std::isfinite(rho_[i]);
    m << (finite_rho && rho_[i] >= kDensityLimit * rho0_
              ? "simulation became unstable (density above " +
                    std::to_string(static_cast<int>(kDensityLimit)) + " rho0) at step "
          : finite_rho && !(rho_[i] > 0.0)
              ? std::string("simulation became unstable (density not positive) at step ")
              : std::string("simulation became non-finite at step "))
      << step_ << ", t = " << time_ << " s: particle " << id_[i] << " (x = " << x_[i].transpose()
      << ", v = " << v_[i].transpose() << ", density = " << rho_[i] << ")";
    throw SimulationError(m.str());
  }
}

template <int D>
typename Solver<D>::StepLimits Solver<D>::step_limits() const {
  StepLimits l;
  const double inf = std::numeric_limits<double>::infinity();
  l.cfl = cfg_.cfl * h_ / (c_ + vmax_);
  l.force = amax_ > 0.0 ? 0.25 * std::sqrt(h_ / amax_) : inf;
  l.viscous = (cfg_.viscosity && cfg_.viscosity->alpha > 0.0)
                  ? 0.25 * (D + 2) * h_ / (cfg_.viscosity->alpha * c_)
                  : inf;
  return l;
}

template <int D>
void Solver<D>::advance_to(double t, FrameStats& stats) {
  if (!(t >= time_)) throw std::invalid_argument("advance_to: target time is before time()");
  const auto t0 = std::chrono::steady_clock::now();
  stats = FrameStats{};
  neighbor_seconds_ = 0.0;
  double min_dt = std::numeric_limits<double>::infinity(), max_dt = 0.0;
  while (time_ < t) {
    if (stop_ && stop_->load(std::memory_order_relaxed)) break;  // time() < t tells the caller
    const StepLimits lim = step_limits();
    const double limit = lim.min();
    double dt = limit;
    if (cfg_.fixed_dt) {
      dt = *cfg_.fixed_dt;
      if (dt > kFixedDtFactor * limit) {
        std::ostringstream m;
        m << "fixed_dt = " << dt << " s exceeds the stability limit " << limit << " s (CFL "
          << cfg_.cfl << " h/(c + v_max) = " << lim.cfl
          << " s, force 0.25 sqrt(h/a_max) = " << lim.force << " s) at step " << step_
          << ", t = " << time_ << " s";
        throw SimulationError(m.str());
      }
    }
    if (!(dt > 0.0) || !std::isfinite(dt)) {
      std::ostringstream m;
      m << "time step collapsed (dt = " << dt << " s) at step " << step_ << ", t = " << time_
        << " s";
      throw SimulationError(m.str());
    }
    const double remaining = t - time_;
    bool last = false;
    if (dt >= remaining) {
      dt = remaining;
      last = true;
    } else if (2.0 * dt > remaining) {
      dt = 0.5 * remaining;  // two even steps instead of a sliver
    }
    step(dt);
    if (last) time_ = t;
    ++stats.steps;
    min_dt = std::min(min_dt, dt);
    max_dt = std::max(max_dt, dt);
    stats.clamped += clamped_in_step_;
  }
  const FrameStats s = current_stats();
  const long steps = stats.steps;
  const std::size_t clamped = stats.clamped;
  stats = s;
  stats.steps = steps;
  stats.clamped = clamped;
  stats.min_dt = steps ? min_dt : 0.0;
  stats.max_dt = max_dt;
  stats.neighbor_seconds = neighbor_seconds_;
  stats.sim_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <int D>
FrameStats Solver<D>::current_stats() const {
  FrameStats s;
  const std::size_t n = x_.size();
  s.particles = n;
  s.max_speed = vmax_;
  const double inv = 1.0 / rho0_;
  s.mean_density_error =
      chunked_sum(n, [&](std::size_t i) { return std::abs(rho_[i] * inv - 1.0); }) /
      static_cast<double>(n);
  s.max_density_error =
      chunked_max(n, [&](std::size_t i) { return std::abs(rho_[i] * inv - 1.0); });
  s.kinetic_energy =
      0.5 * mass_ * chunked_sum(n, [&](std::size_t i) { return v_[i].squaredNorm(); });
  s.potential_energy = -mass_ * chunked_sum(n, [&](std::size_t i) { return g_.dot(x_[i]); });
  return s;
}

template <int D>
Snapshot Solver<D>::snapshot() const {
  Snapshot s;
  const std::size_t n = x_.size();
  s.time = time_;
  for (auto* f : {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.density, &s.pressure})
    f->assign(n, 0.0f);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t k = id_[i];
    s.x[k] = static_cast<float>(x_[i][0]);
    s.y[k] = static_cast<float>(x_[i][1]);
    s.vx[k] = static_cast<float>(v_[i][0]);
    s.vy[k] = static_cast<float>(v_[i][1]);
    if constexpr (D == 3) {
      s.z[k] = static_cast<float>(x_[i][2]);
      s.vz[k] = static_cast<float>(v_[i][2]);
    }
    s.density[k] = static_cast<float>(rho_[i]);
    s.pressure[k] = static_cast<float>(p_[i]);
  }
  return s;
}

template <int D>
std::vector<std::string> Solver<D>::active_terms() const {
  std::vector<std::string> t{"pressure", "gravity"};
  if (cfg_.viscosity) t.push_back("viscosity");
  if (cfg_.surface_tension) t.push_back("surface_tension");
  return t;
}

template <int D>
double Solver<D>::mean_neighbors() const {
  double total = 0.0;
  for (const ChunkLists& L : chunks_)
    total += static_cast<double>(L.fluid.size() + L.boundary.size());
  return x_.empty() ? 0.0 : total / static_cast<double>(x_.size());
}

template <int D>
std::size_t Solver<D>::memory_bytes() const {
  auto vb = [](const auto& v) {
    return v.capacity() * sizeof(typename std::decay_t<decltype(v)>::value_type);
  };
  std::size_t b = vb(x_) + vb(v_) + vb(a_) + vb(rho_) + vb(p_) + vb(pr_) + vb(drho_) + vb(id_) +
                  vb(bx_) + vb(bpsi_) + vb(bnd_) + vb(bnear_) + vb(bpr_) + vb(bflag_) +
                  vb(bactive_) + vb(state_) + vb(fbeg_) + vb(fcnt_) + vb(bbeg_) + vb(bcnt_) +
                  vb(scratch_vec_) + vb(scratch_d_) + vb(scratch_id_) + vb(chunks_) +
                  vb(chunk_search_s_) + vb(chunk_total_s_) + grid_.memory_bytes() +
                  bgrid_.memory_bytes();
  for (int d = 0; d < D; ++d) b += vb(xc_[d]) + vb(bc_[d]);
  for (const ChunkLists& L : chunks_) b += vb(L.fluid) + vb(L.boundary);
  return b;
}

// ---- state --------------------------------------------------------------------------------

namespace {
template <class T>
void put(std::ostream& o, const T& v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
void put_vec(std::ostream& o, const std::vector<T>& v) {
  put<std::uint64_t>(o, v.size());
  o.write(reinterpret_cast<const char*>(v.data()),
          static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <class T>
T get(std::istream& i) {
  T v{};
  if (!i.read(reinterpret_cast<char*>(&v), sizeof(T)))
    throw std::runtime_error("load_state: truncated stream");
  return v;
}
template <class T>
void get_vec(std::istream& i, std::vector<T>& v, std::size_t expect) {
  const auto n = get<std::uint64_t>(i);
  if (n != expect) throw std::runtime_error("load_state: array size does not match this scene");
  std::vector<T> tmp(n);
  if (!i.read(reinterpret_cast<char*>(tmp.data()), static_cast<std::streamsize>(n * sizeof(T))))
    throw std::runtime_error("load_state: truncated stream");
  v.swap(tmp);
}
}  // namespace

template <int D>
void Solver<D>::save_state(std::ostream& out) const {
  out.write(kMagic, sizeof(kMagic));
  put<std::int32_t>(out, D);
  put<std::uint64_t>(out, x_.size());
  put<std::uint64_t>(out, bx_.size());
  put<double>(out, dx_);
  put<double>(out, h_);
  put<double>(out, c_);
  put<double>(out, time_);
  put<std::int64_t>(out, step_);
  put_vec(out, x_);
  put_vec(out, v_);
  put_vec(out, a_);
  put_vec(out, rho_);
  put_vec(out, p_);
  put_vec(out, pr_);
  put_vec(out, drho_);
  put_vec(out, id_);
  if (!out) throw std::runtime_error("save_state: write failed");
}

namespace {
constexpr double kMaxLoadedSpeed = 100.0;  // in units of the speed of sound
}  // namespace

template <int D>
void Solver<D>::load_state(std::istream& in) {
  char magic[sizeof(kMagic)];
  if (!in.read(magic, sizeof(magic)) || std::memcmp(magic, kMagic, sizeof(kMagic)) != 0)
    throw std::runtime_error("load_state: not a wcsph solver state");
  if (get<std::int32_t>(in) != D) throw std::runtime_error("load_state: dimension mismatch");
  const std::size_t n = x_.size();
  if (get<std::uint64_t>(in) != n || get<std::uint64_t>(in) != bx_.size())
    throw std::runtime_error("load_state: particle counts do not match this scene");
  if (get<double>(in) != dx_ || get<double>(in) != h_ || get<double>(in) != c_)
    throw std::runtime_error("load_state: spacing, h or speed of sound differ from this scene");
  const double t = get<double>(in);
  const auto s = get<std::int64_t>(in);
  std::vector<Vec> x, v, a;
  std::vector<double> rho, p, pr, drho;
  std::vector<std::uint32_t> id;
  get_vec(in, x, n);
  get_vec(in, v, n);
  get_vec(in, a, n);
  get_vec(in, rho, n);
  get_vec(in, p, n);
  get_vec(in, pr, n);
  get_vec(in, drho, drho_.size());
  get_vec(in, id, n);
  // Every value before any use: the cell sort below indexes the grid with the positions.
  if (!std::isfinite(t) || t < 0.0) throw std::runtime_error("load_state: time is not a time >= 0");
  if (s < 0) throw std::runtime_error("load_state: step count is negative");
  auto finite = [](const auto& values, const char* field) {
    for (std::size_t i = 0; i < values.size(); ++i) {
      bool ok;
      if constexpr (std::is_same_v<std::decay_t<decltype(values[i])>, double>)
        ok = std::isfinite(values[i]);
      else
        ok = values[i].allFinite();
      if (!ok)
        throw std::runtime_error(std::string("load_state: ") + field + " of particle slot " +
                                 std::to_string(i) + " is not finite");
    }
  };
  finite(x, "position");
  finite(v, "velocity");
  finite(a, "acceleration");
  finite(rho, "density");
  finite(p, "pressure");
  finite(pr, "pressure / density^2");
  finite(drho, "density rate");
  // Inside the neighbour grid (the tank grown by the support: the solver puts particles back
  // into the tank) and slower than 100 c (the time step falls with the speed).
  const Vec lo = tank_lo_.array() - 2.0 * h_, hi = tank_hi_.array() + 2.0 * h_;
  for (std::size_t i = 0; i < n; ++i) {
    if ((x[i].array() < lo.array()).any() || (x[i].array() > hi.array()).any())
      throw std::runtime_error("load_state: position of particle slot " + std::to_string(i) +
                               " lies outside the tank");
    if (v[i].norm() > kMaxLoadedSpeed * c_)
      throw std::runtime_error("load_state: velocity of particle slot " + std::to_string(i) +
                               " is faster than 100 times the speed of sound");
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!(rho[i] > 0.0 && rho[i] < kDensityLimit * rho0_))
      throw std::runtime_error("load_state: density of particle slot " + std::to_string(i) +
                               " is outside (0, " + std::to_string(kDensityLimit) + " rho0)");
  std::vector<char> seen(n, 0);
  for (std::uint32_t k : id) {
    if (k >= n || seen[k]) throw std::runtime_error("load_state: corrupt particle ids");
    seen[k] = 1;
  }
  x_.swap(x);
  v_.swap(v);
  a_.swap(a);
  rho_.swap(rho);
  p_.swap(p);
  pr_.swap(pr);
  drho_.swap(drho);
  id_.swap(id);
  time_ = t;
  step_ = s;
  if (!drho_.empty()) {
    // continuity: the next step's rate needs the neighbour lists of these positions; the saved
    // arrays are in the cell order of these positions (sorted by the last evaluation), so the
    // sort keeps the order and the lists are those of the uninterrupted run
    sort_by_cell(true);
    for_chunks(x_.size(),
               [&](std::size_t c, std::size_t b, std::size_t e) { search_chunk(c, b, e); });
  }
  update_extrema();
  check_finite();
}

template class Solver<2>;
template class Solver<3>;

// ---- public entry points ---------------------------------------------------------------------

std::unique_ptr<Simulation> Simulation::create(const Config& config) {
  validate(config);
  if (config.dimension == 2) return std::make_unique<Solver<2>>(config);
  return std::make_unique<Solver<3>>(config);
}

ParticleEstimate estimate(const Config& config) {
  validate(config);
  return config.dimension == 2 ? estimate_d<2>(config) : estimate_d<3>(config);
}

}  // namespace wcsph::sim
