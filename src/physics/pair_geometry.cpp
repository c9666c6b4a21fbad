#include "physics/pair_geometry.hpp"

namespace isph {

void PairGeometry::compute(const Particles& particles, const NeighbourList& candidates,
                           const CubicSpline2D& kernel) {
  kernel_ = &kernel;
  const std::size_t n = particles.size();
  const std::size_t slots = candidates.index.size();
  neighbours.offset.assign(candidates.offset.begin(), candidates.offset.begin() + n + 1);
  neighbours.row_end.resize(n);
  // Sized like the candidate list's storage, which keeps its capacity between builds.
  if (neighbours.index.size() < slots) {
    neighbours.index.resize(slots);
    f.resize(slots);
  }
  const double* x = particles.x.data();
  const double* y = particles.y.data();
  std::uint32_t* index = neighbours.index.data();
#pragma omp parallel
  {
    std::vector<double> r;  // one row's |r_ij|, for the kernel's vectorised loop
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t b = candidates.offset[i], e = candidates.offset[i + 1];
      if (r.size() < e - b) r.resize(e - b);
      std::uint32_t o = 0;
      const double xi = x[i], yi = y[i];
      for (std::uint32_t k = b; k < e; ++k) {
        const std::uint32_t j = candidates.index[k];
        const double dx = xi - x[j], dy = yi - y[j];
        const double r2 = dx * dx + dy * dy;
        if (!kernel.inside_support_squared(r2)) continue;
        index[b + o] = j;
        r[o] = std::sqrt(r2);
        ++o;
      }
      neighbours.row_end[i] = b + o;
      double* fi = f.data() + b;
      for (std::uint32_t k = 0; k < o; ++k) fi[k] = kernel.gradient_factor_inside_support(r[k]);
    }
  }
}

}  // namespace isph
