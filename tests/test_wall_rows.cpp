// The wall rows' normal-velocity term (PpeInputs::u_star ... wall_normal_y; the case key
// solver.wall_normal_velocity): the projection u = u* - dt grad p / rho brings the fluid's
// velocity normal to a wall to the wall's when the pressure steps across the wall by
// -rho0 d_n (u*_f - u*_w).n / dt. On the Sec. 3.2 tank's water at rest on the lattice, with the
// fluid's u* a uniform U = 0.1 m/s towards the right wall:
//  - the right wall's rows (the fluid approaching) gain rho0 U d / dt on the right-hand side, d
//    the kernel-weighted mean distance d_n to their fluid neighbours: between dx and the kernel's
//    reach 2h; the left wall's rows (the fluid leaving) lose as much; the floor's rows (the flow
//    along it) are unchanged, as is every matrix entry and every fluid row;
//  - with u* the same on the fluid and the walls (water at rest: u* = g dt on both) the system is
//    the one without the term, entry for entry.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "flat_tank.hpp"
#include "pressure/ppe_assembly.hpp"

using namespace isph;

namespace {

struct Velocities {
  std::vector<double> u, v, nx, ny;
};

Velocities velocities(const test::FlatTank& t, double fluid_u, double fluid_v, double wall_u, double wall_v) {
  Velocities s;
  const std::size_t n = t.P.size(), nf = t.P.n_fluid;
  s.u.assign(n, wall_u);
  s.v.assign(n, wall_v);
  for (std::size_t i = 0; i < nf; ++i) { s.u[i] = fluid_u; s.v[i] = fluid_v; }
  t.scene.wall_normals(s.nx, s.ny);
  return s;
}

PpeSystem assemble(const test::FlatTank& t, const Velocities* s, double share = 1.0) {
  PpeInputs in = test::inputs(t);
  in.normal_velocity_share = share;
  if (s) {
    in.u_star = s->u.data();
    in.v_star = s->v.data();
    in.wall_normal_x = s->nx.data();
    in.wall_normal_y = s->ny.data();
  }
  PpeSystem system;
  system.assemble(in);
  return system;
}

void expect_same_matrix(const PpeSystem& a, const PpeSystem& b) {
  ASSERT_EQ(a.unknowns(), b.unknowns());
  ASSERT_EQ(a.matrix().col, b.matrix().col);
  ASSERT_EQ(a.matrix().val, b.matrix().val);
}

}  // namespace

TEST(WallRows, TheNormalVelocityTermRaisesTheWallPressureAheadOfApproachingFluid) {
  test::FlatTank t;
  test::build(t);
  const double U = 0.1, dt = test::inputs(t).dt, rho0 = t.P.density, dx = t.P.dx, reach = t.kernel.support();
  const Velocities towards_right = velocities(t, U, 0.0, 0.0, 0.0);
  const PpeSystem plain = assemble(t, nullptr), with = assemble(t, &towards_right);
  expect_same_matrix(plain, with);
  const std::size_t nf = t.P.n_fluid;
  std::size_t right = 0, left = 0, floor = 0;
  for (std::size_t i = 0; i < t.P.size(); ++i) {
    const std::uint32_t r = plain.row_of(i);
    if (r == PpeSystem::no_row) continue;
    const double delta = with.rhs()[r] - plain.rhs()[r];
    if (i < nf) {
      EXPECT_EQ(delta, 0.0) << "fluid particle " << i;
      continue;
    }
    const double nx = towards_right.nx[i - nf], ny = towards_right.ny[i - nf];
    // The mean distance d of the stopping pressure rho0 U d / dt, in the row's own scale.
    const double scale = plain.matrix().val[plain.matrix().diag[r]];
    const double d = delta / (scale * rho0 * U / dt);
    if (nx == -1.0 && ny == 0.0) {  // the right wall: the fluid comes towards it
      EXPECT_GE(d, dx * (1.0 - 1e-9)) << "wall particle " << i;
      EXPECT_LE(d, reach) << "wall particle " << i;
      ++right;
    } else if (nx == 1.0 && ny == 0.0) {  // the left wall: the fluid leaves it
      EXPECT_LE(d, -dx * (1.0 - 1e-9)) << "wall particle " << i;
      EXPECT_GE(d, -reach) << "wall particle " << i;
      ++left;
    } else if (nx == 0.0 && ny == 1.0) {  // the floor: the flow runs along it
      EXPECT_EQ(delta, 0.0) << "wall particle " << i;
      ++floor;
    }
  }
  std::printf("wall rows: %zu right, %zu left, %zu floor\n", right, left, floor);
  EXPECT_GT(right, 20u);
  EXPECT_GT(left, 20u);
  EXPECT_GT(floor, 50u);
}

TEST(WallRows, WithTheFluidAndTheWallsAtTheSameVelocityTheTermAddsNothing) {
  test::FlatTank t;
  test::build(t);
  const double g_dt = -9.81 * test::inputs(t).dt;
  const Velocities at_rest = velocities(t, 0.0, g_dt, 0.0, g_dt);
  const PpeSystem plain = assemble(t, nullptr), with = assemble(t, &at_rest);
  expect_same_matrix(plain, with);
  EXPECT_EQ(plain.rhs(), with.rhs());
}

// The share (solver.wall_normal_velocity) scales the term and nothing else: with half of it every
// wall row's right-hand side moves by half as much, to round-off, and the matrix is the same.
TEST(WallRows, TheShareScalesTheTermAndNothingElse) {
  test::FlatTank t;
  test::build(t);
  const Velocities towards_right = velocities(t, 0.1, 0.0, 0.0, 0.0);
  const PpeSystem plain = assemble(t, nullptr), full = assemble(t, &towards_right), half = assemble(t, &towards_right, 0.5);
  expect_same_matrix(plain, half);
  std::size_t changed = 0;
  for (std::size_t r = 0; r < plain.rhs().size(); ++r) {
    const double d_full = full.rhs()[r] - plain.rhs()[r], d_half = half.rhs()[r] - plain.rhs()[r];
    EXPECT_NEAR(d_half, 0.5 * d_full, 1e-12 * (std::abs(plain.rhs()[r]) + std::abs(d_full))) << "row " << r;
    if (d_full != 0.0) ++changed;
  }
  EXPECT_GT(changed, 40u);
}
