#include "cases/case_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <utility>

#include "analysis/sloshing_linear.hpp"
#include "analysis/solitary_wave.hpp"
#include "cases/case_schema.hpp"
#include "cases/scene_builder.hpp"
#include "geometry/solids.hpp"
#include "physics/free_surface.hpp"
#include "pressure/ppe_solver.hpp"

namespace isph {
namespace {

using schema::Reader;

template <class T>
void get(const Reader& r, const toml::table& root, const char* path, T& out) {
  const toml::node* node = root.at_path(path).node();
  if (!node) return;
  if constexpr (std::is_same_v<T, double>) out = node->value<double>().value();
  else if constexpr (std::is_same_v<T, int>) out = static_cast<int>(node->value<std::int64_t>().value());
  else if constexpr (std::is_same_v<T, std::size_t>) {
    const std::int64_t v = node->value<std::int64_t>().value();
    if (v <= 0) r.fail(path, node->source(), "must be positive");
    out = static_cast<std::size_t>(v);
  } else if constexpr (std::is_same_v<T, bool>) out = node->value<bool>().value();
  else if constexpr (std::is_same_v<T, std::vector<double>>) {
    out.clear();
    for (const auto& e : *node->as_array()) out.push_back(e.value<double>().value());
  } else out = node->value<std::string>().value();
}

void require_positive(const Reader& r, const toml::table& root, const char* path, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) r.fail(path, r.where(root, path), fmt::format("must be positive (got {})", v));
}

CaseKind parse_kind(const Reader& r, const toml::table& root) {
  const toml::node* node = root.at_path("case.kind").node();
  if (!node) r.fail("case.kind", "missing required key");
  const auto s = node->value<std::string>();
  if (!s) r.fail("case.kind", node->source(), "must be a string");
  for (CaseKind k : {CaseKind::dam_break, CaseKind::sloshing, CaseKind::solitary_wave})
    if (*s == to_string(k)) return k;
  r.fail("case.kind", node->source(),
         fmt::format("unknown case kind '{}' (expected \"dam_break\", \"sloshing\" or \"solitary_wave\")", *s));
}

// Checks the top-level tables of the document; returns the sections of the schema.
std::vector<std::string> check_sections(const Reader& r, const toml::table& root) {
  std::vector<std::string> sections;
  for (const auto& s : schema::case_keys())
    if (std::find(sections.begin(), sections.end(), s.section) == sections.end()) sections.push_back(s.section);
  std::vector<std::string> known = sections;
  known.insert(known.end(), {"probes", "obstacles"});
  for (auto&& [k, node] : root) {
    const std::string key(k.str());
    if (key == "probes" || key == "obstacles") {
      const toml::array* arr = node.as_array();
      if (!arr || !arr->is_array_of_tables()) r.fail(key, node.source(), "must be an array of tables ([[" + key + "]])");
      continue;
    }
    if (std::find(sections.begin(), sections.end(), key) == sections.end())
      r.fail(key, node.source(), "unknown section" + schema::suggestion(key, known));
    if (!node.is_table()) r.fail(key, node.source(), "must be a table ([" + key + "])");
  }
  return sections;
}

void read_values(const Reader& r, const toml::table& root, CaseConfig& c) {
  get(r, root, "case.name", c.name);
  get(r, root, "fluid.density", c.density);
  get(r, root, "fluid.viscosity", c.viscosity);
  get(r, root, "fluid.gravity", c.gravity);
  get(r, root, "fluid.turbulence", c.turbulence);
  get(r, root, "fluid.smagorinsky", c.smagorinsky);
  get(r, root, "geometry.tank_length", c.tank_length);
  get(r, root, "geometry.tank_height", c.tank_height);
  get(r, root, "geometry.column_width", c.column_width);
  get(r, root, "geometry.column_height", c.column_height);
  get(r, root, "geometry.water_depth", c.water_depth);
  get(r, root, "geometry.slope_angle", c.slope_angle);
  get(r, root, "geometry.slope_toe", c.slope_toe);
  get(r, root, "geometry.baffle_x", c.baffle_x);
  get(r, root, "geometry.baffle_height", c.baffle_height);
  get(r, root, "geometry.baffle_thickness", c.baffle_thickness);
  get(r, root, "motion.amplitude", c.amplitude);
  get(r, root, "wave.height", c.wave_height);
  get(r, root, "resolution.dx", c.dx);
  get(r, root, "resolution.h_over_dx", c.h_over_dx);
  get(r, root, "resolution.max_particles", c.max_particles);
  get(r, root, "resolution.jitter", c.jitter);
  get(r, root, "resolution.jitter_seed", c.jitter_seed);
  get(r, root, "time.end", c.end);
  get(r, root, "time.dt", c.dt);
  get(r, root, "time.output_interval", c.output_interval);
  get(r, root, "time.sample_interval", c.sample_interval);
  if (root.at_path("time.checkpoint_interval").node()) {
    c.checkpoint_interval.emplace();
    get(r, root, "time.checkpoint_interval", *c.checkpoint_interval);
  }
  get(r, root, "time.checkpoint_wall_interval", c.checkpoint_wall_interval);
  get(r, root, "time.profile_times", c.profile_times);
  get(r, root, "analysis.error_start", c.error_start);
  get(r, root, "analysis.error_end", c.error_end);
  get(r, root, "solver.scheme", c.scheme);
  std::string pressure = to_string(c.pressure);
  get(r, root, "solver.pressure", pressure);
  if (!parse_pressure_mode(pressure, c.pressure))
    r.fail("solver.pressure", r.where(root, "solver.pressure"),
           fmt::format("unknown pressure mode '{}' (expected {})", pressure, pressure_mode_names()));
  get(r, root, "solver.model", c.model);
  get(r, root, "solver.gnn_start", c.gnn_start);
  get(r, root, "solver.guard_residual", c.guard_residual);
  get(r, root, "solver.correction_iterations", c.correction_iterations);
  get(r, root, "solver.relaxation_sweeps", c.relaxation_sweeps);
  get(r, root, "solver.coarse_correction", c.coarse_correction);
  get(r, root, "solver.gnn_residuals", c.gnn_residuals);
  std::string precision = to_string(c.gnn_precision);
  get(r, root, "solver.gnn_precision", precision);
  if (!parse_gnn_precision(precision, c.gnn_precision))
    r.fail("solver.gnn_precision", r.where(root, "solver.gnn_precision"),
           fmt::format("unknown precision '{}' (expected {})", precision, gnn_precision_names()));
  get(r, root, "solver.linear_solver", c.linear_solver);
  get(r, root, "solver.amg_setup_interval", c.amg_setup_interval);
  get(r, root, "solver.tolerance", c.tolerance);
  get(r, root, "solver.max_iterations", c.max_iterations);
  get(r, root, "solver.alpha", c.alpha);
  get(r, root, "solver.density_relaxation_time", c.density_relaxation_time);
  get(r, root, "solver.surface_blend", c.surface_blend);
  get(r, root, "solver.surface_pressure", c.surface_pressure);
  get(r, root, "solver.wall_pressure", c.wall_pressure);
  get(r, root, "solver.surface_quadrant_density_max", c.surface_quadrant_density_max);
  get(r, root, "solver.wall_normal_velocity", c.wall_normal_velocity);
  get(r, root, "solver.wall_contact_ramp", c.wall_contact_ramp);
  get(r, root, "solver.wall_contact_distance", c.wall_contact_distance);
  get(r, root, "solver.pressure_stage", c.pressure_stage);
  get(r, root, "solver.surface_density_reference", c.surface_density_reference);
  get(r, root, "solver.dry_walls", c.dry_walls);
  get(r, root, "solver.clamp_negative_pressure", c.clamp_negative_pressure);
  get(r, root, "solver.shifting", c.shifting);
  get(r, root, "solver.shifting_coefficient", c.shifting_coefficient);
  get(r, root, "solver.free_surface_shifting", c.free_surface_shifting);
  get(r, root, "solver.shifting_speed_floor", c.shifting_speed_floor);
  get(r, root, "solver.shifting_pressure_coefficient", c.shifting_pressure_coefficient);
}

void validate_common(const Reader& r, const toml::table& root, CaseConfig& c) {
  require_positive(r, root, "fluid.density", c.density);
  if (c.turbulence != "none" && c.turbulence != "sps")
    r.fail("fluid.turbulence", r.where(root, "fluid.turbulence"),
           fmt::format("unknown turbulence model '{}' (expected \"none\" or \"sps\")", c.turbulence));
  if (c.viscosity < 0.0) r.fail("fluid.viscosity", r.where(root, "fluid.viscosity"), "must not be negative");
  if (!(c.smagorinsky > 0.0 && c.smagorinsky <= 1.0))
    r.fail("fluid.smagorinsky", r.where(root, "fluid.smagorinsky"),
           fmt::format("must lie in (0, 1], the SPS closure's C_s (got {})", c.smagorinsky));
  if (!(c.pressure_stage >= 0.5 && c.pressure_stage <= 1.0))
    r.fail("solver.pressure_stage", r.where(root, "solver.pressure_stage"),
           fmt::format("must lie in [0.5, 1]: below 0.5 the step amplifies an oscillation (got {})", c.pressure_stage));
  if (c.gravity < 0.0) r.fail("fluid.gravity", r.where(root, "fluid.gravity"), "must not be negative (it points down)");
  require_positive(r, root, "resolution.dx", c.dx);
  if (c.jitter_seed < 0) r.fail("resolution.jitter_seed", r.where(root, "resolution.jitter_seed"), "must not be negative");
  if (!(c.jitter >= 0.0 && c.jitter <= 0.25))
    r.fail("resolution.jitter", r.where(root, "resolution.jitter"), fmt::format("must lie in [0, 0.25] (got {})", c.jitter));
  if (!(c.h_over_dx >= 1.0 && c.h_over_dx <= 2.0))
    r.fail("resolution.h_over_dx", r.where(root, "resolution.h_over_dx"), fmt::format("must lie in [1, 2] (got {})", c.h_over_dx));
  require_positive(r, root, "time.end", c.end);
  if (c.dt < 0.0 || (root.at_path("time.dt").node() && !(c.dt > 0.0)))
    r.fail("time.dt", r.where(root, "time.dt"), "must be positive (leave it out for dt = 0.1 dx)");
  for (const char* k : {"time.output_interval", "time.sample_interval", "time.checkpoint_interval", "time.checkpoint_wall_interval"}) {
    const double v = root.at_path(k).value<double>().value_or(0.0);
    if (v < 0.0 || !std::isfinite(v)) r.fail(k, r.where(root, k), "must not be negative");
  }
  if (c.checkpoint_interval && root.at_path("time.checkpoint_wall_interval").node())
    r.fail("time.checkpoint_wall_interval", r.where(root, "time.checkpoint_wall_interval"),
           "applies only where time.checkpoint_interval is left out (give one of the two)");
  for (std::size_t i = 0; i < c.profile_times.size(); ++i) {
    const double t = c.profile_times[i];
    if (t < 0.0 || !std::isfinite(t) || (i > 0 && t <= c.profile_times[i - 1]))
      r.fail("time.profile_times", r.where(root, "time.profile_times"),
             fmt::format("must be increasing non-negative times (entry {} is {})", i, t));
  }
  const auto past_end = std::find_if(c.profile_times.begin(), c.profile_times.end(), [&](double t) { return t > c.end; });
  if (past_end != c.profile_times.end()) {
    c.warnings.push_back(fmt::format("time.profile_times: {} profile time(s) after time.end = {} s are not written",
                                     c.profile_times.end() - past_end, c.end));
    c.profile_times.erase(past_end, c.profile_times.end());
  }
  if (c.error_start < 0.0 || c.error_end < 0.0 || (c.error_end > 0.0 && c.error_end <= c.error_start))
    r.fail("analysis.error_end", r.where(root, "analysis.error_end"), "the error window must satisfy 0 <= error_start < error_end");
  if (c.scheme != "conventional" && c.scheme != "cq")
    r.fail("solver.scheme", r.where(root, "solver.scheme"),
           fmt::format("unknown scheme '{}' (expected \"conventional\" or \"cq\")", c.scheme));
  if (c.dry_walls != "off" && c.dry_walls != "detection" && c.dry_walls != "all")
    r.fail("solver.dry_walls", r.where(root, "solver.dry_walls"),
           fmt::format("unknown value '{}' (expected \"off\", \"detection\" or \"all\")", c.dry_walls));
  if (c.uses_gnn() && c.model.empty())
    r.fail("solver.model", r.where(root, "solver.pressure"),
           fmt::format("pressure = \"{}\" needs a model file: set solver.model = \"PATH.h5\"", to_string(c.pressure)));
  if (root.at_path("solver.gnn_start").node() && !(c.gnn_start >= 0.0))
    r.fail("solver.gnn_start", r.where(root, "solver.gnn_start"), "must not be negative");
  if (!(c.guard_residual > 0.0)) r.fail("solver.guard_residual", r.where(root, "solver.guard_residual"), "must be positive");
  // Corrections of a given pressure (iterations, sweeps) need a mode that gives one.
  const bool corrects = c.pressure != PressureMode::ppe && c.pressure != PressureMode::gnn_warmstart;
  const auto wrong_mode = [&](const char* key) {
    r.fail(key, r.where(root, key),
           fmt::format("applies to the gnn, hybrid and ppe_truncated modes, not to pressure = \"{}\"", to_string(c.pressure)));
  };
  const bool correction_given = root.at_path("solver.correction_iterations").node() != nullptr;
  if (correction_given && c.correction_iterations < 0)
    r.fail("solver.correction_iterations", r.where(root, "solver.correction_iterations"), "must not be negative");
  else if (c.pressure == PressureMode::ppe_truncated && !correction_given)
    r.fail("solver.correction_iterations", r.where(root, "solver.pressure"),
           "pressure = \"ppe_truncated\" needs solver.correction_iterations (0 reuses the previous step's pressure)");
  else if (c.correction_iterations_used() > 0 && !corrects)
    wrong_mode("solver.correction_iterations");
  if (c.relaxation_sweeps < 0)
    r.fail("solver.relaxation_sweeps", r.where(root, "solver.relaxation_sweeps"), "must not be negative");
  else if (c.relaxation_sweeps > 0 && !corrects)
    wrong_mode("solver.relaxation_sweeps");
  if (!(c.coarse_correction == 0.0 || c.coarse_correction >= 2.0))
    r.fail("solver.coarse_correction", r.where(root, "solver.coarse_correction"),
           "must be 0 (none) or a cell size of at least 2 (in units of dx)");
  else if (c.coarse_correction > 0.0 && !corrects)
    wrong_mode("solver.coarse_correction");
  if (c.gnn_residuals && c.pressure != PressureMode::gnn)
    r.fail("solver.gnn_residuals", r.where(root, "solver.gnn_residuals"),
           fmt::format("applies to pressure = \"gnn\" (the other modes report the residuals anyway), not to pressure = \"{}\"",
                       to_string(c.pressure)));
  try {
    parse_linear_solver(c.linear_solver);
  } catch (const std::invalid_argument&) {
    r.fail("solver.linear_solver", r.where(root, "solver.linear_solver"),
           fmt::format("unknown linear solver '{}' (expected {})", c.linear_solver, linear_solver_names()));
  }
  if (c.amg_setup_interval < 1)
    r.fail("solver.amg_setup_interval", r.where(root, "solver.amg_setup_interval"), "must be at least 1");
  if (!(c.tolerance > 0.0 && c.tolerance < 1.0)) r.fail("solver.tolerance", r.where(root, "solver.tolerance"), "must lie in (0, 1)");
  if (c.max_iterations <= 0) r.fail("solver.max_iterations", r.where(root, "solver.max_iterations"), "must be positive");
  if (!(c.alpha >= 0.0 && c.alpha <= 1.0)) r.fail("solver.alpha", r.where(root, "solver.alpha"), "must lie in [0, 1]");
  if (!(c.density_relaxation_time >= 0.0) || !std::isfinite(c.density_relaxation_time))
    r.fail("solver.density_relaxation_time", r.where(root, "solver.density_relaxation_time"),
           fmt::format("must be positive, or 0 for solver.alpha (got {})", c.density_relaxation_time));
  const double surface_threshold = FreeSurfaceParameters{}.density_ratio_threshold;
  if (!(c.surface_blend >= 0.0 && c.surface_blend <= 0.1))
    r.fail("solver.surface_blend", r.where(root, "solver.surface_blend"),
           fmt::format("must lie in [0, 0.1], a band of density ratios above the free-surface threshold {} (got {})", surface_threshold, c.surface_blend));
  if (c.surface_quadrant_density_max != 0.0 && !(c.surface_quadrant_density_max > surface_threshold))
    r.fail("solver.surface_quadrant_density_max", r.where(root, "solver.surface_quadrant_density_max"),
           fmt::format("must be 0 (no bound) or above the free-surface threshold {} (got {})", surface_threshold, c.surface_quadrant_density_max));
  if (c.wall_pressure != "neighbours" && c.wall_pressure != "mirror")
    r.fail("solver.wall_pressure", r.where(root, "solver.wall_pressure"),
           fmt::format("unknown value '{}' (expected \"neighbours\" or \"mirror\")", c.wall_pressure));
  if (c.surface_pressure != "zero" && c.surface_pressure != "layer")
    r.fail("solver.surface_pressure", r.where(root, "solver.surface_pressure"),
           fmt::format("unknown value '{}' (expected \"zero\" or \"layer\")", c.surface_pressure));
  if (!(c.shifting_speed_floor >= 0.0 && c.shifting_speed_floor <= 1.0))
    r.fail("solver.shifting_speed_floor", r.where(root, "solver.shifting_speed_floor"),
           fmt::format("must lie in [0, 1] (got {})", c.shifting_speed_floor));
  if (c.shifting_coefficient < 0.0) r.fail("solver.shifting_coefficient", r.where(root, "solver.shifting_coefficient"), "must not be negative");
  if (!(c.wall_normal_velocity >= 0.0 && c.wall_normal_velocity <= 1.0))
    r.fail("solver.wall_normal_velocity", r.where(root, "solver.wall_normal_velocity"),
           fmt::format("must lie in [0, 1], the share of the wall term the wall rows carry (got {})", c.wall_normal_velocity));
  if (!(c.wall_contact_ramp >= 0.0 && c.wall_contact_ramp <= 2.0))
    r.fail("solver.wall_contact_ramp", r.where(root, "solver.wall_contact_ramp"),
           fmt::format("must lie in [0, 2] (in units of dx; got {})", c.wall_contact_ramp));
  if (!(c.wall_contact_distance >= 0.25 && c.wall_contact_distance <= 1.0))
    r.fail("solver.wall_contact_distance", r.where(root, "solver.wall_contact_distance"),
           fmt::format("must lie in [0.25, 1] (in units of dx: from the dx/4 a particle is put back at, to a spacing; got {})",
                       c.wall_contact_distance));
  if (!(c.shifting_pressure_coefficient >= 0.0))
    r.fail("solver.shifting_pressure_coefficient", r.where(root, "solver.shifting_pressure_coefficient"),
           fmt::format("must not be negative (got {})", c.shifting_pressure_coefficient));
}

void validate_dam_break(const Reader& r, const toml::table& root, const CaseConfig& c) {
  for (const char* k : {"geometry.tank_length", "geometry.tank_height", "geometry.column_width", "geometry.column_height"})
    require_positive(r, root, k, root.at_path(k).value<double>().value());
  if (c.column_width > c.tank_length * (1 + 1e-9))
    r.fail("geometry.column_width", r.where(root, "geometry.column_width"),
           fmt::format("the column ({} m wide) does not fit the tank ({} m long)", c.column_width, c.tank_length));
  if (c.column_height > c.tank_height * (1 + 1e-9))
    r.fail("geometry.column_height", r.where(root, "geometry.column_height"),
           fmt::format("the column ({} m high) does not fit the tank ({} m high)", c.column_height, c.tank_height));
  if (c.column_width < c.dx || c.column_height < c.dx)
    r.fail("resolution.dx", r.where(root, "resolution.dx"), "is larger than the water column");
}

void validate_depth(const Reader& r, const toml::table& root, const CaseConfig& c) {
  require_positive(r, root, "geometry.tank_height", c.tank_height);
  require_positive(r, root, "geometry.water_depth", c.water_depth);
  if (c.water_depth >= c.tank_height)
    r.fail("geometry.water_depth", r.where(root, "geometry.water_depth"),
           fmt::format("the water ({} m deep) must be below the top of the walls (tank_height = {} m)", c.water_depth, c.tank_height));
  if (c.water_depth < 2.0 * c.dx) r.fail("resolution.dx", r.where(root, "resolution.dx"), "is larger than half the water depth");
}

// The water fills whole lattice rows: the depth that is simulated (and compared) is n dx.
void round_depth_to_lattice(CaseConfig& c) {
  if (!(c.water_depth > 0.0)) return;  // reported by validate_depth
  const double rows = std::max(1.0, std::round(c.water_depth / c.dx));
  const double depth = rows * c.dx;
  if (std::abs(depth - c.water_depth) > 1e-9 * c.water_depth)
    c.warnings.push_back(fmt::format("geometry.water_depth = {} m is not a whole number of spacings dx = {} m; "
                                     "the water fills {} rows, {:.6g} m deep, and the references use that depth",
                                     c.water_depth, c.dx, rows, depth));
  c.water_depth = depth;
}

void validate_sloshing(const Reader& r, const toml::table& root, CaseConfig& c) {
  require_positive(r, root, "geometry.tank_length", c.tank_length);
  validate_depth(r, root, c);
  require_positive(r, root, "motion.amplitude", c.amplitude);
  const toml::node* om = root.at_path("motion.omega").node();
  const toml::node* ratio = root.at_path("motion.omega_ratio").node();
  if (!om && !ratio) r.fail("motion.omega", root.at_path("motion").node()->source(), "give either omega (rad/s) or omega_ratio (omega / omega_1)");
  if (om && ratio) r.fail("motion.omega_ratio", ratio->source(), "give either omega or omega_ratio, not both");
  const double omega1 = SloshingLinear::natural_frequency(0, c.tank_length, c.water_depth, c.gravity);
  if (om) {
    c.omega = om->value<double>().value();
    require_positive(r, root, "motion.omega", c.omega);
  } else {
    const double q = ratio->value<double>().value();
    require_positive(r, root, "motion.omega_ratio", q);
    c.omega = q * omega1;
  }
  if (c.amplitude >= 0.5 * c.tank_length)
    r.fail("motion.amplitude", r.where(root, "motion.amplitude"), "must be smaller than half the tank length");
  for (int n = 0; n < 50; ++n)
    if (std::abs(c.omega / SloshingLinear::natural_frequency(n, c.tank_length, c.water_depth, c.gravity) - 1.0) < 1e-6)
      r.fail("motion.omega", r.where(root, "motion.omega"),
             fmt::format("omega = {} rad/s is the natural frequency of mode {}: the linear solution is unbounded there", c.omega, n));
}

void validate_solitary(const Reader& r, const toml::table& root, CaseConfig& c) {
  validate_depth(r, root, c);
  if (const toml::node* n = root.at_path("geometry.flume_length").node()) {
    c.tank_length = n->value<double>().value();
    require_positive(r, root, "geometry.flume_length", c.tank_length);
  } else {
    c.tank_length = 40.0 * c.water_depth;
  }
  require_positive(r, root, "wave.height", c.wave_height);
  const double ratio = c.wave_height / c.water_depth;
  if (ratio >= 0.78)
    r.fail("wave.height", r.where(root, "wave.height"),
           fmt::format("H/d = {:.3g} >= 0.78: a solitary wave this high breaks before it leaves the wavemaker", ratio));
  if (ratio >= 0.6)
    c.warnings.push_back(fmt::format("wave.height: H/d = {:.3g} >= 0.6 is close to breaking; the first-order "
                                     "Boussinesq reference is poor there", ratio));
  const double stroke = SolitaryWave{c.wave_height, c.water_depth, c.gravity}.stroke();
  if (stroke + 10.0 * c.water_depth > c.tank_length)
    r.fail("geometry.flume_length", r.where(root, "geometry.flume_length"),
           fmt::format("the flume ({} m) is shorter than the piston stroke ({:.3f} m) plus 10 water depths", c.tank_length, stroke));
  if (c.slope_angle != 0.0) {
    if (!(c.slope_angle > 0.0 && c.slope_angle < 90.0))
      r.fail("geometry.slope_angle", r.where(root, "geometry.slope_angle"), "must lie in (0, 90) degrees");
    if (!root.at_path("geometry.slope_toe").node()) r.fail("geometry.slope_toe", "a slope needs its toe position");
    if (!(c.slope_toe > stroke + 2.0 * c.dx && c.slope_toe < c.tank_length))
      r.fail("geometry.slope_toe", r.where(root, "geometry.slope_toe"),
             fmt::format("must lie between the piston stroke ({:.3f} m) and the end of the flume ({} m)", stroke, c.tank_length));
  }
  if (c.baffle_height != 0.0) {
    require_positive(r, root, "geometry.baffle_height", c.baffle_height);
    require_positive(r, root, "geometry.baffle_thickness", c.baffle_thickness);
    if (c.baffle_height >= c.tank_height)
      r.fail("geometry.baffle_height", r.where(root, "geometry.baffle_height"), "must be lower than the tank walls");
    if (!(c.baffle_x > stroke + 2.0 * c.dx && c.baffle_x + c.baffle_thickness < c.tank_length))
      r.fail("geometry.baffle_x", r.where(root, "geometry.baffle_x"),
             fmt::format("must lie between the piston stroke ({:.3f} m) and the end of the flume ({} m)", stroke, c.tank_length));
  }
}

std::vector<ObstacleConfig> read_obstacles(const Reader& r, const toml::table& root, const CaseConfig& c) {
  std::vector<ObstacleConfig> out;
  const toml::array* arr = root["obstacles"].as_array();
  if (!arr) return out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::table& t = *arr->get(i)->as_table();
    const std::string label = fmt::format("obstacles[{}]", i);
    r.check_table(t, "obstacles", schema::obstacle_keys(), c.kind, label);
    ObstacleConfig o;
    o.name = t["name"].value<std::string>().value_or(fmt::format("obstacle_{}", i));
    const std::string shape = t["shape"].value<std::string>().value();
    auto need = [&](const char* key) {
      if (!t.contains(key)) r.fail(label + "." + key, t.source(), fmt::format("a {} needs {}", shape, key));
    };
    auto forbid = [&](const char* key) {
      if (t.contains(key)) r.fail(label + "." + key, t[key].node()->source(), fmt::format("a {} does not take {}", shape, key));
    };
    if (shape == "rectangle" || shape == "polygon") {
      o.shape = shape == "rectangle" ? ObstacleShape::rectangle : ObstacleShape::polygon;
      need("points");
      for (const char* k : {"x", "y", "radius"}) forbid(k);
      for (const auto& p : *t["points"].as_array()) {
        const toml::array& xy = *p.as_array();
        o.points.push_back({xy[0].value<double>().value(), xy[1].value<double>().value()});
      }
      if (o.shape == ObstacleShape::rectangle ? o.points.size() != 2 : o.points.size() < 3)
        r.fail(label + ".points", t["points"].node()->source(),
               o.shape == ObstacleShape::rectangle ? "a rectangle takes two opposite corners" : "a polygon needs at least 3 points");
    } else if (shape == "circle") {
      o.shape = ObstacleShape::circle;
      for (const char* k : {"x", "y", "radius"}) need(k);
      forbid("points");
      o.x = t["x"].value<double>().value();
      o.y = t["y"].value<double>().value();
      o.radius = t["radius"].value<double>().value();
      if (!(o.radius > 0.0)) r.fail(label + ".radius", t["radius"].node()->source(), "must be positive");
    } else {
      r.fail(label + ".shape", t["shape"].node()->source(),
             fmt::format("unknown shape '{}' (expected \"rectangle\", \"polygon\" or \"circle\")", shape));
    }
    out.push_back(std::move(o));
  }
  return out;
}

// Obstacles must lie in the tank, clear of a dam-break column and of a piston's stroke.
void validate_obstacles(const Reader& r, const toml::table& root, const CaseConfig& c) {
  const std::vector<Solid> solids = obstacle_solids(c);
  const double stroke = c.kind == CaseKind::solitary_wave ? SolitaryWave{c.wave_height, c.water_depth, c.gravity}.stroke() : 0.0;
  for (std::size_t i = 0; i < c.obstacles.size(); ++i) {
    const Solid& s = solids[i];
    const std::string label = fmt::format("obstacles[{}]", i);
    const toml::source_region& where = root["obstacles"][i].node()->source();
    const auto b = bounding_box(s);
    if (b[0] < -1e-9 || b[2] > c.tank_length + 1e-9 || b[3] <= 0.0 || b[3] > c.tank_height + 1e-9)
      r.fail(label, where, fmt::format("'{}' reaches outside the tank [0, {}] x [0, {}]", s.name, c.tank_length, c.tank_height));
    if (c.kind == CaseKind::solitary_wave && b[0] < stroke + 2.0 * c.dx)
      r.fail(label, where, fmt::format("'{}' lies in the piston's stroke (x < {:.3f} m)", s.name, stroke + 2.0 * c.dx));
    if (c.kind == CaseKind::dam_break) {
      const long nw = std::lround(c.column_width / c.dx), nh = std::lround(c.column_height / c.dx);
      for (long j = 0; j < nh; ++j)
        for (long k = 0; k < nw; ++k)
          if (signed_distance(s, (k + 0.5) * c.dx, (j + 0.5) * c.dx).d < 0.5 * c.dx * (1.0 - 1e-9))
            r.fail(label, where, fmt::format("'{}' overlaps the initial water column [0, {}] x [0, {}]", s.name,
                                             c.column_width, c.column_height));
    }
  }
}

void read_probes(const Reader& r, const toml::table& root, CaseConfig& c) {
  const toml::array* arr = root["probes"].as_array();
  if (!arr) return;
  std::set<std::string> names;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::table& t = *arr->get(i)->as_table();
    const std::string label = fmt::format("probes[{}]", i);
    r.check_table(t, "probes", schema::probe_keys(), c.kind, label);
    ProbeConfig p;
    p.name = t["name"].value<std::string>().value();
    const std::string kind = t["kind"].value<std::string>().value();
    p.x = t["x"].value<double>().value();
    p.y = t["y"].value<double>().value_or(0.0);
    if (p.name.empty() || p.name == "time" || p.name.find_first_of(",\" \t\n") != std::string::npos)
      r.fail(label + ".name", t["name"].node()->source(), "must be a non-empty word other than 'time' (no commas, quotes or spaces)");
    if (!names.insert(p.name).second) r.fail(label + ".name", t["name"].node()->source(), fmt::format("duplicate probe name '{}'", p.name));
    if (kind == "pressure") {
      p.kind = ProbeKind::pressure;
      if (!t.contains("y")) r.fail(label + ".y", t.source(), "a pressure probe needs y");
    } else if (kind == "wave_gauge") {
      p.kind = ProbeKind::wave_gauge;
      if (t.contains("y")) r.fail(label + ".y", t["y"].node()->source(), "a wave gauge takes x only");
    } else {
      r.fail(label + ".kind", t["kind"].node()->source(), fmt::format("unknown probe kind '{}' (expected \"pressure\" or \"wave_gauge\")", kind));
    }
    if (p.x < 0.0 || p.x > c.tank_length)
      r.fail(label + ".x", t["x"].node()->source(), fmt::format("x = {} lies outside the tank [0, {}]", p.x, c.tank_length));
    if (p.kind == ProbeKind::pressure && (p.y < 0.0 || p.y > c.tank_height))
      r.fail(label + ".y", t["y"].node()->source(), fmt::format("y = {} lies outside the tank [0, {}]", p.y, c.tank_height));
    c.probes.push_back(p);
  }
}

}  // namespace

const char* to_string(CaseKind k) {
  switch (k) {
    case CaseKind::dam_break: return "dam_break";
    case CaseKind::sloshing: return "sloshing";
    case CaseKind::solitary_wave: return "solitary_wave";
  }
  return "?";
}

int CaseConfig::wall_layers() const {
  // Enough layers to fill the kernel support (2h) of a fluid particle half a spacing from the wall.
  return static_cast<int>(std::ceil(2.0 * h_over_dx - 1e-9));
}

namespace {
constexpr std::pair<const char*, PressureMode> kPressureModes[] = {
    {"ppe", PressureMode::ppe},
    {"gnn", PressureMode::gnn},
    {"hybrid", PressureMode::hybrid},
    {"gnn_warmstart", PressureMode::gnn_warmstart},
    {"ppe_truncated", PressureMode::ppe_truncated},
};
}  // namespace

bool parse_pressure_mode(const std::string& name, PressureMode& mode) {
  for (const auto& [n, m] : kPressureModes)
    if (name == n) return mode = m, true;
  return false;
}

const char* to_string(PressureMode m) {
  for (const auto& [n, mode] : kPressureModes)
    if (mode == m) return n;
  return "?";
}

std::string pressure_mode_names() {
  std::string s;
  for (std::size_t k = 0; k < std::size(kPressureModes); ++k)
    s += fmt::format("{}\"{}\"", k == 0 ? "" : k + 1 == std::size(kPressureModes) ? " or " : ", ", kPressureModes[k].first);
  return s;
}

double CaseConfig::gnn_start_time() const {
  if (gnn_start >= 0.0) return gnn_start;
  if (kind == CaseKind::dam_break) return 0.8 * std::sqrt(tank_length / gravity);
  return 10.0 * time_step();
}

std::size_t CaseConfig::estimated_particles() const {
  const double nl = wall_layers();
  const double fluid = kind == CaseKind::dam_break ? std::round(column_width / dx) * std::round(column_height / dx)
                                                   : std::round(tank_length / dx) * std::round(water_depth / dx);
  double walls = nl * (std::ceil(tank_length / dx) + 2.0 * nl) + 2.0 * nl * std::ceil(tank_height / dx);
  for (const ObstacleConfig& o : obstacles) {
    double perimeter = 2.0 * std::numbers::pi * o.radius;
    for (std::size_t i = 0, j = o.points.size() - 1; i < o.points.size(); j = i++)
      perimeter += std::hypot(o.points[i][0] - o.points[j][0], o.points[i][1] - o.points[j][1]) *
                   (o.shape == ObstacleShape::rectangle ? 2.0 : 1.0);
    walls += nl * perimeter / dx;
  }
  if (slope_angle > 0.0) walls += nl * 2.0 * tank_height / std::sin(slope_angle * std::numbers::pi / 180.0) / dx;
  const double total = fluid + walls;
  return total > 1e18 || !std::isfinite(total) ? static_cast<std::size_t>(1e18) : static_cast<std::size_t>(total);
}

CaseConfig parse_case(const std::string& text, const std::string& source, const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw CaseError(fmt::format("{}:{}: malformed TOML: {}", source, e.source().begin.line, e.description()));
  }
  std::set<std::string> overridden;
  for (const auto& o : overrides) schema::apply_override(root, o, overridden);
  const Reader r(source, overridden);
  // solver.alpha and solver.density_relaxation_time give the density-error share two ways: a
  // --set of one replaces the case file's other; both in the file (or both set) is an error.
  if (toml::table* solver = root["solver"].as_table(); solver && solver->contains("alpha") && solver->contains("density_relaxation_time")) {
    const bool set_alpha = overridden.count("solver.alpha") > 0, set_time = overridden.count("solver.density_relaxation_time") > 0;
    if (set_alpha != set_time) solver->erase(set_alpha ? "density_relaxation_time" : "alpha");
    else r.fail("solver.density_relaxation_time", r.where(root, "solver.density_relaxation_time"),
                "give solver.alpha or solver.density_relaxation_time, not both");
  }

  const std::vector<std::string> sections = check_sections(r, root);
  CaseConfig c;
  c.kind = parse_kind(r, root);
  static const toml::table empty;
  for (const std::string& section : sections) {
    const toml::table* t = root[section].as_table();
    r.check_table(t ? *t : empty, section, schema::case_keys(), c.kind, section);
  }
  read_values(r, root, c);
  if (!c.model.empty() && !overridden.count("solver.model") && std::filesystem::path(c.model).is_relative())
    c.model = (std::filesystem::path(source).parent_path() / c.model).lexically_normal().string();
  if (c.name.empty()) c.name = std::filesystem::path(source).stem().string();

  validate_common(r, root, c);
  switch (c.kind) {
    case CaseKind::dam_break: validate_dam_break(r, root, c); break;
    case CaseKind::sloshing: round_depth_to_lattice(c); validate_sloshing(r, root, c); break;
    case CaseKind::solitary_wave: round_depth_to_lattice(c); validate_solitary(r, root, c); break;
  }
  c.obstacles = read_obstacles(r, root, c);
  validate_obstacles(r, root, c);

  // The particle count, before anything is allocated.
  const std::size_t n = c.estimated_particles();
  if (n > c.max_particles)
    r.fail("resolution.dx", r.where(root, "resolution.dx"),
           fmt::format("dx = {} m would need about {} particles, above resolution.max_particles = {} "
                       "(raise it with --set resolution.max_particles=N if the memory allows: about 1.5 kB per particle)",
                       c.dx, n, c.max_particles));
  read_probes(r, root, c);
  return c;
}

CaseConfig load_case(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CaseError(fmt::format("{}: cannot open the case file", path));
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_case(ss.str(), path, overrides);
}

}  // namespace isph
