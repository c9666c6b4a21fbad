#include "dataset/sweep_spec.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <optional>
#include <filesystem>
#include <random>
#include <toml++/toml.h>

#include "cases/case_config.hpp"
#include "core/random.hpp"

namespace isph {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& msg) { throw CaseError(path + ": " + msg); }

double number(const toml::node& n, const std::string& path, const std::string& key) {
  if (auto v = n.value<double>()) return *v;
  fail(path, key + " must be a number");
}

SweepValue parse_value(const toml::node& n, const std::string& path, const std::string& key, bool varied) {
  SweepValue v;
  auto list = [&](const toml::array& a) {
    std::vector<double> out;
    for (const auto& e : a) out.push_back(number(e, path, key));
    return out;
  };
  if (const auto* a = n.as_array()) {
    if (!varied) fail(path, "sweep.set." + key + " must be a number or { value = ..., times = ... }");
    v.kind = SweepValue::Kind::range;
    v.values = list(*a);
  } else if (const auto* t = n.as_table()) {
    for (const auto& [k, _] : *t) {
      const std::string s(k.str());
      if (s != "value" && s != "range" && s != "choice" && s != "times") fail(path, key + ": unknown entry '" + s + "' (value, range, choice, times)");
    }
    if (const auto* times = t->get("times")) {
      if (!times->is_string()) fail(path, key + ".times must be a case-file key (a string)");
      v.times = *times->value<std::string>();
    }
    const int given = (t->contains("value") ? 1 : 0) + (t->contains("range") ? 1 : 0) + (t->contains("choice") ? 1 : 0);
    if (given != 1) fail(path, key + ": give exactly one of value, range or choice");
    if (const auto* val = t->get("value")) {
      v.kind = SweepValue::Kind::fixed;
      v.values = {number(*val, path, key)};
    } else {
      const bool range = t->contains("range");
      const auto* arr = t->get(range ? "range" : "choice")->as_array();
      if (!arr) fail(path, key + (range ? ".range" : ".choice") + " must be an array of numbers");
      v.kind = range ? SweepValue::Kind::range : SweepValue::Kind::choice;
      v.values = list(*arr);
    }
  } else {
    v.kind = SweepValue::Kind::fixed;
    v.values = {number(n, path, key)};
  }
  if (v.kind == SweepValue::Kind::range && (v.values.size() != 2 || !(v.values[0] <= v.values[1])))
    fail(path, key + ": a range is [lo, hi] with lo <= hi");
  if (v.kind == SweepValue::Kind::choice && v.values.empty()) fail(path, key + ": an empty choice");
  if (!varied && v.kind != SweepValue::Kind::fixed) fail(path, "sweep.set." + key + " must be a fixed value (ranges and choices go in sweep.vary)");
  if (varied && v.kind == SweepValue::Kind::fixed) fail(path, "sweep.vary." + key + " must be a range or a choice (fixed values go in sweep.set)");
  return v;
}

// Resolves every key's value for one draw (`raw`: the drawn or fixed factor before `times`).
std::map<std::string, double> resolve(const SweepSpec& s, const std::map<std::string, double>& raw, const toml::table& base) {
  std::map<std::string, double> out;
  auto spec_value = [&](const std::string& key) -> const SweepValue* {
    if (auto it = s.set.find(key); it != s.set.end()) return &it->second;
    if (auto it = s.vary.find(key); it != s.vary.end()) return &it->second;
    return nullptr;
  };
  std::function<double(const std::string&, int)> value_of = [&](const std::string& key, int depth) -> double {
    if (depth > 8) fail(s.path, "the 'times' references of " + key + " form a cycle");
    if (auto it = out.find(key); it != out.end()) return it->second;
    const SweepValue* v = spec_value(key);
    double x;
    if (!v) {
      const auto node = base.at_path(key);
      if (!node || !node.value<double>()) fail(s.path, "'times' refers to " + key + ", which neither the spec nor the base case sets");
      x = *node.value<double>();
    } else {
      x = raw.at(key);
      if (!v->times.empty()) x *= value_of(v->times, depth + 1);
    }
    out[key] = x;
    return x;
  };
  for (const auto& [k, _] : raw) value_of(k, 0);
  return out;
}

std::string format_override(const std::string& key, double v) { return fmt::format("{}={:.17g}", key, v); }

}  // namespace

SweepSpec load_sweep_spec(const std::string& path, const std::vector<std::string>& overrides) {
  if (!std::filesystem::is_regular_file(path)) throw CaseError(path + ": no such sweep spec");
  toml::table doc;
  try {
    doc = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw CaseError(fmt::format("{}:{}: {}", path, e.source().begin.line, e.description()));
  }
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || o.rfind("sweep.", 0) != 0) throw CaseError("--set " + o + ": expected sweep.key=value");
    const std::string key = o.substr(0, eq), value = o.substr(eq + 1);
    toml::table parsed;
    try {
      parsed = toml::parse("v = " + value);
    } catch (const toml::parse_error&) {
      parsed = toml::table{{"v", value}};
    }
    // Walk to the parent table (quoted case-file keys after sweep.set. / sweep.vary. stay whole).
    toml::table* t = doc["sweep"].as_table();
    if (!t) throw CaseError(path + ": no [sweep] table");
    std::string rest = key.substr(6);
    for (const char* sub : {"set.", "vary."})
      if (rest.rfind(sub, 0) == 0) {
        const std::string name(sub, std::strlen(sub) - 1);
        if (!t->contains(name)) t->insert(name, toml::table{});
        t = (*t)[name].as_table();
        rest = rest.substr(std::strlen(sub));
        break;
      }
    t->insert_or_assign(rest, *parsed.get("v"));
  }
  const toml::table* sw = doc["sweep"].as_table();
  if (!sw) fail(path, "no [sweep] table");
  SweepSpec s;
  s.path = path;
  static const std::vector<std::string> known = {"base_case", "train_cases", "test_cases", "seed", "frames", "frame_interval",
                                                 "scheme", "dx", "exclude_base", "set", "vary"};
  for (const auto& [k, _] : *sw)
    if (std::find(known.begin(), known.end(), std::string(k.str())) == known.end())
      fail(path, "unknown key sweep." + std::string(k.str()));
  for (const auto& [k, _] : doc)
    if (k.str() != "sweep") fail(path, "unknown table [" + std::string(k.str()) + "] (a spec has [sweep], [sweep.set], [sweep.vary])");
  auto need = [&](const char* key) -> const toml::node& {
    const toml::node* n = sw->get(key);
    if (!n) fail(path, std::string("sweep.") + key + " is required");
    return *n;
  };
  auto integer = [&](const char* key) -> std::int64_t {
    auto v = need(key).value<std::int64_t>();
    if (!v || *v < 0) fail(path, std::string("sweep.") + key + " must be a non-negative integer");
    return *v;
  };
  const auto base = need("base_case").value<std::string>();
  if (!base) fail(path, "sweep.base_case must be a path (string)");
  const std::filesystem::path bp = std::filesystem::path(*base).is_absolute() ? std::filesystem::path(*base)
                                                                               : std::filesystem::path(path).parent_path() / *base;
  s.base_case = bp.lexically_normal().string();
  if (!std::filesystem::is_regular_file(s.base_case)) fail(path, "sweep.base_case: no such case file " + s.base_case);
  s.train_cases = static_cast<int>(integer("train_cases"));
  s.test_cases = static_cast<int>(integer("test_cases"));
  if (s.train_cases + s.test_cases == 0) fail(path, "sweep.train_cases + sweep.test_cases must be positive");
  s.seed = static_cast<std::uint64_t>(integer("seed"));
  s.frames = static_cast<int>(integer("frames"));
  if (s.frames < 1) fail(path, "sweep.frames must be at least 1");
  s.frame_interval = number(need("frame_interval"), path, "sweep.frame_interval");
  if (!(s.frame_interval > 0.0)) fail(path, "sweep.frame_interval must be positive");
  if (const toml::node* n = sw->get("dx")) {
    s.dx = number(*n, path, "sweep.dx");
    if (!(s.dx > 0.0)) fail(path, "sweep.dx must be positive");
  } else {
    try {
      s.dx = load_case(s.base_case).dx;
    } catch (const CaseError& e) {
      fail(path, std::string("sweep.base_case: ") + e.what());
    }
    s.dx_source = "base case resolution.dx";
  }
  if (const auto* n = sw->get("scheme")) {
    auto v = n->value<std::string>();
    if (!v || (*v != "cq" && *v != "conventional")) fail(path, "sweep.scheme must be \"cq\" or \"conventional\"");
    s.scheme = *v;
  }
  if (const auto* n = sw->get("exclude_base")) {
    auto v = n->value<bool>();
    if (!v) fail(path, "sweep.exclude_base must be true or false");
    s.exclude_base = *v;
  }
  for (const char* which : {"set", "vary"}) {
    const toml::node* n = sw->get(which);
    if (!n) continue;
    const auto* t = n->as_table();
    if (!t) fail(path, std::string("sweep.") + which + " must be a table");
    for (const auto& [k, v] : *t) {
      const std::string key(k.str());
      if (key.find('.') == std::string::npos) fail(path, std::string("sweep.") + which + "." + key + ": keys are case-file keys, section.key");
      if (key == "resolution.dx" || key == "solver.scheme" || key == "time.end")
        fail(path, "sweep." + std::string(which) + "." + key + ": set through sweep.dx, sweep.scheme and sweep.frames instead");
      (std::string(which) == "set" ? s.set : s.vary)[key] = parse_value(v, path, key, std::string(which) == "vary");
    }
  }
  for (const auto& [k, _] : s.vary)
    if (s.set.count(k)) fail(path, k + " is both set and varied");
  return s;
}

double sweep_end_time(const SweepSpec& s) { return (s.frames + 0.5) * s.frame_interval; }

std::vector<SweepCase> draw_sweep_cases(const SweepSpec& s) {
  const toml::table base = toml::parse_file(s.base_case);
  std::mt19937_64 rng(s.seed);
  auto draw = [&]() {
    std::map<std::string, double> raw;
    for (const auto& [k, v] : s.set) raw[k] = v.values[0];
    for (const auto& [k, v] : s.vary) {
      const double u = uniform01(rng);
      if (v.kind == SweepValue::Kind::range) raw[k] = v.values[0] + u * (v.values[1] - v.values[0]);
      else raw[k] = v.values[std::min(v.values.size() - 1, static_cast<std::size_t>(u * v.values.size()))];
    }
    return resolve(s, raw, base);
  };
  auto is_base = [&](const std::map<std::string, double>& p) {
    if (s.vary.empty()) return false;
    for (const auto& [k, _] : s.vary) {
      const auto node = base.at_path(k);
      const auto b = node ? node.value<double>() : std::nullopt;
      if (!b || std::abs(p.at(k) - *b) > 0.01 * std::abs(*b)) return false;
    }
    return true;
  };
  std::vector<SweepCase> cases;
  for (int split = 0; split < 2; ++split) {
    const int n = split == 0 ? s.train_cases : s.test_cases;
    for (int i = 0; i < n; ++i) {
      SweepCase c;
      c.split = split == 0 ? "train" : "test";
      c.index = i;
      int tries = 0;
      do {
        c.parameters = draw();
        if (++tries > 1000) fail(s.path, "every draw is within 1 % of the base case; widen sweep.vary or set exclude_base = false");
      } while (s.exclude_base && is_base(c.parameters));
      for (const auto& [k, v] : c.parameters) c.overrides.push_back(format_override(k, v));
      c.overrides.push_back(format_override("resolution.dx", s.dx));
      c.overrides.push_back("solver.scheme=\"" + s.scheme + "\"");
      c.overrides.push_back(format_override("time.end", sweep_end_time(s)));
      c.overrides.push_back("time.output_interval=0.0");
      c.overrides.push_back("time.checkpoint_interval=0.0");
      try {
        (void)load_case(s.base_case, c.overrides);
      } catch (const CaseError& e) {
        fail(s.path, fmt::format("{} case {}: {}", c.split, c.index, e.what()));
      }
      cases.push_back(std::move(c));
    }
  }
  return cases;
}

}  // namespace isph
