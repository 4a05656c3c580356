// The particle count and memory a Config will take, without allocating its particles.
#pragma once

#include "sim/simulation.h"

namespace wcsph::sim {

// estimate() for a checked config of dimension D.
template <int D>
ParticleEstimate estimate_particles(const Config& c);

}  // namespace wcsph::sim
