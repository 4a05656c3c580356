// VTK XML files written by the format's specification ("VTK File Formats", VTK User's Guide,
// XML section): PolyData (.vtp) with every array in one raw appended block, each array preceded
// by its UInt64 byte count (header_type="UInt64", byte_order="LittleEndian"), and the .pvd
// collection that gives ParaView the frame times. Written without libvtk, read back by VTK's own
// reader in the tests.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "mesh/mesh.h"
#include "scenes/axes.h"
#include "sim/simulation.h"

namespace wcsph::scenes {

// Points with a vertex cell each (so ParaView draws them) and point arrays velocity (3
// components), density and pressure, in the file axes `up`.
void write_particles_vtp(const std::filesystem::path& path, const sim::Snapshot& snapshot,
                         UpAxis up);

// Triangles (Polys) with the point array normals, in the file axes `up`. `time` goes into the
// field data as TimeValue so the file alone still knows its time.
void write_mesh_vtp(const std::filesystem::path& path, const Mesh& mesh, double time, UpAxis up);

// A .pvd collection: one DataSet per frame with its time; the file names are relative to the
// collection's folder. Rewritten whole (atomically) on every add, so a killed run leaves a valid
// collection of the frames written so far.
class PvdCollection {
 public:
  struct Entry {
    double time = 0.0;
    std::string file;
  };
  // `earlier`: the frames a resumed run wrote before, listed ahead of the new ones.
  PvdCollection(std::filesystem::path path, std::vector<Entry> earlier)
      : path_(std::move(path)), entries_(std::move(earlier)) {}
  void add(double time, const std::string& file);

 private:
  std::filesystem::path path_;
  std::vector<Entry> entries_;
};

}  // namespace wcsph::scenes
