#include "scenes/budget.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace wcsph::scenes {

namespace {
std::string sci(double v) {
  std::ostringstream o;
  o.precision(3);
  o << v;
  return o.str();
}
}  // namespace

void check_frame_budget(const Scene& scene, std::size_t particles) {
  const bool mesh = scene.surface.method != surface::Method::kNone &&
                    (scene.render.renderer == render::Renderer::kEmbree || scene.output.meshes);
  if (mesh) {
    const surface::Params& p = scene.surface;
    const double scale = p.method == surface::Method::kAnisotropic ? p.aniso_scale : 1.0;
    const double per_particle = std::pow(2.0 * p.radius_ratio * scale / p.cell_ratio, 3);
    const double evaluations = per_particle * static_cast<double>(particles);
    if (evaluations > kMaxFieldEvaluations)
      throw SceneError(
          scene.source + ": surface.cell_ratio: a frame would need about " + sci(evaluations) +
          " field evaluations (" + std::to_string(particles) + " particles x " + sci(per_particle) +
          " cells each, from surface.radius_ratio / surface.cell_ratio), more than "
          "the budget of " +
          sci(kMaxFieldEvaluations) + "; raise surface.cell_ratio or lower surface.radius_ratio");
    const double cell = p.cell_ratio * scene.sim.spacing;
    double tank_cells = 1.0;
    for (int d = 0; d < 3; ++d)
      tank_cells *= std::ceil((scene.sim.tank.max[d] - scene.sim.tank.min[d]) / cell) + 1.0;
    const double cells = std::min(tank_cells, evaluations);
    if (cells > kMaxFieldCells)
      throw SceneError(scene.source + ": surface.cell_ratio: the surface grid would hold about " +
                       sci(cells) + " cells, more than the budget of " + sci(kMaxFieldCells) +
                       "; raise surface.cell_ratio");
  }
  if (scene.render.renderer != render::Renderer::kNone) {
    const render::Params& r = scene.render;
    const double samples = static_cast<double>(r.width) * r.height * r.samples;
    if (samples > kMaxRenderSamples)
      throw SceneError(scene.source + ": render.samples: a frame would trace " + sci(samples) +
                       " camera samples (" + std::to_string(r.width) + " x " +
                       std::to_string(r.height) + " x " + std::to_string(r.samples) +
                       "), more than the budget of " + sci(kMaxRenderSamples));
  }
}

}  // namespace wcsph::scenes
