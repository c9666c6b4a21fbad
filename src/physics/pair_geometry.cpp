#include "physics/pair_geometry.hpp"

#include <cmath>

namespace isph {

void PairGeometry::compute(const Particles& particles, const NeighbourList& candidates,
                           const CubicSpline2D& kernel) {
  const std::size_t n = particles.size();
  const std::size_t slots = candidates.index.size();
  neighbours.offset.assign(candidates.offset.begin(), candidates.offset.begin() + n + 1);
  neighbours.row_end.resize(n);
  // Sized like the candidate list's storage, which keeps its capacity between builds.
  if (neighbours.index.size() < slots) {
    neighbours.index.resize(slots);
    rx.resize(slots); ry.resize(slots); w.resize(slots); f.resize(slots);
  }
  const double* x = particles.x.data();
  const double* y = particles.y.data();
  std::uint32_t* index = neighbours.index.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t b = candidates.offset[i];
    std::uint32_t o = b;
    const double xi = x[i], yi = y[i];
    for (std::uint32_t k = b; k < candidates.offset[i + 1]; ++k) {
      const std::uint32_t j = candidates.index[k];
      const double dx = xi - x[j], dy = yi - y[j];
      if (!kernel.inside_support_squared(dx * dx + dy * dy)) continue;
      index[o] = j;
      rx[o] = dx; ry[o] = dy;
      ++o;
    }
    neighbours.row_end[i] = o;
    kernel.evaluate_inside_support(rx.data() + b, ry.data() + b, o - b, w.data() + b, f.data() + b);
  }
}

}  // namespace isph
