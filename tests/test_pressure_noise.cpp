// Regression tests on the particle-scale noise of the pressure (the clean-pressure issue), on the
// paper's own sloshing settings (Sec. 3.2: alpha = 0.01, laminar viscosity) at L/dx = 50, to
// t = 5 s, probes sampled every step, both schemes:
//  - the noise index of the left-wall pressure at y = d/2 over t in [1, 5] s, rms(p - p_bar) /
//    std(p_bar) with p_bar the centred 0.05 s moving average, is at most 0.05: the step-to-step
//    scatter stays a twentieth of the sloshing signal. Without shifting the free-surface particles
//    it was 0.78 (conventional) and 0.50 (cq): the surface row scattered into a band several dx
//    thick and the wall pressure grew spikes of several hundred Pa;
//  - the high-frequency rms of the left-wall gauge, the same moving average, is at most 0.5 mm
//    (a fortieth of dx; it was 7.3 and 3.8 mm);
//  - persistence, ||p^{n+1} - p^n|| / ||p^{n+1} - p_s^{n+1}|| over the fluid particles off the
//    free surface, averaged over the steps of t in [1, 5] s: the pressure changes from one step
//    to the next by a fraction of its dynamic part (the sloshing's own change over one step, 590
//    steps a period, is about 2 pi / 590 = 0.011 of it; the rest is particle-scale change).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cases/case_config.hpp"
#include "physics_helpers.hpp"
#include "sim/observers.hpp"
#include "sim/simulation.hpp"

namespace {

using namespace isph;

struct NoiseResult {
  double noise_index = 0.0, gauge_hf_rms = 0.0, persistence = 0.0;
};

// The noise measures of a run of c over t in [1, last_time] s, from its probes "left_wall_pressure"
// and "left_wall" sampled every step.
NoiseResult measure_noise(const CaseConfig& c, double last_time) {
  std::size_t pressure_probe = c.probes.size(), gauge_probe = c.probes.size();
  for (std::size_t k = 0; k < c.probes.size(); ++k) {
    if (c.probes[k].name == "left_wall_pressure") pressure_probe = k;
    if (c.probes[k].name == "left_wall") gauge_probe = k;
  }
  EXPECT_LT(pressure_probe, c.probes.size());
  EXPECT_LT(gauge_probe, c.probes.size());
  Simulation sim(c);
  const auto first = static_cast<std::size_t>(std::llround(1.0 / sim.dt()));
  const auto steps = static_cast<std::size_t>(std::llround(std::min(c.end, last_time) / sim.dt()));
  std::vector<double> pressure, gauge;
  double persistence_sum = 0.0;
  std::size_t persistence_steps = 0;
  for (std::size_t s = 0; s < steps; ++s) {
    const StepReport report = sim.step();
    EXPECT_FALSE(sim.check_state().has_value());
    if (sim.step_index() > first) {
      persistence_sum += report.persistence;
      ++persistence_steps;
    }
    const NeighbourSearch& search = sim.search_at_current_positions();
    const std::vector<double> v = sample_probes(sim, search, c.probes, c.still_water_level());
    pressure.push_back(v.at(pressure_probe));
    gauge.push_back(v.at(gauge_probe));
  }
  const auto half = static_cast<std::size_t>(std::llround(0.025 / sim.dt()));
  const auto [p_hf, p_signal] = test::moving_average_split(pressure, first - 1, half);
  NoiseResult r;
  r.noise_index = p_hf / p_signal;
  r.gauge_hf_rms = test::moving_average_split(gauge, first - 1, half).first;
  r.persistence = persistence_sum / double(persistence_steps);
  return r;
}

NoiseResult run_sloshing(const char* scheme) {
  const std::string text = isph::test::sloshing_s32_tank_toml() + R"([solver]
alpha = 0.01
[time]
end = 5.0
[[probes]]
name = "left_wall_pressure"
kind = "pressure"
x = 0.0
y = 0.25
[[probes]]
name = "left_wall"
kind = "wave_gauge"
x = 0.0
)";
  const CaseConfig c = parse_case(text, "sloshing.toml", {std::string("solver.scheme=\"") + scheme + "\""});
  return measure_noise(c, c.end);
}

class PressureNoise : public ::testing::TestWithParam<const char*> {};

TEST_P(PressureNoise, SloshingWallPressureIsSmoothOnThePapersSettings) {
  const NoiseResult r = run_sloshing(GetParam());
  std::printf("sloshing L/dx = 50, alpha = 0.01, laminar, %s, t in [1, 5] s: noise index %.4f, gauge hf rms %.3f mm, "
              "persistence %.4f\n", GetParam(), r.noise_index, 1e3 * r.gauge_hf_rms, r.persistence);
  // The issue's bounds. Measured: noise index 0.017 (conventional) and 0.019 (cq), gauge hf rms
  // 0.10 mm, persistence 0.037 and 0.046; without the surface shifting 0.78 / 0.50, 7.3 / 3.8 mm
  // and 0.19 / 0.17, and with it but the density error against 1, persistence 0.053 / 0.093.
  EXPECT_LT(r.noise_index, 0.05);
  EXPECT_LT(r.gauge_hf_rms, 0.5e-3);
  EXPECT_LT(r.persistence, 0.05);
}

INSTANTIATE_TEST_SUITE_P(Schemes, PressureNoise, ::testing::Values("conventional", "cq"),
                         [](const auto& info) { return std::string(info.param); });

// The same tank, all but still (the sway's amplitude 1e-7 m), with the shipped case's alpha = 0.1:
// the water must stay at rest for 5 s. When the density error of the source was measured against
// 1, the rows under the free surface (density ratio 0.990 at rest one row down) were pulled up
// towards it, the compressed layer buckled, and from t = 2 s a row-scale zigzag grew to 0.19 m/s
// by t = 4 s. The bound, over t in [1, 5] s (after the lattice's start-up settling, up to 5 mm/s
// in the first 0.3 s), is a thousandth of the long-wave speed sqrt(g d) (2.2 mm/s).
TEST_P(PressureNoise, StillTankStaysAtRestWithTheCasesAlpha) {
  const std::string text = isph::test::sloshing_s32_tank_toml() + R"([solver]
alpha = 0.1
[time]
end = 5.0
)";
  const CaseConfig c = parse_case(text, "still_tank.toml", {"motion.amplitude=1e-7", std::string("solver.scheme=\"") + GetParam() + "\""});
  Simulation sim(c);
  const auto steps = static_cast<std::size_t>(std::llround(c.end / sim.dt()));
  const auto first = static_cast<std::size_t>(std::llround(1.0 / sim.dt()));
  double start_up = 0.0, max_speed = 0.0;
  for (std::size_t s = 0; s < steps; ++s) {
    const double speed = sim.step().max_speed;
    (s < first ? start_up : max_speed) = std::max(s < first ? start_up : max_speed, speed);
    ASSERT_FALSE(sim.check_state().has_value());
  }
  std::printf("still tank, alpha = 0.1, %s: largest fluid speed %.3g m/s over t in [0, 1) s, %.3g m/s over [1, 5] s\n",
              GetParam(), start_up, max_speed);
  EXPECT_LT(max_speed, 1e-3 * std::sqrt(9.81 * 0.5));
}

// The shipped Sec. 3.2 case file (alpha = 0.1, SPS, shifting A = 6 with the speed floor, PPE rows
// blended towards p = 0 over density ratios 0.90-0.95, the wall contact at 0.35 dx, C_s = 0.3, the
// pressure at the step's midpoint) at L/dx = 50
// over its full duration, t sqrt(g/L) = 39.2: the noise index of the left-wall pressure at y = d/2 over t in [1, 12.5] s,
// the median of three runs (1e-9 dx perturbations, seeds 1-3: a single run is chaotic and an
// occasional lone spike moves it), is at most the issue's 0.05. Without the blended rows the same
// three runs gave 0.577 / 0.078 / 0.079 (conventional) and 0.045 / 0.134 / 0.074 (cq): a
// contact-line particle joining the surface switched its row to p = 0 at once and moved the whole
// wall's pressure; with them 0.040 / 0.050 / 0.044 and 0.047 / 0.045 / 0.048 (README, "Clean
// pressure"); with the wall contact at 0.35 dx instead of 0.5, the 8-run medians fell from 0.046 /
// 0.048 to 0.025 / 0.032 (docs/clean_pressure.md, "The wall contact's distance"), and with C_s = 0.3 and
// the midpoint to 0.017 / 0.014 ("The eddy viscosity's length", "The pressure at the step's midpoint").
double case_file_noise_index(const char* scheme, int seed) {
  const CaseConfig c = load_case(ISPH_CASES_DIR "/sloshing_zhang_s32.toml",
                                 {"resolution.dx=0.02", std::string("solver.scheme=\"") + scheme + "\"", "resolution.jitter=1e-9",
                                  "resolution.jitter_seed=" + std::to_string(seed)});
  return measure_noise(c, 12.5).noise_index;
}

TEST_P(PressureNoise, SloshingCaseFileWallPressureIsSmoothOverItsDuration) {
  std::vector<double> index;
  for (int seed : {1, 2, 3}) index.push_back(case_file_noise_index(GetParam(), seed));
  std::printf("sloshing case file, L/dx = 50, %s, t in [1, 12.5] s: noise index %.4f, %.4f, %.4f (seeds 1-3)\n",
              GetParam(), index[0], index[1], index[2]);
  std::sort(index.begin(), index.end());
  EXPECT_LT(index[1], 0.05);
}

}  // namespace
