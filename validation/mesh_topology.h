// Topology of an indexed triangle mesh: is it a closed, consistently oriented 2-manifold, and of
// which Euler characteristic (2 per sphere-like component).
#pragma once

#include "mesh/mesh.h"

namespace wcsph::validation {

struct Topology {
  bool edges_manifold = true;  // every undirected edge in exactly two triangles
  bool oriented = true;        // ... once in each direction
  bool all_vertices_used = true;
  bool degenerate_index = false;  // a triangle repeating a vertex index
  long V = 0, E = 0, F = 0;
  int components = 0;  // connected through shared vertices
  long euler() const { return V - E + F; }
  bool closed() const {
    return edges_manifold && oriented && all_vertices_used && !degenerate_index;
  }
};

Topology mesh_topology(const Mesh& mesh);

}  // namespace wcsph::validation
