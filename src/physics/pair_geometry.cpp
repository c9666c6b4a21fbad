#include "physics/pair_geometry.hpp"

#include <cmath>

namespace isph {

void PairGeometry::compute(const Particles& particles, const NeighbourList& list,
                           const CubicSpline2D& kernel) {
  const std::size_t n = particles.size();
  const std::size_t m = list.offset[n];
  if (rx.size() < m) {
    const std::size_t cap = list.index.size();
    rx.resize(cap); ry.resize(cap); w.resize(cap); f.resize(cap);
  }
  const double* x = particles.x.data();
  const double* y = particles.y.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = list.offset[i]; k < list.offset[i + 1]; ++k) {
      const std::uint32_t j = list.index[k];
      const double dx = x[i] - x[j], dy = y[i] - y[j];
      const double r = std::sqrt(dx * dx + dy * dy);
      rx[k] = dx; ry[k] = dy;
      w[k] = kernel.value(r);
      f[k] = r > 0.0 ? kernel.gradient_factor(r) : 0.0;
    }
  }
}

}  // namespace isph
