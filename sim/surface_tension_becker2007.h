// Cohesion surface tension (Becker & Teschner 2007 eq. 14): dv_a/dt = -(kappa / m_a) sum_b m_b
// W_ab x_ab, here with equal masses: -kappa sum_b W_ab x_ab. The fused force loop sums
// -W_ab x_ab into its cohesion lanes and adds kappa times the sum. T is a double or V8.
#pragma once

namespace wcsph::sim {

// the weight of x_ab in the cohesion sum (to be subtracted)
template <class K, class T>
inline T cohesion_pair(const K& kernel, T r) {
  return kernel.W(r);
}

}  // namespace wcsph::sim
