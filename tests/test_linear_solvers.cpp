// The PPE's linear solvers on model problems: BiCGSTAB with Jacobi, ILU(0) and algebraic multigrid.
// Multigrid's point is an iteration count that does not grow with the number of unknowns, while
// the one-level preconditioners need more iterations on a finer grid (for the Laplacian, Jacobi's
// count grows like the grid's side).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "pressure/amg_preconditioner.hpp"
#include "pressure/krylov.hpp"
#include "model_problems.hpp"

namespace {

using isph::test::convection_diffusion;

// Solves A x = b for b = A 1 from x = 0; returns the iterations, and checks the solution.
int solve(const isph::CsrMatrix& a, isph::Preconditioner& m, double tolerance) {
  std::vector<double> ones(a.rows, 1.0), b(a.rows), x(a.rows, 0.0), r(a.rows);
  a.multiply(ones.data(), b.data());
  m.setup(a);
  isph::Workspace workspace;
  const isph::SolveStats s = isph::bicgstab(a, m, b.data(), x.data(), tolerance, 2000, workspace);
  EXPECT_EQ(workspace.in_use(), 0u);  // the solver's vectors are given back
  EXPECT_TRUE(s.converged);
  a.multiply(x.data(), r.data());
  double rr = 0.0, bb = 0.0;
  for (std::size_t i = 0; i < a.rows; ++i) {
    rr += (b[i] - r[i]) * (b[i] - r[i]);
    bb += b[i] * b[i];
  }
  EXPECT_LE(std::sqrt(rr / bb), tolerance);  // the true residual, not only the recurrence's
  return s.iterations;
}

}  // namespace

TEST(AmgPreconditioner, IterationsDoNotGrowWithTheGrid) {
  // 32^2 and 128^2 unknowns. Two V-cycles an iteration reduce the error by far more than ten at
  // every size; Jacobi's count grows about like the grid's side (4 times the side here).
  std::vector<int> amg, jacobi;
  for (int m : {32, 128}) {
    const isph::CsrMatrix a = convection_diffusion(m);
    isph::AmgPreconditioner amg_m;
    isph::JacobiPreconditioner jacobi_m;
    amg.push_back(solve(a, amg_m, 1e-8));
    jacobi.push_back(solve(a, jacobi_m, 1e-8));
  }
  EXPECT_LE(amg[0], 10);
  EXPECT_LE(amg[1], 10);
  EXPECT_LE(amg[1], amg[0] + 2) << amg[0] << " " << amg[1];
  EXPECT_GT(jacobi[1], 2 * jacobi[0]) << jacobi[0] << " " << jacobi[1];  // the contrast: a one-level method's count grows
}

namespace {

// `a` spread over a space of 2 a.rows + 3 rows: row r becomes row 2 r + 1, and the other rows are
// placeholders x = 0 (the PPE's every_particle layout). Diagonal first in each row, or all the
// columns in increasing order.
isph::CsrMatrix spread(const isph::CsrMatrix& a, bool diagonal_first) {
  isph::CsrMatrix s;
  s.rows = 2 * a.rows + 3;
  s.row_start.push_back(0);
  for (std::size_t q = 0; q < s.rows; ++q) {
    const std::size_t start = s.col.size();
    if (q % 2 == 0 || q / 2 >= a.rows) {
      s.col.push_back(std::uint32_t(q));
      s.val.push_back(1.0);
    } else {
      const std::size_t r = q / 2;
      if (diagonal_first) {
        s.col.push_back(std::uint32_t(q));
        s.val.push_back(a.val[a.diag[r]]);
      }
      for (std::uint32_t e = a.row_start[r]; e < a.row_start[r + 1]; ++e) {
        if (diagonal_first && e == a.diag[r]) continue;
        s.col.push_back(2 * a.col[e] + 1);
        s.val.push_back(a.val[e]);
      }
    }
    for (std::size_t e = start; e < s.col.size(); ++e)
      if (s.col[e] == q) s.diag.push_back(std::uint32_t(e));
    s.row_start.push_back(std::uint32_t(s.col.size()));
  }
  return s;
}

}  // namespace

TEST(AmgPreconditioner, WorksInAFixedSpaceWithPlaceholderRows) {
  // The PPE's unknowns are a subset of the particles; for AMG it spreads them over a row per
  // particle. Such a system solves as well as the unknowns' own. hypre works on a matrix with
  // its diagonal first as it is, and on any other after a copy with the diagonal moved to the
  // front: the two give the same V-cycle to the last bit.
  const isph::CsrMatrix a = convection_diffusion(64);
  const isph::CsrMatrix first = spread(a, true), sorted = spread(a, false);
  isph::AmgPreconditioner m;
  EXPECT_LE(solve(first, m, 1e-8), 10);
  isph::AmgPreconditioner m_first, m_sorted;
  m_first.setup(first);
  m_sorted.setup(sorted);
  std::vector<double> r(first.rows), z_first(first.rows), z_sorted(first.rows);
  for (std::size_t q = 0; q < r.size(); ++q) r[q] = q % 2 == 0 ? 0.0 : std::sin(0.1 * double(q));
  m_first.apply(r.data(), z_first.data());
  m_sorted.apply(r.data(), z_sorted.data());
  double largest = 0.0;
  for (std::size_t q = 0; q < r.size(); ++q) {
    ASSERT_EQ(z_first[q], z_sorted[q]) << q;
    largest = std::max(largest, std::abs(z_first[q]));
  }
  EXPECT_GT(largest, 0.0);
}

TEST(AmgPreconditioner, VCycleIsTheSameOnEveryThreadCount) {
  // The V-cycle runs on all threads (hypre's own runs on one); its Gauss-Seidel sweeps work in a
  // fixed number of blocks, so that its result does not depend on the threads: the same to the
  // last bit on 1, 2 and 3 of them, with and without rows swept last. 128^2 unknowns, above the
  // size from which the levels run in parallel.
  const isph::CsrMatrix a = convection_diffusion(128);
  std::vector<double> r(a.rows);
  for (std::size_t q = 0; q < r.size(); ++q) r[q] = std::sin(0.01 * double(q)) + (q % 7 == 0 ? 1.0 : 0.0);
  const int threads = omp_get_max_threads();
  for (const std::size_t last : {a.rows, a.rows - a.rows / 10}) {
    std::vector<std::vector<double>> z;
    for (int t : {1, 2, 3}) {
      omp_set_num_threads(t);
      isph::AmgPreconditioner m;
      m.sweep_last(last);
      m.setup(a);
      z.emplace_back(a.rows);
      m.apply(r.data(), z.back().data());
    }
    omp_set_num_threads(threads);
    for (std::size_t k = 1; k < z.size(); ++k)
      for (std::size_t q = 0; q < a.rows; ++q) ASSERT_EQ(z[0][q], z[k][q]) << "threads " << k + 1 << ", row " << q;
    EXPECT_GT(std::abs(z[0][a.rows / 2]), 0.0);
  }
}

TEST(AmgPreconditioner, KeepsItsHierarchyForTheSetupInterval) {
  // Matrices that change from solve to solve (as the PPE's does from step to step) still solve to
  // the tolerance with a hierarchy built from the first of them; a new one is built after the
  // interval, and whenever the size changes.
  isph::AmgPreconditioner m(isph::AmgParameters{4});
  for (int k = 0; k < 6; ++k) EXPECT_LE(solve(convection_diffusion(64, 0.2 + 0.05 * k), m, 1e-8), 15) << k;
  EXPECT_EQ(m.setups(), 2);
  solve(convection_diffusion(48), m, 1e-8);
  EXPECT_EQ(m.setups(), 3);
}
