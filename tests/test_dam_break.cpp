// Dam break of a column twice as high as wide against the surge-front measurements of Martin &
// Moyce (1952), and volume conservation through it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "physics_helpers.hpp"
#include "sim/observers.hpp"
#include "sim/simulation.hpp"

TEST(DamBreak, SurgeFrontFollowsMartinMoyce) {
  const double a = 0.1, dx = a / 25.0, g = 9.81;
  auto exp = isph::test::read_two_columns(ISPH_REFERENCE_DIR "/martin_moyce1952/front_n2_a2.25in.csv");
  const auto exp2 = isph::test::read_two_columns(ISPH_REFERENCE_DIR "/martin_moyce1952/front_n2_a1.125in.csv");
  exp.insert(exp.end(), exp2.begin(), exp2.end());
  ASSERT_GT(exp.size(), 10u) << "reference data missing: " ISPH_REFERENCE_DIR " (the shared/ folder beside the repository)";

  const double t_end = 3.05 / std::sqrt(2.0 * g / a);
  isph::Simulation sim(isph::test::dam_break_config(5.0 * a, 3.0 * a, a, 2.0 * a, dx, t_end));
  const double v0 = isph::compute_diagnostics(sim, {}).volume;
  std::vector<std::pair<double, double>> front;  // (t sqrt(2g/a), x/a)
  double volume_error = 0.0;
  while (sim.time() < t_end) {
    const isph::StepReport r = sim.step();
    ASSERT_FALSE(sim.check_state().has_value()) << *sim.check_state();
    ASSERT_EQ(r.wall_crossings, 0u);
    const isph::Diagnostics d = isph::compute_diagnostics(sim, r);
    front.emplace_back(sim.time() * std::sqrt(2.0 * g / a), d.front_x / a);
    volume_error = std::max(volume_error, std::abs(d.volume / v0 - 1.0));
  }
  int compared = 0;
  for (const auto& [T, x_exp] : exp) {
    if (T < 1.0 || T > 3.0) continue;
    const auto it = std::min_element(front.begin(), front.end(), [&](auto& p, auto& q) {
      return std::abs(p.first - T) < std::abs(q.first - T);
    });
    // Numerical fronts lead this experiment, whose gate did not open instantly: within 20 %.
    EXPECT_NEAR(it->second, x_exp, 0.20 * x_exp) << "t sqrt(2g/a) = " << T;
    ++compared;
  }
  EXPECT_GE(compared, 4);
  EXPECT_LT(volume_error, 0.01);
}

namespace {
struct LobovskyRun {
  const char* scheme;
  double end;  // t sqrt(g/H)
};
void PrintTo(const LobovskyRun& r, std::ostream* os) { *os << r.scheme << " to t sqrt(g/H) = " << r.end; }
class LobovskyScheme : public ::testing::TestWithParam<LobovskyRun> {};
}  // namespace

// The conventional scheme over the window the checks need; the cq scheme to t sqrt(g/H) = 8, the
// duration of the experiment's record, to show it runs through the splashing without diverging.
INSTANTIATE_TEST_SUITE_P(Schemes, LobovskyScheme,
                         ::testing::Values(LobovskyRun{"conventional", 5.0}, LobovskyRun{"cq", 8.0}),
                         [](const auto& info) { return std::string(info.param.scheme); });

TEST_P(LobovskyScheme, SensorOneAndVolume) {
  // Lobovsky et al. (2014), H = 300 mm, H/dx = 30, the shipped case file: sensor 1 (right wall,
  // y = 3 mm) is hit at t sqrt(g/H) = 2.43-2.46 in the experiment; accepted window 2.3-2.6. The
  // mean pressure over t sqrt(g/H) in [3, 5], after the stochastic first peak, is the robust level:
  // 0.724 rho g H in the experiment, within 15 %. Volume within 1 %. The noise of sensor 1 over
  // that window, rms(p - p_bar) with p_bar its centred moving average over 0.1 in t sqrt(g/H)
  // (the clean-pressure issue's hf rms), below 0.1 rho g H: twice the target; over the
  // unperturbed run and 7 perturbed ones of the case file the largest is 0.099 / 0.069
  // (conventional / cq; medians 0.038 / 0.036), the unperturbed runs 0.035 / 0.050; with p = 0 on
  // the surface particles and no bound on the quadrant test (the file before session 45) 0.049 /
  // 0.074, against 0.24-0.27 (medians of 5 seeds) before the clean-pressure changes.
  const double H = 0.3, g = 9.81;
  isph::CaseConfig c = isph::load_case(ISPH_CASES_DIR "/dam_break_lobovsky_h300.toml",
                                       {"resolution.dx=0.01", std::string("solver.scheme=\"") + GetParam().scheme + "\""});
  const double t_end = GetParam().end * std::sqrt(H / g);
  isph::Simulation sim(c);
  std::vector<double> level;  // p / (rho g H) at sensor 1, every step of t sqrt(g/H) in [3, 5]
  const double v0 = isph::compute_diagnostics(sim, {}).volume;
  double impact = -1.0, volume_error = 0.0;
  const isph::ProbeConfig& sensor1 = c.probes.at(0);
  ASSERT_EQ(sensor1.name, "sensor1");
  while (sim.time() < t_end) {
    const isph::StepReport r = sim.step();
    ASSERT_FALSE(sim.check_state().has_value()) << *sim.check_state();
    ASSERT_EQ(r.wall_crossings, 0u);
    const isph::NeighbourSearch& search = sim.search_at_current_positions();
    const double p = isph::sample_pressure(sim.particles(), search, sim.kernel(), sensor1.x, sensor1.y);
    const double T = sim.time() * std::sqrt(g / H);
    if (impact < 0.0 && p > 0.2 * c.density * g * H) impact = T;
    if (T >= 3.0 && T <= 5.0) level.push_back(p / (c.density * g * H));
    volume_error = std::max(volume_error, std::abs(isph::compute_diagnostics(sim, r).volume / v0 - 1.0));
  }
  ASSERT_GT(level.size(), 100u);
  double mean = 0.0;
  for (double v : level) mean += v;
  mean /= double(level.size());
  const auto half = static_cast<std::size_t>(std::llround(0.05 / (sim.dt() * std::sqrt(g / H))));
  const double hf_rms = isph::test::moving_average_split(level, 0, half).first;
  std::printf("Lobovsky H/dx = 30, %s scheme to t sqrt(g/H) = %.0f: sensor 1 hit at %.3f, mean p/(rho g H) over [3, 5] %.3f, "
              "hf rms %.3f, volume error %.3f %%\n", GetParam().scheme, GetParam().end, impact, mean, hf_rms, 100 * volume_error);
  EXPECT_GE(impact, 2.3);
  EXPECT_LE(impact, 2.6);
  EXPECT_NEAR(mean, 0.724, 0.15 * 0.724);
  EXPECT_LT(hf_rms, 0.1);
  EXPECT_LT(volume_error, 0.01);
}
