// The symmetric pressure force (Becker & Teschner 2007 eq. 5),
//   dv_a/dt = -sum_b m_b (p_a / rho_a^2 + p_b / rho_b^2) grad W_ab,
// as the fused force loop's pair coefficient (times grad_factor and x_ab; T is a double or V8).
#pragma once

namespace wcsph::sim {

template <class T>
inline T pressure_pair(double p_over_rho2_a, T p_over_rho2_b) {
  return -(p_over_rho2_a + p_over_rho2_b);
}

}  // namespace wcsph::sim
