// A plain triangle mesh (the hand-off type from scenes/' mesh reader to sim/), the scene keys'
// transform, and the checks a shape is put through before the solver samples or fills it.
// Orientation: counter-clockwise triangles seen from outside (outward normals), as OBJ, STL and
// PLY files write them; the winding number is +1 inside such a mesh.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace wcsph::sim {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;  // indices into vertices

  std::size_t size() const { return triangles.size(); }
  // Corner c (0..2) of triangle t.
  const Eigen::Vector3d& corner(std::size_t t, int c) const { return vertices[triangles[t][c]]; }
  // Area-weighted normal: (b - a) x (c - a), twice the area long.
  Eigen::Vector3d area_normal(std::size_t t) const;
};

// The scene keys' transform of a mesh's own coordinates, applied in the order scale, rotate,
// translate: x' = R (S x) + t. R = Rz(rz) Ry(ry) Rx(rx): rotations about the fixed x, then y, then
// z axes (extrinsic x-y-z, Blender's default "XYZ Euler"), angles in degrees, right-handed (a
// positive angle turns counter-clockwise looking down the axis at the origin).
struct MeshTransform {
  Eigen::Vector3d scale{1.0, 1.0, 1.0};
  Eigen::Vector3d rotate_deg{0.0, 0.0, 0.0};
  Eigen::Vector3d translate{0.0, 0.0, 0.0};

  Eigen::Matrix3d linear() const;  // R S
  Eigen::Vector3d apply(const Eigen::Vector3d& x) const { return linear() * x + translate; }
};

// The transformed mesh; a scale with an odd number of negative factors mirrors the mesh, so its
// triangles are flipped to keep the normals outward. Throws std::invalid_argument on a zero or
// non-finite scale, a non-finite angle or offset.
TriangleMesh transformed(const TriangleMesh& mesh, const MeshTransform& transform);

// What a mesh is made of, for the caller to refuse or report (scenes/ prints it at start).
struct MeshReport {
  std::size_t triangles = 0;
  std::size_t degenerate = 0;          // area below kDegenerateArea x (bounds diagonal)^2
  std::size_t edges = 0;               // distinct undirected edges of the non-degenerate triangles
  std::size_t open_edges = 0;          // used by one triangle: a hole's rim
  std::size_t non_manifold_edges = 0;  // used by three or more
  std::size_t misoriented_edges = 0;   // used twice in the same direction: a flipped neighbour
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  // vertex bounds
  bool closed() const { return open_edges == 0 && non_manifold_edges == 0; }
  std::string summary() const;  // "N triangles, bounds [..] - [..], k open edges, ..."
};
inline constexpr double kDegenerateArea = 1e-14;

// The distinct undirected edges of the non-degenerate triangles (a < b), sorted by (a, b): how
// many triangles use each, how many of them run a -> b, and the first two of them.
struct MeshEdge {
  std::uint32_t a = 0, b = 0;
  std::uint32_t uses = 0, forward = 0;
  std::array<std::uint32_t, 2> faces{0, 0};
};
std::vector<MeshEdge> edge_table(const TriangleMesh& mesh);

// True where triangle t is degenerate (see MeshReport::degenerate).
std::vector<bool> degenerate_triangles(const TriangleMesh& mesh);

// The enclosed volume, signed: a . (b x c) / 6: positive for an
// outward-oriented closed mesh.
double signed_volume(const TriangleMesh& mesh);
// The mesh with every triangle flipped when signed_volume is negative (a mesh written inside out).
TriangleMesh oriented_outward(const TriangleMesh& mesh);

// Counts the above. Throws std::invalid_argument on an index out of range or a non-finite vertex.
MeshReport inspect(const TriangleMesh& mesh);

// The mesh without its degenerate triangles (the sampler and the winding number skip them anyway;
// the caller refuses a mesh that has nothing else).
TriangleMesh without_degenerate(const TriangleMesh& mesh);

}  // namespace wcsph::sim
