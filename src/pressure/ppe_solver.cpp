#include "pressure/ppe_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/stopwatch.hpp"
#include "pressure/amg_preconditioner.hpp"

namespace isph {

const char* linear_solver_names() { return "\"bicgstab_ilu0\", \"bicgstab_jacobi\" or \"amg\""; }

LinearSolverKind parse_linear_solver(const std::string& name) {
  if (name == "bicgstab_jacobi") return LinearSolverKind::bicgstab_jacobi;
  if (name == "bicgstab_ilu0") return LinearSolverKind::bicgstab_ilu0;
  if (name == "amg") return LinearSolverKind::amg;
  throw std::invalid_argument("unknown linear solver '" + name + "' (expected " + linear_solver_names() + ")");
}

std::string to_string(LinearSolverKind kind) {
  switch (kind) {
    case LinearSolverKind::bicgstab_jacobi: return "bicgstab_jacobi";
    case LinearSolverKind::bicgstab_ilu0: return "bicgstab_ilu0";
    case LinearSolverKind::amg: return "amg";
  }
  return "?";
}

PpeSolver::PpeSolver(PpeSolverParameters params, Workspace& workspace) : params_(params), workspace_(&workspace) {
  switch (params.kind) {
    case LinearSolverKind::bicgstab_jacobi: preconditioner_ = std::make_unique<JacobiPreconditioner>(); break;
    case LinearSolverKind::bicgstab_ilu0: preconditioner_ = std::make_unique<Ilu0Preconditioner>(); break;
    case LinearSolverKind::amg: {
      system_.set_layout(PpeLayout::every_particle);  // hypre works on the PPE's own matrix
      auto amg = std::make_unique<AmgPreconditioner>(AmgParameters{params.amg_setup_interval});
      amg_ = amg.get();
      preconditioner_ = std::move(amg);
      break;
    }
  }
}

void PpeSolver::particles_renumbered() {
  if (amg_) amg_->invalidate();
}

bool PpeSolver::next_solve_is_fresh() const { return !amg_ || amg_->rebuilds_next(); }
bool PpeSolver::next_solve_builds_hierarchy() const { return amg_ && amg_->rebuilds_next(); }

void PpeSolver::clamp_fluid_tension(const Particles& particles) {
  const std::size_t rows = system_.rows(), nf = particles.n_fluid;
  for (std::size_t r = 0; r < rows; ++r)
    if (system_.particle_of(r) < nf) x_[r] = std::max(x_[r], 0.0);  // placeholders are 0
  walls_from_fluid(particles);
}

void PpeSolver::walls_from_fluid(const Particles& particles) {
  // Wall rows refer to fluid unknowns only: solve each for its wall pressure again (Eq. 20).
  const CsrMatrix& a = system_.matrix();
  const std::vector<double>& b = system_.rhs();
  const std::size_t rows = a.rows, nf = particles.n_fluid;
  for (std::size_t r = 0; r < rows; ++r) {
    if (system_.particle_of(r) < nf) continue;
    double s = b[r];
    for (std::uint32_t k = a.row_start[r]; k < a.row_start[r + 1]; ++k)
      if (k != a.diag[r]) s -= a.val[k] * x_[a.col[k]];
    x_[r] = s / a.val[a.diag[r]];
  }
}

void PpeSolver::gather(const Particles& particles) {
  const std::size_t rows = system_.rows();
  x_.resize(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    const std::uint32_t i = system_.particle_of(r);
    x_[r] = system_.is_prescribed(i) ? 0.0 : particles.p[i];  // a placeholder row's x is 0
  }
}

void PpeSolver::scatter(Particles& particles) const {
  const std::size_t n = particles.size();
  for (std::size_t i = 0; i < n; ++i) {
    particles.p[i] = system_.is_prescribed(i) ? system_.prescribed(i) : x_[system_.row_of(i)];
  }
}

double PpeSolver::assemble(const PpeInputs& in, PpeContents contents) {
  const auto t0 = std::chrono::steady_clock::now();
  system_.assemble(in, contents);
  return seconds_since(t0);
}

void PpeSolver::require_whole_system(const char* what) const {
  if (!system_.whole())
    throw std::logic_error(std::string(what) + " needs the whole PPE system; it was assembled with the network's inputs alone");
}

PpeSolveReport PpeSolver::solve_assembled(Particles& particles, int max_iterations) {
  require_whole_system("the PPE solve");
  PpeSolveReport report;
  const auto t0 = std::chrono::steady_clock::now();
  gather(particles);
  if (amg_) amg_->sweep_last(particles.n_fluid);  // every_particle layout: the wall rows come last
  preconditioner_->setup(system_.matrix());
  report.stats = bicgstab(system_.matrix(), *preconditioner_, system_.rhs().data(), x_.data(), params_.tolerance,
                          max_iterations < 0 ? params_.max_iterations : max_iterations, *workspace_);
  if (params_.clamp_negative) clamp_fluid_tension(particles);
  scatter(particles);
  report.unknowns = system_.unknowns();
  report.solve_seconds = seconds_since(t0);
  return report;
}

void PpeSolver::complete_and_scatter(Particles& particles) {
  if (params_.clamp_negative) clamp_fluid_tension(particles);
  else walls_from_fluid(particles);
  scatter(particles);
}

void PpeSolver::complete_from_fluid(Particles& particles) {
  gather(particles);
  complete_and_scatter(particles);
}

void PpeSolver::sweep(int sweeps) {
  const CsrMatrix& a = system_.matrix();
  const std::vector<double>& b = system_.rhs();
  const std::size_t rows = a.rows;
  r_.resize(rows);
  for (int s = 0; s < sweeps; ++s) {
    a.multiply(x_.data(), r_.data());
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < rows; ++i) x_[i] += (b[i] - r_[i]) / a.val[a.diag[i]];
  }
}

void PpeSolver::relax(Particles& particles, int sweeps, double cell) {
  require_whole_system("relaxation");
  gather(particles);
  sweep(sweeps / 2);
  if (cell > 0.0) coarse_correct(particles, cell);
  sweep(sweeps - sweeps / 2);
  complete_and_scatter(particles);
}

void PpeSolver::coarse_correct(const Particles& particles, double cell) {
  const std::size_t rows = system_.rows();
  row_x_.resize(rows);
  row_y_.resize(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    row_x_[r] = particles.x[system_.particle_of(r)];
    row_y_[r] = particles.y[system_.particle_of(r)];
  }
  // The wall rows (Eq. 20) extrapolate the fluid's pressure: the correction extrapolates too. A
  // placeholder row (x = 0, every_particle layout) extrapolates from nothing: it stays 0.
  wall_row_.resize(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    const std::uint32_t i = system_.particle_of(r);
    wall_row_[r] = i >= particles.n_fluid || system_.is_prescribed(i);
  }
  // Where the coarse system cannot be solved (coarse_correction.hpp) the sweeps go on without it.
  coarse_.apply(system_.matrix(), system_.rhs().data(), row_x_.data(), row_y_.data(), cell, x_.data(), wall_row_.data());
}

double PpeSolver::relative_residual(const Particles& particles) {
  require_whole_system("the PPE residual");
  gather(particles);
  const CsrMatrix& a = system_.matrix();
  const std::vector<double>& b = system_.rhs();
  const std::size_t rows = a.rows;
  r_.resize(rows);
  a.multiply(x_.data(), r_.data());
  for (std::size_t i = 0; i < rows; ++i) r_[i] = b[i] - r_[i];
  const double bnorm = std::sqrt(dot(b.data(), b.data(), rows));
  if (rows == 0 || bnorm == 0.0) return 0.0;
  return std::sqrt(dot(r_.data(), r_.data(), rows)) / bnorm;
}

}  // namespace isph
