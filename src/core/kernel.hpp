#pragma once
// Cubic B-spline kernel in 2D (Monaghan & Lattanzio 1985), support radius 2h.
//   W(q) = sigma * { 1 - 1.5 q^2 + 0.75 q^3      0 <= q < 1
//                  { 0.25 (2 - q)^3              1 <= q < 2
//                  { 0                           q >= 2,      q = r/h, sigma = 10 / (7 pi h^2).
// The gradient is returned as F(r) with grad_i W(r_ij) = F(r) * (r_i - r_j); F <= 0.
#include <cmath>
#include <vector>

namespace isph {

class CubicSpline2D {
 public:
  explicit CubicSpline2D(double h);

  double h() const { return h_; }
  double support() const { return 2.0 * h_; }

  // Whether r lies inside the support, where W(r) > 0 (the test value() makes).
  bool inside_support(double r) const { return r * inv_h_ < 2.0; }
  // The same test from r^2, without the square root except within a relative 1e-9 of the
  // support's edge, where the rounding of sqrt and of r / h could decide it.
  bool inside_support_squared(double r2) const {
    // One rarely taken branch (a data-dependent one per pair would be mispredicted).
    const bool edge = (r2 >= inner2_) & (r2 < outer2_);
    if (edge) [[unlikely]] return inside_support(std::sqrt(r2));
    return r2 < inner2_;
  }

  double value(double r) const {
    const double q = r * inv_h_;
    if (q >= 2.0) return 0.0;
    if (q < 1.0) return sigma_ * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    const double t = 2.0 - q;
    return sigma_ * 0.25 * t * t * t;
  }

  // dW/dr divided by r, so that grad_i W = gradient_factor(r) * r_ij. Finite at r -> 0.
  double gradient_factor(double r) const {
    const double q = r * inv_h_;
    if (q >= 2.0) return 0.0;
    if (q < 1.0) return sigma_ * inv_h_ * inv_h_ * (-3.0 + 2.25 * q);
    const double t = 2.0 - q;
    return -sigma_ * 0.75 * t * t * inv_h_ / r;
  }

  // value() and gradient_factor() at a distance r inside the support (the gradient factor 0 at
  // r = 0): the same expressions, rounded the same way, written without branches. PairGeometry
  // stores each pair's F from the second; the operators form W with the first where they use it.
  double value_inside_support(double r) const {
    const double q = r * inv_h_;
    const double t = 2.0 - q;
    const double w_inner = sigma_ * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    const double w_outer = sigma_ * 0.25 * t * t * t;
    return q < 1.0 ? w_inner : w_outer;
  }
  double gradient_factor_inside_support(double r) const {
    const double q = r * inv_h_;
    const double t = 2.0 - q;
    const double f_inner = sigma_ * inv_h_ * inv_h_ * (-3.0 + 2.25 * q);
    const double f_outer = -sigma_ * 0.75 * t * t * inv_h_ / r;
    return r > 0.0 ? (q < 1.0 ? f_inner : f_outer) : 0.0;
  }

 private:
  double h_, inv_h_, sigma_;
  double inner2_, outer2_;  // (2h (1 -+ 1e-9))^2
};

// Sum of W over a perfect square lattice of spacing dx around (and including) a particle:
// the kernel sum of a full neighbourhood, used to turn kernel sums into density ratios.
double lattice_kernel_sum(const CubicSpline2D& kernel, double dx);

// The same lattice cut by a flat free surface `depth` above the particle (its top row at that
// height, nothing above it), as a fraction of the full sum: the density ratio a particle at that
// depth has at rest. 1 from the kernel support down.
double truncated_lattice_ratio(const CubicSpline2D& kernel, double dx, double depth);

// truncated_lattice_ratio tabulated at `intervals` + 1 depths over the kernel support and
// interpolated linearly; 1 from the support down.
class TruncatedLatticeTable {
 public:
  TruncatedLatticeTable(const CubicSpline2D& kernel, double dx, int intervals = 128);
  double operator()(double depth) const;

 private:
  double step_;
  std::vector<double> values_;
};

}  // namespace isph
