// The check of a sim::Config (config_check.h).
#include "sim/config_check.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace wcsph::sim {
namespace {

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

}  // namespace

void check_config(const Config& c) {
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

double sound_speed(const Config& c) {
  if (c.speed_of_sound) return *c.speed_of_sound;
  const double v = std::sqrt(2.0 * gravity_norm(c) * water_height(c));
  if (!(v > 0.0))
    throw std::invalid_argument(
        "sim config: speed of sound is zero (no gravity or no water height): set speed_of_sound");
  return c.sound_factor * v;
}

}  // namespace wcsph::sim
