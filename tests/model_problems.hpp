#pragma once
// Model linear systems for the solver tests.
#include <cstdint>

#include "pressure/sparse_matrix.hpp"

namespace isph::test {

// The 5-point Laplacian -(u_xx + u_yy) on an m x m grid with Dirichlet boundaries (scaled by h^2),
// plus a small upwind convection term so that the matrix is not symmetric, as the PPE's is not.
inline isph::CsrMatrix convection_diffusion(int m, double convection = 0.2) {
  isph::CsrMatrix a;
  a.rows = std::size_t(m) * m;
  a.row_start.push_back(0);
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) {
      const auto add = [&](int ii, int jj, double v) {
        if (ii < 0 || jj < 0 || ii >= m || jj >= m) return;
        a.col.push_back(std::uint32_t(jj * m + ii));
        a.val.push_back(v);
      };
      add(i, j - 1, -1.0);
      add(i - 1, j, -1.0 - convection);
      a.diag.push_back(std::uint32_t(a.col.size()));
      add(i, j, 4.0 + convection);
      add(i + 1, j, -1.0);
      add(i, j + 1, -1.0);
      a.row_start.push_back(std::uint32_t(a.col.size()));
    }
  return a;
}

}  // namespace isph::test
