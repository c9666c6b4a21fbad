#pragma once
// Compressed sparse row matrix with sorted column indices, reused from step to step.
#include <cstdint>
#include <vector>

namespace isph {

struct CsrMatrix {
  std::size_t rows = 0;
  std::vector<std::uint32_t> row_start;  // rows + 1
  std::vector<std::uint32_t> col;
  std::vector<double> val;
  std::vector<std::uint32_t> diag;  // position of the diagonal entry of each row

  std::size_t nnz() const { return row_start.empty() ? 0 : row_start[rows]; }
  // y = A x
  void multiply(const double* x, double* y) const;
};

// Deterministic parallel dot product and norm: fixed blocks summed in order, so the result does
// not depend on the number of threads.
double dot(const double* a, const double* b, std::size_t n);

}  // namespace isph
