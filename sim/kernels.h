// SPH smoothing kernels as value types with h fixed at construction (support 2h, q = r / h).
// Cubic spline: Monaghan 1992 "Smoothed particle hydrodynamics" (ARA&A 30), eq. 2.6 form
//   W = sigma (1 - 1.5 q^2 + 0.75 q^3) for q <= 1, (sigma / 4)(2 - q)^3 for 1 < q <= 2,
//   sigma = 10 / (7 pi h^2) in 2D, 1 / (pi h^3) in 3D.
// Wendland C2: Wendland 1995; Dehnen & Aly 2012 (MNRAS 425) table 1, written with support 2h:
//   W = A (1 - q/2)^4 (2q + 1), A = 7 / (4 pi h^2) in 2D, 21 / (16 pi h^3) in 3D.
// grad_factor(r) = (dW/dr) / r, so grad W(x) = grad_factor(|x|) x; finite at r = 0 for both.
// W and the pair loops' grad_factor(r, 1/r) are templates over the scalar: a vector of eight
// doubles with the same operators (the solver's AVX-512 force loop) evaluates the same operations
// in the same order, so its lanes equal the scalar results bitwise.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

namespace wcsph::sim {

// max(a, 0) and min(a, 0) without a branch (exact: a + |a| is 2a or 0); the pair loops call them
// once per neighbour, where a data-dependent branch would mispredict half the time.
inline double positive_part(double a) {
  return 0.5 * (a + std::abs(a));
}
inline double negative_part(double a) {
  return 0.5 * (a - std::abs(a));
}

template <int D>
class CubicSplineKernel {
  static_assert(D == 2 || D == 3);

 public:
  explicit CubicSplineKernel(double h)
      : h_(h),
        inv_h_(1.0 / h),
        sigma_(D == 2 ? 10.0 / (7.0 * std::numbers::pi * h * h)
                      : 1.0 / (std::numbers::pi * h * h * h)),
        quarter_sigma_(0.25 * sigma_),
        grad_scale_(0.25 * sigma_ / (h * h)),
        grad_scale_h_(0.25 * sigma_ / h) {}

  double h() const { return h_; }
  double support() const { return 2.0 * h_; }

  // W = sigma/4 ((2-q)_+^3 - 4 (1-q)_+^3): both branches without a jump.
  template <class T>
  T W(T r) const {
    const T q = r * inv_h_;
    const T t1 = positive_part(1.0 - q);
    const T t2 = positive_part(2.0 - q);
    return quarter_sigma_ * (t2 * t2 * t2 - 4.0 * t1 * t1 * t1);
  }

  // (dW/dr)/r = sigma/(4 h^2) (-12 + 9q) for q < 1, sigma/(4 h^2) (-3 (2-q)^2 / q) for q >= 1.
  double grad_factor(double r) const {
    const double q = r * inv_h_;
    const double t2 = positive_part(2.0 - q);
    const double inner = -12.0 + 9.0 * q;
    const double outer = -3.0 * t2 * t2 / std::max(q, 1.0);
    return grad_scale_ * (q < 1.0 ? inner : outer);
  }

  // The same for r > 0 given 1/r, without a branch or a division (the pair loops):
  // dW/dq = sigma/4 (12 (1-q)_+^2 - 3 (2-q)_+^2), so (dW/dr)/r = sigma/(4h) (...) / r.
  template <class T>
  T grad_factor(T r, T inv_r) const {
    const T q = r * inv_h_;
    const T t1 = positive_part(1.0 - q);
    const T t2 = positive_part(2.0 - q);
    return grad_scale_h_ * (12.0 * t1 * t1 - 3.0 * t2 * t2) * inv_r;
  }

 private:
  double h_, inv_h_, sigma_, quarter_sigma_, grad_scale_, grad_scale_h_;
};

template <int D>
class WendlandC2Kernel {
  static_assert(D == 2 || D == 3);

 public:
  explicit WendlandC2Kernel(double h)
      : h_(h),
        inv_h_(1.0 / h),
        a_(D == 2 ? 7.0 / (4.0 * std::numbers::pi * h * h)
                  : 21.0 / (16.0 * std::numbers::pi * h * h * h)),
        grad_scale_(-5.0 * a_ / (h * h)) {}

  double h() const { return h_; }
  double support() const { return 2.0 * h_; }

  template <class T>
  T W(T r) const {
    const T q = r * inv_h_;
    const T u = positive_part(1.0 - 0.5 * q);
    const T u2 = u * u;
    return a_ * u2 * u2 * (2.0 * q + 1.0);
  }

  // dW/dq = -5 A q u^3, so (dW/dr)/r = -5 A u^3 / h^2.
  double grad_factor(double r) const { return grad_factor(r, 0.0); }
  template <class T>
  T grad_factor(T r, T /*inv_r*/) const {
    const T u = positive_part(1.0 - 0.5 * r * inv_h_);
    return grad_scale_ * u * u * u;
  }

 private:
  double h_, inv_h_, a_, grad_scale_;
};

}  // namespace wcsph::sim
