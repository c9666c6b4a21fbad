#include "pressure/sparse_matrix.hpp"

#include <algorithm>

namespace isph {

void CsrMatrix::multiply(const double* x, double* y) const {
  const std::uint32_t* rs = row_start.data();
  const std::uint32_t* c = col.data();
  const double* a = val.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < rows; ++i) {
    double s = 0.0;
    for (std::uint32_t k = rs[i]; k < rs[i + 1]; ++k) s += a[k] * x[c[k]];
    y[i] = s;
  }
}

double dot(const double* a, const double* b, std::size_t n) {
  constexpr std::size_t block = 2048;
  const std::size_t nblocks = (n + block - 1) / block;
  constexpr std::size_t stack_blocks = 4096;
  double partial_stack[stack_blocks];
  std::vector<double> partial_heap;
  double* partial = partial_stack;
  if (nblocks > stack_blocks) { partial_heap.resize(nblocks); partial = partial_heap.data(); }
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < nblocks; ++k) {
    const std::size_t lo = k * block, hi = std::min(n, lo + block);
    double s = 0.0;
    for (std::size_t i = lo; i < hi; ++i) s += a[i] * b[i];
    partial[k] = s;
  }
  double s = 0.0;
  for (std::size_t k = 0; k < nblocks; ++k) s += partial[k];
  return s;
}

}  // namespace isph
