#include "physics/pair_geometry.hpp"

#include <omp.h>

#include <stdexcept>

namespace isph {

namespace {
// F of a row's pairs from their distances, in the kernel's vectorised loop; one place, so that a
// row's F formed again is the same to the last bit.
void form_gradient_factors(const CubicSpline2D& kernel, const double* r, std::uint32_t m, double* f) {
  for (std::uint32_t k = 0; k < m; ++k) f[k] = kernel.gradient_factor_inside_support(r[k]);
}
}  // namespace

void PairGeometry::compute(const Particles& particles, const NeighbourSearch& built, const CubicSpline2D& kernel) {
  if (!built.built()) throw std::logic_error("the pairs need a neighbour build");
  kernel_ = &kernel;
  const std::size_t n = particles.size();
  const std::vector<std::uint32_t>& slot = built.candidate_offset();
  if (slot.size() != n + 1) throw std::logic_error("the neighbour build is not of these particles");
  neighbours.offset.resize(n + 1);
  neighbours.row_end.resize(n);
  neighbours.offset[n] = slot[n];
  // As many slots as the candidates have; each thread packs the pairs of its block of rows from
  // where the block's candidates start, so the slots a block leaves at its end are never written
  // (nor resident).
  resize_for_overwrite(neighbours.index, slot[n]);
  resize_for_overwrite(f, slot[n]);
  const double* x = particles.x.data();
  const double* y = particles.y.data();
  std::uint32_t* index = neighbours.index.data();
  const auto inside = [&kernel](double r2) { return kernel.inside_support_squared(r2); };
#pragma omp parallel
  {
    const std::size_t threads = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t lo = n * t / threads, hi = n * (t + 1) / threads;
    std::uint32_t o = lo < n ? slot[lo] : 0;
    std::vector<double> r;  // one row's |r_ij|, for the kernel's vectorised loop
    for (std::size_t i = lo; i < hi; ++i) {
      const std::uint32_t capacity = slot[i + 1] - slot[i];
      if (r.size() < capacity) r.resize(capacity);
      neighbours.offset[i] = o;
      std::uint32_t m = 0;
      built.for_each_candidate_of(i, x, y, inside, [&](std::uint32_t j, double r2) {
        index[o + m] = j;
        r[m] = std::sqrt(r2);
        ++m;
      });
      form_gradient_factors(kernel, r.data(), m, f.data() + o);
      o += m;
      neighbours.row_end[i] = o;
    }
  }
}

void PairGeometry::restore_gradient_factors(const Particles& particles) {
  const std::size_t n = particles.size();
  resize_for_overwrite(f, neighbours.offset[n]);
  const double* x = particles.x.data();
  const double* y = particles.y.data();
  const CubicSpline2D& kernel = *kernel_;
#pragma omp parallel
  {
    std::vector<double> r;
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t b = neighbours.begin(i), e = neighbours.end(i);
      if (r.size() < e - b) r.resize(e - b);
      for (std::uint32_t k = b; k < e; ++k) {
        const std::uint32_t j = neighbours.index[k];
        const double dx = x[i] - x[j], dy = y[i] - y[j];
        r[k - b] = std::sqrt(dx * dx + dy * dy);
      }
      form_gradient_factors(kernel, r.data(), e - b, f.data() + b);
    }
  }
}

}  // namespace isph
