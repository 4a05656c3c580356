// The work of one frame, estimated from the scene before anything runs: a frame whose surface or
// render work exceeds a stated budget is refused up front (exit 2) with the estimate, instead of
// running for hours with settings that are each in range but together extreme.
#pragma once

#include <cstddef>

#include "scenes/scene.h"

namespace wcsph::scenes {

// Kernel evaluations of the surface field per frame: each particle splats over a cube of
// (2 support / cell)^3 cells (an upper bound of its ball). 2e10 is about 10 s a frame on the
// project's 2-core machine (measured about 2e9 evaluations a second).
inline constexpr double kMaxFieldEvaluations = 2e10;
// Cells of the surface grid, bounded by the tank: 4 bytes each.
inline constexpr double kMaxFieldCells = 1e9;
// Camera samples per frame (width x height x samples): an 8192 x 8192 frame at 16 samples.
inline constexpr double kMaxRenderSamples = 1073741824.0;

// Throws SceneError naming the key and the estimate when a frame of `scene` with `particles`
// fluid particles exceeds a budget.
void check_frame_budget(const Scene& scene, std::size_t particles);

}  // namespace wcsph::scenes
