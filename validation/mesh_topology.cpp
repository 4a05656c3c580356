#include "validation/mesh_topology.h"

#include <algorithm>
#include <cstdint>
#include <map>
#include <numeric>
#include <utility>
#include <vector>

namespace wcsph::validation {

Topology mesh_topology(const Mesh& m) {
  Topology t;
  t.V = static_cast<long>(m.vertices.size());
  t.F = static_cast<long>(m.triangles.size());
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  std::vector<int> used(m.vertices.size(), 0);
  std::vector<std::uint32_t> parent(m.vertices.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto root = [&](std::uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (const auto& tri : m.triangles) {
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) t.degenerate_index = true;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = tri[k], b = tri[(k + 1) % 3];
      ++directed[{a, b}];
      used[a] = 1;
      parent[root(a)] = root(b);
    }
  }
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> undirected;
  for (const auto& [e, c] : directed) {
    if (c != 1) t.oriented = false;
    const auto rev = directed.find({e.second, e.first});
    if (rev == directed.end() || rev->second != c) t.oriented = false;
    undirected[{std::min(e.first, e.second), std::max(e.first, e.second)}] += c;
  }
  for (const auto& [e, c] : undirected)
    if (c != 2) t.edges_manifold = false;
  t.E = static_cast<long>(undirected.size());
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    if (!used[v]) t.all_vertices_used = false;
    if (root(static_cast<std::uint32_t>(v)) == v && used[v]) ++t.components;
  }
  return t;
}

}  // namespace wcsph::validation
