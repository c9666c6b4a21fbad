#pragma once
// Helpers for the physics tests: run a case in memory and read the reference data.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cases/case_config.hpp"

namespace isph::test {

// The clean-pressure issue's noise measures of a signal p sampled every step: rms(p - p_bar) and
// std(p_bar), p_bar the centred moving average over 2 half + 1 samples, over the samples whose
// window lies inside [first, end).
inline std::pair<double, double> moving_average_split(const std::vector<double>& p, std::size_t first, std::size_t half) {
  double s2 = 0.0, m = 0.0, m2 = 0.0;
  std::size_t n = 0;
  for (std::size_t i = first + half; i + half < p.size(); ++i) {
    double mean = 0.0;
    for (std::size_t k = i - half; k <= i + half; ++k) mean += p[k];
    mean /= double(2 * half + 1);
    s2 += (p[i] - mean) * (p[i] - mean);
    m += mean;
    m2 += mean * mean;
    ++n;
  }
  const double mean_of_mean = m / double(n);
  return {std::sqrt(s2 / double(n)), std::sqrt(std::max(m2 / double(n) - mean_of_mean * mean_of_mean, 0.0))};
}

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
