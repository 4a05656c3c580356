// Akinci et al. 2012 eq. 4 boundary volumes of surface samples (see sim/shapes.h).
#include <tbb/parallel_for.h>

#include <cmath>
#include <stdexcept>

#include "sim/kernels.h"
#include "sim/shapes.h"

namespace wcsph::sim {

template <int D, class Kernel>
std::vector<double> akinci_volumes(const SurfaceSamples<D>& s, const Kernel& kernel,
                                   double rest_density, double beta) {
  std::vector<double> psi(s.size(), 0.0);
  if (s.size() == 0) return psi;
  VecD<D> lo = s.x[0], hi = s.x[0];
  for (const VecD<D>& x : s.x) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  const double support = kernel.support(), support2 = support * support;
  UniformGrid<D> grid;
  try {
    grid = UniformGrid<D>(lo, hi, support);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("akinci_volumes: ") + e.what() +
                                " (the samples span too many kernel supports)");
  }
  grid.build(s.x.data(), s.size());
  const auto& order = grid.order();
  tbb::parallel_for(std::size_t{0}, s.size(), [&](std::size_t b) {
    const VecD<D>& xb = s.x[b];
    double sum = 0.0;
    grid.for_each_range(xb, support, [&](std::uint32_t first, std::uint32_t last) {
      for (std::uint32_t l = first; l < last; ++l) {
        const std::uint32_t k = order[l];
        const double r2 = (xb - s.x[k]).squaredNorm();
        if (r2 < support2 && s.n[b].dot(s.n[k]) > kVolumeCos) sum += kernel.W(std::sqrt(r2));
      }
    });
    psi[b] = beta * rest_density / sum;  // b itself is in the sum: sum >= W(0) > 0
  });
  return psi;
}

template <int D>
std::vector<BoundarySample<D>> boundary_samples(const SurfaceSamples<D>& s,
                                                const std::vector<double>& psi,
                                                const VecD<D>& velocity, std::uint32_t body) {
  if (psi.size() != s.size())
    throw std::invalid_argument("boundary_samples: one volume per sample expected");
  std::vector<BoundarySample<D>> out(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) out[i] = {s.x[i], psi[i], velocity, body};
  return out;
}

template std::vector<double> akinci_volumes<2>(const SurfaceSamples<2>&,
                                               const CubicSplineKernel<2>&, double, double);
template std::vector<double> akinci_volumes<3>(const SurfaceSamples<3>&,
                                               const CubicSplineKernel<3>&, double, double);
template std::vector<double> akinci_volumes<2>(const SurfaceSamples<2>&, const WendlandC2Kernel<2>&,
                                               double, double);
template std::vector<double> akinci_volumes<3>(const SurfaceSamples<3>&, const WendlandC2Kernel<3>&,
                                               double, double);
template std::vector<BoundarySample<2>> boundary_samples<2>(const SurfaceSamples<2>&,
                                                            const std::vector<double>&,
                                                            const VecD<2>&, std::uint32_t);
template std::vector<BoundarySample<3>> boundary_samples<3>(const SurfaceSamples<3>&,
                                                            const std::vector<double>&,
                                                            const VecD<3>&, std::uint32_t);

}  // namespace wcsph::sim
