// The GNN pressure modes on still water, with networks whose answer is known without training:
// a zero network with the increment target predicts the previous pressure (persistence), one with
// the pressure target and zero output predicts p = p_s; both are (near) hydrostatic, so the water
// must stay at rest with the network in place of the PPE. A network that is off by 10^5 Pa must be
// caught by the guard on every step, and the PPE it falls back to keeps the water at rest; PPE-solver
// iterations after it (correction_iterations) must lower its residual; and the truncated PPE
// without a network (ppe_truncated) must keep the water at rest as the full PPE does.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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
  std::int64_t steps = 0, gnn_steps = 0, fallbacks = 0, truncated_steps = 0;
  double residual_max = 0.0;  // of the pressure the network path gave, after any correction
};

// correction: iterations of the PPE solver after each prediction (0: the network's answer itself);
// sweeps: Jacobi relaxation sweeps before them.
// residuals: the network alone (gnn, nothing after the prediction) assembles the whole PPE, so
// that the residuals are reported (solver.gnn_residuals).
Outcome run_still_water(isph::PressureMode mode, const std::string& model, double seconds, int correction = 0,
                        int sweeps = 0, bool residuals = false) {
  const double d = 0.2, dx = 0.01, width = 0.4;
  isph::CaseConfig c = isph::test::dam_break_config(width, 0.3, width, d, dx, seconds);
  c.pressure = mode;
  c.gnn_residuals = residuals;
  c.model = model;
  c.gnn_start = 0.0;
  c.correction_iterations = correction;
  c.relaxation_sweeps = sweeps;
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
    o.truncated_steps += r.pressure_source == isph::PressureSource::ppe_truncated;
    o.residual_max = std::max(o.residual_max, r.gnn_residual);
  }
  return o;
}

// At rest: below 1 % of the long-wave speed sqrt(g d), the bound of the PPE's still-water test.
const double kAtRest = 0.01 * std::sqrt(9.81 * 0.2);

}  // namespace

TEST(PressureModes, PersistenceNetworkKeepsStillWaterAtRest) {
  const Outcome o = run_still_water(isph::PressureMode::gnn, write_model("persistence", true, 0.0f), 0.5);
  EXPECT_EQ(o.gnn_steps, o.steps);
  EXPECT_LT(o.max_speed, kAtRest);
}

TEST(PressureModes, HydrostaticNetworkKeepsStillWaterAtRest) {
  const Outcome o = run_still_water(isph::PressureMode::hybrid, write_model("hydrostatic", false, 0.0f), 0.5);
  EXPECT_EQ(o.gnn_steps + o.fallbacks, o.steps);
  EXPECT_GT(o.gnn_steps, 0);
  EXPECT_LT(o.max_speed, kAtRest);
}

TEST(PressureModes, GuardCatchesAWrongNetworkEveryStep) {
  // p - p_s = 1e5 Pa everywhere: 50 times the hydrostatic pressure at the bottom.
  const Outcome o = run_still_water(isph::PressureMode::hybrid, write_model("offset", false, 1.0e5f), 0.5);
  EXPECT_EQ(o.gnn_steps, 0);
  EXPECT_EQ(o.fallbacks, o.steps);
  EXPECT_LT(o.max_speed, kAtRest);
}

TEST(PressureModes, UnguardedWrongNetworkIsNotHydrostatic) {
  // The same network without the guard: the test above can fail.
  const Outcome o = run_still_water(isph::PressureMode::gnn, write_model("offset_unguarded", false, 1.0e5f), 0.05);
  EXPECT_GT(o.max_speed, kAtRest);
}

TEST(PressureModes, TruncatedPpeKeepsStillWaterAtRest) {
  // Two iterations a step from the previous (hydrostatic) pressure: the truncated baseline holds
  // still water as the full PPE does, so its pressure path (walls, clamp, free surface) is whole.
  const Outcome o = run_still_water(isph::PressureMode::ppe_truncated, "", 0.5, 2);
  EXPECT_EQ(o.truncated_steps, o.steps);
  EXPECT_LT(o.max_speed, kAtRest);
}

TEST(PressureModes, CorrectionIterationsReduceTheWrongNetworksResidual) {
  // The 1e5 Pa-off network's residual is above that of p = 0, 1 (the guard rejects it on every
  // step above); forty PPE-solver iterations from it must bring it below 1.
  const std::string model = write_model("offset_corrected", false, 1.0e5f);
  const Outcome raw = run_still_water(isph::PressureMode::gnn, model, 0.01, 0, 0, true);
  const Outcome corrected = run_still_water(isph::PressureMode::gnn, model, 0.01, 40);
  EXPECT_GT(raw.residual_max, 1.0);
  EXPECT_LT(corrected.residual_max, 1.0);
}

TEST(PressureModes, RelaxationSweepsSmoothTheResidualOfAPrediction) {
  // p = p_s (the hydrostatic network) differs from the PPE's still-water pressure mostly at the
  // particle scale: p_s steps from column to column with the depth to the nearest surface
  // particle, and the source reacts to the lattice's density errors. A Jacobi sweep multiplies an
  // error mode by 1 - lambda, lambda the mode's eigenvalue of D^-1 A: near 1 for the particle-scale
  // modes, near 0 for smooth ones. The residual weighs the particle-scale part most, so four sweeps
  // must cut the largest residual over the steps by more than half, and keep the water at rest.
  const std::string model = write_model("hydrostatic_relaxed", false, 0.0f);
  const Outcome raw = run_still_water(isph::PressureMode::gnn, model, 0.1, 0, 0, true);
  const Outcome relaxed = run_still_water(isph::PressureMode::gnn, model, 0.1, 0, 4);
  EXPECT_EQ(relaxed.gnn_steps, relaxed.steps);
  EXPECT_LT(relaxed.residual_max, 0.5 * raw.residual_max);
  EXPECT_LT(relaxed.max_speed, kAtRest);
  std::printf("largest residual of p = p_s: %.3g; after four Jacobi sweeps: %.3g\n", raw.residual_max, relaxed.residual_max);
}

TEST(PressureModes, NetworkAloneRunsTheSameOnItsInputsAsOnTheWholeSystem) {
  // The network alone takes gamma, the prescribed particles, the wall rows (Eq. 20) and the
  // floating groups from the PPE, not the system (PpeContents::network_inputs). A dam break with
  // the persistence network, from the start, in both schemes and both layouts of the rows: every
  // particle's position and pressure after 0.15 s must be those of the run that assembles the
  // whole system (solver.gnn_residuals), to the last bit, while its residual columns are nan.
  const std::string model = write_model("persistence_inputs", true, 0.0f);
  for (const char* scheme : {"conventional", "cq"})
    for (const char* solver : {"bicgstab_ilu0", "amg"}) {
      SCOPED_TRACE(std::string(scheme) + ", " + solver);
      std::vector<isph::Particles> end;
      for (bool residuals : {true, false}) {
        isph::CaseConfig c = isph::test::dam_break_config(0.8, 0.4, 0.3, 0.3, 0.02, 0.15);
        c.scheme = scheme;
        c.linear_solver = solver;
        c.pressure = isph::PressureMode::gnn;
        c.model = model;
        c.gnn_start = 0.0;
        c.gnn_residuals = residuals;
        isph::Simulation sim(c);
        const std::int64_t steps = std::lround(c.end / sim.dt());
        for (std::int64_t k = 0; k < steps; ++k) {
          const isph::StepReport r = sim.step();
          ASSERT_EQ(r.pressure_source, isph::PressureSource::gnn);
          ASSERT_EQ(std::isnan(r.gnn_residual), !residuals);
          ASSERT_EQ(std::isnan(r.previous_residual), !residuals);
        }
        ASSERT_FALSE(sim.check_state());
        end.push_back(sim.particles());
      }
      const isph::Particles &a = end[0], &b = end[1];
      ASSERT_EQ(a.size(), b.size());
      std::size_t moved = 0;
      for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a.x[i], b.x[i]) << "particle " << i;
        ASSERT_EQ(a.y[i], b.y[i]) << "particle " << i;
        ASSERT_EQ(a.p[i], b.p[i]) << "particle " << i;
        moved += a.is_fluid(i) && std::abs(a.u[i]) > 0.1;
      }
      EXPECT_GT(moved, 20u);  // the column has collapsed: the comparison is of a flow
    }
}
