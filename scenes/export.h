// The output stage's exports: each file format is one writer, and every writer of a kind is fed
// the same snapshot or mesh. The frame loop hands each frame to the writers the scene asks for
// (output.particle_format, output.mesh_format, output.up_axis) and knows no format.
#pragma once

#include <filesystem>
#include <memory>
#include <vector>

#include "mesh/mesh.h"
#include "scenes/scene.h"
#include "sim/simulation.h"

namespace wcsph::scenes {

class ParticleWriter {
 public:
  virtual ~ParticleWriter() = default;
  virtual void write(int frame, const sim::Snapshot& snapshot) = 0;
};

class MeshWriter {
 public:
  virtual ~MeshWriter() = default;
  virtual void write(int frame, double time, const Mesh& mesh) = 0;
};

// Folders the writers fill, under the output folder: particles/ and meshes/.
inline constexpr const char* kParticleFolder = "particles";
inline constexpr const char* kMeshFolder = "meshes";

// Writers into `out` for frames from `first_frame` on. A .pvd collection lists the earlier frames
// (a resumed run, a render of a later frame range) whose .vtp files are there, at their frame
// times, so it stays whole.
std::vector<std::unique_ptr<ParticleWriter>> particle_writers(const Scene& scene,
                                                              const std::filesystem::path& out,
                                                              int first_frame);
std::vector<std::unique_ptr<MeshWriter>> mesh_writers(const Scene& scene,
                                                      const std::filesystem::path& out,
                                                      int first_frame);

}  // namespace wcsph::scenes
