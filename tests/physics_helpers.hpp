#pragma once
// Helpers for the physics tests: run a case in memory and read the reference data.
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cases/case_config.hpp"

namespace isph::test {

// Rows of a two-column CSV file with a header line.
inline std::vector<std::pair<double, double>> read_two_columns(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::pair<double, double>> rows;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    double a, b;
    char comma;
    if (ss >> a >> comma >> b) rows.emplace_back(a, b);
  }
  return rows;
}

inline CaseConfig dam_break_config(double length, double height, double width, double column, double dx,
                                   double end) {
  CaseConfig c;
  c.kind = CaseKind::dam_break;
  c.tank_length = length;
  c.tank_height = height;
  c.column_width = width;
  c.column_height = column;
  c.dx = dx;
  c.end = end;
  return c;
}

// The swaying tank of the paper's Sec. 3.2 (L = 1 m, D = L, d = 0.5 L, a = 0.01 L,
// omega = 0.8 omega_1) at L/dx = 50, as case-file text; a test appends its [fluid], [solver],
// [time] and [[probes]] tables.
inline std::string sloshing_s32_tank_toml() {
  return R"([case]
kind = "sloshing"
[geometry]
tank_length = 1.0
tank_height = 1.0
water_depth = 0.5
[motion]
amplitude = 0.01
omega_ratio = 0.8
[resolution]
dx = 0.02
)";
}

}  // namespace isph::test
