// The generated marching-cubes table: every case is a consistently oriented surface patch whose
// boundary lies on the cube faces, and two cubes sharing a face always produce the same boundary
// segments there, traversed in opposite directions (so meshes are closed and crack-free).
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <utility>

#include "surface/field.h"
#include "surface/marching_cubes.h"

namespace wcsph::surface::detail {
namespace {

using Seg = std::pair<int, int>;  // directed edge between two cube-edge vertices

// Edges of the cube's triangles used once (the patch boundary); fails if an inner edge is not
// used exactly once in each direction.
std::set<Seg> boundary(int cs) {
  std::map<Seg, int> directed;
  for (const auto& t : mc_table()[cs].triangles)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  std::set<Seg> b;
  for (const auto& [s, c] : directed) {
    EXPECT_EQ(c, 1) << "case " << cs;
    if (!directed.count({s.second, s.first})) b.insert(s);
  }
  return b;
}

bool edge_on_face(int e, int axis, int side) {
  return mc_edge_axis(e) != axis && ((mc_edge_corner(e) >> axis) & 1) == side;
}

TEST(MarchingCubesTable, EmptyAndFullCasesHaveNoTriangles) {
  EXPECT_TRUE(mc_table()[0].triangles.empty());
  EXPECT_TRUE(mc_table()[255].triangles.empty());
  for (int cs = 1; cs < 255; ++cs) EXPECT_FALSE(mc_table()[cs].triangles.empty()) << cs;
}

TEST(MarchingCubesTable, TrianglesUseOnlyCrossingEdges) {
  for (int cs = 0; cs < 256; ++cs)
    for (const auto& t : mc_table()[cs].triangles)
      for (int e : t) {
        const int c0 = mc_edge_corner(e), c1 = c0 | (1 << mc_edge_axis(e));
        EXPECT_NE((cs >> c0) & 1, (cs >> c1) & 1) << "case " << cs << " edge " << e;
      }
}

TEST(MarchingCubesTable, BoundaryLiesOnFacesAndMatchesAcrossNeighbours) {
  // segments on face (axis, side), in the neighbour's edge ids for side 1
  for (int axis = 0; axis < 3; ++axis) {
    for (int lo = 0; lo < 256; ++lo) {
      const std::set<Seg> blo = boundary(lo);
      for (const Seg& s : blo) {
        bool on_some_face = false;
        for (int a = 0; a < 3; ++a)
          for (int side = 0; side < 2; ++side)
            on_some_face |= edge_on_face(s.first, a, side) && edge_on_face(s.second, a, side);
        EXPECT_TRUE(on_some_face) << "case " << lo;
      }
      for (int hi = 0; hi < 256; ++hi) {
        // cube `lo` has cube `hi` on its +axis side: corners must agree on the shared face
        bool agree = true;
        for (int k = 0; k < 8; ++k)
          if (((k >> axis) & 1) && ((lo >> k) & 1) != ((hi >> (k & ~(1 << axis))) & 1))
            agree = false;
        if (!agree) continue;
        std::set<Seg> a, b;
        for (const Seg& s : blo)
          if (edge_on_face(s.first, axis, 1) && edge_on_face(s.second, axis, 1)) a.insert(s);
        for (const Seg& s : boundary(hi))
          if (edge_on_face(s.first, axis, 0) && edge_on_face(s.second, axis, 0)) {
            // same lattice edge seen from cube `lo`: lower corner gains bit `axis`
            auto lift = [&](int e) {
              const int ax = mc_edge_axis(e), c = mc_edge_corner(e) | (1 << axis);
              for (int f = 0; f < 12; ++f)
                if (mc_edge_axis(f) == ax && mc_edge_corner(f) == c) return f;
              return -1;
            };
            b.insert({lift(s.second), lift(s.first)});  // reversed
          }
        ASSERT_EQ(a, b) << "axis " << axis << " cases " << lo << " / " << hi;
      }
    }
  }
}

}  // namespace
}  // namespace wcsph::surface::detail
