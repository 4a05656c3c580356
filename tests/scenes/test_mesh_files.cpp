// The surface mesh files of the default scene: in every frame no vertex lies outside
// the tank's side walls or floor by more than 0.1 dx (above the open top it may rise), and every
// face's vertex normals agree with its winding (outward).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "cli_util.h"

namespace fs = std::filesystem;
using namespace wcsph::testing;

namespace {

constexpr double kDx = 0.03;  // the default scene at half resolution
constexpr int kFrames = 8;    // t = 0 ... 0.7 s: the front runs along the floor and hits the wall

struct MeshFile {
  std::vector<Eigen::Vector3f> x, n;
  std::vector<std::array<std::int32_t, 3>> faces;
};

// The mesh PLY wcsph writes: float x y z nx ny nz, then uchar-int index lists of three.
MeshFile read_mesh(const fs::path& path) {
  const std::string text = read_text(path);
  MeshFile m;
  const auto end = text.find("end_header\n");
  if (end == std::string::npos) return m;
  std::istringstream header(text.substr(0, end));
  std::string line;
  size_t nv = 0, nf = 0;
  while (std::getline(header, line)) {
    std::istringstream w(line);
    std::string a, b;
    w >> a >> b;
    if (a == "element" && b == "vertex") w >> nv;
    if (a == "element" && b == "face") w >> nf;
  }
  const char* p = text.data() + end + 11;
  if (text.size() != end + 11 + nv * 24 + nf * 13) return m;
  for (size_t i = 0; i < nv; ++i, p += 24) {
    float v[6];
    std::memcpy(v, p, sizeof(v));
    m.x.emplace_back(v[0], v[1], v[2]);
    m.n.emplace_back(v[3], v[4], v[5]);
  }
  for (size_t i = 0; i < nf; ++i, p += 13) {
    std::array<std::int32_t, 3> f;
    std::memcpy(f.data(), p + 1, sizeof(f));
    m.faces.push_back(f);
  }
  return m;
}

}  // namespace

TEST(MeshFiles, DefaultSceneMeshStaysInsideTheTankWithOutwardNormals) {
  const fs::path out = fresh_dir("mesh_files_default");
  std::ostringstream end;
  end << (kFrames - 1) / 10.0;
  const CommandResult r =
      run_wcsph({"run", "--out", out.string(), "--quiet", "--set", "particle_spacing=0.03", "--set",
                 "time.end=" + end.str(), "--set", "time.fps=10", "--set", "render.renderer=none",
                 "--set", "output.meshes=true", "--set", "output.movie=false"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Eigen::Vector3f lo(0.0f, 0.0f, 0.0f), hi(1.2f, 0.7f, 0.45f);  // scenes/dam_break_3d.json
  float worst = 0.0f;
  size_t faces = 0, disagree = 0, at_walls = 0;
  for (int f = 0; f < kFrames; ++f) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%04d.ply", f);
    SCOPED_TRACE(name);
    const MeshFile m = read_mesh(out / "meshes" / name);
    ASSERT_FALSE(m.faces.empty());
    for (const auto& v : m.x)
      for (int a = 0; a < 3; ++a) {
        worst = std::max(worst, lo[a] - v[a]);
        if (a != 1) worst = std::max(worst, v[a] - hi[a]);
        at_walls += v[a] - lo[a] < 0.5 * kDx || (a != 1 && hi[a] - v[a] < 0.5 * kDx);
      }
    for (const auto& t : m.faces) {
      const Eigen::Vector3f fn = (m.x[t[1]] - m.x[t[0]]).cross(m.x[t[2]] - m.x[t[0]]);
      ++faces;
      disagree += fn.dot(m.n[t[0]] + m.n[t[1]] + m.n[t[2]]) <= 0.0f;
    }
  }
  EXPECT_LE(worst, 0.1 * kDx) << "largest distance of a vertex outside the walls [m]";
  EXPECT_GT(at_walls, 1000u) << "the water reaches the walls, so the check means something";
  EXPECT_EQ(disagree, 0u) << "of " << faces << " faces, normals against the winding";
}
