// The wall pressure at the mirror image (solver.wall_pressure = "mirror"; physics/wall_mirror.hpp)
// on the Sec. 3.2 tank's water at rest on the lattice at L/dx = 50:
//  - the stencils' weights reproduce a linear field at the image, to round-off (their purpose:
//    the fluid's pressure there, whatever its gradient), and each image within the fluid, at
//    least 2 dx below the surface, has one; the images above the surface have none (they keep
//    Eq. 20);
//  - the wall rows then give each wall particle, the outer layers among them, the pressure that
//    continues the fluid's across the face along the normal with the Neumann condition
//    dp/dn = rho0 g.n: for water at rest, the hydrostatic pressure at the wall particle; on the
//    floor, for a fluid pressure that also varies along the floor, that variation at the wall
//    particle's own x.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "flat_tank.hpp"
#include "physics/wall_mirror.hpp"
#include "pressure/ppe_assembly.hpp"

using namespace isph;

namespace {

WallMirrorStencils stencils(const test::FlatTank& t) {
  const double radius = t.kernel.support() + 0.5 * t.P.dx;
  NeighbourSearch search(t.scene.grid(), radius);
  search.build(t.P, radius);
  WallMirrorStencils m;
  m.compute(t.P, search, t.kernel, t.scene.wall_mirror_x, t.scene.wall_mirror_y);
  return m;
}

// The highest fluid particle's y: the top row, on the free surface (p = 0 prescribed there).
double top_row(const test::FlatTank& t) {
  double y = -1e300;
  for (std::size_t i = 0; i < t.P.n_fluid; ++i) y = std::max(y, t.P.y[i]);
  return y;
}

// The wall particle's pressure that its row gives with the fluid pressures p (the fluid rows'
// unknowns; the prescribed ones enter the right-hand side).
double wall_pressure(const PpeSystem& s, std::size_t i, const std::vector<double>& p) {
  const std::uint32_t r = s.row_of(i);
  const CsrMatrix& a = s.matrix();
  double v = s.rhs()[r];
  for (std::uint32_t k = a.row_start[r]; k < a.row_start[r + 1]; ++k)
    if (k != a.diag[r]) v -= a.val[k] * p[s.particle_of(a.col[k])];
  return v / a.val[a.diag[r]];
}

}  // namespace

TEST(WallMirror, StencilsReproduceALinearFieldAtTheImage) {
  test::FlatTank t;
  test::build(t);
  const WallMirrorStencils m = stencils(t);
  const std::size_t nf = t.P.n_fluid, nw = t.P.size() - nf;
  const double surface = top_row(t), dx = t.P.dx;
  const auto f = [](double x, double y) { return 3.0 + 2.0 * x - 5.0 * y; };
  std::size_t deep = 0, taken = 0;
  for (std::size_t k = 0; k < nw; ++k) {
    const double mx = t.P.x[nf + k] + t.scene.wall_mirror_x[k], my = t.P.y[nf + k] + t.scene.wall_mirror_y[k];
    if (my < surface - 2.0 * dx) {
      EXPECT_TRUE(m.applies(k)) << "wall particle " << nf + k << " at (" << t.P.x[nf + k] << ", " << t.P.y[nf + k] << ")";
      ++deep;
    }
    if (my > surface + dx) EXPECT_FALSE(m.applies(k)) << "wall particle " << nf + k;
    if (!m.applies(k)) continue;
    ++taken;
    double sum = 0.0, value = 0.0;
    for (std::uint32_t a = m.start[k]; a < m.start[k + 1]; ++a) {
      ASSERT_LT(m.index[a], nf);
      sum += m.weight[a];
      value += m.weight[a] * f(t.P.x[m.index[a]], t.P.y[m.index[a]]);
    }
    EXPECT_NEAR(sum, 1.0, 1e-12) << "wall particle " << nf + k;
    EXPECT_NEAR(value, f(mx, my), 1e-11) << "wall particle " << nf + k;
  }
  // Three layers of floor, 50 particles a layer between the side walls, and of each side wall,
  // more than 20 a layer under the surface (d = 25 dx).
  EXPECT_GE(deep, 3u * 50u + 2u * 3u * 20u);
  EXPECT_GE(taken, deep);
}

TEST(WallMirror, WallRowsContinueTheFluidPressureAlongTheNormal) {
  test::FlatTank t;
  test::build(t);
  const WallMirrorStencils m = stencils(t);
  const std::size_t nf = t.P.n_fluid, n = t.P.size();
  const double rho0 = t.P.density, g = 9.81, surface = top_row(t), L = 1.0;
  PpeInputs in = test::inputs(t);
  in.wall_mirror = &m;
  in.wall_mirror_x = t.scene.wall_mirror_x.data();
  in.wall_mirror_y = t.scene.wall_mirror_y.data();
  PpeSystem mirror;
  mirror.assemble(in);
  PpeSystem neighbours;
  neighbours.assemble(test::inputs(t));
  // Water at rest, p = 0 on the top row: hydrostatic at every mirrored wall particle.
  std::vector<double> p(n, 0.0);
  for (std::size_t i = 0; i < nf; ++i) p[i] = rho0 * g * (surface - t.P.y[i]);
  std::size_t checked = 0;
  for (std::size_t i = nf; i < n; ++i) {
    if (!m.applies(i - nf)) continue;
    EXPECT_NEAR(wall_pressure(mirror, i, p), rho0 * g * (surface - t.P.y[i]), 1e-8 * rho0 * g) << "wall particle " << i;
    ++checked;
  }
  EXPECT_GE(checked, 3u * 50u + 2u * 3u * 20u);
  // A pressure that also varies along the floor, by beta (x - L/2)^2 (its normal derivative at
  // the floor still rho0 g): the floor's wall particles take it at their own x, to the linear
  // interpolation's error for a curvature 2 beta over the stencil's spread, below beta h^2.
  const double beta = 2.0e4, h = t.kernel.h();
  for (std::size_t i = 0; i < nf; ++i) p[i] += beta * (t.P.x[i] - 0.5 * L) * (t.P.x[i] - 0.5 * L);
  std::size_t floor = 0;
  for (std::size_t i = nf; i < n; ++i) {
    const double x = t.P.x[i], y = t.P.y[i];
    if (!(y < 0.0 && x > 4.0 * h && x < L - 4.0 * h) || !m.applies(i - nf)) continue;
    const double expected = rho0 * g * (surface - y) + beta * (x - 0.5 * L) * (x - 0.5 * L);
    EXPECT_NEAR(wall_pressure(mirror, i, p), expected, beta * h * h) << "floor wall particle " << i;
    ++floor;
  }
  EXPECT_GE(floor, 3u * 39u);  // three layers over x in (4h, L - 4h), 0.79 L
}
