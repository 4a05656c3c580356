// The solid the water sits in, as plain boxes (surface/ knows nothing of sim/): the mesh is kept
// inside the tank (its top open) and outside the obstacles by clipping the colour field,
//   phi_c(x) = min(phi(x), iso + d(x) / support),
// d the signed distance to the solid's surface, positive on the water's side (inside the tank:
// the smallest distance to a wall plane; outside an obstacle: the largest distance beyond one of
// its face planes). {phi_c > iso} is the water region cut by the solid, so the iso-surface closes
// on the walls and marching cubes keeps it closed (watertight), where projecting vertices onto
// the walls would fold triangles over each other. Inside the tank d is concave along every
// lattice edge, so each interpolated vertex lies inside (to rounding); at an obstacle's edges and
// corners the vertex may sit inside it by a fraction of a cell.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace wcsph::surface {

struct AlignedBox {
  Eigen::Vector3f min = Eigen::Vector3f::Zero();
  Eigen::Vector3f max = Eigen::Vector3f::Zero();
};

struct Container {
  std::optional<AlignedBox> tank;     // the water stays inside; its +y side is open
  std::vector<AlignedBox> obstacles;  // the water stays outside

  bool empty() const { return !tank && obstacles.empty(); }
  // d(x) above: positive where water may be, negative inside the solid.
  float clearance(const Eigen::Vector3f& x) const;
};

}  // namespace wcsph::surface
