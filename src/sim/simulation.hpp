#pragma once
// The projection-method ISPH time loop (the paper's Eqs. 6-12):
//   1. predictor at r_n:   u* = u_n + (g + div(nu grad u_n)) dt,  r* = r_n + u* dt
//   2. at r*: free surface (Appendix A), p_s, PPE (Eq. 9) with wall rows (Eq. 20), correction
//              u_{n+1} = u* - dt/rho grad p,  r_{n+1} = r_n + (u_n + u_{n+1}) dt / 2
//   3. at r_{n+1}: particle shifting.
// The scheme chooses the operators of step 2 (Laplacian, divergence, pressure gradient):
// "conventional" SPH operators, or "cq" Taylor-fit operators (QuadraticFitOperators); the
// viscous term uses the conventional ones in both.
// Neighbour lists are built with a skin and rebuilt when a particle has moved half the skin;
// fluid particles are reordered by cell every `reorder_interval` steps.
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cases/case_config.hpp"
#include "cases/body_motion.hpp"
#include "cases/scene_builder.hpp"
#include "core/kernel.hpp"
#include "core/neighbour_search.hpp"
#include "core/particles.hpp"
#include "core/workspace.hpp"
#include "physics/conventional_operators.hpp"
#include "physics/free_surface.hpp"
#include "physics/quadratic_fit_operators.hpp"
#include "physics/pair_geometry.hpp"
#include "physics/shifting.hpp"
#include "physics/viscosity.hpp"
#include "physics/wall_contact.hpp"
#include "physics/wall_mirror.hpp"
#include "physics/wall_wetness.hpp"
#include "pressure/gnn/gnn_pressure.hpp"
#include "pressure/ppe_solver.hpp"

namespace isph {

struct StepTimings {
  // gnn: the network's prediction (graph, inputs, forward pass, wall pressures from it);
  // residuals: the PPE residuals of the previous and the predicted pressure that the GNN modes
  // measure (the hybrid's guard; diagnostics otherwise).
  double neighbours = 0, operators = 0, assembly = 0, solve = 0, gnn = 0, residuals = 0, rest = 0;
  double total() const { return neighbours + operators + assembly + solve + gnn + residuals + rest; }
  // The pressure stage: the PPE's assembly and solve, or the network's prediction and residuals.
  double pressure() const { return assembly + solve + gnn + residuals; }
};

// Where a step's pressure came from.
enum class PressureSource {
  ppe,             // the PPE solve (pressure = "ppe", or before gnn_start)
  gnn,             // the network's prediction
  guard_fallback,  // the network's prediction failed the guard; the PPE solved from it
  gnn_warmstart,   // the PPE solved from the network's prediction (pressure = "gnn_warmstart")
  ppe_truncated,   // correction_iterations of the PPE solver from the previous pressure
};

struct StepReport {
  int ppe_iterations = 0;
  double ppe_residual = 0.0;
  bool ppe_converged = true;
  double max_speed = 0.0;
  std::size_t wall_crossings = 0;  // fluid particles found inside a solid after this step
  std::size_t wall_contacts = 0;   // fluid particles whose velocity the wall condition corrected
  double wall_penetration = 0.0;   // deepest a fluid particle got into a solid before the correction [m]
  std::size_t operator_fallbacks = 0;  // cq scheme: interior fluid particles whose fit was rejected
  PressureSource pressure_source = PressureSource::ppe;
  // Relative PPE residual of the network's prediction, after its correction iterations if any
  // (ppe_truncated: of the truncated solve); 0 before gnn_start and in ppe mode.
  double gnn_residual = 0.0;
  double previous_residual = 0.0;  // that of the previous step's pressure in this step's system (likewise)
  double pressure_seconds = 0.0;  // the pressure stage of this step
  // Persistence: ||p^{n+1} - p^n|| / ||p^{n+1} - p_s^{n+1}|| over the fluid particles off the free
  // surface at n+1 (0 where the dynamic part is zero): how far the previous pressure is from this
  // step's, relative to the part of it a network predicts. The shares of ||p^{n+1} - p^n||^2
  // carried by particles with a free-surface neighbour, and by the others with a wall neighbour
  // (the rest is the bulk), say where the change sits.
  double persistence = 0.0, change_near_surface = 0.0, change_near_wall = 0.0;
};

// The inputs and the result of one pressure solve, particle by particle in the simulation's
// current order (ids say which is which), for training data: the graph is the particles at r*,
// where the PPE is solved; its inputs u*, the source gamma of Eq. (9) and the pressure the solve
// started from; its output the new pressure; p_s the hydrostatic reference of both.
struct PressureStepRecord {
  double time = 0.0;  // t_{n+1}
  std::vector<std::int64_t> id;
  std::vector<std::uint8_t> kind, free_surface;
  std::vector<double> x, y, u_star, v_star, gamma, p_previous, p, p_s;
};

// What a checkpoint must hold besides the particles to continue bit for bit.
struct SimulationClock {
  std::int64_t step = 0;
  std::int64_t last_reorder_step = 0;
};

// The positions the neighbour lists were last built from: a resumed run rebuilds the same lists
// from them, so a checkpoint changes nothing in the run that writes it.
struct NeighbourBuildPositions {
  std::vector<double> x, y;
};

class Simulation {
 public:
  // With a GNN pressure mode, reads config.model (ModelFileError naming the file and the problem).
  explicit Simulation(const CaseConfig& config);

  StepReport step();
  // While set, every step() fills *record with its pressure solve (nullptr stops it).
  void record_pressure_steps(PressureStepRecord* record) { record_ = record; }
  // A reason if the state is no longer valid (NaN, a particle outside the domain).
  std::optional<std::string> check_state() const;

  double time() const { return static_cast<double>(clock_.step) * dt_; }
  double dt() const { return dt_; }
  std::int64_t step_index() const { return clock_.step; }
  const Particles& particles() const { return particles_; }
  const Scene& scene() const { return scene_; }
  // The wall bodies' displacement, velocity and acceleration at the current time.
  BodyStates bodies() const { return motions_.at(time()); }
  const BodyMotions& motions() const { return motions_; }
  const CubicSpline2D& kernel() const { return kernel_; }
  double lattice_sum() const { return lattice_sum_; }
  double gravity_y() const { return gravity_y_; }
  const StepTimings& timings() const { return timings_; }
  const GnnPressure* gnn() const { return gnn_.get(); }

  // Bins the particles at their current positions for point queries (probes). Changes no state.
  const NeighbourSearch& search_at_current_positions();

  // Checkpoint support: the full state, and a way to put it back.
  const SimulationClock& clock() const { return clock_; }
  NeighbourBuildPositions neighbour_build_positions() const { return {search_.build_x(), search_.build_y()}; }
  // Puts the state back; the neighbour lists are rebuilt from `built` when it matches the
  // particles (and from the current positions otherwise).
  void restore(const Particles& particles, const SimulationClock& clock, const NeighbourBuildPositions& built);
  // Whether a checkpoint taken now resumes bit for bit: not while the PPE's AMG preconditioner
  // reuses a hierarchy built from an earlier step's matrix (a resume starts without it).
  bool checkpoint_resumes_exactly() const { return ppe_.next_solve_is_fresh(); }

 private:
  void ensure_neighbours(bool allow_reorder);
  void compute_pairs(bool allow_reorder);
  // Puts the wall particles where their bodies are at time t, with the bodies' velocity and acceleration.
  void place_walls(double t);
  void fill_record(const std::vector<double>& p_previous);
  void measure_persistence(StepReport& report) const;
  // Per fluid particle, the density ratio at rest from its distance to the free surface (see
  // CaseConfig::surface_density_reference).
  void fill_density_reference(double* reference) const;
  // The wall particles' wetness at the current positions, for the density ratio and the
  // free-surface detection (null when solver.dry_walls is off; physics/wall_wetness.hpp).
  const double* wall_wetness();
  // Free surface and density ratios at the current pairs, with the dry wall particles left out
  // as solver.dry_walls says.
  void detect_free_surface();
  // The pressure at r* by the configured mode, on the PPE system assembled there; fills the
  // report's PPE fields.
  void solve_pressure(StepReport& report);
  // Whether this step's pressure departs from the PPE (the mode's, from gnn_start on).
  bool departs_this_step() const;

  CaseConfig config_;
  Particles particles_;
  BodyMotions motions_;
  Scene scene_;
  CubicSpline2D kernel_;
  double dt_, gravity_y_, lattice_sum_, skin_;
  TruncatedLatticeTable rest_density_;  // the density ratio at rest against the depth below the surface
  NeighbourSearch search_;        // the neighbour build the pairs come from
  NeighbourSearch probe_search_;  // the current positions binned for the probes
  PairGeometry pairs_;
  ConventionalOperators ops_;
  QuadraticFitOperators cq_;
  bool cq_scheme_;
  // The stages' temporaries (the viscous acceleration, the divergence and the PPE's optional
  // inputs, the Krylov vectors, the pressure gradient, the shifts, the reordering's), lent to one
  // stage at a time.
  Workspace workspace_;
  ViscousAcceleration viscosity_;
  FreeSurfaceDetector detector_;
  HydrostaticReference hydrostatic_;
  PpeSolver ppe_;
  std::unique_ptr<GnnPressure> gnn_;  // the GNN modes only
  double gnn_start_ = 0.0;
  ParticleShifting shifting_;
  SimulationClock clock_;
  StepTimings timings_;
  bool force_rebuild_ = true;
  PressureStepRecord* record_ = nullptr;
  static constexpr std::int64_t reorder_interval = 25;

  // Scratch, reused every step.
  std::vector<double> xn_, yn_, un_, vn_, us_, vs_;
  std::vector<double> wall_normal_x_, wall_normal_y_;  // per wall particle, into the fluid
  std::vector<double> p_previous_, p_before_gnn_;
  std::vector<double> wall_wetness_;  // per wall particle
  WallMirrorStencils wall_mirror_;  // solver.wall_pressure = "mirror"
  std::vector<std::uint32_t> order_;
};

}  // namespace isph
