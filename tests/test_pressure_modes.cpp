// The GNN pressure modes on still water, with networks whose answer is known without training:
// a zero network with the increment target predicts the previous pressure (persistence), one with
// the pressure target and zero output predicts p = p_s; both are (near) hydrostatic, so the water
// must stay at rest with the network in place of the PPE. A network that is off by 10^5 Pa must be
// caught by the guard on every step, and the PPE it falls back to keeps the water at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "io/model_file.hpp"
#include "physics_helpers.hpp"
#include "sim/simulation.hpp"

namespace {

std::string write_model(const std::string& name, bool increment, float output_mean) {
  isph::GnnArchitecture arch;
  arch.predict_increment = increment;
  isph::ModelRecord record;
  record.model = isph::make_gnn_model_shapes(arch);
  record.model.normalisation.input_std.fill(1.0f);
  record.model.normalisation.output_std = 1.0f;
  record.model.normalisation.output_mean = output_mean;
  record.dx = 0.01;
  const std::string path = (std::filesystem::temp_directory_path() / ("isph_test_" + name + ".h5")).string();
  isph::write_model_file(path, record);
  return path;
}

struct Outcome {
  double max_speed = 0.0;
  std::int64_t steps = 0, gnn_steps = 0, fallbacks = 0;
};

Outcome run_still_water(const std::string& mode, const std::string& model, double seconds) {
  const double d = 0.2, dx = 0.01, width = 0.4;
  isph::CaseConfig c = isph::test::dam_break_config(width, 0.3, width, d, dx, seconds);
  c.pressure = mode;
  c.model = model;
  c.gnn_start = 0.0;
  isph::Simulation sim(c);
  Outcome o;
  o.steps = std::lround(seconds / sim.dt());
  for (std::int64_t k = 0; k < o.steps; ++k) {
    const isph::StepReport r = sim.step();
    if (sim.check_state()) {
      o.max_speed = INFINITY;
      break;
    }
    o.max_speed = std::max(o.max_speed, r.max_speed);
    o.gnn_steps += r.pressure_source == isph::PressureSource::gnn;
    o.fallbacks += r.pressure_source == isph::PressureSource::guard_fallback;
  }
  return o;
}

// At rest: below 1 % of the long-wave speed sqrt(g d), the bound of the PPE's still-water test.
const double kAtRest = 0.01 * std::sqrt(9.81 * 0.2);

}  // namespace

TEST(PressureModes, PersistenceNetworkKeepsStillWaterAtRest) {
  const Outcome o = run_still_water("gnn", write_model("persistence", true, 0.0f), 0.5);
  EXPECT_EQ(o.gnn_steps, o.steps);
  EXPECT_LT(o.max_speed, kAtRest);
}

TEST(PressureModes, HydrostaticNetworkKeepsStillWaterAtRest) {
  const Outcome o = run_still_water("hybrid", write_model("hydrostatic", false, 0.0f), 0.5);
  EXPECT_EQ(o.gnn_steps + o.fallbacks, o.steps);
  EXPECT_GT(o.gnn_steps, 0);
  EXPECT_LT(o.max_speed, kAtRest);
}

TEST(PressureModes, GuardCatchesAWrongNetworkEveryStep) {
  // p - p_s = 1e5 Pa everywhere: 50 times the hydrostatic pressure at the bottom.
  const Outcome o = run_still_water("hybrid", write_model("offset", false, 1.0e5f), 0.5);
  EXPECT_EQ(o.gnn_steps, 0);
  EXPECT_EQ(o.fallbacks, o.steps);
  EXPECT_LT(o.max_speed, kAtRest);
}

TEST(PressureModes, UnguardedWrongNetworkIsNotHydrostatic) {
  // The same network without the guard: the test above can fail.
  const Outcome o = run_still_water("gnn", write_model("offset_unguarded", false, 1.0e5f), 0.05);
  EXPECT_GT(o.max_speed, kAtRest);
}
