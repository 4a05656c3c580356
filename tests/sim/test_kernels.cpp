// Kernel invariants (Monaghan 1992; Dehnen & Aly 2012): partition of unity on a lattice,
// vanishing gradient sum, gradient = finite difference, compact support.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/kernels.h"
#include "sim/neighbor_grid.h"

namespace wcsph::sim {
namespace {

template <class K, int D>
void check_moments(double ratio) {
  const double dx = 0.01, h = ratio * dx;
  const K k(h);
  const double vol = std::pow(dx, D);
  const int n = static_cast<int>(std::ceil(2.0 * ratio)) + 1;
  // an interior lattice point at the origin, and an off-lattice point
  for (const double shift : {0.0, 0.37}) {
    VecD<D> p = VecD<D>::Constant(shift * dx);
    double sum = 0.0;
    VecD<D> grad = VecD<D>::Zero();
    int cnt = 0;
    for (int i = -n; i <= n; ++i)
      for (int j = -n; j <= n; ++j)
        for (int l = (D == 3 ? -n : 0); l <= (D == 3 ? n : 0); ++l) {
          VecD<D> q;
          q[0] = i * dx;
          q[1] = j * dx;
          if constexpr (D == 3) q[2] = l * dx;
          const VecD<D> x = p - q;
          const double r = x.norm();
          sum += k.W(r) * vol;
          grad += k.grad_factor(r) * x * vol;
          cnt += r < k.support();
        }
    if (shift == 0.0) {
      EXPECT_NEAR(sum, 1.0, 1e-3) << "D=" << D << " ratio " << ratio;
      // symmetric lattice: the gradient sum vanishes to round-off (relative to |grad W| ~ 1/h)
      EXPECT_LT(grad.norm() * h, 1e-12);
    } else {
      EXPECT_NEAR(sum, 1.0, 2e-2);  // off-lattice: still close to one
    }
    EXPECT_GT(cnt, 5);
  }
}

TEST(Kernels, CubicSplineMoments2D) {
  check_moments<CubicSplineKernel<2>, 2>(1.2);
}
TEST(Kernels, CubicSplineMoments3D) {
  check_moments<CubicSplineKernel<3>, 3>(1.2);
}
// Wendland C2 needs a wider kernel for the lattice sum to reach 1e-3 (1.8 % at h = 1.2 dx).
TEST(Kernels, WendlandMoments2D) {
  check_moments<WendlandC2Kernel<2>, 2>(2.2);
}
TEST(Kernels, WendlandMoments3D) {
  check_moments<WendlandC2Kernel<3>, 3>(2.2);
}

// Integral of W over the support = 1 (numerical quadrature in radius).
template <class K, int D>
void check_normalisation() {
  const double h = 0.7;
  const K k(h);
  const int n = 200000;
  const double dr = k.support() / n;
  double s = 0.0;
  for (int i = 0; i < n; ++i) {
    const double r = (i + 0.5) * dr;
    s += k.W(r) * (D == 2 ? 2.0 * M_PI * r : 4.0 * M_PI * r * r) * dr;
  }
  EXPECT_NEAR(s, 1.0, 1e-8);
}
TEST(Kernels, Normalisation) {
  check_normalisation<CubicSplineKernel<2>, 2>();
  check_normalisation<CubicSplineKernel<3>, 3>();
  check_normalisation<WendlandC2Kernel<2>, 2>();
  check_normalisation<WendlandC2Kernel<3>, 3>();
}

template <class K>
void check_gradient_and_support() {
  const double h = 0.013;
  const K k(h);
  for (int i = 1; i < 400; ++i) {
    const double r = i * (2.2 * h) / 400.0;
    const double e = 1e-7 * h;
    const double fd = (k.W(r + e) - k.W(r - e)) / (2.0 * e);
    const double analytic = k.grad_factor(r) * r;  // dW/dr
    EXPECT_NEAR(analytic, fd, 1e-6 * std::abs(k.W(0.0)) / h) << "r/h = " << r / h;
    // the pair loops' branch-free form, given 1/r
    EXPECT_NEAR(k.grad_factor(r, 1.0 / r), k.grad_factor(r), 1e-12 * std::abs(k.grad_factor(0.0)))
        << "r/h = " << r / h;
    if (r >= k.support()) {
      EXPECT_EQ(k.W(r), 0.0);
      EXPECT_EQ(k.grad_factor(r), 0.0);
      EXPECT_EQ(k.grad_factor(r, 1.0 / r), 0.0);
    } else {
      EXPECT_GT(k.W(r), 0.0);
    }
  }
  // r = 2h: q = r * (1/h) may round to 2 - ulp, leaving W ~ ulp^3 (4 ulp^4) times W(0)
  EXPECT_LT(k.W(2.0 * h), 1e-30 * k.W(0.0));
  EXPECT_EQ(k.W(2.0 * h * (1.0 + 1e-12)), 0.0);
  EXPECT_EQ(k.W(5.0 * h), 0.0);
  EXPECT_TRUE(std::isfinite(k.grad_factor(0.0)));
  EXPECT_LT(k.grad_factor(0.5 * h), 0.0);  // repulsive direction: dW/dr < 0
}
TEST(Kernels, GradientIsFiniteDifferenceAndSupportIsCompact) {
  check_gradient_and_support<CubicSplineKernel<2>>();
  check_gradient_and_support<CubicSplineKernel<3>>();
  check_gradient_and_support<WendlandC2Kernel<2>>();
  check_gradient_and_support<WendlandC2Kernel<3>>();
}

TEST(Kernels, CubicSplineConstants) {
  const double h = 0.1;
  EXPECT_NEAR(CubicSplineKernel<2>(h).W(0.0), 10.0 / (7.0 * M_PI * h * h), 1e-9);
  EXPECT_NEAR(CubicSplineKernel<3>(h).W(0.0), 1.0 / (M_PI * h * h * h), 1e-9);
  // q = 1: sigma / 4
  EXPECT_NEAR(CubicSplineKernel<3>(h).W(h), 0.25 / (M_PI * h * h * h), 1e-9);
}

}  // namespace
}  // namespace wcsph::sim
