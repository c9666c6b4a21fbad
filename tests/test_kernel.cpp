// The cubic B-spline kernel: it integrates to one, its gradient is the derivative of its value,
// and on a lattice its discrete moments are those of the continuous kernel.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/kernel.hpp"

using isph::CubicSpline2D;

TEST(Kernel, IntegratesToOne) {
  const CubicSpline2D k(0.013);
  // Midpoint rule in polar coordinates: integral of W over the plane = 2 pi int_0^2h W(r) r dr.
  const int n = 20000;
  const double dr = k.support() / n;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double r = (i + 0.5) * dr;
    sum += k.value(r) * r * dr;
  }
  EXPECT_NEAR(2.0 * M_PI * sum, 1.0, 1e-8);
}

TEST(Kernel, GradientIsTheDerivative) {
  const CubicSpline2D k(1.0);
  for (double r : {0.1, 0.5, 0.99, 1.01, 1.5, 1.9}) {
    const double e = 1e-6;
    const double dwdr = (k.value(r + e) - k.value(r - e)) / (2 * e);
    EXPECT_NEAR(k.gradient_factor(r) * r, dwdr, 1e-7) << "r = " << r;
  }
  EXPECT_EQ(k.value(2.0), 0.0);
  EXPECT_EQ(k.gradient_factor(2.0), 0.0);
  EXPECT_TRUE(std::isfinite(k.gradient_factor(1e-12)));
}

TEST(Kernel, BranchFreeEvaluationRoundsAsTheScalarOne) {
  // The operators form W and F with value_inside_support() and gradient_factor_inside_support();
  // the tests reason with value() and gradient_factor(). They must agree to the last bit, at
  // random offsets and at the branch points (r = h, r -> 2h, r = 0).
  const CubicSpline2D k(0.013);
  std::vector<double> rx, ry;
  unsigned state = 12345;
  auto uniform = [&state] { state = state * 1664525u + 1013904223u; return (state >> 8) * (1.0 / 16777216.0); };
  for (int i = 0; i < 20000; ++i) {
    const double r = uniform() * k.support(), a = uniform() * 2.0 * M_PI;
    rx.push_back(r * std::cos(a));
    ry.push_back(r * std::sin(a));
  }
  for (double r : {0.0, 1e-12, k.h(), std::nextafter(k.h(), 0.0), std::nextafter(k.support(), 0.0)}) {
    rx.push_back(r);
    ry.push_back(0.0);
  }
  for (std::size_t i = 0; i < rx.size(); ++i) {
    const double r = std::sqrt(rx[i] * rx[i] + ry[i] * ry[i]);
    ASSERT_TRUE(k.inside_support(r));
    ASSERT_TRUE(k.inside_support_squared(rx[i] * rx[i] + ry[i] * ry[i]));
    const double w = k.value_inside_support(r), f = k.gradient_factor_inside_support(r);
    ASSERT_EQ(w, k.value(r)) << "r = " << r;
    ASSERT_EQ(f, r > 0.0 ? k.gradient_factor(r) : 0.0) << "r = " << r;
    ASSERT_GT(w, 0.0);
  }
  // Next to the edge of the support the squared test decides as the test on r, and both as
  // W > 0 (r = 2h itself can round either way: q = r / h is rounded).
  for (double r = 0.999999 * k.support(); r < 1.000001 * k.support(); r += 1e-7 * k.support())
    for (double s : {r, std::nextafter(r, 0.0), std::nextafter(r, 1.0)}) {
      const double rs = std::sqrt(s * s);
      ASSERT_EQ(k.inside_support_squared(s * s), k.inside_support(rs)) << "r = " << s;
      ASSERT_EQ(k.inside_support(rs), k.value(rs) > 0.0) << "r = " << s;
    }
}

TEST(Kernel, LatticeMomentsMatchTheContinuum) {
  // On a square lattice with h = 1.3 dx: sum_j V W_ij = 1 (partition of unity) and
  // sum_j V (r_j - r_i) (x) grad_i W_ij = I (what a consistent gradient needs), to within the
  // quadrature error of the lattice (about 1 % for h/dx = 1.3).
  const double dx = 0.01;
  const CubicSpline2D k(1.3 * dx);
  EXPECT_NEAR(isph::lattice_kernel_sum(k, dx) * dx * dx, 1.0, 5e-3);
  double mxx = 0.0, mxy = 0.0, myy = 0.0;
  for (int a = -4; a <= 4; ++a)
    for (int b = -4; b <= 4; ++b) {
      const double rx = -a * dx, ry = -b * dx;  // r_i - r_j with r_i at the origin
      const double f = k.gradient_factor(std::hypot(rx, ry));
      mxx += -dx * dx * f * rx * rx;
      mxy += -dx * dx * f * rx * ry;
      myy += -dx * dx * f * ry * ry;
    }
  EXPECT_NEAR(mxx, 1.0, 1.5e-2);
  EXPECT_NEAR(myy, 1.0, 1.5e-2);
  EXPECT_NEAR(mxy, 0.0, 1e-12);
}

TEST(Kernel, TruncatedLatticeRatioIsTheRestDensityUnderASurface) {
  // A particle on the surface row of a half lattice has the kernel sum of the rows at and below
  // it; one row down, that of the rows up to one spacing above it; from the support down, the
  // full sum. In between the ratio grows with depth, and it is continuous.
  const double dx = 0.01;
  const CubicSpline2D k(1.3 * dx);
  const double full = isph::lattice_kernel_sum(k, dx);
  auto rows_up_to = [&](int top) {  // kernel sum over the lattice rows b <= top
    double s = 0.0;
    for (int a = -4; a <= 4; ++a)
      for (int b = -4; b <= top; ++b) s += k.value(dx * std::hypot(double(a), double(b)));
    return s / full;
  };
  EXPECT_NEAR(isph::truncated_lattice_ratio(k, dx, 0.0), rows_up_to(0), 1e-12);
  EXPECT_NEAR(isph::truncated_lattice_ratio(k, dx, dx), rows_up_to(1), 1e-12);
  // On the surface the upper half of the support is empty but the particle's own row is kept.
  EXPECT_GT(isph::truncated_lattice_ratio(k, dx, 0.0), 0.5);
  EXPECT_LT(isph::truncated_lattice_ratio(k, dx, 0.0), 0.9);
  EXPECT_DOUBLE_EQ(isph::truncated_lattice_ratio(k, dx, k.support()), 1.0);
  double previous = 0.0;
  for (double z = 0.0; z <= k.support(); z += 0.01 * dx) {
    const double r = isph::truncated_lattice_ratio(k, dx, z);
    EXPECT_GE(r, previous - 1e-15) << z;
    EXPECT_LT(r - previous, z == 0.0 ? 1.0 : 0.01) << z;  // no jump between samples 0.01 dx apart
    previous = r;
  }
}
