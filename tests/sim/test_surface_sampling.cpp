// Surface samples and their Akinci et al. 2012 volumes (sim/shapes.h): spacing within 10 % of dx
// on a sphere (triangles larger and smaller than dx) and a cube, every surface point within dx of
// a sample; the density beside a flat mesh wall equal to the calibrated box wall's and to the
// full-lattice sum; a plate 0.3 dx thin carries a whole layer per face, a sharp concave wedge a
// layer up to its crease; offset samples stay inside the body; the same bits on 1 and 2 threads.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <random>

#include "sim/shapes.h"
#include "sim/solver.h"
#include "sim_test_util.h"
#include "test_meshes.h"

namespace wcsph::sim {
namespace {

// Nearest-neighbour distance of every sample (brute force).
template <int D>
std::vector<double> nearest_distances(const SurfaceSamples<D>& s) {
  std::vector<double> out(s.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = 0; j < s.size(); ++j)
      if (i != j) out[i] = std::min(out[i], (s.x[i] - s.x[j]).norm());
  return out;
}

// Points spread uniformly by area over the mesh (fixed seed).
std::vector<Eigen::Vector3d> surface_points(const TriangleMesh& m, int n, unsigned seed) {
  std::vector<double> cum;
  double total = 0.0;
  for (std::size_t t = 0; t < m.size(); ++t) cum.push_back(total += m.area_normal(t).norm());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < n; ++k) {
    const std::size_t t = std::lower_bound(cum.begin(), cum.end(), u(rng) * total) - cum.begin();
    double a = u(rng), b = u(rng);
    if (a + b > 1.0) a = 1.0 - a, b = 1.0 - b;
    out.push_back(m.corner(t, 0) + a * (m.corner(t, 1) - m.corner(t, 0)) +
                  b * (m.corner(t, 2) - m.corner(t, 0)));
  }
  return out;
}

struct Coverage {
  double mean_nn = 0.0, min_nn = 0.0, max_gap = 0.0;
};
Coverage coverage(const TriangleMesh& m, const SurfaceSamples<3>& s) {
  Coverage c;
  const std::vector<double> nn = nearest_distances(s);
  c.min_nn = *std::min_element(nn.begin(), nn.end());
  for (double d : nn) c.mean_nn += d / nn.size();
  for (const Eigen::Vector3d& p : surface_points(m, 4000, 11)) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& x : s.x) best = std::min(best, (p - x).norm());
    c.max_gap = std::max(c.max_gap, best);
  }
  return c;
}

void expect_even_spacing(const TriangleMesh& m, double dx, const char* what) {
  const MeshBvh bvh(m);
  const SurfaceSamples<3> s = sample_surface(m, bvh, dx);
  const Coverage c = coverage(m, s);
  std::printf(
      "%s: %zu samples, nearest neighbour mean %.3f dx, min %.3f dx; farthest surface "
      "point %.3f dx from a sample\n",
      what, s.size(), c.mean_nn / dx, c.min_nn / dx, c.max_gap / dx);
  EXPECT_NEAR(c.mean_nn / dx, 1.0, 0.1) << what;
  EXPECT_GE(c.min_nn / dx, kMinSeparation - 1e-9) << what;  // one outward side everywhere
  EXPECT_LE(c.max_gap / dx, 1.0) << what;
}

TEST(SurfaceSampling, SphereAndCubeEvenlyAtDx) {
  expect_even_spacing(test::icosphere(2), 0.05, "sphere, 320 triangles (edges 5 dx)");
  expect_even_spacing(test::icosphere(5), 0.05, "sphere, 20480 triangles (edges 0.7 dx)");
  expect_even_spacing(test::box_mesh({0, 0, 0}, {1, 1, 1}), 0.05, "unit cube, 12 triangles");
}

TEST(SurfaceSampling, PolygonEdgesEvenlyAtDx) {
  Polygon circle;
  for (int k = 0; k < 300; ++k) {  // edges 0.5 dx
    const double a = 2 * std::numbers::pi * k / 300;
    circle.points.emplace_back(0.5 * std::cos(a), 0.5 * std::sin(a));
  }
  const double dx = 0.02;
  const SurfaceSamples<2> s = sample_surface(circle, dx);
  const std::vector<double> nn = nearest_distances(s);
  double mean = 0.0;
  for (double d : nn) mean += d / nn.size();
  EXPECT_NEAR(mean / dx, 1.0, 0.1);
  EXPECT_NEAR(static_cast<double>(s.size()), std::numbers::pi / dx, 0.1 * std::numbers::pi / dx);
  // a 2D plate 0.3 dx thin: samples on both long sides
  const Polygon plate{{{0, 0}, {1, 0}, {1, 0.3 * dx}, {0, 0.3 * dx}}};
  const SurfaceSamples<2> p = sample_surface(plate, dx);
  int up = 0, down = 0;
  for (const auto& n : p.n) up += n.y() > 0.9, down += n.y() < -0.9;
  EXPECT_GE(up, 48);
  EXPECT_GE(down, 48);
}

// The calibrated box layer of the solver (WallModel::kAkinciLayer): its floor's offset behind
// the face, its beta (psi = beta rho0 / sum W) and the density of a first-row particle in the
// middle of the floor, all read from a Solver on a flat floor without gravity.
struct BoxLayer {
  double offset = 0.0, beta = 0.0, floor_density = 0.0, mass = 0.0, h = 0.0;
};
BoxLayer box_layer(double dx) {
  Config c;
  c.dimension = 3;
  c.spacing = dx;
  c.gravity = Eigen::Vector3d::Zero();
  c.speed_of_sound = 10.0;
  c.tank = test::box3(0, 0, 0, 16 * dx, 24 * dx, 12 * dx);
  c.fluid_blocks = {test::box3(0, 0, 0, 16 * dx, 14 * dx, 12 * dx)};
  Solver<3> sim(c);
  BoxLayer b;
  b.mass = sim.particle_mass();
  b.h = sim.smoothing_length();
  const CubicSplineKernel<3> kernel(b.h);
  const VecD<3> mid(8.5 * dx, 0.5 * dx, 6.5 * dx);
  for (std::size_t i = 0; i < sim.fluid_count(); ++i)
    if ((sim.positions()[i] - mid).norm() < 1e-9) b.floor_density = sim.densities()[i];
  const auto& bx = sim.boundary_positions();
  std::size_t k0 = 0;
  for (std::size_t k = 0; k < bx.size(); ++k) {
    b.offset = std::max(b.offset, -bx[k].y());
    const VecD<3> below(mid.x(), bx[k].y(), mid.z());
    if ((bx[k] - below).norm() < (bx[k0] - VecD<3>(mid.x(), bx[k0].y(), mid.z())).norm()) k0 = k;
  }
  double sum = 0.0;
  for (const auto& x : bx) sum += kernel.W((x - bx[k0]).norm());
  b.beta = sim.boundary_psi()[k0] * sum / c.rest_density;
  return b;
}

// m sum_j W over the fluid lattice above y = 0 plus sum_k psi_k W: the density at x.
double density_beside(const Eigen::Vector3d& x, const SurfaceSamples<3>& s,
                      const std::vector<double>& psi, const CubicSplineKernel<3>& kernel, double dx,
                      double m) {
  double rho = 0.0;
  const int reach = static_cast<int>(std::ceil(kernel.support() / dx)) + 1;
  for (int i = -reach; i <= reach; ++i)
    for (int j = 0; j <= 2 * reach; ++j)
      for (int k = -reach; k <= reach; ++k) {
        const Eigen::Vector3d q((i + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx);
        rho += m * kernel.W((x - q).norm());
      }
  for (std::size_t k = 0; k < s.size(); ++k) rho += psi[k] * kernel.W((x - s.x[k]).norm());
  return rho;
}

TEST(SurfaceSampling, FlatMeshWallGivesTheBoxWallsDensity) {
  const double dx = 0.01;
  const BoxLayer box = box_layer(dx);
  ASSERT_GT(box.floor_density, 0.0);
  ASSERT_GT(box.offset, 0.5 * dx);
  const CubicSplineKernel<3> kernel(box.h);
  const TriangleMesh m = test::box_mesh({-0.1, -0.05, -0.1}, {0.1, 0.0, 0.1});  // face y = 0
  const MeshBvh bvh(m);
  const SurfaceSamples<3> s = sample_surface(m, bvh, dx, box.offset);
  const std::vector<double> psi = akinci_volumes<3>(s, kernel, 1000.0, box.beta);
  const double full =
      test::full_lattice_density<3>(VecD<3>(0.5 * dx, 0.5 * dx, 0.5 * dx), kernel, dx, box.mass);
  double worst_box = 0.0, worst_full = 0.0;
  for (int i = -2; i <= 2; ++i)
    for (int k = -2; k <= 2; ++k) {
      const Eigen::Vector3d x((i + 0.5) * dx, 0.5 * dx, (k + 0.5) * dx);
      const double rho = density_beside(x, s, psi, kernel, dx, box.mass);
      worst_box = std::max(worst_box, std::abs(rho / box.floor_density - 1.0));
      worst_full = std::max(worst_full, std::abs(rho / full - 1.0));
    }
  std::printf(
      "box layer: offset %.3f dx, beta %.3f, first-row density %.2f (full lattice %.2f); "
      "mesh wall: worst |rho / rho_box - 1| %.4f, |rho / rho_full - 1| %.4f\n",
      box.offset / dx, box.beta, box.floor_density, full, worst_box, worst_full);
  EXPECT_LT(worst_box, 0.02);
  EXPECT_LT(worst_full, 0.02);
}

// The farthest of `points` from a sample facing the way of `normal` (n . normal > kSameSideCos).
double worst_gap(const SurfaceSamples<3>& s, const std::vector<Eigen::Vector3d>& points,
                 const Eigen::Vector3d& normal) {
  double worst = 0.0;
  for (const Eigen::Vector3d& p : points) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < s.size(); ++j)
      if (s.n[j].dot(normal) > kSameSideCos) best = std::min(best, (s.x[j] - p).norm());
    worst = std::max(worst, best);
  }
  return worst;
}

// True where every sample lies inside the body (winding number above 1/2).
bool all_inside(const MeshBvh& bvh, const SurfaceSamples<3>& s) {
  for (const auto& x : s.x)
    if (!(bvh.winding_number(x) > 0.5)) return false;
  return true;
}

TEST(SurfaceSampling, ThinPlateCarriesAWholeLayerOnEachFace) {
  const double dx = 0.01;
  const BoxLayer box = box_layer(dx);
  const CubicSplineKernel<3> kernel(box.h);
  const double t = 0.3 * dx;
  const TriangleMesh plate = test::box_mesh({-0.1, -t, -0.1}, {0.1, 0.0, 0.1});
  const TriangleMesh thick = test::box_mesh({-0.1, -0.05, -0.1}, {0.1, 0.0, 0.1});
  const MeshBvh pb(plate), tb(thick);
  const SurfaceSamples<3> ps = sample_surface(plate, pb, dx, box.offset);
  const SurfaceSamples<3> ts = sample_surface(thick, tb, dx, box.offset);
  // each face of the plate covered by samples facing its way, as densely as the thick box's
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  std::vector<Eigen::Vector3d> top, bottom;
  for (int k = 0; k < 1000; ++k) {
    top.emplace_back(u(rng), 0.0, u(rng));
    bottom.emplace_back(u(rng), -t, u(rng));
  }
  EXPECT_LE(worst_gap(ps, top, {0, 1, 0}), dx);
  EXPECT_LE(worst_gap(ps, bottom, {0, -1, 0}), dx);
  auto count = [](const SurfaceSamples<3>& s, double ny) {
    int n = 0;
    for (const auto& v : s.n) n += v.y() * ny > kSameSideCos;
    return n;
  };
  EXPECT_NEAR(count(ps, 1.0), count(ts, 1.0), 0.05 * count(ts, 1.0));
  EXPECT_NEAR(count(ps, -1.0), count(ts, -1.0), 0.05 * count(ts, 1.0));
  // the offset stops at the mid-plane: each face's layer on its own side of it
  for (std::size_t k = 0; k < ps.size(); ++k) {
    if (ps.n[k].y() > 0.9) {
      EXPECT_GE(ps.x[k].y(), -0.5 * t - 1e-12);
    }
    if (ps.n[k].y() < -0.9) {
      EXPECT_LE(ps.x[k].y(), -0.5 * t + 1e-12);
    }
  }
  EXPECT_TRUE(all_inside(pb, ps));
  EXPECT_TRUE(all_inside(tb, ts));
  // the far face does not dilute the near face's volumes: the top face's psi as on the thick box
  auto mean_top_psi = [](const SurfaceSamples<3>& s, const std::vector<double>& psi) {
    double sum = 0.0;
    int n = 0;
    for (std::size_t k = 0; k < s.size(); ++k)
      if (s.n[k].y() > 0.9 && std::abs(s.x[k].x()) < 0.07 && std::abs(s.x[k].z()) < 0.07)
        sum += psi[k], ++n;
    return sum / n;
  };
  // water above sees at least the thick wall's density at every height (the far face's volumes
  // do not dilute the near face's)
  const std::vector<double> ppsi = akinci_volumes<3>(ps, kernel, 1000.0, box.beta);
  const std::vector<double> tpsi = akinci_volumes<3>(ts, kernel, 1000.0, box.beta);
  EXPECT_NEAR(mean_top_psi(ps, ppsi) / mean_top_psi(ts, tpsi), 1.0, 0.05);
  for (double y : {0.25, 0.5, 1.0, 1.5}) {
    const Eigen::Vector3d x(0.5 * dx, y * dx, 0.5 * dx);
    EXPECT_GE(density_beside(x, ps, ppsi, kernel, dx, box.mass),
              density_beside(x, ts, tpsi, kernel, dx, box.mass))
        << "at " << y << " dx above the face";
  }
}

TEST(SurfaceSampling, SharpConcaveWedgeIsSampledUpToItsCrease) {
  const double dx = 0.01;
  const BoxLayer box = box_layer(dx);
  const CubicSplineKernel<3> kernel(box.h);
  const double depth = 0.1, angle = 30.0;  // a V of 30 degrees, 10 dx deep
  const TriangleMesh m = test::v_trough(angle, depth, 0.1, 0.1);
  ASSERT_TRUE(inspect(m).closed());
  const MeshBvh bvh(m);
  const SurfaceSamples<3> s0 = sample_surface(m, bvh, dx);
  // every point of the two V faces within dx of a sample facing its way
  const double half = 0.5 * angle * std::numbers::pi / 180.0;
  const Eigen::Vector3d n_right(-std::cos(half), std::sin(half), 0.0);  // into the V (water)
  const Eigen::Vector3d n_left(std::cos(half), std::sin(half), 0.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (bool right : {false, true}) {
    std::vector<Eigen::Vector3d> face;
    const Eigen::Vector3d dir(right ? std::sin(half) : -std::sin(half), std::cos(half), 0.0);
    for (int k = 0; k < 1000; ++k)
      face.push_back(Eigen::Vector3d(0, -depth, 0.01 + u(rng) * 0.08) +
                     u(rng) * depth / std::cos(half) * dir);
    EXPECT_LE(worst_gap(s0, face, right ? n_right : n_left), dx) << (right ? "right" : "left");
  }
  // with the box layer's offset every sample is inside the solid, and the wall is at least as
  // dense along the V's bisector as a flat wall at the same distance from its face
  const SurfaceSamples<3> s = sample_surface(m, bvh, dx, box.offset);
  EXPECT_TRUE(all_inside(bvh, s));
  const std::vector<double> psi = akinci_volumes<3>(s, kernel, 1000.0, box.beta);
  const TriangleMesh flat = test::box_mesh({-0.1, -0.05, -0.1}, {0.1, 0.0, 0.1});
  const MeshBvh fb(flat);
  const SurfaceSamples<3> fs = sample_surface(flat, fb, dx, box.offset);
  const std::vector<double> fpsi = akinci_volumes<3>(fs, kernel, 1000.0, box.beta);
  auto wall = [&](const SurfaceSamples<3>& ss, const std::vector<double>& pp,
                  const Eigen::Vector3d& x) {
    double r = 0.0;
    for (std::size_t k = 0; k < ss.size(); ++k) r += pp[k] * kernel.W((x - ss.x[k]).norm());
    return r;
  };
  for (double d : {0.5, 1.0, 2.0}) {  // distance from each face, on the bisector
    const Eigen::Vector3d x(0.0, -depth + d * dx / std::sin(half), 0.05);
    EXPECT_GE(wall(s, psi, x), wall(fs, fpsi, Eigen::Vector3d(0.0, d * dx, 0.0))) << d;
  }
}

TEST(SurfaceSampling, SameBitsOnOneAndTwoThreads) {
  const TriangleMesh m = test::torus(0.3, 0.1, 48, 24);
  const MeshBvh bvh(m);
  const CubicSplineKernel<3> kernel(0.012);
  auto run = [&](int threads) {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
    const SurfaceSamples<3> s = sample_surface(m, bvh, 0.01, 0.011);
    return std::make_pair(s.x, akinci_volumes<3>(s, kernel, 1000.0, 4.0));
  };
  const auto one = run(1), two = run(2);
  ASSERT_EQ(one.first.size(), two.first.size());
  for (std::size_t k = 0; k < one.first.size(); ++k) {
    ASSERT_EQ(one.first[k], two.first[k]);
    ASSERT_EQ(one.second[k], two.second[k]);
  }
}

}  // namespace
}  // namespace wcsph::sim
