// Particle lattices of known volume: N particles on a cubic lattice of spacing dx stand for the
// volume N dx^3, the exact answer a reconstructed surface is measured against.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace wcsph::validation {

// Offset of the lattice points from the integer points (in dx): the cell centres.
inline const Eigen::Vector3d kCellCentres{0.5, 0.5, 0.5};

// Lattice points p dx (p = integer + offset) with |p| < radius (radius in dx), in order of z,
// then y, then x. An offset off the cell centres breaks the ball's symmetry about the grid.
std::vector<Eigen::Vector3f> lattice_ball(double radius, double dx,
                                          const Eigen::Vector3d& offset = kCellCentres);

// nx * ny * nz particles at origin + (i + 0.5) dx: the water fills [origin, origin + n dx].
std::vector<Eigen::Vector3f> lattice_box(int nx, int ny, int nz, float dx,
                                         const Eigen::Vector3f& origin = {0, 0, 0});

}  // namespace wcsph::validation
