// The wall pressure of the lattice wall samples (Adami, Hu & Adams 2012, J. Comput. Phys. 231,
// eq. 27, static walls a_w = 0): the Shepard average of the fluid pressure around the sample plus
// the hydrostatic head to it,
//   p_w = (sum_f p_f W_wf + g . sum_f rho_f (x_w - x_f) W_wf) / sum_f W_wf,
// and rho_w from the inverse Tait equation (eq. 28), for the force term of eq. 29
// (wall_adami2012.h). Only the samples in some fluid particle's list this step (flags set by a
// gather over the lists, each to the same value), each a gather over the fluid grid summed in cell
// order: the same bits for any thread count.
#include "sim/wall_adami2012.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>

#include "sim/equation_of_state.h"
#include "sim/solver.h"

namespace wcsph::sim {

template <int D>
void Solver<D>::wall_pressure() {
  with_kernel([&](const auto& kernel) { wall_pressure(kernel); });
}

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
      const double rho = tait_density(p, rho0_, inv_B);
      wall_p_over_rho2_[w] = p / (rho * rho);
    }
  });
}

template void Solver<2>::wall_pressure();
template void Solver<3>::wall_pressure();

}  // namespace wcsph::sim
