#include "sim/triangle_mesh.h"

#include <tbb/parallel_sort.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace wcsph::sim {

Eigen::Vector3d TriangleMesh::area_normal(std::size_t t) const {
  const Eigen::Vector3d& a = corner(t, 0);
  return (corner(t, 1) - a).cross(corner(t, 2) - a);
}

Eigen::Matrix3d MeshTransform::linear() const {
  const double k = std::numbers::pi / 180.0;
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(rotate_deg.z() * k, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(rotate_deg.y() * k, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rotate_deg.x() * k, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  return r * scale.asDiagonal();
}

TriangleMesh transformed(const TriangleMesh& mesh, const MeshTransform& tr) {
  for (int d = 0; d < 3; ++d) {
    if (!std::isfinite(tr.scale[d]) || tr.scale[d] == 0.0)
      throw std::invalid_argument("mesh transform: scale must be finite and non-zero");
    if (!std::isfinite(tr.rotate_deg[d]) || !std::isfinite(tr.translate[d]))
      throw std::invalid_argument("mesh transform: rotate_deg and translate must be finite");
  }
  const Eigen::Matrix3d m = tr.linear();
  TriangleMesh out;
  out.vertices.reserve(mesh.vertices.size());
  for (const Eigen::Vector3d& v : mesh.vertices) out.vertices.push_back(m * v + tr.translate);
  out.triangles = mesh.triangles;
  if (tr.scale.prod() < 0.0)
    for (auto& t : out.triangles) std::swap(t[1], t[2]);
  return out;
}

namespace {

void bounds(const TriangleMesh& mesh, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  lo = hi = Eigen::Vector3d::Zero();
  if (mesh.vertices.empty()) return;
  lo = hi = mesh.vertices.front();
  for (const Eigen::Vector3d& v : mesh.vertices) {
    if (!v.allFinite()) throw std::invalid_argument("mesh: a vertex is not finite");
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
}

}  // namespace

std::vector<bool> degenerate_triangles(const TriangleMesh& mesh) {
  Eigen::Vector3d lo, hi;
  bounds(mesh, lo, hi);
  // |area normal| = 2 area
  const double min_norm = 2.0 * kDegenerateArea * (hi - lo).squaredNorm();
  std::vector<bool> out(mesh.size());
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    for (std::uint32_t i : mesh.triangles[t])
      if (i >= mesh.vertices.size())
        throw std::invalid_argument("mesh: triangle " + std::to_string(t) +
                                    " indexes a vertex out of range");
    out[t] = !(mesh.area_normal(t).norm() > min_norm);
  }
  return out;
}

std::vector<MeshEdge> edge_table(const TriangleMesh& mesh) {
  const std::vector<bool> degenerate = degenerate_triangles(mesh);
  // each directed edge as (low << 32 | high, triangle << 1 | runs low -> high), sorted: equal
  // keys are one edge, its triangles in index order
  std::vector<std::pair<std::uint64_t, std::uint64_t>> half;
  half.reserve(3 * mesh.size());
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    if (degenerate[t]) continue;
    const auto& tri = mesh.triangles[t];
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t a = tri[c], b = tri[(c + 1) % 3];
      half.emplace_back(static_cast<std::uint64_t>(std::min(a, b)) << 32 | std::max(a, b),
                        static_cast<std::uint64_t>(t) << 1 | (a < b));
    }
  }
  tbb::parallel_sort(half.begin(), half.end());  // unique entries: one order on any thread count
  std::vector<MeshEdge> edges;
  for (std::size_t i = 0; i < half.size();) {
    MeshEdge e;
    e.a = static_cast<std::uint32_t>(half[i].first >> 32);
    e.b = static_cast<std::uint32_t>(half[i].first);
    std::size_t j = i;
    for (; j < half.size() && half[j].first == half[i].first; ++j) {
      if (e.uses < 2) e.faces[e.uses] = static_cast<std::uint32_t>(half[j].second >> 1);
      ++e.uses;
      e.forward += static_cast<std::uint32_t>(half[j].second & 1);
    }
    edges.push_back(e);
    i = j;
  }
  return edges;
}

MeshReport inspect(const TriangleMesh& mesh) {
  MeshReport r;
  r.triangles = mesh.size();
  bounds(mesh, r.lo, r.hi);
  for (bool d : degenerate_triangles(mesh)) r.degenerate += d;
  for (const MeshEdge& e : edge_table(mesh)) {
    ++r.edges;
    if (e.uses == 1) ++r.open_edges;
    if (e.uses > 2) ++r.non_manifold_edges;
    if (e.uses == 2 && e.forward != 1) ++r.misoriented_edges;
  }
  return r;
}

std::string MeshReport::summary() const {
  std::ostringstream s;
  s << triangles << " triangles, bounds [" << lo.x() << ", " << lo.y() << ", " << lo.z() << "] - ["
    << hi.x() << ", " << hi.y() << ", " << hi.z() << "]";
  if (degenerate) s << ", " << degenerate << " degenerate";
  if (open_edges) s << ", " << open_edges << " open edges";
  if (non_manifold_edges) s << ", " << non_manifold_edges << " non-manifold edges";
  if (misoriented_edges) s << ", " << misoriented_edges << " edges between flipped triangles";
  return s.str();
}

double signed_volume(const TriangleMesh& mesh) {
  double v = 0.0;
  for (std::size_t t = 0; t < mesh.size(); ++t)
    v += mesh.corner(t, 0).dot(mesh.corner(t, 1).cross(mesh.corner(t, 2)));
  return v / 6.0;
}

TriangleMesh oriented_outward(const TriangleMesh& mesh) {
  TriangleMesh out = mesh;
  if (signed_volume(mesh) < 0.0)
    for (auto& t : out.triangles) std::swap(t[1], t[2]);
  return out;
}

TriangleMesh without_degenerate(const TriangleMesh& mesh) {
  const std::vector<bool> degenerate = degenerate_triangles(mesh);
  TriangleMesh out;
  out.vertices = mesh.vertices;
  for (std::size_t t = 0; t < mesh.size(); ++t)
    if (!degenerate[t]) out.triangles.push_back(mesh.triangles[t]);
  return out;
}

}  // namespace wcsph::sim
