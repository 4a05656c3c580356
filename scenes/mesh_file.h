// Mesh files for scene shapes: OBJ, STL (ASCII and binary) and PLY read with Assimp into the
// plain triangle arrays sim/ takes (sim/ reads no files). A mesh file is untrusted input: its
// size is bounded before it is read, binary STL and PLY headers' triangle counts before their
// bodies, and every failure is a MeshFileError naming the file and what is wrong (the scene
// loader maps it to exit 2, as a SceneError).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "sim/triangle_mesh.h"

namespace wcsph::scenes {

class MeshFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MeshFileLimits {
  std::uintmax_t max_bytes = 256ull << 20;  // 256 MiB: a 5M-triangle binary STL
  std::size_t max_triangles = 4'000'000;    // ~0.5 GB while Assimp holds the file's scene
};

// The triangles of every mesh in the file (node transforms applied, polygons triangulated,
// identical vertices joined so that shared edges are found), degenerate triangles dropped.
// Throws MeshFileError: missing, not a regular file, empty, over a limit, an extension other than
// .obj, .stl or .ply, not a mesh Assimp can parse, no triangles, or only degenerate ones.
sim::TriangleMesh read_mesh_file(const std::filesystem::path& path,
                                 const MeshFileLimits& limits = {});

// "<path>: N triangles, bounds [..] - [..]" and, when there are any, the open, non-manifold and
// flipped edges (what the run prints at start).
std::string mesh_summary(const std::filesystem::path& path, const sim::TriangleMesh& mesh);

}  // namespace wcsph::scenes
