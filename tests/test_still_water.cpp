// Still water: a column filling the tank, depth d = 0.2 m, d/dx = 20, must stay at rest for 1 s
// with the hydrostatic pressure.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "physics_helpers.hpp"
#include "sim/observers.hpp"
#include "sim/simulation.hpp"

namespace {

struct StillWater {
  double d = 0.2, dx = 0.01, width = 0.4;
  isph::CaseConfig config = isph::test::dam_break_config(width, 0.3, width, d, dx, 1.0);
};

class StillWaterScheme : public ::testing::TestWithParam<const char*> {};

// Runs 1 s, each step converged, valid and without wall crossings; the last step's largest speed.
double run_one_second(isph::Simulation& sim) {
  const int steps = static_cast<int>(std::lround(1.0 / sim.dt()));
  double max_speed = 0.0;
  for (int k = 0; k < steps; ++k) {
    const isph::StepReport r = sim.step();
    EXPECT_FALSE(sim.check_state().has_value()) << *sim.check_state();
    EXPECT_TRUE(r.ppe_converged) << "step " << k;
    EXPECT_EQ(r.wall_crossings, 0u);
    if (sim.check_state().has_value() || !r.ppe_converged) break;
    max_speed = r.max_speed;
  }
  return max_speed;
}

}  // namespace

// Both schemes: the conventional operators and the cq (Taylor-fit) ones.
INSTANTIATE_TEST_SUITE_P(Schemes, StillWaterScheme, ::testing::Values("conventional", "cq"),
                         [](const auto& info) { return std::string(info.param); });

TEST_P(StillWaterScheme, StaysAtRestWithHydrostaticPressure) {
  StillWater s;
  s.config.scheme = GetParam();
  isph::Simulation sim(s.config);
  const std::size_t n_fluid = sim.particles().n_fluid;
  const double max_speed = run_one_second(sim);
  ASSERT_FALSE(HasFailure());
  // At rest: below 1 % of the long-wave speed sqrt(g d).
  EXPECT_LT(max_speed, 0.01 * std::sqrt(9.81 * s.d));
  // No particle lost: all still inside the tank, below the initial surface plus a spacing.
  const isph::Particles& P = sim.particles();
  ASSERT_EQ(P.n_fluid, n_fluid);
  for (std::size_t i = 0; i < P.n_fluid; ++i) {
    EXPECT_GT(P.x[i], 0.0);
    EXPECT_LT(P.x[i], s.width);
    EXPECT_GT(P.y[i], 0.0);
    EXPECT_LT(P.y[i], s.d + s.dx);
  }
  // Pressure at mid-depth and near the bottom. The scheme imposes p = 0 on the free-surface
  // particles, whose centres lie dx/2 below the surface y = d: the discrete hydrostatic pressure is
  // rho g (d - dx/2 - y). Against it the tolerance is 3 % (2 % at mid-depth, as the issue of the
  // cq scheme asks); against rho g (d - y) the error is the offset rho g dx / 2 on top of that (5 %
  // at mid-depth for d/dx = 20, see the README).
  const isph::NeighbourSearch& search = sim.search_at_current_positions();
  const double rho_g = 1000.0 * 9.81;
  for (double y : {0.5 * s.d, 0.5 * s.dx}) {
    const double p = isph::sample_pressure(P, search, sim.kernel(), 0.5 * s.width, y);
    const double exact = rho_g * (s.d - y);
    const double discrete = rho_g * (s.d - 0.5 * s.dx - y);
    EXPECT_NEAR(p, discrete, (y == 0.5 * s.d ? 0.02 : 0.03) * discrete) << "y = " << y;
    EXPECT_NEAR(p, exact, 0.03 * exact + 0.5 * rho_g * s.dx) << "y = " << y;
  }
}

TEST_P(StillWaterScheme, WithTheSurfaceLayerPressureIsHydrostaticToTheRealSurface) {
  // surface_pressure = "layer" gives the free-surface particles the pressure of the dx/2 layer
  // above their centres, so the Dirichlet condition p = 0 lies on the surface y = d itself: the
  // pressure is rho g (d - y) up to the operators' error, which the test above bounds by 2 % at
  // mid-depth against its own reference; without the layer the offset alone is 5 % there.
  StillWater s;
  s.config.scheme = GetParam();
  s.config.surface_pressure = "layer";
  isph::Simulation sim(s.config);
  const double max_speed = run_one_second(sim);
  ASSERT_FALSE(HasFailure());
  EXPECT_LT(max_speed, 0.01 * std::sqrt(9.81 * s.d));
  const isph::Particles& P = sim.particles();
  const isph::NeighbourSearch& search = sim.search_at_current_positions();
  const double rho_g = 1000.0 * 9.81;
  for (double y : {0.5 * s.d, 0.5 * s.dx}) {
    const double p = isph::sample_pressure(P, search, sim.kernel(), 0.5 * s.width, y);
    const double exact = rho_g * (s.d - y);
    std::printf("%s y = %.3f: p = %.2f Pa, rho g (d - y) = %.2f Pa (%+.2f %%)\n", GetParam(), y, p, exact,
                100.0 * (p / exact - 1.0));
    EXPECT_NEAR(p, exact, (y == 0.5 * s.d ? 0.02 : 0.03) * exact) << "y = " << y;
  }
}

TEST(PressureStepRecord, HoldsTheSolveInputsAndResult) {
  // In still water the recorded solve is hydrostatic: u* = g dt on fluid particles, the new
  // pressure near p_s, gamma zero on free-surface particles, every particle once. The record is
  // taken at t = 0.5 s: the initial lattice is not quite the scheme's rest state, and the top rows
  // settle first (they rise by 0.026 dx over about 0.3 s, at up to 2 mm/s, with the density error
  // measured against the rest density ratio under the surface).
  StillWater s;
  isph::Simulation sim(s.config);
  for (int k = 0; k < 500; ++k) sim.step();
  isph::PressureStepRecord r;
  sim.record_pressure_steps(&r);
  sim.step();
  sim.record_pressure_steps(nullptr);
  const isph::Particles& P = sim.particles();
  ASSERT_EQ(r.id.size(), P.size());
  EXPECT_NEAR(r.time, sim.time(), 1e-12);
  const double g = 9.81, dt = sim.dt(), rho_g = 1000.0 * g;
  std::vector<char> seen(P.size(), 0);
  for (std::size_t i = 0; i < r.id.size(); ++i) {
    ASSERT_LT(static_cast<std::size_t>(r.id[i]), P.size());
    EXPECT_FALSE(seen[r.id[i]]);
    seen[r.id[i]] = 1;
    if (r.kind[i] != 0) continue;
    EXPECT_NEAR(r.v_star[i], -g * dt, 0.05 * g * dt) << i;
    EXPECT_EQ(r.p[i], P.p[i]);  // the solve's result is the pressure the step used
    if (r.free_surface[i]) EXPECT_EQ(r.gamma[i], 0.0);
    // Against p_s = rho g (d - y): within the free-surface offset rho g dx/2 plus 3 %.
    EXPECT_NEAR(r.p[i], r.p_s[i], 0.5 * rho_g * s.dx + 0.03 * r.p_s[i] + 1.0) << i;
    EXPECT_NEAR(r.p_previous[i], r.p[i], 0.02 * rho_g * s.d) << i;  // at rest: a step changes little
  }
}

TEST(StillWaterAmg, SolvesToToleranceAndMatchesIlu0) {
  // The AMG-preconditioned solve meets the tolerance at every step and gives the ILU(0) run's
  // pressure. Both stop at a relative residual of 1e-6, so their solutions differ by at most about
  // kappa * 1e-6 of the pressure scale, kappa the condition number of the PPE matrix: about
  // (2 n / pi)^2 for a Laplacian n = d/dx = 20 rows deep, so about 2e-4 of rho g d. The bound is
  // 1e-3 rho g d on every particle after 0.2 s (200 steps), which also covers the trajectories
  // drifting apart by as much over the steps.
  StillWater s;
  s.config.end = 0.2;
  isph::CaseConfig amg_config = s.config;
  amg_config.linear_solver = "amg";
  isph::Simulation ilu(s.config), amg(amg_config);
  const int steps = static_cast<int>(std::lround(0.2 / ilu.dt()));
  int amg_iterations = 0;
  for (int k = 0; k < steps; ++k) {
    ASSERT_TRUE(ilu.step().ppe_converged) << "step " << k;
    const isph::StepReport r = amg.step();
    ASSERT_TRUE(r.ppe_converged) << "step " << k;
    EXPECT_LE(r.ppe_residual, s.config.tolerance);
    amg_iterations += r.ppe_iterations;
  }
  const double rho_g_d = 1000.0 * 9.81 * s.d;
  const isph::Particles& a = amg.particles();
  const isph::Particles& b = ilu.particles();
  ASSERT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a.p[i] - b.p[i]));
  std::printf("AMG against ILU(0), still water after 0.2 s: largest pressure difference %.3g of rho g d; "
              "%.2f AMG iterations a step\n", worst / rho_g_d, double(amg_iterations) / steps);
  EXPECT_LT(worst, 1e-3 * rho_g_d);
  // Multigrid: a few iterations a step where ILU(0) needs tens.
  EXPECT_LE(double(amg_iterations) / steps, 6.0);
}
