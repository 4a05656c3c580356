#include "scenes/mesh_file.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cstring>
#include <fstream>
#include <sstream>

namespace wcsph::scenes {

namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw MeshFileError("mesh file " + path.string() + ": " + what);
}

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// Triangle counts a header states, checked before Assimp reads the body: a binary STL's count
// (and its size, 84 + 50 n bytes) and a PLY's "element face n".
void check_header(const std::filesystem::path& path, const std::string& ext, std::uintmax_t bytes,
                  const MeshFileLimits& limits) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot be opened");
  char head[4096] = {};
  in.read(head, sizeof(head) - 1);
  const std::size_t got = static_cast<std::size_t>(in.gcount());
  auto over = [&](std::uint64_t n) {
    if (n > limits.max_triangles)
      fail(path, "states " + std::to_string(n) + " triangles, over the limit of " +
                     std::to_string(limits.max_triangles));
  };
  if (ext == ".stl" && got >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, head + 80, 4);  // little-endian on every platform wcsph builds for
    if (bytes == 84ull + 50ull * n)
      over(n);  // binary (an ASCII file never matches)
    else if (std::strncmp(head, "solid", 5) != 0)
      fail(path, "is neither ASCII STL (\"solid ...\") nor binary STL (84 + 50 x " +
                     std::to_string(n) + " bytes expected, " + std::to_string(bytes) + " found)");
  }
  if (ext == ".ply") {
    std::istringstream header(std::string(head, got));
    std::string line;
    while (std::getline(header, line) && line.rfind("end_header", 0) != 0) {
      std::istringstream words(line);
      std::string element, name;
      std::uint64_t n = 0;
      if (words >> element >> name >> n && element == "element" && name == "face") over(n);
    }
  }
}

}  // namespace

sim::TriangleMesh read_mesh_file(const std::filesystem::path& path, const MeshFileLimits& limits) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) fail(path, "not found");
  if (!std::filesystem::is_regular_file(status)) fail(path, "is not a regular file");
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (ec) fail(path, "cannot be read (" + ec.message() + ")");
  if (bytes == 0) fail(path, "is empty");
  if (bytes > limits.max_bytes)
    fail(path,
         std::to_string(bytes) + " bytes, over the limit of " + std::to_string(limits.max_bytes));
  const std::string ext = lower_extension(path);
  if (ext != ".obj" && ext != ".stl" && ext != ".ply")
    fail(path, "extension \"" + ext + "\": expected .obj, .stl or .ply");
  check_header(path, ext, bytes, limits);

  Assimp::Importer importer;
  // points and lines are dropped (SortByPType + the removal flags), polygons triangulated
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene =
      importer.ReadFile(path.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                           aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (!scene)
    fail(path, std::string("not a mesh Assimp can read (") + importer.GetErrorString() + ")");
  sim::TriangleMesh mesh;
  std::size_t faces = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) faces += scene->mMeshes[m]->mNumFaces;
  if (faces > limits.max_triangles)
    fail(path, std::to_string(faces) + " triangles, over the limit of " +
                   std::to_string(limits.max_triangles));
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    const std::uint32_t base = static_cast<std::uint32_t>(mesh.vertices.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      mesh.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh.triangles.push_back(
          {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  if (mesh.triangles.empty()) fail(path, "contains no triangles");
  sim::MeshReport report;
  try {
    report = sim::inspect(mesh);
  } catch (const std::invalid_argument& e) {
    fail(path, e.what());
  }
  if (report.degenerate == report.triangles)
    fail(path, "all " + std::to_string(report.triangles) + " triangles are degenerate (zero area)");
  return report.degenerate ? sim::without_degenerate(mesh) : mesh;
}

std::string mesh_summary(const std::filesystem::path& path, const sim::TriangleMesh& mesh) {
  return path.string() + ": " + sim::inspect(mesh).summary();
}

}  // namespace wcsph::scenes
