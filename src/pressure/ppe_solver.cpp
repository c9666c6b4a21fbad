#include "pressure/ppe_solver.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace isph {

LinearSolverKind parse_linear_solver(const std::string& name) {
  if (name == "bicgstab_jacobi") return LinearSolverKind::bicgstab_jacobi;
  if (name == "bicgstab_ilu0") return LinearSolverKind::bicgstab_ilu0;
  throw std::invalid_argument("unknown linear solver '" + name + "' (expected \"bicgstab_ilu0\" or \"bicgstab_jacobi\")");
}

std::string to_string(LinearSolverKind kind) {
  return kind == LinearSolverKind::bicgstab_jacobi ? "bicgstab_jacobi" : "bicgstab_ilu0";
}

PpeSolver::PpeSolver(PpeSolverParameters params) : params_(params) {
  if (params.kind == LinearSolverKind::bicgstab_jacobi) preconditioner_ = std::make_unique<JacobiPreconditioner>();
  else preconditioner_ = std::make_unique<Ilu0Preconditioner>();
}

void PpeSolver::clamp_fluid_tension(const Particles& particles) {
  const CsrMatrix& a = system_.matrix();
  const std::vector<double>& b = system_.rhs();
  const std::size_t rows = a.rows, nf = particles.n_fluid;
  for (std::size_t r = 0; r < rows; ++r)
    if (system_.particle_of(r) < nf) x_[r] = std::max(x_[r], 0.0);
  // Wall rows refer to fluid unknowns only: solve each for its wall pressure again (Eq. 20).
  for (std::size_t r = 0; r < rows; ++r) {
    if (system_.particle_of(r) < nf) continue;
    double s = b[r];
    for (std::uint32_t k = a.row_start[r]; k < a.row_start[r + 1]; ++k)
      if (k != a.diag[r]) s -= a.val[k] * x_[a.col[k]];
    x_[r] = s / a.val[a.diag[r]];
  }
}

PpeSolveReport PpeSolver::solve(const PpeInputs& in, Particles& particles) {
  using clock = std::chrono::steady_clock;
  PpeSolveReport report;
  const auto t0 = clock::now();
  system_.assemble(in);
  const std::size_t rows = system_.unknowns();
  x_.resize(rows);
  for (std::size_t r = 0; r < rows; ++r) x_[r] = particles.p[system_.particle_of(r)];
  const auto t1 = clock::now();
  preconditioner_->setup(system_.matrix());
  report.stats = krylov_.solve(system_.matrix(), *preconditioner_, system_.rhs().data(), x_.data(),
                               params_.tolerance, params_.max_iterations);
  if (params_.clamp_negative) clamp_fluid_tension(particles);
  const std::size_t n = particles.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t r = system_.row_of(i);
    particles.p[i] = r == PpeSystem::no_row ? 0.0 : x_[r];
  }
  const auto t2 = clock::now();
  report.unknowns = rows;
  report.assembly_seconds = std::chrono::duration<double>(t1 - t0).count();
  report.solve_seconds = std::chrono::duration<double>(t2 - t1).count();
  return report;
}

}  // namespace isph
