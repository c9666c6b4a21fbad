#pragma once
// A training-data sweep: a base case, parameters drawn at random per trajectory, fixed overrides.
//
//   [sweep]
//   base_case = "../cases/dam_break_zhang_s31.toml"  # relative to the spec file
//   train_cases = 50
//   test_cases = 30
//   seed = 1
//   frames = 128            # recorded pressure solves per trajectory
//   frame_interval = 0.006  # simulated seconds between them
//   scheme = "cq"           # "cq" (default) or "conventional"
//   dx = 0.02               # particle spacing [m]; default: the base case's resolution.dx
//   exclude_base = true     # redraw a case whose every varied value is within 1 % of the base case's
//   [sweep.set]             # fixed case-file values
//   "geometry.tank_length" = 2.0
//   "geometry.flume_length" = { value = 40, times = "geometry.water_depth" }
//   [sweep.vary]            # random case-file values
//   "geometry.column_height" = [0.4, 1.0]                           # uniform in a range
//   "motion.omega_ratio" = { choice = [0.6, 0.8, 0.9] }             # one of a list
//   "wave.height" = { range = [0.2, 0.4], times = "geometry.water_depth" }  # times another value
//
// `times` refers to a key set or varied in the spec, or else to the base case's value.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace isph {

struct SweepValue {
  enum class Kind { fixed, range, choice } kind = Kind::fixed;
  std::vector<double> values;  // fixed: 1; range: lo, hi; choice: the list
  std::string times;           // empty, or the key this value multiplies
};

struct SweepSpec {
  std::string path;       // the spec file
  std::string base_case;  // resolved path
  int train_cases = 0, test_cases = 0;
  std::uint64_t seed = 0;
  int frames = 0;
  double frame_interval = 0.0;
  std::string scheme = "cq";
  double dx = 0.0;
  std::string dx_source = "sweep.dx";  // or "base case resolution.dx" where the spec gives none
  bool exclude_base = true;
  std::map<std::string, SweepValue> set, vary;
};

struct SweepCase {
  std::string split;  // "train" or "test"
  int index = 0;      // within the split
  std::map<std::string, double> parameters;  // every set and varied key, resolved
  std::vector<std::string> overrides;        // "section.key=value" for load_case
};

// Reads and checks a spec (SpecError naming the key on any problem); `overrides` are
// "sweep.key=value" or "sweep.set.<key>=value" strings applied on top.
SweepSpec load_sweep_spec(const std::string& path, const std::vector<std::string>& overrides = {});
// The cases of the sweep, train first, drawn deterministically from the seed. Each is checked by
// loading the base case with its overrides.
std::vector<SweepCase> draw_sweep_cases(const SweepSpec& spec);
// The simulated end time a trajectory needs for its frames.
double sweep_end_time(const SweepSpec& spec);

}  // namespace isph
