// The Akinci layer's placement and weight (see boundary_akinci2012.h).
#include "sim/boundary_akinci2012.h"

#include <cmath>

#include "sim/kernels.h"

namespace wcsph::sim {
namespace {

// The bisection's upper bound for the layer depth, as a fraction of the support: short of it,
// because at the support the wall's kernel sums vanish and their ratio is undefined.
constexpr double kLayerReach = 0.98;
constexpr int kBisections = 60;  // halvings: the bracket shrinks below a double's resolution

template <int D, class K>
WallLayer layer_of_kernel(const K& kernel, double dx) {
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
  double lo = 0.5, hi = kLayerReach * kernel.support() / dx;
  if (!(missing > 0.0) || !(gf > 0.0)) return {};
  for (int it = 0; it < kBisections; ++it) {
    const double mid = 0.5 * (lo + hi);
    (wall(mid, false) / wall(mid, true) > target ? lo : hi) = mid;
  }
  const double z = 0.5 * (lo + hi);
  return {(z - 0.5) * dx, missing / wall(z, false)};
}

}  // namespace

template <int D>
WallLayer wall_layer(const Config& c) {
  const double h = c.smoothing_ratio * c.spacing;
  return c.kernel == KernelType::kCubicSpline
             ? layer_of_kernel<D>(CubicSplineKernel<D>(h), c.spacing)
             : layer_of_kernel<D>(WendlandC2Kernel<D>(h), c.spacing);
}
template WallLayer wall_layer<2>(const Config&);
template WallLayer wall_layer<3>(const Config&);

}  // namespace wcsph::sim
