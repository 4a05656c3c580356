// Mesh files (scenes/mesh_file.h): a cube written as OBJ (quads), ASCII STL, binary STL and PLY
// (ASCII and binary) reads back closed with 12 triangles and its bounds; every bad input class is
// a MeshFileError naming the file: missing, a directory, empty, an unknown extension, not a mesh,
// over the size limit, a binary STL or PLY header over the triangle limit, a truncated binary
// STL, only degenerate triangles.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "scenes/mesh_file.h"

namespace wcsph::scenes {
namespace {

namespace fs = std::filesystem;

fs::path work_dir() {
  const fs::path d = fs::path(WCSPH_TEST_WORK_DIR) / "mesh_file";
  fs::create_directories(d);
  return d;
}

fs::path write(const std::string& name, const std::string& bytes) {
  const fs::path p = work_dir() / name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

// The unit cube [0, 1]^3: 8 corners (bit k of the index: x, y, z), 6 outward quads.
const int kQuads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                          {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
double corner(int k, int d) {
  return (k >> d) & 1;
}

std::string cube_obj() {
  std::string s = "# unit cube\n";
  for (int k = 0; k < 8; ++k)
    s += "v " + std::to_string(corner(k, 0)) + " " + std::to_string(corner(k, 1)) + " " +
         std::to_string(corner(k, 2)) + "\n";
  for (const auto& q : kQuads)
    s += "f " + std::to_string(q[0] + 1) + " " + std::to_string(q[1] + 1) + " " +
         std::to_string(q[2] + 1) + " " + std::to_string(q[3] + 1) + "\n";
  return s;
}

std::vector<std::array<int, 3>> cube_triangles() {
  std::vector<std::array<int, 3>> t;
  for (const auto& q : kQuads) {
    t.push_back({q[0], q[1], q[2]});
    t.push_back({q[0], q[2], q[3]});
  }
  return t;
}

std::string cube_stl_ascii() {
  std::string s = "solid cube\n";
  for (const auto& t : cube_triangles()) {
    s += " facet normal 0 0 0\n  outer loop\n";
    for (int k : t)
      s += "   vertex " + std::to_string(corner(k, 0)) + " " + std::to_string(corner(k, 1)) + " " +
           std::to_string(corner(k, 2)) + "\n";
    s += "  endloop\n endfacet\n";
  }
  return s + "endsolid cube\n";
}

std::string cube_stl_binary(std::uint32_t stated = 12) {
  std::string s(80, ' ');
  s.append(reinterpret_cast<const char*>(&stated), 4);
  for (const auto& t : cube_triangles()) {
    float f[12] = {0, 0, 0};
    for (int c = 0; c < 3; ++c)
      for (int d = 0; d < 3; ++d) f[3 + 3 * c + d] = static_cast<float>(corner(t[c], d));
    s.append(reinterpret_cast<const char*>(f), sizeof(f));
    s.append(2, '\0');
  }
  return s;
}

std::string cube_ply(bool binary) {
  std::string s = std::string("ply\nformat ") + (binary ? "binary_little_endian" : "ascii") +
                  " 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float "
                  "z\nelement face 6\nproperty list uchar int vertex_indices\nend_header\n";
  for (int k = 0; k < 8; ++k) {
    if (binary) {
      const float v[3] = {static_cast<float>(corner(k, 0)), static_cast<float>(corner(k, 1)),
                          static_cast<float>(corner(k, 2))};
      s.append(reinterpret_cast<const char*>(v), sizeof(v));
    } else {
      s += std::to_string(corner(k, 0)) + " " + std::to_string(corner(k, 1)) + " " +
           std::to_string(corner(k, 2)) + "\n";
    }
  }
  for (const auto& q : kQuads) {
    if (binary) {
      s += static_cast<char>(4);
      s.append(reinterpret_cast<const char*>(q), 4 * sizeof(int));
    } else {
      s += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) +
           " " + std::to_string(q[3]) + "\n";
    }
  }
  return s;
}

TEST(MeshFile, EveryFormatReadsTheClosedCube) {
  const std::vector<std::pair<std::string, std::string>> files = {
      {"cube.obj", cube_obj()},
      {"cube_ascii.stl", cube_stl_ascii()},
      {"cube_binary.stl", cube_stl_binary()},
      {"cube_ascii.ply", cube_ply(false)},
      {"cube_binary.PLY", cube_ply(true)}};
  for (const auto& [name, bytes] : files) {
    const sim::TriangleMesh m = read_mesh_file(write(name, bytes));
    const sim::MeshReport r = sim::inspect(m);
    EXPECT_EQ(r.triangles, 12u) << name;
    EXPECT_TRUE(r.closed()) << name << ": " << r.summary();
    EXPECT_EQ(r.misoriented_edges, 0u) << name;
    EXPECT_EQ(r.lo, Eigen::Vector3d(0, 0, 0)) << name;
    EXPECT_EQ(r.hi, Eigen::Vector3d(1, 1, 1)) << name;
    EXPECT_NEAR(sim::signed_volume(m), 1.0, 1e-6) << name;  // outward, as written
    const std::string summary = mesh_summary(name, m);
    EXPECT_NE(summary.find("12 triangles, bounds [0, 0, 0] - [1, 1, 1]"), std::string::npos)
        << summary;
  }
}

// read_mesh_file(path) throws a MeshFileError whose message names the file and holds `what`.
void expect_refused(const fs::path& path, const std::string& what, MeshFileLimits limits = {}) {
  try {
    read_mesh_file(path, limits);
    ADD_FAILURE() << path << " was read";
  } catch (const MeshFileError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

TEST(MeshFile, BadInputIsAMeshFileErrorNamingTheFile) {
  expect_refused(work_dir() / "no_such.obj", "not found");
  expect_refused(work_dir(), "not a regular file");
  expect_refused(write("empty.obj", ""), "is empty");
  expect_refused(write("cube.txt", cube_obj()), "expected .obj, .stl or .ply");
  expect_refused(write("noise.obj", "this is not a mesh\n"), "no triangles");
  expect_refused(write("noise.ply", "ply?\nrandom words\n"), "not a mesh Assimp can read");
  expect_refused(write("noise.stl", std::string(200, 'x')), "neither ASCII STL");
  MeshFileLimits small;
  small.max_bytes = 100;
  expect_refused(write("big.obj", cube_obj()), "over the limit of 100", small);
  // headers stating more triangles than allowed are refused before their bodies are read
  expect_refused(write("huge.stl", cube_stl_binary(12)), "states 12 triangles",
                 MeshFileLimits{1 << 20, 10});
  std::string ply = cube_ply(false);
  ply.replace(ply.find("element face 6"), 14, "element face 4000000000");
  expect_refused(write("huge.ply", ply), "states 4000000000 triangles");
  // a binary STL cut short: its size does not match its count
  expect_refused(write("cut.stl", cube_stl_binary().substr(0, 400)), "binary STL");
  expect_refused(write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 3 2\n"),
                 "all 2 triangles are degenerate");
}

TEST(MeshFile, DegenerateTrianglesAreDropped) {
  const std::string obj = cube_obj() + "v 5 5 5\nf 9 9 1\n";
  const sim::TriangleMesh m = read_mesh_file(write("cube_plus.obj", obj));
  EXPECT_EQ(m.size(), 12u);
}

}  // namespace
}  // namespace wcsph::scenes

namespace wcsph::scenes {
namespace {

// The shipped mesh (scenes/meshes/bowl.obj, written by make_bowl.py) is closed, outward and
// holds the volume of its two hemispheres (2/3 pi (1 - 0.88^3) = 0.667, less the facets).
TEST(MeshFile, ShippedBowlIsClosedAndOutward) {
  const fs::path path = fs::path(WCSPH_SOURCE_DIR) / "scenes" / "meshes" / "bowl.obj";
  const sim::TriangleMesh m = read_mesh_file(path);
  const sim::MeshReport r = sim::inspect(m);
  EXPECT_EQ(r.triangles, 3072u);
  EXPECT_TRUE(r.closed());
  EXPECT_EQ(r.misoriented_edges, 0u);
  EXPECT_NEAR(sim::signed_volume(m), 0.6636, 1e-3);
  EXPECT_NEAR(r.lo.y(), -1.0, 1e-9);
  EXPECT_NEAR(r.hi.y(), 0.0, 1e-9);
}

}  // namespace
}  // namespace wcsph::scenes
