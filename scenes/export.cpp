#include "scenes/export.h"

#include <string>

#include "scenes/output.h"
#include "scenes/vtk_xml.h"

namespace wcsph::scenes {

namespace fs = std::filesystem;

namespace {

class PlyParticles final : public ParticleWriter {
 public:
  PlyParticles(fs::path folder, UpAxis up) : folder_(std::move(folder)), up_(up) {}
  void write(int frame, const sim::Snapshot& s) override {
    write_particles_ply(folder_ / frame_name(frame, "ply"), s, up_);
  }

 private:
  fs::path folder_;
  UpAxis up_;
};

class PlyMesh final : public MeshWriter {
 public:
  PlyMesh(fs::path folder, UpAxis up) : folder_(std::move(folder)), up_(up) {}
  void write(int frame, double time, const Mesh& mesh) override {
    write_mesh_ply(folder_ / frame_name(frame, "ply"), mesh, time, up_);
  }

 private:
  fs::path folder_;
  UpAxis up_;
};

// <out>/<folder>.pvd listing <folder>/frame_NNNN.vtp.
class VtpSeries {
 public:
  VtpSeries(const Scene& scene, const fs::path& out, const std::string& folder, int first_frame)
      : out_(out),
        folder_(folder),
        up_(scene.output.up_axis),
        pvd_(out / (folder + ".pvd"), earlier(scene, out, folder, first_frame)) {}

 protected:
  fs::path file(int frame) const { return out_ / folder_ / frame_name(frame, "vtp"); }
  void listed(int frame, double time) { pvd_.add(time, folder_ + "/" + frame_name(frame, "vtp")); }
  UpAxis up() const { return up_; }

 private:
  static std::vector<PvdCollection::Entry> earlier(const Scene& scene, const fs::path& out,
                                                   const std::string& folder, int first_frame) {
    std::vector<PvdCollection::Entry> entries;
    for (int f = 0; f < first_frame; ++f)
      if (fs::exists(out / folder / frame_name(f, "vtp")))
        entries.push_back({scene.frame_time(f), folder + "/" + frame_name(f, "vtp")});
    return entries;
  }

  fs::path out_;
  std::string folder_;
  UpAxis up_;
  PvdCollection pvd_;
};

class VtpParticles final : public ParticleWriter, VtpSeries {
 public:
  using VtpSeries::VtpSeries;
  void write(int frame, const sim::Snapshot& s) override {
    write_particles_vtp(file(frame), s, up());
    listed(frame, s.time);
  }
};

class VtpMesh final : public MeshWriter, VtpSeries {
 public:
  using VtpSeries::VtpSeries;
  void write(int frame, double time, const Mesh& mesh) override {
    write_mesh_vtp(file(frame), mesh, time, up());
    listed(frame, time);
  }
};

}  // namespace

std::vector<std::unique_ptr<ParticleWriter>> particle_writers(const Scene& scene,
                                                              const fs::path& out,
                                                              int first_frame) {
  std::vector<std::unique_ptr<ParticleWriter>> writers;
  if (!scene.output.particles) return writers;
  const FileFormat f = scene.output.particle_format;
  if (has_ply(f))
    writers.push_back(std::make_unique<PlyParticles>(out / kParticleFolder, scene.output.up_axis));
  if (has_vtp(f))
    writers.push_back(std::make_unique<VtpParticles>(scene, out, kParticleFolder, first_frame));
  return writers;
}

std::vector<std::unique_ptr<MeshWriter>> mesh_writers(const Scene& scene, const fs::path& out,
                                                      int first_frame) {
  std::vector<std::unique_ptr<MeshWriter>> writers;
  if (!scene.output.meshes || scene.surface.method == surface::Method::kNone) return writers;
  const FileFormat f = scene.output.mesh_format;
  if (has_ply(f))
    writers.push_back(std::make_unique<PlyMesh>(out / kMeshFolder, scene.output.up_axis));
  if (has_vtp(f))
    writers.push_back(std::make_unique<VtpMesh>(scene, out, kMeshFolder, first_frame));
  return writers;
}

}  // namespace wcsph::scenes
