// The PPE's linear solvers on model problems: BiCGSTAB with Jacobi, ILU(0) and algebraic multigrid.
// Multigrid's point is an iteration count that does not grow with the number of unknowns, while
// the one-level preconditioners need more iterations on a finer grid (for the Laplacian, Jacobi's
// count grows like the grid's side).
#include <gtest/gtest.h>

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

TEST(AmgPreconditioner, WorksInAFixedSpaceWithIdentityRows) {
  // The PPE's rows are a subset of the particles. The hierarchy lives in the particle space: a
  // system over the even-numbered "particles" of a larger space solves as well as on its own.
  const isph::CsrMatrix a = convection_diffusion(64);
  std::vector<std::uint32_t> particle_of(a.rows);
  for (std::size_t r = 0; r < a.rows; ++r) particle_of[r] = std::uint32_t(2 * r + 1);
  isph::AmgPreconditioner m;
  m.set_row_space(&particle_of, 2 * a.rows + 3);
  EXPECT_LE(solve(a, m, 1e-8), 10);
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
