// Still water: a column filling the tank, depth d = 0.2 m, d/dx = 20, must stay at rest for 1 s
// with the hydrostatic pressure.
#include <gtest/gtest.h>

#include <cmath>

#include "physics_helpers.hpp"
#include "sim/observers.hpp"
#include "sim/simulation.hpp"

namespace {

struct StillWater {
  double d = 0.2, dx = 0.01, width = 0.4;
  isph::CaseConfig config = isph::test::dam_break_config(width, 0.3, width, d, dx, 1.0);
};

}  // namespace

TEST(StillWater, StaysAtRestWithHydrostaticPressure) {
  StillWater s;
  isph::Simulation sim(s.config);
  const std::size_t n_fluid = sim.particles().n_fluid;
  const int steps = static_cast<int>(std::lround(1.0 / sim.dt()));
  double max_speed = 0.0;
  for (int k = 0; k < steps; ++k) {
    const isph::StepReport r = sim.step();
    ASSERT_FALSE(sim.check_state().has_value()) << *sim.check_state();
    ASSERT_TRUE(r.ppe_converged) << "step " << k;
    ASSERT_EQ(r.wall_crossings, 0u);
    max_speed = r.max_speed;
  }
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
  // rho g (d - dx/2 - y). Against it the tolerance is 3 %; against rho g (d - y) the error is the
  // offset rho g dx / 2 on top of that (5 % at mid-depth for d/dx = 20, see the README).
  const isph::NeighbourSearch& search = sim.search_at_current_positions();
  const double rho_g = 1000.0 * 9.81;
  for (double y : {0.5 * s.d, 0.5 * s.dx}) {
    const double p = isph::sample_pressure(P, search, sim.kernel(), 0.5 * s.width, y);
    const double exact = rho_g * (s.d - y);
    const double discrete = rho_g * (s.d - 0.5 * s.dx - y);
    EXPECT_NEAR(p, discrete, 0.03 * discrete) << "y = " << y;
    EXPECT_NEAR(p, exact, 0.03 * exact + 0.5 * rho_g * s.dx) << "y = " << y;
  }
}
