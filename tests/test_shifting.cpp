// The pressure term of the particle shifting (ShiftingParameters::pressure_coefficient B:
// D gains B max(p, 0) dt^2 / rho), on the Sec. 3.2 tank's water at rest on the lattice at
// L/dx = 50, one particle pair in the middle of the tank pushed 0.3 dx closer, no velocity (so
// that Skillen's A h |u| dt is zero and only the pressure term can shift):
//  - without it nothing moves; with it the crowded pair moves apart, along the line joining it;
//  - the shift is linear in the pressure (twice the pressure, twice the shift) and zero where the
//    pressure is not positive;
//  - particles whose kernel support holds no disturbed particle and no wall or surface stay where
//    they are: on the lattice the repulsion cancels.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "cases/case_config.hpp"
#include "cases/scene_builder.hpp"
#include "core/kernel.hpp"
#include "core/neighbour_search.hpp"
#include "core/workspace.hpp"
#include "physics/pair_geometry.hpp"
#include "physics/shifting.hpp"
#include "physics_helpers.hpp"

using namespace isph;

namespace {

constexpr double kDx = 0.02, kDt = 0.1 * kDx;

struct CrowdedTank {
  Scene scene;
  Particles P;
  std::size_t left = 0, right = 0;  // the crowded pair, left of right on one row
};

CrowdedTank crowded_tank() {
  const CaseConfig c = parse_case(isph::test::sloshing_s32_tank_toml() + "[time]\nend = 1.0\n", "tank.toml", {});
  CrowdedTank t;
  t.scene = build_scene(c, 0.0, t.P);
  // The fluid particle nearest the middle of the water, and its right-hand neighbour on its row.
  double xmid = 0.0, ymid = 0.0, ymax = 0.0;
  for (std::size_t i = 0; i < t.P.n_fluid; ++i) { xmid = std::max(xmid, t.P.x[i]); ymax = std::max(ymax, t.P.y[i]); }
  xmid *= 0.5;
  ymid = 0.5 * ymax;
  double best = 1e30;
  for (std::size_t i = 0; i < t.P.n_fluid; ++i) {
    const double d = std::hypot(t.P.x[i] - xmid, t.P.y[i] - ymid);
    if (d < best) { best = d; t.left = i; }
  }
  for (std::size_t i = 0; i < t.P.n_fluid; ++i)
    if (std::abs(t.P.y[i] - t.P.y[t.left]) < 1e-9 && std::abs(t.P.x[i] - t.P.x[t.left] - kDx) < 1e-9) t.right = i;
  EXPECT_NE(t.right, t.left);
  t.P.x[t.right] -= 0.3 * kDx;
  for (std::size_t i = 0; i < t.P.size(); ++i) t.P.u[i] = t.P.v[i] = 0.0;
  return t;
}

// The shifts of every fluid particle of t with the given B and every pressure equal to p.
std::vector<std::array<double, 2>> shifts(const CrowdedTank& t, double B, double p) {
  Particles P = t.P;
  for (std::size_t i = 0; i < P.size(); ++i) P.p[i] = p;
  const CubicSpline2D kernel(1.3 * kDx);
  const double radius = kernel.support() + 0.5 * kDx;
  NeighbourSearch search(t.scene.grid(), radius);
  search.build(P, radius);
  PairGeometry pairs;
  pairs.compute(P, search, kernel);
  ShiftingParameters params;
  params.pressure_coefficient = B;
  Workspace workspace;
  const std::vector<double> x0 = P.x, y0 = P.y;
  ParticleShifting(params, kernel, kDx).apply(P, pairs, kDt, workspace);
  std::vector<std::array<double, 2>> s(P.n_fluid);
  for (std::size_t i = 0; i < P.n_fluid; ++i) s[i] = {P.x[i] - x0[i], P.y[i] - y0[i]};
  return s;
}

}  // namespace

TEST(Shifting, ThePressureTermPushesACrowdedPairApartInProportionToThePressure) {
  const CrowdedTank t = crowded_tank();
  const double p = 2000.0;  // Pa, about rho g d / 2 at mid-depth
  const auto none = shifts(t, 0.0, p), once = shifts(t, 2.0, p), twice = shifts(t, 2.0, 2.0 * p);
  const auto negative = shifts(t, 2.0, -p);
  for (std::size_t i = 0; i < none.size(); ++i) {
    ASSERT_EQ(none[i][0], 0.0);
    ASSERT_EQ(none[i][1], 0.0);
    ASSERT_EQ(negative[i][0], 0.0);
    ASSERT_EQ(negative[i][1], 0.0);
  }
  const auto& l = once[t.left];
  const auto& r = once[t.right];
  std::printf("crowded pair at 0.7 dx, p = %.0f Pa, B = 2: shifts %.3e and %.3e dx\n", p, l[0] / kDx, r[0] / kDx);
  EXPECT_LT(l[0], 0.0);  // the left one moves left
  EXPECT_GT(r[0], 0.0);  // the right one moves right
  EXPECT_LT(std::abs(l[1]), 1e-9 * std::abs(l[0]));  // along the row (the lattice is symmetric about it)
  EXPECT_LT(std::abs(r[1]), 1e-9 * std::abs(r[0]));
  EXPECT_GT(std::abs(l[0]), 1e-4 * kDx);  // a shift that counts, and below the 0.2 dx cap
  EXPECT_LT(std::abs(l[0]), 0.2 * kDx);
  EXPECT_NEAR(twice[t.left][0], 2.0 * l[0], 1e-12 * std::abs(l[0]));
  EXPECT_NEAR(twice[t.right][0], 2.0 * r[0], 1e-12 * std::abs(r[0]));
  // Far from the pair, the walls and the surface, the lattice does not move.
  const double far = 2.0 * 1.3 * kDx + 0.31 * kDx;
  double ymax = 0.0, xmax = 0.0;
  for (std::size_t i = 0; i < t.P.n_fluid; ++i) { ymax = std::max(ymax, t.P.y[i]); xmax = std::max(xmax, t.P.x[i]); }
  std::size_t checked = 0;
  for (std::size_t i = 0; i < t.P.n_fluid; ++i) {
    const double x = t.P.x[i], y = t.P.y[i];
    if (std::hypot(x - t.P.x[t.left], y - t.P.y[t.left]) < far + kDx) continue;
    if (x < far || y < far || xmax - x < far || ymax - y < far) continue;
    EXPECT_LT(std::hypot(once[i][0], once[i][1]), 1e-9 * kDx) << "particle " << i;
    ++checked;
  }
  EXPECT_GT(checked, 100u);
}
