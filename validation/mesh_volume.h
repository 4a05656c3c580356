// Size of a closed triangle mesh: the volume it encloses and its area.
#pragma once

#include "mesh/mesh.h"

namespace wcsph::validation {

// Signed volume by the divergence theorem, V = 1/6 sum_t x0 . (x1 x x2): positive for a closed
// mesh wound counter-clockwise seen from outside, negative when wound inward.
double mesh_volume(const Mesh& mesh);

// Sum of the triangle areas.
double mesh_area(const Mesh& mesh);

}  // namespace wcsph::validation
