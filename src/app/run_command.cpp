#include "app/run_command.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/progress.hpp"
#include "app/run_analysis.hpp"
#include "cases/case_config.hpp"
#include "core/stopwatch.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/csv_writer.hpp"
#include "io/text_file.hpp"
#include "io/vtk_writer.hpp"
#include "sim/observers.hpp"
#include "sim/reference_solution.hpp"
#include "sim/simulation.hpp"

namespace fs = std::filesystem;

namespace isph {
namespace {

constexpr double kCflWarning = 0.5;  // u_max dt / h

// Each wave gauge is followed by its analytical value where the case has one.
std::vector<std::string> probe_columns(const CaseConfig& c, const ReferenceSolution& ref) {
  std::vector<std::string> cols;
  for (const auto& p : c.probes) {
    cols.push_back(p.name);
    if (p.kind == ProbeKind::wave_gauge && ref.available()) cols.push_back(p.name + "_analytical");
  }
  return cols;
}

std::vector<std::string> diagnostic_columns(const CaseConfig& c) {
  std::vector<std::string> cols = {"volume", "kinetic_energy", "potential_energy", "total_energy"};
  if (c.kind == CaseKind::dam_break) cols.insert(cols.end(), {"front_x", "column_height"});
  if (c.kind == CaseKind::sloshing) cols.insert(cols.end(), {"tank_x"});
  if (c.kind == CaseKind::solitary_wave) cols.insert(cols.end(), {"piston_x", "crest_x", "crest_height", "crest_x_analytical"});
  cols.insert(cols.end(), {"max_speed", "ppe_iterations"});
  if (c.departs_from_ppe()) cols.insert(cols.end(), {"pressure_source", "gnn_residual", "previous_residual"});
  cols.insert(cols.end(), {"persistence", "change_near_surface", "change_near_wall"});
  return cols;
}

std::int64_t steps_for(double interval, double dt) {
  if (interval <= 0.0) return 0;
  return std::max<std::int64_t>(1, std::llround(interval / dt));
}

class Run {
 public:
  Run(const RunOptions& o, CaseConfig c, std::string fingerprint)
      : opt_(o), config_(std::move(c)), fingerprint_(std::move(fingerprint)), sim_(config_), reference_(config_) {
    out_ = opt_.out_dir;
    dt_ = sim_.dt();
    total_steps_ = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(config_.end / dt_ - 1e-9)));
    frame_every_ = steps_for(config_.output_interval, dt_);
    sample_every_ = std::max<std::int64_t>(1, steps_for(config_.sample_interval, dt_));
    checkpoint_every_ = config_.checkpoint_interval ? steps_for(*config_.checkpoint_interval, dt_) : 0;
    checkpoint_wall_seconds_ = config_.checkpoint_interval ? 0.0 : config_.checkpoint_wall_interval;
  }

  const Simulation& simulation() const { return sim_; }

  void start_fresh() {
    fs::create_directories(out_ / "frames");
    for (const auto& e : fs::directory_iterator(out_ / "frames")) fs::remove(e.path());
    fs::remove_all(out_ / "profiles");
    for (const char* f : {"checkpoint.bin", "summary.json"}) fs::remove(out_ / f);
    probes_.create(out_ / "probes.csv", probe_columns(config_, reference_));
    diagnostics_.create(out_ / "diagnostics.csv", diagnostic_columns(config_));
    initial_volume_ = compute_diagnostics(sim_, StepReport{}).volume;
    observe(StepReport{}, true, true);
  }

  void resume(const Checkpoint& c) {
    sim_.restore(c.particles, c.clock, c.neighbours);
    frames_ = c.frames;
    stats_ = c.stats;
    initial_volume_ = c.initial_volume;
    probes_.resume(out_ / "probes.csv", c.probes_bytes);
    diagnostics_.resume(out_ / "diagnostics.csv", c.diagnostics_bytes);
    write_pvd(out_ / "particles.pvd", frames_);
    while (next_profile_ < config_.profile_times.size() &&
           config_.profile_times[next_profile_] < sim_.time() + 0.5 * dt_)
      ++next_profile_;
  }

  int loop() {
    const auto t0 = std::chrono::steady_clock::now();
    auto last_checkpoint = t0;
    bool checkpoint_pending = false;
    const std::int64_t first = sim_.step_index();
    Progress progress(total_steps_ * dt_, total_steps_, first, opt_.quiet);
    bool warned_cfl = false, warned_ppe = false;
    while (sim_.step_index() < total_steps_) {
      const StepReport report = sim_.step();
      const std::int64_t step = sim_.step_index();
      stats_.ppe_iterations_sum += report.ppe_iterations;
      count_pressure(report, step, progress);
      stats_.wall_crossings += static_cast<std::int64_t>(report.wall_crossings);
      stats_.wall_penetration_max = std::max(stats_.wall_penetration_max, report.wall_penetration);
      const double cfl = report.max_speed * dt_ / sim_.kernel().h();
      stats_.cfl_max = std::max(stats_.cfl_max, cfl);
      if (!report.ppe_converged) {
        ++stats_.ppe_unconverged_steps;
        if (!warned_ppe) {
          progress.finish();
          fmt::print(stderr, "warning: step {}: the PPE solve stopped at relative residual {:.2e} after {} iterations "
                             "(solver.tolerance = {:g}); counted in summary.json\n",
                     step, report.ppe_residual, report.ppe_iterations, config_.tolerance);
          warned_ppe = true;
        }
      }
      if (cfl > kCflWarning && !warned_cfl) {
        progress.finish();
        fmt::print(stderr, "warning: step {} (t = {:.4f} s): CFL number u_max dt / h = {:.2f} exceeds {}; "
                           "consider a smaller time.dt\n", step, sim_.time(), cfl, kCflWarning);
        warned_cfl = true;
      }
      if (const auto why = sim_.check_state()) {
        progress.finish();
        elapsed_ = stats_.wall_seconds + seconds_since(t0);
        probes_.flush();
        diagnostics_.flush();
        write_pvd(out_ / "particles.pvd", frames_);
        write_summary("diverged", *why);
        fmt::print(stderr, "error: the run diverged at step {} (t = {:.5f} s): {}; frames written so far are kept in {}\n",
                   step, sim_.time(), *why, out_.string());
        return 3;
      }
      const bool last = step == total_steps_;
      observe(report, last || step % sample_every_ == 0, last || (frame_every_ > 0 && step % frame_every_ == 0));
      // A checkpoint changes nothing in the run (see Simulation::restore), so one taken by the
      // wall clock, at a step that differs from run to run, leaves the outputs as they were. One
      // that falls while the AMG preconditioner reuses a hierarchy waits for its next rebuild
      // (at most amg_setup_interval steps), so that the resume matches to the last bit.
      checkpoint_pending = checkpoint_pending || (checkpoint_every_ > 0 && step % checkpoint_every_ == 0) ||
                           (checkpoint_wall_seconds_ > 0.0 && seconds_since(last_checkpoint) >= checkpoint_wall_seconds_);
      if (checkpoint_pending && !last && sim_.checkpoint_resumes_exactly()) {
        checkpoint_pending = false;
        elapsed_ = stats_.wall_seconds + seconds_since(t0);
        checkpoint();
        last_checkpoint = std::chrono::steady_clock::now();
      }
      progress.update(sim_.time(), step);
    }
    progress.finish();
    elapsed_ = stats_.wall_seconds + seconds_since(t0);
    probes_.flush();
    diagnostics_.flush();
    write_summary("ok", "");
    fs::remove(out_ / "checkpoint.bin");  // stale now: --resume finds the finished run in summary.json
    return 0;
  }

 private:
  // Counts where the step's pressure came from; every guard fallback is logged (the first
  // kLoggedFallbacks on the terminal, all of them counted in summary.json).
  void count_pressure(const StepReport& report, std::int64_t step, Progress& progress) {
    static constexpr std::int64_t kLoggedFallbacks = 20;
    stats_.pressure_seconds += report.pressure_seconds;
    if (report.pressure_source == PressureSource::gnn) ++stats_.gnn_steps;
    else ++stats_.ppe_steps;
    if (report.pressure_source != PressureSource::guard_fallback) return;
    if (++stats_.guard_fallbacks <= kLoggedFallbacks) {
      progress.finish();
      fmt::print(stderr, "guard: step {} (t = {:.4f} s): the GNN pressure's PPE residual {:.3g} exceeds "
                         "solver.guard_residual = {:g} (previous pressure's: {:.3g}); solved by the PPE in {} iterations{}\n",
                 step, sim_.time(), report.gnn_residual, config_.guard_residual, report.previous_residual, report.ppe_iterations,
                 stats_.guard_fallbacks == kLoggedFallbacks ? " (further fallbacks are counted in summary.json only)" : "");
    }
  }

  void observe(const StepReport& report, bool sample, bool frame) {
    const bool profile = next_profile_ < config_.profile_times.size() &&
                         config_.profile_times[next_profile_] < sim_.time() + 0.5 * dt_;
    if (sample || profile) {
      const NeighbourSearch& search = sim_.search_at_current_positions();
      const double level = config_.still_water_level(), t = sim_.time();
      if (profile) write_profile(search);
      if (!sample) return;
      const std::vector<double> values = sample_probes(sim_, search, config_.probes, level);
      std::vector<double> row;
      for (std::size_t k = 0; k < values.size(); ++k) {
        row.push_back(values[k]);
        if (config_.probes[k].kind == ProbeKind::wave_gauge && reference_.available())
          row.push_back(reference_.elevation(config_.probes[k].x, t));
      }
      probes_.row(t, row);
      const Diagnostics d = compute_diagnostics(sim_, report);
      const BodyStates bodies = sim_.bodies();
      row = {d.volume, d.kinetic_energy, d.potential_energy, d.kinetic_energy + d.potential_energy};
      if (config_.kind == CaseKind::dam_break) row.insert(row.end(), {d.front_x, d.column_height});
      if (config_.kind == CaseKind::sloshing) row.push_back(bodies[static_cast<int>(BodyId::tank)].x);
      if (config_.kind == CaseKind::solitary_wave) {
        const Crest c = measure_crest(sim_, search, level);
        row.insert(row.end(), {bodies[static_cast<int>(BodyId::piston)].x, c.x, c.height, reference_.crest_x(t)});
      }
      row.insert(row.end(), {d.max_speed, double(d.ppe_iterations)});
      if (config_.departs_from_ppe()) row.insert(row.end(), {double(static_cast<int>(report.pressure_source)), report.gnn_residual, report.previous_residual});
      row.insert(row.end(), {report.persistence, report.change_near_surface, report.change_near_wall});
      diagnostics_.row(t, row);
      if (initial_volume_ > 0.0)
        stats_.volume_error_max = std::max(stats_.volume_error_max, std::abs(d.volume - initial_volume_) / initial_volume_);
    }
    if (frame) {
      const std::string name = fmt::format("frames/frame_{:06d}.vtu", frames_.size());
      write_vtu(out_ / name, sim_.particles());
      frames_.push_back({sim_.time(), name});
      write_pvd(out_ / "particles.pvd", frames_);
    }
  }

  // The free surface every dx/2 along the tank, with the analytical elevation where there is one.
  void write_profile(const NeighbourSearch& search) {
    const double t = sim_.time(), level = config_.still_water_level();
    const auto profile = sample_profile(sim_, search, 0.0, config_.tank_length, 0.5 * config_.dx, level);
    const fs::path dir = out_ / "profiles";
    fs::create_directories(dir);
    const std::string name = fmt::format("profile_t{:09.4f}.csv", config_.profile_times[next_profile_]);
    write_atomically(dir / name, [&](std::ostream& o) {
      o << (reference_.available() ? "x,eta,eta_analytical\n" : "x,eta\n");
      for (const auto& p : profile) {
        o << fmt::format("{:.6g},{:.6g}", p[0], p[1]);
        if (reference_.available()) o << fmt::format(",{:.6g}", reference_.elevation(p[0], t));
        o << "\n";
      }
    });
    ++next_profile_;
  }

  void checkpoint() {
    const auto t0 = std::chrono::steady_clock::now();
    ++stats_.checkpoints_written;
    probes_.flush();
    diagnostics_.flush();
    Checkpoint c;
    c.case_fingerprint = fingerprint_;
    c.clock = sim_.clock();
    c.particles = sim_.particles();
    c.neighbours = sim_.neighbour_build_positions();
    c.frames = frames_;
    c.probes_bytes = probes_.size();
    c.diagnostics_bytes = diagnostics_.size();
    c.initial_volume = initial_volume_;
    c.stats = stats_;
    c.stats.wall_seconds = elapsed_;
    save_checkpoint(out_ / "checkpoint.bin", c);
    stats_.checkpoint_seconds += seconds_since(t0);
  }

  void write_summary(const std::string& status, const std::string& reason) {
    const Particles& P = sim_.particles();
    const StepTimings& t = sim_.timings();
    const std::int64_t steps = sim_.step_index();
    nlohmann::ordered_json j;
    j["status"] = status;
    if (!reason.empty()) j["reason"] = reason;
    j["steps"] = steps;
    j["sim_time"] = sim_.time();
    j["wall_seconds"] = elapsed_;
    j["n_fluid"] = P.n_fluid;
    j["n_wall"] = P.n_wall();
    j["particle_steps_per_second"] = elapsed_ > 0.0 ? double(P.n_fluid) * double(steps) / elapsed_ : 0.0;
    j["ppe_iterations_mean"] = steps > 0 ? double(stats_.ppe_iterations_sum) / double(steps) : 0.0;
    j["volume_error_max"] = stats_.volume_error_max;
    j["case"] = config_.name;
    j["case_fingerprint"] = fingerprint_digest(fingerprint_);
    j["version"] = ISPH_VERSION;
    j["dx"] = config_.dx;
    j["dt"] = dt_;
    j["h_over_dx"] = config_.h_over_dx;
    j["scheme"] = config_.scheme;
    j["pressure_mode"] = to_string(config_.pressure);
    if (config_.uses_gnn()) {
      j["model"] = config_.model;
      j["gnn_precision"] = to_string(config_.gnn_precision);
    }
    if (config_.departs_from_ppe()) {
      j["gnn_start"] = config_.gnn_start_time();
      j["correction_iterations"] = config_.correction_iterations_used();
      j["relaxation_sweeps"] = config_.relaxation_sweeps;
      j["coarse_correction"] = config_.coarse_correction;
    }
    if (config_.pressure == PressureMode::hybrid) j["guard_residual"] = config_.guard_residual;
    if (config_.pressure == PressureMode::gnn) j["gnn_residuals"] = !config_.assembles_network_inputs_only();
    j["gnn_steps"] = stats_.gnn_steps;
    j["ppe_steps"] = stats_.ppe_steps;
    j["guard_fallbacks"] = stats_.guard_fallbacks;
    j["pressure_seconds"] = stats_.pressure_seconds;
    j["pressure_seconds_per_step"] = steps > 0 ? stats_.pressure_seconds / double(steps) : 0.0;
    j["linear_solver"] = config_.linear_solver;
    j["ppe_unconverged_steps"] = stats_.ppe_unconverged_steps;
    j["wall_crossings"] = stats_.wall_crossings;
    j["wall_penetration_max"] = stats_.wall_penetration_max;
    j["cfl_max"] = stats_.cfl_max;
    j["checkpoints_written"] = stats_.checkpoints_written;
    j["checkpoint_seconds"] = stats_.checkpoint_seconds;
    j["threads"] = omp_get_max_threads();
    j["kind"] = to_string(config_.kind);
    const GoringPiston* piston = sim_.motions().piston();
    const nlohmann::ordered_json analysis = analyse_run(config_, out_, piston ? piston->duration() : 0.0);
    for (auto it = analysis.begin(); it != analysis.end(); ++it) j[it.key()] = it.value();
    j["seconds_this_session"] = {{"neighbours", t.neighbours}, {"operators", t.operators},
                                 {"ppe_assembly", t.assembly}, {"ppe_solve", t.solve}, {"gnn", t.gnn}, {"gnn_residuals", t.residuals}, {"rest", t.rest}};
    write_atomically(out_ / "summary.json", [&](std::ostream& o) { o << j.dump(2) << "\n"; });
  }

  RunOptions opt_;
  CaseConfig config_;
  std::string fingerprint_;
  Simulation sim_;
  ReferenceSolution reference_;
  std::size_t next_profile_ = 0;
  fs::path out_;
  double dt_ = 0.0, initial_volume_ = 0.0, elapsed_ = 0.0;
  std::int64_t total_steps_ = 0, frame_every_ = 0, sample_every_ = 1, checkpoint_every_ = 0;
  double checkpoint_wall_seconds_ = 0.0;
  CsvLog probes_, diagnostics_;
  std::vector<FrameEntry> frames_;
  RunStatistics stats_;
};

// What DIR/summary.json says of the run there: whether it finished, and the digest of its case.
struct RunOnRecord {
  bool finished = false;
  std::string fingerprint;
};

RunOnRecord finished_run(const fs::path& dir) {
  RunOnRecord r;
  const std::string text = read_text_file(dir / "summary.json");
  if (text.empty()) return r;
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_object()) return r;
  r.finished = j.value("status", "") == "ok";
  r.fingerprint = j.value("case_fingerprint", "");
  return r;
}

}  // namespace

int run_command(const RunOptions& options) {
  RunOptions o = options;
  CaseConfig config;
  try {
    config = load_case(o.case_file, o.overrides);
  } catch (const CaseError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  for (const auto& w : config.warnings) fmt::print(stderr, "warning: {}\n", w);
  if (o.out_dir.empty()) o.out_dir = (fs::path("out") / fs::path(o.case_file).stem()).string();
  std::string fingerprint = read_text_file(o.case_file);
  for (const auto& s : o.overrides) fingerprint += "\n--set " + s;

  Checkpoint checkpoint;
  if (o.resume) {
    const fs::path dir = o.out_dir, file = dir / "checkpoint.bin";
    const RunOnRecord done = finished_run(dir);
    if (done.finished && done.fingerprint == fingerprint_digest(fingerprint)) {
      fmt::print(stderr, "{}: this run finished already (summary.json: status ok); nothing to resume\n", dir.string());
      return 0;
    }
    if (!fs::exists(file)) {
      if (done.finished) {
        fmt::print(stderr, "error: cannot resume: {} holds a finished run of another case file or other --set values\n",
                   dir.string());
        return 2;
      }
      if (!fs::exists(dir / "probes.csv")) {
        fmt::print(stderr, "error: cannot resume: {} holds no run to resume (no checkpoint.bin, no probes.csv)\n", dir.string());
        return 2;
      }
      fmt::print(stderr, "{}: no checkpoint yet (the run stopped before its first one); starting from the beginning\n",
                 file.string());
      o.resume = false;
    } else {
      try {
        checkpoint = load_checkpoint(file);
      } catch (const std::exception& e) {
        fmt::print(stderr, "error: cannot resume: {}\n", e.what());
        return 2;
      }
      if (checkpoint.case_fingerprint != fingerprint) {
        fmt::print(stderr, "error: cannot resume: {} was written for another case file or other --set values\n",
                   file.string());
        return 2;
      }
    }
  }
  try {
    Run run(o, config, fingerprint);
    if (const Simulation& sim = run.simulation(); sim.gnn()) {
      const std::string w = gnn_spacing_warning(sim.gnn()->record(), config.model, config.dx);
      if (!w.empty()) fmt::print(stderr, "warning: {}\n", w);
    }
    if (o.resume) {
      run.resume(checkpoint);
      fmt::print(stderr, "resuming {} at step {} (t = {:.4f} s)\n", config.name, checkpoint.clock.step,
                 double(checkpoint.clock.step) * config.time_step());
    } else {
      run.start_fresh();
    }
    return run.loop();
  } catch (const ModelFileError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
}

}  // namespace isph
