// Still water against hydrostatics: p = rho0 g (surface - y) in a column of depth H.
#pragma once

#include <cstddef>

#include "sim/simulation.h"

namespace wcsph::validation {

// Where the water column is and what it is made of.
struct StillWater {
  double bottom = 0.0;      // y of the tank floor the water stands on
  double depth = 0.0;       // H: the surface is at bottom + depth
  double rest_density = 0;  // rho0
  double gravity = 0.0;     // g, the magnitude
  double skip_depth = 0.0;  // particles above bottom + depth - skip_depth are left out
};

// The top layers are left out because summation density misses neighbours at the free surface,
// so their pressure is low by construction, not by error.
inline constexpr int kHydrostaticSkipLayers = 2;

// Mean |p - rho0 g (surface - y)| and mean (p - rho0 g (surface - y)), both over rho0 g H, over
// the particles below the skipped layers.
struct HydrostaticError {
  double mean_abs = 0.0, mean_signed = 0.0;
  std::size_t particles = 0;  // how many particles were compared
};
// Throws std::runtime_error when no particle lies below the skipped layers (no figure to give).
HydrostaticError hydrostatic_error(const sim::Snapshot& snapshot, const StillWater& water);

}  // namespace wcsph::validation
