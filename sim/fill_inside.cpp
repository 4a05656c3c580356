// Fluid filled from a shape on the lattice, by the winding number (see sim/shapes.h).
#include <tbb/parallel_for.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sim/shapes.h"

namespace wcsph::sim {

namespace {

inline constexpr double kMaxFillPoints = 1e9;  // lattice points tested before a refusal

// Tests every lattice point origin + (i + 1/2) dx in [lo, hi] with `winding`, in parallel over
// rows along x, each row's points kept in order and the rows joined in order.
template <int D, class Winding>
FillResult<D> fill_lattice(const VecD<D>& lo, const VecD<D>& hi, const VecD<D>& origin, double dx,
                           Winding&& winding) {
  if (!(dx > 0.0) || !std::isfinite(dx))
    throw std::invalid_argument("fill_inside: spacing must be positive");
  std::array<long, D> i0, n;
  double total = 1.0;
  for (int d = 0; d < D; ++d) {
    i0[d] = static_cast<long>(std::ceil((lo[d] - origin[d]) / dx - 0.5));
    const long i1 = static_cast<long>(std::floor((hi[d] - origin[d]) / dx - 0.5));
    n[d] = std::max(0L, i1 - i0[d] + 1);
    total *= static_cast<double>(n[d]);
  }
  if (!(total <= kMaxFillPoints))
    throw std::invalid_argument("fill_inside: the shape spans more than 1e9 lattice points");
  const std::size_t rows = static_cast<std::size_t>(D == 3 ? n[1] * n[2] : n[1]);
  std::vector<std::vector<VecD<D>>> inside(rows);
  std::vector<std::size_t> ambiguous(rows, 0);
  tbb::parallel_for(std::size_t{0}, rows, [&](std::size_t r) {
    VecD<D> p;
    p[1] = origin[1] + (i0[1] + static_cast<long>(r % n[1]) + 0.5) * dx;
    if constexpr (D == 3) p[2] = origin[2] + (i0[2] + static_cast<long>(r / n[1]) + 0.5) * dx;
    for (long i = 0; i < n[0]; ++i) {
      p[0] = origin[0] + (i0[0] + i + 0.5) * dx;
      const double w = winding(p);
      if (std::abs(w - std::round(w)) > kAmbiguousWinding) ++ambiguous[r];
      if (w >= 0.5) inside[r].push_back(p);
    }
  });
  FillResult<D> out;
  out.tested = static_cast<std::size_t>(total);
  std::size_t count = 0;
  for (const auto& row : inside) count += row.size();
  out.points.reserve(count);
  for (std::size_t r = 0; r < rows; ++r) {
    out.points.insert(out.points.end(), inside[r].begin(), inside[r].end());
    out.ambiguous += ambiguous[r];
  }
  return out;
}

}  // namespace

FillResult<3> fill_inside(const MeshBvh& bvh, const Eigen::Vector3d& origin, double dx) {
  return fill_lattice<3>(bvh.lo(), bvh.hi(), origin, dx,
                         [&](const VecD<3>& p) { return bvh.winding_number(p); });
}

FillResult<2> fill_inside(const Polygon& polygon, const Eigen::Vector2d& origin, double dx) {
  VecD<2> lo = polygon.points.at(0), hi = lo;
  for (const Eigen::Vector2d& q : polygon.points) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  return fill_lattice<2>(lo, hi, origin, dx,
                         [&](const VecD<2>& p) { return winding_number(polygon, p); });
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
