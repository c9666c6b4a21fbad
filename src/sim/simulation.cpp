#include "sim/simulation.hpp"

#include <fmt/format.h>
#include <malloc.h>

#include <algorithm>
#include <cmath>

#include "core/stopwatch.hpp"

namespace isph {
namespace {

using clock_type = std::chrono::steady_clock;

PpeSolverParameters ppe_parameters(const CaseConfig& c) {
  PpeSolverParameters p;
  p.kind = parse_linear_solver(c.linear_solver);
  p.tolerance = c.tolerance;
  p.max_iterations = c.max_iterations;
  p.amg_setup_interval = c.amg_setup_interval;
  p.clamp_negative = c.clamp_negative_pressure;
  return p;
}

ViscosityParameters viscosity_parameters(const CaseConfig& c) {
  ViscosityParameters v;
  v.nu = c.viscosity;
  v.model = parse_turbulence_model(c.turbulence);
  v.smagorinsky = c.smagorinsky;
  return v;
}

ShiftingParameters shifting_parameters(const CaseConfig& c) {
  ShiftingParameters s;
  s.enabled = c.shifting;
  s.coefficient = c.shifting_coefficient;
  s.free_surface = c.free_surface_shifting;
  s.speed_floor = c.shifting_speed_floor;
  s.pressure_coefficient = c.shifting_pressure_coefficient;
  return s;
}

}  // namespace

Simulation::Simulation(const CaseConfig& config)
    : config_(config),
      motions_(config),
      scene_(build_scene(config, motions_.max_excursion(), particles_)),
      kernel_(config.h_over_dx * config.dx),
      dt_(config.time_step()),
      gravity_y_(-config.gravity),
      lattice_sum_(lattice_kernel_sum(kernel_, config.dx)),
      skin_(0.5 * config.dx),
      rest_density_(kernel_, config.dx),
      search_(scene_.grid(), kernel_.support() + skin_),
      probe_search_(scene_.grid(), kernel_.support() + skin_),
      ops_(kernel_.h()),
      cq_(kernel_.h()),
      cq_scheme_(config.scheme == "cq"),
      viscosity_(viscosity_parameters(config)),
      detector_(FreeSurfaceParameters{.quadrant_density_ratio_max = config.surface_quadrant_density_max}),
      ppe_(ppe_parameters(config), workspace_),
      shifting_(shifting_parameters(config), kernel_, config.dx) {
  if (config.uses_gnn()) gnn_ = std::make_unique<GnnPressure>(config.model, config.dx, config.gnn_precision);
  if (config.departs_from_ppe()) gnn_start_ = config.gnn_start_time();
  if (config.wall_normal_velocity > 0.0) scene_.wall_normals(wall_normal_x_, wall_normal_y_);
  place_walls(0.0);
  // Initial state: fluid at rest, free surface detected, hydrostatic pressure as the first guess.
  compute_pairs(true);
  detect_free_surface();
  hydrostatic_.compute(particles_, gravity_y_);
  for (std::size_t i = 0; i < particles_.n_fluid; ++i) particles_.p[i] = particles_.p_s[i];
}

void Simulation::place_walls(double t) {
  const BodyStates b = motions_.at(t);
  Particles& P = particles_;
  for (std::size_t k = 0, i = P.n_fluid; i < P.size(); ++i, ++k) {
    const BodyState& s = b[static_cast<int>(scene_.wall_body[k])];
    P.x[i] = scene_.wall_rest_x[k] + s.x;
    P.u[i] = s.u;
    P.v[i] = 0.0;
    P.wall_ax[k] = s.a;
    P.wall_ay[k] = 0.0;
  }
}

void Simulation::ensure_neighbours(bool allow_reorder) {
  const Particles& P = particles_;
  const std::size_t n = P.size();
  const std::vector<double>& xb = search_.build_x();
  const std::vector<double>& yb = search_.build_y();
  bool rebuild = force_rebuild_ || !search_.built() || xb.size() != n;
  if (!rebuild) {
    const double limit2 = 0.25 * skin_ * skin_;
    for (std::size_t i = 0; i < n && !rebuild; ++i) {
      const double dx = P.x[i] - xb[i], dy = P.y[i] - yb[i];
      rebuild = dx * dx + dy * dy > limit2;
    }
  }
  if (!rebuild) return;
  if (allow_reorder && clock_.step - clock_.last_reorder_step >= reorder_interval) {
    search_.bin(particles_);
    search_.fluid_cell_order(particles_.n_fluid, order_);
    particles_.permute_fluid(order_, workspace_.borrow(1, particles_.n_fluid)[0]);
    ppe_.particles_renumbered();
    clock_.last_reorder_step = clock_.step;
  }
  search_.build(particles_, kernel_.support() + skin_);
  force_rebuild_ = false;
}

void Simulation::compute_pairs(bool allow_reorder) {
  auto t0 = clock_type::now();
  ensure_neighbours(allow_reorder);
  timings_.neighbours += seconds_since(t0);
  t0 = clock_type::now();
  pairs_.compute(particles_, search_, kernel_);
  timings_.operators += seconds_since(t0);
}

const NeighbourSearch& Simulation::search_at_current_positions() {
  probe_search_.bin(particles_);
  return probe_search_;
}

void Simulation::restore(const Particles& particles, const SimulationClock& clock, const NeighbourBuildPositions& built) {
  particles_ = particles;
  clock_ = clock;
  force_rebuild_ = built.x.size() != particles_.size() || built.y.size() != particles_.size();
  if (force_rebuild_) return;
  // The lists the interrupted run had: the same positions binned and searched in the same order
  // give the same candidate pairs in the same order.
  Particles at_build = particles_;
  at_build.x = built.x;
  at_build.y = built.y;
  search_.build(at_build, kernel_.support() + skin_);
}

StepReport Simulation::step() {
  Particles& P = particles_;
  const std::size_t n = P.size(), nf = P.n_fluid;
  const double dt = dt_, gy = gravity_y_, theta = config_.pressure_stage;
  StepReport report;
  for (auto* a : {&xn_, &yn_, &un_, &vn_, &us_, &vs_}) a->resize(n);
  const OperatorContext ctx{P, pairs_};

  // 1. Predictor at r_n.
  compute_pairs(true);
  auto t0 = clock_type::now();
  {
    const Workspace::Lease viscous = workspace_.borrow(2, nf);
    double *const lu = viscous[0], *const lv = viscous[1];
    if (viscosity_.active()) {
      if (viscosity_.needs_gradient()) ops_.prepare_gradient(ctx);
      viscosity_.compute(ctx, ops_, lu, lv, workspace_);
    } else {
      std::fill(lu, lu + nf, 0.0);
      std::fill(lv, lv + nf, 0.0);
    }
    timings_.operators += seconds_since(t0);
    t0 = clock_type::now();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < nf; ++i) {
      xn_[i] = P.x[i]; yn_[i] = P.y[i]; un_[i] = P.u[i]; vn_[i] = P.v[i];
      us_[i] = P.u[i] + lu[i] * dt;
      vs_[i] = P.v[i] + (gy + lv[i]) * dt;
      P.x[i] += us_[i] * theta * dt;
      P.y[i] += vs_[i] * theta * dt;
    }
  }
  // The walls move to t_n + theta dt: the pressure is found at r* = r_n + theta dt u*, by default
  // (theta = 1) at r* ~ r_{n+1}. For an oscillation x'' = -omega^2 x whose force is taken at
  // x_n + theta dt v_n, the step's map (with the trapezoidal position update below) has the
  // determinant 1 + (omega dt)^2 (1/2 - theta): theta = 1 takes (omega dt)^2 / 4 of the amplitude a
  // step, theta = 1/2 keeps it (docs/clean_pressure.md, "The pressure at the step's midpoint").
  place_walls((static_cast<double>(clock_.step) + theta) * dt);
  // Wall particles carry the intermediate velocity that the projection turns into the wall
  // velocity: u*_w = U_w + (g - a_w) dt, since their pressure gradient (Eq. 20) is rho (g - a_w).
  // The divergence of u* then sees the wall without a spurious source (still water stays still).
  for (std::size_t i = nf; i < n; ++i) {
    us_[i] = P.u[i] + (0.0 - P.wall_ax[i - nf]) * dt;
    vs_[i] = P.v[i] + (gy - P.wall_ay[i - nf]) * dt;
  }
  timings_.rest += seconds_since(t0);

  // 2. Pressure at r*.
  compute_pairs(false);
  t0 = clock_type::now();
  detect_free_surface();
  hydrostatic_.compute(P, gy);
  ops_.prepare_gradient(ctx);
  const double pressure_start = timings_.pressure();
  {
    const Workspace::Lease divergence = workspace_.borrow(1, nf);  // div u*, until the PPE is assembled
    double* const div = divergence[0];
    if (cq_scheme_) {
      cq_.prepare(ctx, ops_);
      cq_.divergence(ctx, us_.data(), vs_.data(), div);
      report.operator_fallbacks = cq_.fallback_count();
    } else {
      ops_.divergence(ctx, us_.data(), vs_.data(), div);
    }
    timings_.operators += seconds_since(t0);
    const double* laplacian = cq_scheme_ ? cq_.laplacian_coefficients().data() : nullptr;
    PpeInputs in{P, pairs_, laplacian, ops_, div, dt, config_.density_error_share(), 0.0, gy};
    if (config_.wall_normal_velocity > 0.0) {
      in.normal_velocity_share = config_.wall_normal_velocity;
      in.u_star = us_.data();
      in.v_star = vs_.data();
      in.wall_normal_x = wall_normal_x_.data();
      in.wall_normal_y = wall_normal_y_.data();
    }
    if (config_.wall_pressure == "mirror") {
      wall_mirror_.compute(P, search_, kernel_, scene_.wall_mirror_x, scene_.wall_mirror_y);
      in.wall_mirror = &wall_mirror_;
      in.wall_mirror_x = scene_.wall_mirror_x.data();
      in.wall_mirror_y = scene_.wall_mirror_y.data();
    }
    const Workspace::Lease options = workspace_.borrow(3, nf);  // the optional inputs, as configured
    if (config_.surface_density_reference) {
      fill_density_reference(options[0]);
      in.density_reference = options[0];
    }
    if (config_.surface_blend > 0.0) {
      surface_dirichlet_share(P, detector_.density_ratio_threshold(), config_.surface_blend, options[1]);
      in.dirichlet_share = options[1];
    }
    if (config_.surface_pressure == "layer") {
      surface_layer_pressure(P, pairs_, gy, in.dirichlet_share, options[2]);
      in.surface_pressure = options[2];
    }
    // The network alone needs gamma, the prescribed particles, the wall rows and the floating
    // groups of the PPE, not the system itself (PpeContents).
    const bool inputs_only = config_.assembles_network_inputs_only() && departs_this_step();
    timings_.assembly += ppe_.assemble(in, inputs_only ? PpeContents::network_inputs : PpeContents::whole);
  }
  p_previous_.assign(P.p.begin(), P.p.end());  // for persistence and the training record
  // A hierarchy's build works about 100 bytes a particle above the rest of the step, and the
  // pairs' F (about 160) is not read until the solve is done: it is given back for the build
  // and formed again after it, with the heap's free pages returned on either side, so that the
  // build takes fresh pages where F was and F takes back those the build let go
  // (docs/speed.md, "F lent to the AMG hierarchy's build").
  const bool lend_f = config_.pressure == PressureMode::ppe && ppe_.next_solve_builds_hierarchy();
  if (lend_f) {
    pairs_.release_gradient_factors();
    malloc_trim(0);
  }
  solve_pressure(report);
  if (lend_f) {
    malloc_trim(0);
    const auto t_f = clock_type::now();
    pairs_.restore_gradient_factors(P);
    timings_.operators += seconds_since(t_f);
  }
  report.pressure_seconds = timings_.pressure() - pressure_start;
  for (std::uint32_t i : ppe_.system().floating_particles()) P.free_surface[i] = 1;
  measure_persistence(report);
  if (record_) fill_record(p_previous_);
  {
    const Workspace::Lease gradient = workspace_.borrow(2, nf);
    double *const grad_x = gradient[0], *const grad_y = gradient[1];  // of the pressure
    t0 = clock_type::now();
    if (cq_scheme_) cq_.gradient(ctx, P.p.data(), grad_x, grad_y);
    else ops_.gradient(ctx, P.p.data(), grad_x, grad_y);
    timings_.operators += seconds_since(t0);
    t0 = clock_type::now();
    const double inv_rho = 1.0 / P.density;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < nf; ++i) {
      P.u[i] = us_[i] - dt * inv_rho * grad_x[i];
      P.v[i] = vs_[i] - dt * inv_rho * grad_y[i];
      P.x[i] = xn_[i] + 0.5 * (un_[i] + P.u[i]) * dt;
      P.y[i] = yn_[i] + 0.5 * (vn_[i] + P.v[i]) * dt;
    }
    timings_.rest += seconds_since(t0);
  }

  // 3. Shifting at r_{n+1}; the density ratio there is kept for the diagnostics.
  if (theta != 1.0) place_walls(static_cast<double>(clock_.step + 1) * dt);  // the walls at t_{n+1}
  compute_pairs(false);
  t0 = clock_type::now();
  compute_density_ratio(P, pairs_, kernel_, lattice_sum_, config_.dry_walls == "all" ? wall_wetness() : nullptr);
  shifting_.apply(P, pairs_, dt, workspace_);
  // Last, so that no later position change can move a particle into a wall.
  const BodyStates bodies = motions_.at(static_cast<double>(clock_.step + 1) * dt);
  const WallContactReport contact = enforce_wall_contact(P, scene_.solids, bodies, config_.wall_contact_ramp,
                                                          config_.wall_contact_distance);
  report.wall_contacts = contact.corrected;
  report.wall_penetration = contact.max_penetration;
  timings_.operators += seconds_since(t0);

  t0 = clock_type::now();
  ++clock_.step;
  double vmax2 = 0.0;
  for (std::size_t i = 0; i < nf; ++i) vmax2 = std::max(vmax2, P.u[i] * P.u[i] + P.v[i] * P.v[i]);
  report.max_speed = std::sqrt(vmax2);
  report.wall_crossings = count_wall_crossings(P, scene_.solids, bodies);
  timings_.rest += seconds_since(t0);
  return report;
}

void Simulation::detect_free_surface() {
  detector_.detect(particles_, pairs_, kernel_, lattice_sum_, wall_wetness());
  // The source's density error counts every wall particle unless dry_walls = "all".
  if (config_.dry_walls == "detection") compute_density_ratio(particles_, pairs_, kernel_, lattice_sum_, nullptr);
}

const double* Simulation::wall_wetness() {
  if (config_.dry_walls == "off") return nullptr;
  compute_wall_wetness(particles_, search_, scene_.wall_mirror_x, scene_.wall_mirror_y, wall_wetness_);
  return wall_wetness_.data();
}

void Simulation::fill_density_reference(double* reference) const {
  const Particles& P = particles_;
  const std::size_t nf = P.n_fluid;
  const std::vector<double>& distance = hydrostatic_.surface_distance();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nf; ++i)  // surface particles have no source: p = 0 is imposed
    reference[i] = P.free_surface[i] ? 1.0 : rest_density_(distance[i]);
}

bool Simulation::departs_this_step() const {
  const double t_next = static_cast<double>(clock_.step + 1) * dt_;
  return config_.pressure != PressureMode::ppe && t_next >= gnn_start_ - 0.5 * dt_;
}

void Simulation::solve_pressure(StepReport& report) {
  Particles& P = particles_;
  const auto take = [&](const PpeSolveReport& solve) {
    timings_.solve += solve.solve_seconds;
    report.ppe_iterations = solve.stats.iterations;
    report.ppe_residual = solve.stats.relative_residual;
    report.ppe_converged = solve.stats.converged;
  };
  if (!departs_this_step()) {
    take(ppe_.solve_assembled(P));
    report.pressure_source = PressureSource::ppe;
  } else {
    // Kept for a solve that may start again from it (a fallback, a warm start that breaks down).
    const bool may_solve = config_.pressure == PressureMode::hybrid || config_.pressure == PressureMode::gnn_warmstart;
    if (may_solve) p_before_gnn_.assign(P.p.begin(), P.p.end());
    // The network alone without gnn_residuals has no system to take residuals in.
    const bool residuals = ppe_.system().whole();
    auto t0 = clock_type::now();
    // The previous step's pressure in this step's system: the yardstick of a prediction.
    report.previous_residual = residuals ? ppe_.relative_residual(P) : std::nan("");
    timings_.residuals += seconds_since(t0);
    t0 = clock_type::now();
    if (gnn_) {
      gnn_->predict(P, us_.data(), vs_.data(), ppe_.system().gamma());
      ppe_.complete_from_fluid(P);
    }
    timings_.gnn += seconds_since(t0);
    // Jacobi sweeps smooth the particle-scale part of the prediction's (or the reused pressure's)
    // error, the part that local inputs do not predict; a coarse-grid correction between their
    // halves takes out the smooth, field-wide part, which the sweeps leave (README, ISPH_GNN).
    if (config_.relaxation_sweeps > 0 || config_.coarse_correction > 0.0) {
      t0 = clock_type::now();
      ppe_.relax(P, config_.relaxation_sweeps, config_.coarse_correction * config_.dx);
      timings_.solve += seconds_since(t0);
    }
    // A few iterations of the PPE solver remove the prediction's particle-scale residual, which
    // a network of local features cannot predict (README, ISPH_GNN); they are not meant to
    // converge. ppe_truncated runs them from the previous pressure instead.
    if (const int k = config_.correction_iterations_used(); k > 0 && config_.pressure != PressureMode::gnn_warmstart) {
      take(ppe_.solve_assembled(P, k));
      report.ppe_converged = true;
    } else if (!gnn_ && config_.relaxation_sweeps == 0 && config_.coarse_correction == 0.0) {
      // ppe_truncated with K = 0: the previous step's fluid pressure, with this step's
      // free-surface and wall rows, is the pressure.
      ppe_.complete_from_fluid(P);
    }
    t0 = clock_type::now();
    report.gnn_residual = residuals ? ppe_.relative_residual(P) : std::nan("");
    timings_.residuals += seconds_since(t0);
    report.pressure_source = config_.pressure == PressureMode::ppe_truncated ? PressureSource::ppe_truncated : PressureSource::gnn;
    // A solve from the prediction that breaks down (BiCGSTAB can, from a poor guess) or stops
    // short is repeated from the previous step's pressure, the PPE's own initial guess.
    const auto solve_from = [&](bool from_prediction) {
      PpeSolveReport solve = ppe_.solve_assembled(P);
      if (!solve.stats.converged && from_prediction) {
        const int spent = solve.stats.iterations;
        const double seconds = solve.solve_seconds;
        std::copy(p_before_gnn_.begin(), p_before_gnn_.end(), P.p.begin());
        solve = ppe_.solve_assembled(P);
        solve.stats.iterations += spent;
        solve.solve_seconds += seconds;
      }
      solve.stats.iterations += report.ppe_iterations;  // the correction's, if any
      take(solve);
    };
    if (config_.pressure == PressureMode::gnn_warmstart) {
      solve_from(true);
      report.pressure_source = PressureSource::gnn_warmstart;
    } else if (config_.pressure == PressureMode::hybrid && !(report.gnn_residual <= config_.guard_residual)) {
      // The fallback starts from whichever of the prediction and the previous pressure has the
      // smaller residual: a rejected prediction is often the worse start (README, ISPH_GNN).
      const bool from_prediction = report.gnn_residual < report.previous_residual;
      if (!from_prediction) std::copy(p_before_gnn_.begin(), p_before_gnn_.end(), P.p.begin());
      solve_from(from_prediction);
      report.pressure_source = PressureSource::guard_fallback;
    }
  }
}

void Simulation::measure_persistence(StepReport& report) const {
  const Particles& P = particles_;
  const std::size_t nf = P.n_fluid;
  double change = 0.0, dynamic = 0.0, surface = 0.0, wall = 0.0;
  for (std::size_t i = 0; i < nf; ++i) {
    if (P.free_surface[i]) continue;
    const double d = P.p[i] - p_previous_[i], q = P.p[i] - P.p_s[i];
    bool near_surface = false, near_wall = false;
    const NeighbourList& list = pairs_.neighbours;
    for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
      const std::uint32_t j = list.index[k];
      if (j >= nf) near_wall = true;
      else if (P.free_surface[j]) near_surface = true;
    }
    change += d * d;
    dynamic += q * q;
    if (near_surface) surface += d * d;
    else if (near_wall) wall += d * d;
  }
  report.persistence = dynamic > 0.0 ? std::sqrt(change / dynamic) : 0.0;
  report.change_near_surface = change > 0.0 ? surface / change : 0.0;
  report.change_near_wall = change > 0.0 ? wall / change : 0.0;
}

void Simulation::fill_record(const std::vector<double>& p_previous) {
  const Particles& P = particles_;
  const std::size_t n = P.size();
  PressureStepRecord& r = *record_;
  r.time = static_cast<double>(clock_.step + 1) * dt_;
  r.id.assign(P.id.begin(), P.id.end());
  r.free_surface.assign(P.free_surface.begin(), P.free_surface.end());
  r.kind.resize(n);
  for (std::size_t i = 0; i < n; ++i) r.kind[i] = static_cast<std::uint8_t>(i < P.n_fluid ? ParticleKind::fluid : ParticleKind::wall);
  r.x.assign(P.x.begin(), P.x.end());
  r.y.assign(P.y.begin(), P.y.end());
  r.u_star.assign(us_.begin(), us_.begin() + static_cast<std::ptrdiff_t>(n));
  r.v_star.assign(vs_.begin(), vs_.begin() + static_cast<std::ptrdiff_t>(n));
  const std::vector<double>& gamma = ppe_.system().gamma();
  r.gamma.assign(n, 0.0);
  std::copy(gamma.begin(), gamma.end(), r.gamma.begin());
  r.p_previous = p_previous;
  r.p.assign(P.p.begin(), P.p.end());
  r.p_s.assign(P.p_s.begin(), P.p_s.end());
}

std::optional<std::string> Simulation::check_state() const {
  const Particles& P = particles_;
  const GridBounds d = scene_.domain();
  for (std::size_t i = 0; i < P.n_fluid; ++i) {
    if (!std::isfinite(P.x[i]) || !std::isfinite(P.y[i]) || !std::isfinite(P.u[i]) ||
        !std::isfinite(P.v[i]) || !std::isfinite(P.p[i]))
      return fmt::format("fluid particle {} has a non-finite position, velocity or pressure", P.id[i]);
    if (P.x[i] < d.xmin || P.x[i] > d.xmax || P.y[i] < d.ymin || P.y[i] > d.ymax)
      return fmt::format("fluid particle {} left the domain at ({:.4g}, {:.4g}) m", P.id[i], P.x[i], P.y[i]);
  }
  return std::nullopt;
}

}  // namespace isph
