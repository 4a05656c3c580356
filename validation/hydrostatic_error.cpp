#include "validation/hydrostatic_error.h"

#include <cmath>
#include <stdexcept>

namespace wcsph::validation {

HydrostaticError hydrostatic_error(const sim::Snapshot& s, const StillWater& w) {
  const double surface = w.bottom + w.depth;
  const double rho0_g = w.rest_density * w.gravity;
  double abs_sum = 0.0, sum = 0.0;
  HydrostaticError e;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.y[i] > surface - w.skip_depth) continue;
    const double d = s.pressure[i] - rho0_g * (surface - s.y[i]);
    abs_sum += std::abs(d);
    sum += d;
    ++e.particles;
  }
  if (e.particles == 0)
    throw std::runtime_error("hydrostatic error: no particle below the top layers");
  const double n = static_cast<double>(e.particles), scale = rho0_g * w.depth;
  e.mean_abs = abs_sum / n / scale;
  e.mean_signed = sum / n / scale;
  return e;
}

}  // namespace wcsph::validation
