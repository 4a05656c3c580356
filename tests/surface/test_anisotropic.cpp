// Anisotropic kernels (Yu & Turk 2013): flat water stays flat, thin sheets stay thin,
// the ball keeps its volume and topology, and results do not depend on threads or units.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <numbers>

#include "surface/field.h"
#include "surface/kernel.h"
#include "surface/particles.h"
#include "surface/reconstruct.h"
#include "tests/surface/mesh_checks.h"

namespace wcsph::surface {
namespace {

constexpr float kDx = 0.02f;

Mesh run(const std::vector<Eigen::Vector3f>& x, Method method, float dx = kDx) {
  Params p;
  p.method = method;
  ParticleInput in;
  in.positions = x;
  in.mass = 1000.0f * dx * dx * dx;
  in.rest_density = 1000.0f;
  in.spacing = dx;
  return reconstruct(in, p);
}

TEST(Anisotropic, BallVolumeAndTopology) {
  const double R = 20.0;
  const Mesh m = run(validation::lattice_ball(R, kDx, test::kOffGrid), Method::kAnisotropic);
  const validation::Topology t = validation::mesh_topology(m);
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.euler(), 2);
  const double r = R * kDx;
  const double v0 = 4.0 / 3.0 * std::numbers::pi * r * r * r, a0 = 4.0 * std::numbers::pi * r * r;
  std::printf("aniso ball: V/V0 %.4f A/A0 %.4f\n", validation::mesh_volume(m) / v0,
              validation::mesh_area(m) / a0);
  EXPECT_NEAR(validation::mesh_volume(m) / v0, 1.0, 0.03);
  EXPECT_NEAR(validation::mesh_area(m) / a0, 1.0, 0.05);
  EXPECT_GT(test::normals_agree(m), 0.999);
}

TEST(Anisotropic, FlatSurfaceNormalsAtLeastTwiceAsAccurate) {
  auto x = validation::lattice_box(24, 12, 24, kDx);
  test::jitter(x, 0.1f * kDx, 5);
  const Eigen::Vector2f lo(5 * kDx, 5 * kDx), hi(19 * kDx, 19 * kDx);  // away from the edges
  const float y_min = 11 * kDx;                                        // top face only
  const Mesh iso = run(x, Method::kIsotropic), aniso = run(x, Method::kAnisotropic);
  const double e_iso = test::rms_angle_to_up(iso, y_min, lo, hi);
  const double e_aniso = test::rms_angle_to_up(aniso, y_min, lo, hi);
  std::printf("flat: rms normal angle iso %.3f deg, aniso %.3f deg\n",
              e_iso * 180 / std::numbers::pi, e_aniso * 180 / std::numbers::pi);
  ASSERT_GT(e_iso, 0.0);
  ASSERT_GT(e_aniso, 0.0);
  EXPECT_LE(e_aniso, 0.5 * e_iso);
  EXPECT_TRUE(validation::mesh_topology(aniso).closed());
}

TEST(Anisotropic, OneParticleSheetIsConnectedClosedAndThinner) {
  const auto x = validation::lattice_box(24, 1, 24, kDx);  // y = 0.5 dx
  const Mesh iso = run(x, Method::kIsotropic), aniso = run(x, Method::kAnisotropic);
  const validation::Topology t = validation::mesh_topology(aniso);
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.euler(), 2);
  const Eigen::Vector2f lo(5 * kDx, 5 * kDx), hi(19 * kDx, 19 * kDx);
  const double h_iso = test::half_thickness(iso, 0.5f * kDx, lo, hi);
  const double h_aniso = test::half_thickness(aniso, 0.5f * kDx, lo, hi);
  std::printf("sheet: half thickness iso %.3f dx, aniso %.3f dx\n", h_iso / kDx, h_aniso / kDx);
  EXPECT_TRUE(validation::mesh_topology(iso).closed());
  EXPECT_LT(h_aniso, 0.9 * h_iso);
  // and the sheet is really covered: every interior particle lies inside the slab
  EXPECT_GT(h_aniso, 0.2 * kDx);
}

TEST(Anisotropic, IdenticalMeshesWithOneAndTwoThreads) {
  auto x = validation::lattice_ball(10, kDx, test::kOffGrid);
  test::jitter(x, 0.3f * kDx, 11);
  for (int i = 0; i < 300; ++i)  // a thin jet and loose droplets
    x.push_back(Eigen::Vector3f(0.3f + 0.01f * i, 0.002f * (i % 5), 0.05f * std::sin(0.3f * i)));
  Mesh m1, m2;
  tbb::task_arena(1).execute([&] { m1 = run(x, Method::kAnisotropic); });
  tbb::task_arena(2).execute([&] { m2 = run(x, Method::kAnisotropic); });
  ASSERT_FALSE(m1.empty());
  EXPECT_TRUE(m1.vertices == m2.vertices);
  EXPECT_TRUE(m1.normals == m2.normals);
  EXPECT_TRUE(m1.triangles == m2.triangles);
  EXPECT_TRUE(validation::mesh_topology(m1).closed());
}

TEST(Anisotropic, IndependentOfUnits) {
  // k_s is derived from the spacing: the same water in millimetres gives the same mesh, scaled
  auto x = validation::lattice_ball(8, kDx, test::kOffGrid);
  test::jitter(x, 0.2f * kDx, 3);
  std::vector<Eigen::Vector3f> xmm = x;
  for (auto& p : xmm) p *= 1000.0f;
  const Mesh m = run(x, Method::kAnisotropic), mm = run(xmm, Method::kAnisotropic, 1000.0f * kDx);
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m.triangles.size(), mm.triangles.size());
  EXPECT_NEAR(validation::mesh_volume(mm) / (validation::mesh_volume(m) * 1e9), 1.0, 1e-3);
}

TEST(Anisotropic, CoincidentParticlesStayFinite) {
  // 40 particles on one point: zero covariance, count above N_eps
  std::vector<Eigen::Vector3f> x(40, Eigen::Vector3f(0.1f, 0.2f, 0.3f));
  x.push_back(Eigen::Vector3f(0.1f + kDx, 0.2f, 0.3f));
  const Mesh m = run(x, Method::kAnisotropic);
  ASSERT_FALSE(m.empty());
  for (const auto& v : m.vertices) EXPECT_TRUE(v.allFinite());
  for (const auto& n : m.normals) EXPECT_TRUE(n.allFinite());
  EXPECT_TRUE(validation::mesh_topology(m).closed());
}

TEST(Anisotropic, SparseFieldEqualsBruteForceSum) {
  // stretched kernels reach past the isotropic support: the block field must hold all of them
  auto x = validation::lattice_box(12, 1, 3, kDx);  // a narrow strip: strongly anisotropic
  test::jitter(x, 0.05f * kDx, 9);
  x.push_back(Eigen::Vector3f(0.5f, 0.5f, 0.5f));  // an isolated particle
  const std::vector<float> vol(x.size(), kDx * kDx * kDx);
  detail::AnisotropySettings s;
  s.support = 2.0f * kDx;
  s.radius = 3.3f * kDx;
  s.n_eps = 5;
  s.spacing = kDx;
  const detail::Splats sp = detail::anisotropic_splats(x, vol, s);
  float max_stretch = 0.0f;
  for (const auto& e : sp.extent) max_stretch = std::max(max_stretch, e.maxCoeff() / s.support);
  EXPECT_GT(max_stretch, 1.0f);  // some kernel really is longer than the isotropic one
  const float cell = 0.5f * kDx;
  const detail::SparseField f = detail::evaluate_field(sp, cell, 0.5f);
  double max_err = 0.0, max_val = 0.0;
  for (int k = -12; k < 20; ++k)
    for (int j = -12; j < 14; ++j)
      for (int i = -12; i < 40; ++i) {
        const Eigen::Vector3f p = Eigen::Vector3f(i, j, k) * cell;
        double ref = 0.0;
        for (std::size_t q = 0; q < sp.size(); ++q)
          ref += sp.amplitude[q] * detail::profile((sp.G[q] * (p - sp.centers[q])).squaredNorm());
        max_err = std::max(max_err, std::abs(ref - f.at({i, j, k})));
        max_val = std::max(max_val, ref);
      }
  EXPECT_GT(max_val, 1.0);
  EXPECT_LT(max_err, 1e-4 * max_val);
}

TEST(Anisotropic, LatticeVarianceMatchesContinuumLimit) {
  // sum w x^2 / sum w over a ball tends to 0.15 r^2 (w = 1 - (d/r)^3)
  EXPECT_NEAR(detail::lattice_variance(30.0) / (30.0 * 30.0), 0.15, 0.002);
  // and an interior lattice particle gets exactly the isotropic kernel
  const auto x = validation::lattice_box(11, 11, 11, kDx);
  const std::vector<float> vol(x.size(), kDx * kDx * kDx);
  detail::AnisotropySettings s;
  s.support = 2.0f * kDx;
  s.radius = 3.3f * kDx;
  s.lambda = 0.9f;
  s.spacing = kDx;
  const detail::Splats sp = detail::anisotropic_splats(x, vol, s);
  const std::size_t c = (5 * 11 + 5) * 11 + 5;
  EXPECT_LT((sp.G[c] - Eigen::Matrix3f::Identity() / s.support).norm() * s.support, 1e-4f);
  EXPECT_LT((sp.centers[c] - x[c]).norm(), 1e-6f);
}

}  // namespace
}  // namespace wcsph::surface
