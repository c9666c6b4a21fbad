#include "core/kernel.hpp"

#include <cmath>
#include <numbers>

namespace isph {

CubicSpline2D::CubicSpline2D(double h)
    : h_(h), inv_h_(1.0 / h), sigma_(10.0 / (7.0 * std::numbers::pi * h * h)),
      inner2_((2.0 * h * (1.0 - 1e-9)) * (2.0 * h * (1.0 - 1e-9))),
      outer2_((2.0 * h * (1.0 + 1e-9)) * (2.0 * h * (1.0 + 1e-9))) {}

double lattice_kernel_sum(const CubicSpline2D& kernel, double dx) {
  const int n = static_cast<int>(std::ceil(kernel.support() / dx)) + 1;
  double sum = 0.0;
  for (int a = -n; a <= n; ++a)
    for (int b = -n; b <= n; ++b) sum += kernel.value(dx * std::sqrt(double(a * a + b * b)));
  return sum;
}

double truncated_lattice_ratio(const CubicSpline2D& kernel, double dx, double depth) {
  const int n = static_cast<int>(std::ceil(kernel.support() / dx)) + 1;
  double missing = 0.0;
  for (int m = 1; depth + m * dx < kernel.support(); ++m)
    for (int a = -n; a <= n; ++a) missing += kernel.value(std::hypot(dx * a, depth + m * dx));
  return 1.0 - missing / lattice_kernel_sum(kernel, dx);
}

TruncatedLatticeTable::TruncatedLatticeTable(const CubicSpline2D& kernel, double dx, int intervals)
    : step_(kernel.support() / double(intervals)) {
  for (int k = 0; k <= intervals; ++k) values_.push_back(truncated_lattice_ratio(kernel, dx, k * step_));
}

double TruncatedLatticeTable::operator()(double depth) const {
  const double s = depth / step_;
  if (!(s < double(values_.size() - 1))) return 1.0;  // a whole support deep (or infinitely deep)
  const std::size_t k = static_cast<std::size_t>(s);
  const double f = s - double(k);
  return (1.0 - f) * values_[k] + f * values_[k + 1];
}

}  // namespace isph
