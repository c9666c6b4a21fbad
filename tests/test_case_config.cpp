// Case files: values are read, and each kind of bad input is reported naming the key and line.
#include <gtest/gtest.h>

#include <string>

#include "cases/case_config.hpp"

namespace {

const std::string kCase = R"([case]
kind = "dam_break"
[geometry]
tank_length = 1.0
tank_height = 0.5
column_width = 0.3
column_height = 0.2
[resolution]
dx = 0.01
[time]
end = 0.5
[[probes]]
name = "p1"
kind = "pressure"
x = 1.0
y = 0.01
)";

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    isph::parse_case(text, "case.toml", overrides);
  } catch (const isph::CaseError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CaseConfig, ReadsValuesAndDefaults) {
  const isph::CaseConfig c = isph::parse_case(kCase, "case.toml");
  EXPECT_EQ(c.kind, isph::CaseKind::dam_break);
  EXPECT_DOUBLE_EQ(c.dx, 0.01);
  EXPECT_DOUBLE_EQ(c.time_step(), 0.001);  // dt = 0.1 dx
  EXPECT_DOUBLE_EQ(c.alpha, 0.01);
  EXPECT_EQ(c.wall_layers(), 3);  // 2h = 2.6 dx
  ASSERT_EQ(c.probes.size(), 1u);
  EXPECT_EQ(c.probes[0].name, "p1");
}

TEST(CaseConfig, OverridesApply) {
  const isph::CaseConfig c = isph::parse_case(kCase, "case.toml", {"resolution.dx=0.02", "solver.linear_solver=bicgstab_jacobi"});
  EXPECT_DOUBLE_EQ(c.dx, 0.02);
  EXPECT_EQ(c.linear_solver, "bicgstab_jacobi");
}

TEST(CaseConfig, MisspeltKeyIsNamedWithItsLineAndASuggestion) {
  std::string text = kCase;
  text.replace(text.find("tank_height"), 11, "tank_hieght");
  const std::string e = error_of(text);
  EXPECT_NE(e.find("geometry.tank_hieght"), std::string::npos) << e;
  EXPECT_NE(e.find("case.toml:5"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'tank_height'"), std::string::npos) << e;
}

TEST(CaseConfig, BadValuesAreNamed) {
  EXPECT_NE(error_of(kCase, {"resolution.dx=-0.01"}).find("resolution.dx"), std::string::npos);
  EXPECT_NE(error_of(kCase, {"resolution.dx=\"fine\""}).find("must be a number"), std::string::npos);
  EXPECT_NE(error_of(kCase, {"geometry.column_width=2.0"}).find("does not fit"), std::string::npos);
  EXPECT_NE(error_of(kCase, {"resolution.dx=0.00001"}).find("max_particles"), std::string::npos);
  EXPECT_NE(error_of(kCase, {"solver.sheme=\"cq\""}).find("unknown key"), std::string::npos);
  EXPECT_NE(error_of("[case\nkind = 1").find("malformed TOML"), std::string::npos);
  EXPECT_NE(error_of(kCase, {"fluid.turbulence=\"les\""}).find("fluid.turbulence"), std::string::npos);
}

// solver.density_relaxation_time tau gives the density-error share as alpha = dt / tau, so that
// the share corrected per second, alpha / dt, is the same at every dx; a --set of solver.alpha
// replaces the file's tau (and the other way round); both in the file is refused.
TEST(CaseConfig, DensityRelaxationTimeKeepsTheShareASecond) {
  const isph::CaseConfig fine = isph::parse_case(kCase, "case.toml", {"solver.density_relaxation_time=0.02"});
  const isph::CaseConfig coarse = isph::parse_case(kCase, "case.toml", {"solver.density_relaxation_time=0.02", "resolution.dx=0.02"});
  EXPECT_DOUBLE_EQ(fine.density_error_share(), 0.05);    // dt = 0.001 s
  EXPECT_DOUBLE_EQ(coarse.density_error_share(), 0.1);   // dt = 0.002 s
  EXPECT_DOUBLE_EQ(fine.density_error_share() / fine.time_step(), coarse.density_error_share() / coarse.time_step());
  EXPECT_DOUBLE_EQ(isph::parse_case(kCase, "case.toml", {"solver.alpha=0.03"}).density_error_share(), 0.03);
  EXPECT_DOUBLE_EQ(isph::parse_case(kCase, "case.toml", {"solver.density_relaxation_time=0.0001"}).density_error_share(), 1.0);

  std::string with_time = kCase + "[solver]\ndensity_relaxation_time = 0.02\n";
  EXPECT_DOUBLE_EQ(isph::parse_case(with_time, "case.toml", {"solver.alpha=0.01"}).density_error_share(), 0.01);
  std::string with_alpha = kCase + "[solver]\nalpha = 0.3\n";
  EXPECT_DOUBLE_EQ(isph::parse_case(with_alpha, "case.toml", {"solver.density_relaxation_time=0.02"}).density_error_share(), 0.05);
  const std::string both = error_of(kCase + "[solver]\nalpha = 0.1\ndensity_relaxation_time = 0.02\n");
  EXPECT_NE(both.find("not both"), std::string::npos) << both;
  const std::string negative = error_of(kCase, {"solver.density_relaxation_time=-1"});
  EXPECT_NE(negative.find("solver.density_relaxation_time"), std::string::npos) << negative;
}
