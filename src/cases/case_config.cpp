#include "cases/case_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <toml++/toml.h>

namespace isph {
namespace {

enum class Type { number, integer, string, boolean };

struct KeySpec {
  const char* section;
  const char* key;
  Type type;
  bool required;
};

// The schema of a case file. [[probes]] is described separately.
const KeySpec kSchema[] = {
    {"case", "name", Type::string, false},
    {"case", "kind", Type::string, true},
    {"fluid", "density", Type::number, false},
    {"fluid", "viscosity", Type::number, false},
    {"fluid", "gravity", Type::number, false},
    {"fluid", "turbulence", Type::string, false},
    {"geometry", "tank_length", Type::number, true},
    {"geometry", "tank_height", Type::number, true},
    {"geometry", "column_width", Type::number, true},
    {"geometry", "column_height", Type::number, true},
    {"resolution", "dx", Type::number, true},
    {"resolution", "h_over_dx", Type::number, false},
    {"resolution", "max_particles", Type::integer, false},
    {"time", "end", Type::number, true},
    {"time", "dt", Type::number, false},
    {"time", "output_interval", Type::number, false},
    {"time", "sample_interval", Type::number, false},
    {"time", "checkpoint_interval", Type::number, false},
    {"solver", "scheme", Type::string, false},
    {"solver", "pressure", Type::string, false},
    {"solver", "linear_solver", Type::string, false},
    {"solver", "tolerance", Type::number, false},
    {"solver", "max_iterations", Type::integer, false},
    {"solver", "alpha", Type::number, false},
    {"solver", "clamp_negative_pressure", Type::boolean, false},
    {"solver", "shifting", Type::boolean, false},
    {"solver", "shifting_coefficient", Type::number, false},
};

const KeySpec kProbeSchema[] = {
    {"probes", "name", Type::string, true},
    {"probes", "kind", Type::string, true},
    {"probes", "x", Type::number, true},
    {"probes", "y", Type::number, false},
};

const char* type_name(Type t) {
  switch (t) {
    case Type::number: return "a number";
    case Type::integer: return "an integer";
    case Type::string: return "a string";
    case Type::boolean: return "true or false";
  }
  return "?";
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

std::string suggestion(const std::string& word, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_d = 4;
  for (const auto& k : known) {
    const std::size_t d = edit_distance(word, k);
    if (d < best_d) { best_d = d; best = k; }
  }
  return best.empty() ? "" : fmt::format(" (did you mean '{}'?)", best);
}

class Reader {
 public:
  Reader(std::string source, std::set<std::string> overridden)
      : source_(std::move(source)), overridden_(std::move(overridden)) {}

  [[noreturn]] void fail(const std::string& key, const toml::source_region& where, const std::string& what) const {
    if (overridden_.count(key)) throw CaseError(fmt::format("--set {}: {}", key, what));
    if (where.begin.line > 0) throw CaseError(fmt::format("{}:{}: {}: {}", source_, where.begin.line, key, what));
    throw CaseError(fmt::format("{}: {}: {}", source_, key, what));
  }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    fail(key, toml::source_region{}, what);
  }

  void check_table(const toml::table& table, const std::string& section, const KeySpec* begin,
                   const KeySpec* end, const std::string& label) const {
    std::vector<std::string> known;
    for (const KeySpec* s = begin; s != end; ++s)
      if (section == s->section) known.push_back(s->key);
    for (auto&& [k, node] : table) {
      const std::string key(k.str());
      const std::string full = label + "." + key;
      const KeySpec* spec = nullptr;
      for (const KeySpec* s = begin; s != end; ++s)
        if (section == s->section && key == s->key) spec = s;
      if (!spec) fail(full, node.source(), "unknown key" + suggestion(key, known));
      bool ok = false;
      switch (spec->type) {
        case Type::number: ok = node.is_floating_point() || node.is_integer(); break;
        case Type::integer: ok = node.is_integer(); break;
        case Type::string: ok = node.is_string(); break;
        case Type::boolean: ok = node.is_boolean(); break;
      }
      if (!ok) fail(full, node.source(), fmt::format("must be {}", type_name(spec->type)));
    }
    for (const KeySpec* s = begin; s != end; ++s)
      if (section == s->section && s->required && !table.contains(s->key))
        fail(label + "." + s->key, table.source(), "missing required key");
  }

  template <class T>
  void get(const toml::table& root, const char* section, const char* key, T& out) const {
    const toml::node* node = root.at_path(std::string(section) + "." + key).node();
    if (!node) return;
    if constexpr (std::is_same_v<T, double>) out = node->value<double>().value();
    else if constexpr (std::is_same_v<T, int>) out = static_cast<int>(node->value<std::int64_t>().value());
    else if constexpr (std::is_same_v<T, std::size_t>) {
      const std::int64_t v = node->value<std::int64_t>().value();
      if (v <= 0) fail(std::string(section) + "." + key, node->source(), "must be positive");
      out = static_cast<std::size_t>(v);
    } else if constexpr (std::is_same_v<T, bool>) out = node->value<bool>().value();
    else out = node->value<std::string>().value();
  }

  const toml::source_region& where(const toml::table& root, const std::string& path) const {
    static const toml::source_region none{};
    const toml::node* node = root.at_path(path).node();
    return node ? node->source() : none;
  }

 private:
  std::string source_;
  std::set<std::string> overridden_;
};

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

void require_positive(const Reader& r, const toml::table& root, const char* path, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) r.fail(path, r.where(root, path), fmt::format("must be positive (got {})", v));
}

}  // namespace

int CaseConfig::wall_layers() const {
  // Enough layers to fill the kernel support (2h) of a fluid particle half a spacing from the wall.
  return static_cast<int>(std::ceil(2.0 * h_over_dx - 1e-9));
}

std::size_t CaseConfig::estimated_particles() const {
  const double nl = wall_layers();
  const double fluid = std::round(column_width / dx) * std::round(column_height / dx);
  const double walls = nl * (std::ceil(tank_length / dx) + 2.0 * nl) + 2.0 * nl * std::ceil(tank_height / dx);
  const double total = fluid + walls;
  return total > 1e18 ? static_cast<std::size_t>(1e18) : static_cast<std::size_t>(total);
}

CaseConfig parse_case(const std::string& text, const std::string& source, const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw CaseError(fmt::format("{}:{}: malformed TOML: {}", source, e.source().begin.line, e.description()));
  }
  std::set<std::string> overridden;
  for (const auto& o : overrides) apply_override(root, o, overridden);
  const Reader r(source, overridden);

  std::vector<std::string> sections;
  for (const KeySpec& s : kSchema)
    if (std::find(sections.begin(), sections.end(), s.section) == sections.end()) sections.push_back(s.section);
  std::vector<std::string> top_known = sections;
  top_known.push_back("probes");
  for (auto&& [k, node] : root) {
    const std::string key(k.str());
    if (key == "probes") {
      const toml::array* arr = node.as_array();
      if (!arr || !arr->is_array_of_tables()) r.fail("probes", node.source(), "must be an array of tables ([[probes]])");
      continue;
    }
    if (std::find(sections.begin(), sections.end(), key) == sections.end())
      r.fail(key, node.source(), "unknown section" + suggestion(key, top_known));
    if (!node.is_table()) r.fail(key, node.source(), "must be a table ([" + key + "])");
  }
  for (const auto& s : sections) {
    const toml::table* t = root[s].as_table();
    static const toml::table empty;
    r.check_table(t ? *t : empty, s, std::begin(kSchema), std::end(kSchema), s);
  }

  CaseConfig c;
  r.get(root, "case", "name", c.name);
  r.get(root, "case", "kind", c.kind);
  r.get(root, "fluid", "density", c.density);
  r.get(root, "fluid", "viscosity", c.viscosity);
  r.get(root, "fluid", "gravity", c.gravity);
  r.get(root, "fluid", "turbulence", c.turbulence);
  r.get(root, "geometry", "tank_length", c.tank_length);
  r.get(root, "geometry", "tank_height", c.tank_height);
  r.get(root, "geometry", "column_width", c.column_width);
  r.get(root, "geometry", "column_height", c.column_height);
  r.get(root, "resolution", "dx", c.dx);
  r.get(root, "resolution", "h_over_dx", c.h_over_dx);
  r.get(root, "resolution", "max_particles", c.max_particles);
  r.get(root, "time", "end", c.end);
  r.get(root, "time", "dt", c.dt);
  r.get(root, "time", "output_interval", c.output_interval);
  r.get(root, "time", "sample_interval", c.sample_interval);
  r.get(root, "time", "checkpoint_interval", c.checkpoint_interval);
  r.get(root, "solver", "scheme", c.scheme);
  r.get(root, "solver", "pressure", c.pressure);
  r.get(root, "solver", "linear_solver", c.linear_solver);
  r.get(root, "solver", "tolerance", c.tolerance);
  r.get(root, "solver", "max_iterations", c.max_iterations);
  r.get(root, "solver", "alpha", c.alpha);
  r.get(root, "solver", "clamp_negative_pressure", c.clamp_negative_pressure);
  r.get(root, "solver", "shifting", c.shifting);
  r.get(root, "solver", "shifting_coefficient", c.shifting_coefficient);
  if (c.name.empty()) c.name = std::filesystem::path(source).stem().string();

  // Values.
  if (c.kind != "dam_break")
    r.fail("case.kind", r.where(root, "case.kind"), fmt::format("unknown case kind '{}' (expected \"dam_break\")", c.kind));
  require_positive(r, root, "fluid.density", c.density);
  if (c.turbulence != "none" && c.turbulence != "sps")
    r.fail("fluid.turbulence", r.where(root, "fluid.turbulence"),
           fmt::format("unknown turbulence model '{}' (expected \"none\" or \"sps\")", c.turbulence));
  if (c.viscosity < 0.0) r.fail("fluid.viscosity", r.where(root, "fluid.viscosity"), "must not be negative");
  if (c.gravity < 0.0) r.fail("fluid.gravity", r.where(root, "fluid.gravity"), "must not be negative (it points down)");
  for (const char* k : {"geometry.tank_length", "geometry.tank_height", "geometry.column_width", "geometry.column_height"})
    require_positive(r, root, k, root.at_path(k).value<double>().value());
  require_positive(r, root, "resolution.dx", c.dx);
  if (!(c.h_over_dx >= 1.0 && c.h_over_dx <= 2.0))
    r.fail("resolution.h_over_dx", r.where(root, "resolution.h_over_dx"), fmt::format("must lie in [1, 2] (got {})", c.h_over_dx));
  if (c.column_width > c.tank_length * (1 + 1e-9))
    r.fail("geometry.column_width", r.where(root, "geometry.column_width"),
           fmt::format("the column ({} m wide) does not fit the tank ({} m long)", c.column_width, c.tank_length));
  if (c.column_height > c.tank_height * (1 + 1e-9))
    r.fail("geometry.column_height", r.where(root, "geometry.column_height"),
           fmt::format("the column ({} m high) does not fit the tank ({} m high)", c.column_height, c.tank_height));
  if (c.column_width < c.dx || c.column_height < c.dx)
    r.fail("resolution.dx", r.where(root, "resolution.dx"), "is larger than the water column");
  require_positive(r, root, "time.end", c.end);
  if (c.dt < 0.0 || (root.at_path("time.dt").node() && !(c.dt > 0.0)))
    r.fail("time.dt", r.where(root, "time.dt"), "must be positive (leave it out for dt = 0.1 dx)");
  for (const char* k : {"time.output_interval", "time.sample_interval", "time.checkpoint_interval"}) {
    const double v = root.at_path(k).value<double>().value_or(0.0);
    if (v < 0.0 || !std::isfinite(v)) r.fail(k, r.where(root, k), "must not be negative");
  }
  if (c.scheme != "conventional")
    r.fail("solver.scheme", r.where(root, "solver.scheme"), fmt::format("unknown scheme '{}' (expected \"conventional\")", c.scheme));
  if (c.pressure != "ppe")
    r.fail("solver.pressure", r.where(root, "solver.pressure"), fmt::format("unknown pressure mode '{}' (expected \"ppe\")", c.pressure));
  if (c.linear_solver != "bicgstab_ilu0" && c.linear_solver != "bicgstab_jacobi")
    r.fail("solver.linear_solver", r.where(root, "solver.linear_solver"),
           fmt::format("unknown linear solver '{}' (expected \"bicgstab_ilu0\" or \"bicgstab_jacobi\")", c.linear_solver));
  if (!(c.tolerance > 0.0 && c.tolerance < 1.0)) r.fail("solver.tolerance", r.where(root, "solver.tolerance"), "must lie in (0, 1)");
  if (c.max_iterations <= 0) r.fail("solver.max_iterations", r.where(root, "solver.max_iterations"), "must be positive");
  if (!(c.alpha >= 0.0 && c.alpha <= 1.0)) r.fail("solver.alpha", r.where(root, "solver.alpha"), "must lie in [0, 1]");
  if (c.shifting_coefficient < 0.0) r.fail("solver.shifting_coefficient", r.where(root, "solver.shifting_coefficient"), "must not be negative");

  // The particle count, before anything is allocated.
  const std::size_t n = c.estimated_particles();
  if (n > c.max_particles)
    r.fail("resolution.dx", r.where(root, "resolution.dx"),
           fmt::format("dx = {} m would need about {} particles, above resolution.max_particles = {} "
                       "(raise it with --set resolution.max_particles=N if the memory allows: about 1.5 kB per particle)",
                       c.dx, n, c.max_particles));

  // Probes.
  if (const toml::array* arr = root["probes"].as_array()) {
    std::set<std::string> names;
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const toml::table& t = *arr->get(i)->as_table();
      const std::string label = fmt::format("probes[{}]", i);
      r.check_table(t, "probes", std::begin(kProbeSchema), std::end(kProbeSchema), label);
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
