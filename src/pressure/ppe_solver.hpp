#pragma once
// The pressure solve of the projection step: assembles the PPE (ppe_assembly.hpp), solves it
// with BiCGSTAB from the previous pressure as initial guess, and writes the pressure of fluid and
// wall particles (zero where prescribed).
#include <memory>
#include <string>

#include "pressure/krylov.hpp"
#include "pressure/ppe_assembly.hpp"

namespace isph {

enum class LinearSolverKind { bicgstab_jacobi, bicgstab_ilu0 };

LinearSolverKind parse_linear_solver(const std::string& name);  // throws std::invalid_argument
std::string to_string(LinearSolverKind kind);

struct PpeSolverParameters {
  LinearSolverKind kind = LinearSolverKind::bicgstab_ilu0;
  double tolerance = 1e-6;
  int max_iterations = 2000;
  // Negative pressures are set to zero after the solve: a free-surface flow of water cannot
  // sustain tension, and tension in particle methods drives the tensile instability.
  bool clamp_negative = true;
};

struct PpeSolveReport {
  SolveStats stats;
  std::size_t unknowns = 0;
  double assembly_seconds = 0.0;
  double solve_seconds = 0.0;
};

class PpeSolver {
 public:
  explicit PpeSolver(PpeSolverParameters params);

  PpeSolveReport solve(const PpeInputs& in, Particles& particles);
  const PpeSystem& system() const { return system_; }

 private:
  PpeSolverParameters params_;
  PpeSystem system_;
  std::unique_ptr<Preconditioner> preconditioner_;
  BiCgStab krylov_;
  std::vector<double> x_;
};

}  // namespace isph
