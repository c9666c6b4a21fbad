#include "cases/case_schema.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace isph::schema {
namespace {

const char* type_name(Type t) {
  switch (t) {
    case Type::number: return "a number";
    case Type::integer: return "an integer";
    case Type::string: return "a string";
    case Type::boolean: return "true or false";
    case Type::number_array: return "an array of numbers";
    case Type::point_array: return "an array of [x, y] points";
  }
  return "?";
}

bool has_type(const toml::node& node, Type t) {
  switch (t) {
    case Type::number: return node.is_floating_point() || node.is_integer();
    case Type::integer: return node.is_integer();
    case Type::string: return node.is_string();
    case Type::boolean: return node.is_boolean();
    case Type::number_array: {
      const toml::array* a = node.as_array();
      if (!a) return false;
      for (const auto& e : *a)
        if (!e.is_floating_point() && !e.is_integer()) return false;
      return true;
    }
    case Type::point_array: {
      const toml::array* a = node.as_array();
      if (!a) return false;
      for (const auto& e : *a) {
        const toml::array* p = e.as_array();
        if (!p || p->size() != 2 || !has_type(*p->get(0), Type::number) || !has_type(*p->get(1), Type::number))
          return false;
      }
      return true;
    }
  }
  return false;
}

std::string kinds_text(unsigned mask) {
  std::string s;
  for (CaseKind k : {CaseKind::dam_break, CaseKind::sloshing, CaseKind::solitary_wave})
    if (mask & bit(k)) s += (s.empty() ? "" : " or ") + std::string(to_string(k));
  return s;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

}  // namespace

const std::vector<KeySpec>& case_keys() {
  static const std::vector<KeySpec> keys = {
      {"case", "name", Type::string, kAll, 0},
      {"case", "kind", Type::string, kAll, kAll},
      {"fluid", "density", Type::number, kAll, 0},
      {"fluid", "viscosity", Type::number, kAll, 0},
      {"fluid", "gravity", Type::number, kAll, 0},
      {"fluid", "turbulence", Type::string, kAll, 0},
      {"fluid", "smagorinsky", Type::number, kAll, 0},
      {"geometry", "tank_length", Type::number, kDam | kSlosh, kDam | kSlosh},
      {"geometry", "tank_height", Type::number, kAll, kAll},
      {"geometry", "column_width", Type::number, kDam, kDam},
      {"geometry", "column_height", Type::number, kDam, kDam},
      {"geometry", "water_depth", Type::number, kSlosh | kWave, kSlosh | kWave},
      {"geometry", "flume_length", Type::number, kWave, 0},
      {"geometry", "slope_angle", Type::number, kWave, 0},
      {"geometry", "slope_toe", Type::number, kWave, 0},
      {"geometry", "baffle_x", Type::number, kWave, 0},
      {"geometry", "baffle_height", Type::number, kWave, 0},
      {"geometry", "baffle_thickness", Type::number, kWave, 0},
      {"motion", "amplitude", Type::number, kSlosh, kSlosh},
      {"motion", "omega", Type::number, kSlosh, 0},
      {"motion", "omega_ratio", Type::number, kSlosh, 0},
      {"wave", "height", Type::number, kWave, kWave},
      {"resolution", "dx", Type::number, kAll, kAll},
      {"resolution", "h_over_dx", Type::number, kAll, 0},
      {"resolution", "max_particles", Type::integer, kAll, 0},
      {"resolution", "jitter", Type::number, kAll, 0},
      {"resolution", "jitter_seed", Type::integer, kAll, 0},
      {"time", "end", Type::number, kAll, kAll},
      {"time", "dt", Type::number, kAll, 0},
      {"time", "output_interval", Type::number, kAll, 0},
      {"time", "sample_interval", Type::number, kAll, 0},
      {"time", "checkpoint_interval", Type::number, kAll, 0},
      {"time", "checkpoint_wall_interval", Type::number, kAll, 0},
      {"time", "profile_times", Type::number_array, kAll, 0},
      {"analysis", "error_start", Type::number, kSlosh | kWave, 0},
      {"analysis", "error_end", Type::number, kSlosh | kWave, 0},
      {"solver", "scheme", Type::string, kAll, 0},
      {"solver", "pressure", Type::string, kAll, 0},
      {"solver", "model", Type::string, kAll, 0},
      {"solver", "gnn_start", Type::number, kAll, 0},
      {"solver", "guard_residual", Type::number, kAll, 0},
      {"solver", "correction_iterations", Type::integer, kAll, 0},
      {"solver", "relaxation_sweeps", Type::integer, kAll, 0},
      {"solver", "coarse_correction", Type::number, kAll, 0},
      {"solver", "gnn_residuals", Type::boolean, kAll, 0},
      {"solver", "gnn_precision", Type::string, kAll, 0},
      {"solver", "linear_solver", Type::string, kAll, 0},
      {"solver", "amg_setup_interval", Type::integer, kAll, 0},
      {"solver", "tolerance", Type::number, kAll, 0},
      {"solver", "max_iterations", Type::integer, kAll, 0},
      {"solver", "alpha", Type::number, kAll, 0},
      {"solver", "density_relaxation_time", Type::number, kAll, 0},
      {"solver", "surface_density_reference", Type::boolean, kAll, 0},
      {"solver", "dry_walls", Type::string, kAll, 0},
      {"solver", "surface_blend", Type::number, kAll, 0},
      {"solver", "surface_pressure", Type::string, kAll, 0},
      {"solver", "wall_pressure", Type::string, kAll, 0},
      {"solver", "surface_quadrant_density_max", Type::number, kAll, 0},
      {"solver", "wall_normal_velocity", Type::number, kAll, 0},
      {"solver", "wall_contact_ramp", Type::number, kAll, 0},
      {"solver", "wall_contact_distance", Type::number, kAll, 0},
      {"solver", "pressure_stage", Type::number, kAll, 0},
      {"solver", "clamp_negative_pressure", Type::boolean, kAll, 0},
      {"solver", "shifting", Type::boolean, kAll, 0},
      {"solver", "shifting_coefficient", Type::number, kAll, 0},
      {"solver", "free_surface_shifting", Type::boolean, kAll, 0},
      {"solver", "shifting_speed_floor", Type::number, kAll, 0},
      {"solver", "shifting_pressure_coefficient", Type::number, kAll, 0},
  };
  return keys;
}

const std::vector<KeySpec>& probe_keys() {
  static const std::vector<KeySpec> keys = {
      {"probes", "name", Type::string, kAll, kAll},
      {"probes", "kind", Type::string, kAll, kAll},
      {"probes", "x", Type::number, kAll, kAll},
      {"probes", "y", Type::number, kAll, 0},
  };
  return keys;
}

const std::vector<KeySpec>& obstacle_keys() {
  static const std::vector<KeySpec> keys = {
      {"obstacles", "name", Type::string, kAll, 0},
      {"obstacles", "shape", Type::string, kAll, kAll},
      {"obstacles", "points", Type::point_array, kAll, 0},
      {"obstacles", "x", Type::number, kAll, 0},
      {"obstacles", "y", Type::number, kAll, 0},
      {"obstacles", "radius", Type::number, kAll, 0},
  };
  return keys;
}

std::string suggestion(const std::string& word, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_d = 4;
  for (const auto& k : known) {
    const std::size_t d = edit_distance(word, k);
    if (d < best_d) { best_d = d; best = k; }
  }
  return best.empty() ? "" : fmt::format(" (did you mean '{}'?)", best);
}

void Reader::fail(const std::string& key, const toml::source_region& where, const std::string& what) const {
  if (overridden_.count(key)) throw CaseError(fmt::format("--set {}: {}", key, what));
  if (where.begin.line > 0) throw CaseError(fmt::format("{}:{}: {}: {}", source_, where.begin.line, key, what));
  throw CaseError(fmt::format("{}: {}: {}", source_, key, what));
}

void Reader::check_table(const toml::table& table, const std::string& section, const std::vector<KeySpec>& specs,
                         CaseKind kind, const std::string& label) const {
  std::vector<std::string> known;
  for (const KeySpec& s : specs)
    if (section == s.section && (s.kinds & bit(kind))) known.push_back(s.key);
  for (auto&& [k, node] : table) {
    const std::string key(k.str());
    const std::string full = label + "." + key;
    const KeySpec* spec = nullptr;
    for (const KeySpec& s : specs)
      if (section == s.section && key == s.key) spec = &s;
    if (!spec) fail(full, node.source(), "unknown key" + suggestion(key, known));
    if (!(spec->kinds & bit(kind)))
      fail(full, node.source(), fmt::format("is not a key of a {} case (it belongs to {})", to_string(kind),
                                            kinds_text(spec->kinds)));
    if (!has_type(node, spec->type)) fail(full, node.source(), fmt::format("must be {}", type_name(spec->type)));
  }
  for (const KeySpec& s : specs)
    if (section == s.section && (s.required & bit(kind)) && !table.contains(s.key))
      fail(label + "." + s.key, table.source(), fmt::format("missing required key (a {} case needs it)", to_string(kind)));
}

const toml::source_region& Reader::where(const toml::table& root, const std::string& path) const {
  static const toml::source_region none{};
  const toml::node* node = root.at_path(path).node();
  return node ? node->source() : none;
}

void apply_override(toml::table& root, const std::string& text, std::set<std::string>& overridden) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) throw CaseError(fmt::format("--set {}: expected section.key=value", text));
  std::string path = text.substr(0, eq), value = text.substr(eq + 1);
  path.erase(path.find_last_not_of(" \t") + 1);
  const auto dot = path.find('.');
  if (dot == std::string::npos || path.find('.', dot + 1) != std::string::npos || dot == 0 || dot + 1 == path.size())
    throw CaseError(fmt::format("--set {}: the key must be section.key", text));
  const std::string section = path.substr(0, dot), key = path.substr(dot + 1);
  toml::table parsed;
  bool is_toml = true;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    is_toml = false;
  }
  if (!root.contains(section)) root.insert(section, toml::table{});
  toml::table* table = root[section].as_table();
  if (!table) throw CaseError(fmt::format("--set {}: '{}' is not a table", text, section));
  if (is_toml) table->insert_or_assign(key, std::move(*parsed.get("v")));
  else table->insert_or_assign(key, value);
  overridden.insert(path);
}

}  // namespace isph::schema
