#include "physics/pair_geometry.hpp"

#include <omp.h>

namespace isph {

void PairGeometry::compute(const Particles& particles, const NeighbourList& candidates,
                           const CubicSpline2D& kernel) {
  kernel_ = &kernel;
  const std::size_t n = particles.size();
  const std::size_t slots = candidates.offset[n];
  neighbours.offset.resize(n + 1);
  neighbours.row_end.resize(n);
  neighbours.offset[n] = static_cast<std::uint32_t>(slots);
  // As many slots as the candidates have; each thread packs the pairs of its block of rows from
  // where the block's candidates start, so the slots a block leaves at its end are never written
  // (nor resident).
  resize_for_overwrite(neighbours.index, slots);
  resize_for_overwrite(f, slots);
  const double* x = particles.x.data();
  const double* y = particles.y.data();
  std::uint32_t* index = neighbours.index.data();
#pragma omp parallel
  {
    const std::size_t threads = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t lo = n * t / threads, hi = n * (t + 1) / threads;
    std::uint32_t o = lo < n ? candidates.offset[lo] : 0;
    std::vector<double> r;  // one row's |r_ij|, for the kernel's vectorised loop
    for (std::size_t i = lo; i < hi; ++i) {
      const std::uint32_t b = candidates.offset[i], e = candidates.offset[i + 1];
      if (r.size() < e - b) r.resize(e - b);
      neighbours.offset[i] = o;
      const double xi = x[i], yi = y[i];
      std::uint32_t m = 0;
      for (std::uint32_t k = b; k < e; ++k) {
        const std::uint32_t j = candidates.index[k];
        const double dx = xi - x[j], dy = yi - y[j];
        const double r2 = dx * dx + dy * dy;
        if (!kernel.inside_support_squared(r2)) continue;
        index[o + m] = j;
        r[m] = std::sqrt(r2);
        ++m;
      }
      double* fi = f.data() + o;
      for (std::uint32_t k = 0; k < m; ++k) fi[k] = kernel.gradient_factor_inside_support(r[k]);
      o += m;
      neighbours.row_end[i] = o;
    }
  }
}

}  // namespace isph
