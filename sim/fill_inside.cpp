// Fluid filled from a shape on the lattice, by the winding number (see sim/shapes.h).
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>

#include "sim/shapes.h"

namespace wcsph::sim {

namespace {

inline constexpr double kMaxFillPoints = 1 << 28;  // lattice points tested (a flag byte each)
inline constexpr long kFillBlock = 4;              // lattice points per block side

constexpr std::uint8_t kInside = 1, kAmbiguous = 2;  // a lattice point's flags

// The flagged points in lattice order (x fastest) into out, and the count of ambiguous ones.
template <int D>
void gather(const std::vector<std::uint8_t>& flags, const std::array<long, D>& i0,
            const std::array<long, D>& n, const VecD<D>& origin, double dx, FillResult<D>& out) {
  std::array<long, 3> c{0, 0, 0};
  for (std::size_t idx = 0; idx < flags.size(); ++idx) {
    if (flags[idx] & kAmbiguous) ++out.ambiguous;
    if (flags[idx] & kInside) {
      VecD<D> p;
      for (int d = 0; d < D; ++d) p[d] = origin[d] + (static_cast<double>(i0[d] + c[d]) + 0.5) * dx;
      out.points.push_back(p);
    }
    for (int d = 0; d < D && ++c[d] == n[d]; ++d) c[d] = 0;  // the next lattice index
  }
}

// Tests the lattice points origin + (i + 1/2) dx in [lo, hi] in blocks of kFillBlock^D points.
// A block that no surface element's bounding box touches holds no piece of the surface, so the
// winding number is the same at all its points (locally constant off a closed surface; smooth
// off an open one): one test at its centre serves them all. The other blocks test every point.
// Parallel over blocks, each writing its own points' flags; the points are then gathered in
// lattice order (x fastest), so the thread count never changes the result.
// for_each_box(f) calls f(lo, hi) with every surface element's bounding box.
template <int D, class Winding, class ForEachBox>
FillResult<D> fill_lattice(const VecD<D>& lo, const VecD<D>& hi, const VecD<D>& origin, double dx,
                           Winding&& winding, ForEachBox&& for_each_box) {
  if (!(dx > 0.0) || !std::isfinite(dx))
    throw std::invalid_argument("fill_inside: spacing must be positive");
  std::array<long, D> i0, n, nb;
  double total = 1.0, blocks = 1.0;
  for (int d = 0; d < D; ++d) {
    i0[d] = static_cast<long>(std::ceil((lo[d] - origin[d]) / dx - 0.5));
    const long i1 = static_cast<long>(std::floor((hi[d] - origin[d]) / dx - 0.5));
    n[d] = std::max(0L, i1 - i0[d] + 1);
    nb[d] = (n[d] + kFillBlock - 1) / kFillBlock;
    total *= static_cast<double>(n[d]);
    blocks *= static_cast<double>(nb[d]);
  }
  if (!(total <= kMaxFillPoints))
    throw std::invalid_argument("fill_inside: the shape spans more than 2^28 lattice points");
  FillResult<D> out;
  out.tested = static_cast<std::size_t>(total);
  if (out.tested == 0) return out;
  auto block_of = [&](double x, int d) {  // the block holding the lattice point nearest x
    const double i = std::floor((x - origin[d]) / dx - 0.5) - static_cast<double>(i0[d]);
    return static_cast<long>(std::clamp(i / kFillBlock, 0.0, static_cast<double>(nb[d] - 1)));
  };
  std::vector<std::uint8_t> near(static_cast<std::size_t>(blocks), 0);
  for_each_box([&](const VecD<D>& blo, const VecD<D>& bhi) {
    std::array<long, 3> a{0, 0, 0}, b{0, 0, 0};
    for (int d = 0; d < D; ++d) {  // one lattice point of margin each way
      a[d] = block_of(blo[d] - dx, d);
      b[d] = block_of(bhi[d] + 2.0 * dx, d);
    }
    for (long z = a[2]; z <= b[2]; ++z)
      for (long y = a[1]; y <= b[1]; ++y)
        for (long x = a[0]; x <= b[0]; ++x)
          near[static_cast<std::size_t>(x + nb[0] * (y + (D == 3 ? nb[1] * z : 0)))] = 1;
  });
  auto flag = [](double w) {
    return static_cast<std::uint8_t>(
        (w >= 0.5 ? kInside : 0) |
        (std::abs(w - std::round(w)) > kAmbiguousWinding ? kAmbiguous : 0));
  };
  std::vector<std::uint8_t> flags(out.tested, 0);
  tbb::parallel_for(std::size_t{0}, near.size(), [&](std::size_t blk) {
    std::array<long, 3> b{0, 0, 0}, first{0, 0, 0}, last{0, 0, 0};
    for (int d = 0, rest = static_cast<int>(blk); d < D; rest /= static_cast<int>(nb[d]), ++d) {
      b[d] = rest % nb[d];
      first[d] = b[d] * kFillBlock;
      last[d] = std::min(first[d] + kFillBlock, n[d]) - 1;
    }
    auto point = [&](const std::array<double, 3>& i) {
      VecD<D> p;
      for (int d = 0; d < D; ++d) p[d] = origin[d] + (static_cast<double>(i0[d]) + i[d] + 0.5) * dx;
      return p;
    };
    std::uint8_t shared = 0;
    if (!near[blk]) {
      std::array<double, 3> mid{0, 0, 0};
      for (int d = 0; d < D; ++d) mid[d] = 0.5 * static_cast<double>(first[d] + last[d]);
      shared = flag(winding(point(mid)));
    }
    for (long z = first[2]; z <= last[2]; ++z)
      for (long y = first[1]; y <= last[1]; ++y)
        for (long x = first[0]; x <= last[0]; ++x) {
          const std::size_t idx =
              static_cast<std::size_t>(x + n[0] * (y + (D == 3 ? n[1] * z : 0)));
          flags[idx] = near[blk]
                           ? flag(winding(point({static_cast<double>(x), static_cast<double>(y),
                                                 static_cast<double>(z)})))
                           : shared;
        }
  });
  gather<D>(flags, i0, n, origin, dx, out);
  return out;
}

}  // namespace

FillResult<3> fill_inside(const MeshBvh& bvh, const Eigen::Vector3d& origin, double dx) {
  return fill_lattice<3>(
      bvh.lo(), bvh.hi(), origin, dx, [&](const VecD<3>& p) { return bvh.winding_number(p); },
      [&](auto&& mark) {
        bvh.for_each_triangle(
            [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
              mark(VecD<3>(a.cwiseMin(b).cwiseMin(c)), VecD<3>(a.cwiseMax(b).cwiseMax(c)));
            });
      });
}

FillResult<2> fill_inside(const Polygon& polygon, const Eigen::Vector2d& origin, double dx) {
  VecD<2> lo = polygon.points.at(0), hi = lo;
  for (const Eigen::Vector2d& q : polygon.points) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const auto& q = polygon.points;
  return fill_lattice<2>(
      lo, hi, origin, dx, [&](const VecD<2>& p) { return winding_number(polygon, p); },
      [&](auto&& mark) {
        for (std::size_t i = 0; i < q.size(); ++i) {
          const Eigen::Vector2d& a = q[i];
          const Eigen::Vector2d& b = q[(i + 1) % q.size()];
          mark(VecD<2>(a.cwiseMin(b)), VecD<2>(a.cwiseMax(b)));
        }
      });
}

std::string fill_refusal(const MeshReport& report, const FillResult<3>& fill) {
  std::ostringstream s;
  if (fill.points.empty()) {
    s << "encloses no lattice point (" << report.summary() << ")";
    return s.str();
  }
  const double frac = static_cast<double>(fill.ambiguous) / static_cast<double>(fill.points.size());
  if (report.open_edges > 0 && frac > kMaxAmbiguousFraction) {
    s << report.open_edges << " open edges (hole rims); " << fill.ambiguous << " of the "
      << fill.points.size() << " lattice points inside have a winding number between "
      << kAmbiguousWinding << " and " << 1.0 - kAmbiguousWinding
      << ": not closed enough to say what is inside";
    return s.str();
  }
  return {};
}

}  // namespace wcsph::sim
