#pragma once
// The pressure solve of the projection step: assembles the PPE (ppe_assembly.hpp), solves it
// with BiCGSTAB from the previous pressure as initial guess, and writes the pressure of fluid and
// wall particles (zero where prescribed).
#include <memory>
#include <string>

#include "pressure/coarse_correction.hpp"
#include "pressure/krylov.hpp"
#include "pressure/ppe_assembly.hpp"

namespace isph {

class AmgPreconditioner;

// BiCGSTAB preconditioned by Jacobi (the paper's solver), by ILU(0), or by one V-cycle of
// algebraic multigrid (amg_preconditioner.hpp).
enum class LinearSolverKind { bicgstab_jacobi, bicgstab_ilu0, amg };

const char* linear_solver_names();  // the names parse_linear_solver takes, for messages
LinearSolverKind parse_linear_solver(const std::string& name);  // throws std::invalid_argument
std::string to_string(LinearSolverKind kind);

struct PpeSolverParameters {
  LinearSolverKind kind = LinearSolverKind::bicgstab_ilu0;
  double tolerance = 1e-6;
  int max_iterations = 2000;
  int amg_setup_interval = 10;  // amg: solves between two builds of the multigrid hierarchy
  // Negative fluid pressures set to zero after the solve ([solver] clamp_negative_pressure), and
  // the wall pressures extrapolated again by Eq. (20) from the clamped fluid: water in a
  // free-surface flow sustains no tension, and without the clamp the tension under thin dam-break
  // fronts and at impacts sucks particles through the walls. Wall particles above a still free
  // surface keep their (negative) linear extrapolation, which balances the corner particles.
  bool clamp_negative = true;
};

struct PpeSolveReport {
  SolveStats stats;
  std::size_t unknowns = 0;
  double solve_seconds = 0.0;
};

class PpeSolver {
 public:
  // The Krylov solver's vectors are borrowed from `workspace` (which outlives the solver).
  PpeSolver(PpeSolverParameters params, Workspace& workspace);

  // Assembles the system at the current positions (in every mode: the GNN modes take gamma, the
  // rows and the residual from it; the network alone only what it needs, PpeContents); its
  // assembly time is returned.
  double assemble(const PpeInputs& in, PpeContents contents = PpeContents::whole);
  // Solves the assembled system from the pressure now in `particles` as the initial guess.
  // solve_assembled, relax and relative_residual need the whole system (std::logic_error if not).
  PpeSolveReport solve_assembled(Particles& particles, int max_iterations = -1);
  // Takes the fluid pressure now in `particles` as the fluid part of the solution: zero where the
  // system prescribes it (free surface, floating groups), tension clamped where configured, and
  // the wall pressure of Eq. (20) from that fluid pressure.
  void complete_from_fluid(Particles& particles);
  // `sweeps` Jacobi sweeps x <- x + D^-1 (b - A x) on the assembled system (fluid and wall rows)
  // from the pressure now in `particles`, then completed as by complete_from_fluid. A smoother:
  // it damps the particle-scale part of the error and leaves the smooth part nearly as it was.
  // With cell > 0 a coarse-grid correction (coarse_correction.hpp, cells of `cell` m) comes
  // between the first sweeps / 2 sweeps and the rest.
  void relax(Particles& particles, int sweeps, double cell = 0.0);
  // ||b - A x|| / ||b|| of the pressure now in `particles`, the solver's own residual measure
  // (one sparse product). 0 where b = 0.
  double relative_residual(const Particles& particles);

  // The particles were renumbered (the fluid reordered for memory locality): a preconditioner
  // kept from earlier steps (AMG's hierarchy) is built anew at the next solve.
  void particles_renumbered();
  // Whether the next solve starts afresh, with nothing kept from earlier solves but the initial
  // guess (false while AMG reuses a hierarchy): a checkpoint taken then resumes bit for bit.
  bool next_solve_is_fresh() const;
  // Whether the next solve builds an AMG hierarchy (linear_solver = "amg").
  bool next_solve_builds_hierarchy() const;

  const PpeSystem& system() const { return system_; }
  const PpeSolverParameters& parameters() const { return params_; }

 private:
  void gather(const Particles& particles);  // x_ from the particles' pressure
  void scatter(Particles& particles) const;  // the particles' pressure from x_
  void clamp_fluid_tension(const Particles& particles);
  void walls_from_fluid(const Particles& particles);
  // The rows x_ holds completed as the system prescribes (tension clamped where configured, or
  // the walls of Eq. (20) from the fluid) and written back to the particles.
  void complete_and_scatter(Particles& particles);
  void require_whole_system(const char* what) const;

  PpeSolverParameters params_;
  PpeSystem system_;
  std::unique_ptr<Preconditioner> preconditioner_;
  AmgPreconditioner* amg_ = nullptr;  // preconditioner_ when it is the AMG one
  Workspace* workspace_;
  std::vector<double> x_, r_, row_x_, row_y_;
  std::vector<std::uint8_t> wall_row_;
  CoarseCorrection coarse_;
  void sweep(int sweeps);  // Jacobi sweeps on x_
  void coarse_correct(const Particles& particles, double cell);  // the coarse-grid correction of x_
};

}  // namespace isph
