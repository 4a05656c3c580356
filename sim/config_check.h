// THE check of a sim::Config: every range and geometry condition the solver needs, in one place.
#pragma once

#include "sim/simulation.h"

namespace wcsph::sim {

// Throws std::invalid_argument on a config the solver cannot run.
void check_config(const Config& c);

// c = sound_factor sqrt(2 g H) unless speed_of_sound is set; throws if that is zero.
double sound_speed(const Config& c);

}  // namespace wcsph::sim
