// Files of a run: atomic writes, particle and mesh PLY, stats.csv. Every file is written to a
// temporary name in the same folder and renamed into place, so a killed run or a full disk never
// leaves a truncated file and never damages the previous version.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenes/axes.h"
#include "sim/simulation.h"
#include "surface/mesh.h"

namespace wcsph::scenes {

// A failure to read or write a file during a run. Exit code 1.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes through `fill` into "<path>.tmp", checks every byte reached the disk, then renames.
void write_atomic(const std::filesystem::path& path,
                  const std::function<void(std::ostream&)>& fill);

// frames/frame_0007.png style names.
std::string frame_name(int frame, const std::string& extension);

// Binary little-endian PLY, float x y z vx vy vz density pressure (z = 0 in 2D), in the file axes
// `up` (header "comment up_axis z" when turned) with the frame time as "comment time <s>". The
// reader turns positions and velocities back into the solver's y-up axes.
void write_particles_ply(const std::filesystem::path& path, const sim::Snapshot& snapshot,
                         UpAxis up = UpAxis::kY);
sim::Snapshot read_particles_ply(const std::filesystem::path& path);

// Binary little-endian PLY: float x y z nx ny nz per vertex, uchar-int index lists per face, in
// the file axes `up`, with the frame time as "comment time <s>".
void write_mesh_ply(const std::filesystem::path& path, const surface::Mesh& mesh, double time,
                    UpAxis up = UpAxis::kY);

// One stats.csv row per frame.
struct StatsRow {
  int frame = 0;
  double time = 0.0;
  sim::FrameStats sim;
  double surface_seconds = 0.0;
  double render_seconds = 0.0;
  std::size_t triangles = 0;
};
std::string stats_header();
std::string stats_line(const StatsRow& row);

}  // namespace wcsph::scenes
