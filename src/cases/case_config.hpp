#pragma once
// A case file (TOML) turned into a validated configuration. Every key is checked against the
// schema in case_schema.cpp, which also says which keys each case kind takes: unknown keys, keys
// of another kind, wrong types and impossible values are reported as a CaseError naming the key
// and, where known, the line.
#include <algorithm>
#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pressure/gnn/gnn_precision.hpp"

namespace isph {

class CaseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class CaseKind { dam_break, sloshing, solitary_wave };
const char* to_string(CaseKind k);

enum class ProbeKind { pressure, wave_gauge };

// [solver] pressure: where each step's pressure comes from from gnn_start on (README, ISPH_GNN).
enum class PressureMode { ppe, gnn, hybrid, gnn_warmstart, ppe_truncated };
// The mode of a case-file name, or false where the name is not one.
bool parse_pressure_mode(const std::string& name, PressureMode& mode);
const char* to_string(PressureMode m);
// The names, for messages: "ppe", "gnn", ...
std::string pressure_mode_names();

struct ProbeConfig {
  std::string name;
  ProbeKind kind = ProbeKind::pressure;
  double x = 0.0, y = 0.0;  // tank coordinates (sloshing: moving with the tank; flume: from the piston's rest position)
};

enum class ObstacleShape { rectangle, polygon, circle };

// A solid obstacle fixed to the tank (it moves with a swaying tank).
struct ObstacleConfig {
  std::string name;
  ObstacleShape shape = ObstacleShape::rectangle;
  std::vector<std::array<double, 2>> points;  // rectangle: two corners; polygon: the vertices
  double x = 0.0, y = 0.0, radius = 0.0;      // circle
};

struct CaseConfig {
  // [case]
  std::string name;
  CaseKind kind = CaseKind::dam_break;
  // [fluid]
  double density = 1000.0;    // kg/m^3
  double viscosity = 1.0e-6;  // kinematic, m^2/s
  double gravity = 9.81;      // m/s^2, pointing down (-y)
  std::string turbulence = "none";  // "none" (laminar) or "sps" (Smagorinsky sub-particle scale)
  double smagorinsky = 0.12;       // C_s of the SPS closure: nu_t = (C_s dx)^2 |S|
  // [geometry]
  double tank_length = 0.0;  // inner length; for a flume, geometry.flume_length (default 40 d)
  double tank_height = 0.0;
  double column_width = 0.0, column_height = 0.0;  // dam break
  double water_depth = 0.0;                         // sloshing, solitary wave
  double slope_angle = 0.0, slope_toe = 0.0;        // flume beach: degrees (0: none), toe x
  double baffle_x = 0.0, baffle_height = 0.0, baffle_thickness = 0.0;  // flume baffle (height 0: none)
  // [motion] sloshing: x_tank = amplitude sin(omega t)
  double amplitude = 0.0, omega = 0.0;
  // [wave] solitary wave height
  double wave_height = 0.0;
  // [resolution]
  double dx = 0.0;
  double h_over_dx = 1.3;
  std::size_t max_particles = 2'000'000;
  // Initial fluid positions perturbed by a uniform random offset of up to jitter * dx in x and y
  // (0: the lattice), drawn from a generator seeded with jitter_seed: a robustness check, since a
  // run that a 1e-9 dx perturbation changes beyond its tolerance is chaotic there.
  double jitter = 0.0;
  int jitter_seed = 0;
  // [time]
  double end = 0.0;
  double dt = 0.0;  // 0: 0.1 * dx (s, dx in m)
  double output_interval = 0.0;  // 0: frames at start and end only
  double sample_interval = 0.0;  // probes and diagnostics; 0: every step
  // Checkpoints: every checkpoint_interval simulated seconds where that key is given (0: none),
  // and otherwise every checkpoint_wall_interval wall-clock seconds (0: none).
  std::optional<double> checkpoint_interval;
  double checkpoint_wall_interval = 300.0;
  std::vector<double> profile_times;  // free-surface profiles written at these times (s)
  // [analysis] the window of the elevation error against the analytical solution (s; end 0: run end)
  double error_start = 0.0, error_end = 0.0;
  // [solver]
  std::string scheme = "conventional";
  // Pressure mode: "ppe" (the Poisson solve every step); "gnn" (the network's prediction from
  // gnn_start on, unchecked); "hybrid" (the prediction, checked by the guard: where its relative
  // PPE residual exceeds guard_residual the step is solved by the PPE from the prediction);
  // "gnn_warmstart" (the PPE solved to its tolerance from the prediction as initial guess);
  // "ppe_truncated" (no network: correction_iterations of the PPE solver from the previous
  // pressure, the baseline a corrected prediction has to beat).
  PressureMode pressure = PressureMode::ppe;
  std::string model;         // the GNN model file (relative paths: to the case file's folder)
  double gnn_start = -1.0;   // s; < 0: the family's default (gnn_start_time())
  double guard_residual = 1.0;
  // gnn, hybrid: iterations of the PPE solver applied to the prediction before the guard looks
  // at it (0: the prediction as it is, the paper's method); ppe_truncated: its iterations.
  // < 0: the mode's default (correction_iterations_used()).
  int correction_iterations = -1;
  // gnn, hybrid, ppe_truncated: Jacobi sweeps x += D^-1 (b - A x) on the PPE applied to the
  // prediction (or the reused pressure) before the correction iterations and the guard: a smoother
  // for the particle-scale part of the pressure, which local inputs do not predict (README,
  // ISPH_GNN). 0: none.
  int relaxation_sweeps = 0;
  // gnn, hybrid, ppe_truncated: a Galerkin coarse-grid correction of the prediction (or the reused
  // pressure) on the bilinear hats of a grid of this cell size in units of dx
  // (pressure/coarse_correction.hpp), between the first half of the relaxation sweeps and the
  // second: the field-wide part of the error, which sweeps and local inputs leave. 0: none.
  double coarse_correction = 0.0;
  // gnn with nothing after the prediction (no correction iterations, sweeps or coarse correction):
  // true assembles the whole PPE each network step, to report the residuals of the network's and
  // the previous step's pressure in it (diagnostics.csv: gnn_residual, previous_residual); false
  // assembles only what the network needs (PpeContents::network_inputs), and those columns are nan.
  bool gnn_residuals = false;
  // The network's inference precision: "fp32", or "bf16" (the dense layers' products in
  // bfloat16 with float sums, GnnPrecision; twice the multiply-adds a cycle on AVX512_BF16).
  GnnPrecision gnn_precision = GnnPrecision::fp32;
  std::string linear_solver = "bicgstab_ilu0";  // or "bicgstab_jacobi", "amg"
  int amg_setup_interval = 10;  // amg: PPE solves between two builds of the multigrid hierarchy
  double tolerance = 1e-6;
  int max_iterations = 2000;
  double alpha = 0.01;
  // [s] The density-error share given as a relaxation time tau instead: alpha = dt / tau (at most
  // 1), so that the share of the density error corrected per second, alpha / dt, stays the same
  // when dx and with it dt change. 0: solver.alpha itself.
  double density_relaxation_time = 0.0;
  double density_error_share() const {
    return density_relaxation_time > 0.0 ? std::min(1.0, time_step() / density_relaxation_time) : alpha;
  }
  // The density error in the source is measured against the density ratio a particle at its
  // distance from the free surface has at rest (the kernel sum of a lattice cut by a flat
  // surface), instead of against 1; false: against 1 everywhere.
  bool surface_density_reference = true;
  // Wall particles above the free surface (no fluid at their mirror image, physics/wall_wetness.hpp):
  // "off", every wall particle counts as fluid; "detection", the dry ones are left out of the
  // free-surface detection (its density test and its quadrants); "all", out of the density ratio
  // of the PPE source too (README, "Clean pressure").
  std::string dry_walls = "off";
  // Width of the band of density ratios above the free-surface threshold (0.9) over which the PPE
  // row of a fluid particle not flagged as free surface blends from the Dirichlet row p = 0 (at
  // the threshold) to the interior row (at the threshold + the width), with a cosine ramp, so that
  // a particle joining or leaving the surface changes its row by a little; 0: no blending (the
  // default: with the default shifting it can feed the disorder it is meant to smooth; README,
  // "Clean pressure").
  double surface_blend = 0.0;
  // The Dirichlet value of the free-surface particles: "zero", p = 0 at their centres; "layer",
  // the hydrostatic pressure of the half spacing between a particle's centre and the surface above
  // it, rho0 g (dx / 2) max(0, n_y) with n the outward normal -sum_j grad_i W_ij normalised, so
  // that p = 0 lies on the surface rather than dx/2 below it (README, "Clean pressure"). With
  // surface_blend, the blended rows tend to that value instead of 0.
  std::string surface_pressure = "zero";
  // The free-surface detection's quadrant test (3) flags only particles whose density ratio is at
  // most this (physics/free_surface.hpp); 0: no bound (the default).
  double surface_quadrant_density_max = 0.0;
  // The share of the projection's wall term that the wall rows carry (PpeInputs::u_star ...;
  // README, "Clean pressure"): 0, Eq. (20) alone; 1, the pressure step that stops each fluid
  // neighbour's normal velocity relative to the wall in one step.
  double wall_normal_velocity = 0.0;
  // The wall pressure: "neighbours", Eq. (20), each fluid neighbour's pressure continued
  // hydrostatically to the wall particle; "mirror", the fluid pressure at the wall particle's
  // mirror image across the face (linear moving-least-squares weights) continued along the
  // normal, Eq. (20) where those weights do not apply (physics/wall_mirror.hpp).
  std::string wall_pressure = "neighbours";
  double wall_contact_ramp = 0.0;  // [dx] the wall contact slows approaching water from its distance + this, a limiter
  // [dx] the wall contact stops a fluid particle's motion into a wall closer than this (a limiter;
  // physics/wall_contact.hpp); in [0.25, 1].
  double wall_contact_distance = 0.5;
  // Where in the step the pressure is found: r* = r_n + theta dt u*, the walls at t_n + theta dt.
  // 1: at the step's end (the paper's r* ~ r_{n+1}); a free oscillation then loses (omega dt)^2 / 4
  // of its amplitude a step. 0.5: at its midpoint, which keeps it (README, "The method").
  double pressure_stage = 1.0;
  bool clamp_negative_pressure = true;
  bool shifting = true;
  double shifting_coefficient = 2.0;
  bool free_surface_shifting = true;
  double shifting_speed_floor = 0.0;  // the fraction of the largest fluid speed below which D stops falling
  double shifting_pressure_coefficient = 0.0;  // B: D gains B max(p, 0) dt^2 / rho
  // [[probes]], [[obstacles]]
  std::vector<ProbeConfig> probes;
  std::vector<ObstacleConfig> obstacles;
  // Warnings found while reading (printed by the caller).
  std::vector<std::string> warnings;

  double time_step() const { return dt > 0.0 ? dt : 0.1 * dx; }
  // Whether the mode needs the network (a model file).
  bool uses_gnn() const {
    return pressure == PressureMode::gnn || pressure == PressureMode::hybrid ||
           pressure == PressureMode::gnn_warmstart;
  }
  // The correction iterations the mode runs: correction_iterations, or by default
  // kHybridCorrectionIterations for hybrid and none for the others (gnn is the paper's network).
  static constexpr int kHybridCorrectionIterations = 8;
  int correction_iterations_used() const {
    if (correction_iterations >= 0) return correction_iterations;
    return pressure == PressureMode::hybrid ? kHybridCorrectionIterations : 0;
  }
  // Whether the network's steps assemble only the network's inputs of the PPE: gnn with nothing
  // after the prediction and without gnn_residuals.
  bool assembles_network_inputs_only() const {
    return pressure == PressureMode::gnn && correction_iterations_used() == 0 && relaxation_sweeps == 0 &&
           coarse_correction == 0.0 && !gnn_residuals;
  }
  // Whether the pressure stops being the full PPE solve at gnn_start (every mode but ppe).
  bool departs_from_ppe() const { return pressure != PressureMode::ppe; }
  // Simulated time from which the GNN modes use the network: gnn_start, or by default
  // t sqrt(g/L) = 0.8 for a dam break (the paper's section 3.1, L the tank length) and ten steps
  // for the wave cases, which start from rest (the network needs a PPE pressure to start from).
  double gnn_start_time() const;
  int wall_layers() const;
  // Still-water level above the bottom (0 for a dam break): wave gauges report elevation above it.
  double still_water_level() const { return kind == CaseKind::dam_break ? 0.0 : water_depth; }
  // Particle count of the case, computed before anything is allocated.
  std::size_t estimated_particles() const;
};

// Reads and validates a case file; `overrides` are "section.key=value" strings applied on top
// (the value is read as a TOML value, or as a string where it is not one).
CaseConfig load_case(const std::string& path, const std::vector<std::string>& overrides = {});
// Same, from TOML text (for tests); `source` names it in messages.
CaseConfig parse_case(const std::string& text, const std::string& source,
                      const std::vector<std::string>& overrides = {});

}  // namespace isph
