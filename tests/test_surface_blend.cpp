// PPE rows blended towards the Dirichlet row p = 0 over a band of density ratios above the
// free-surface threshold (CaseConfig::surface_blend), on the Sec. 3.2 tank's water on the lattice
// at L/dx = 50 under a flat surface:
//  - the Dirichlet share is 1 at the detection threshold, 0 from threshold + band up, 1/2 at the
//    band's middle, and 0 on free-surface particles (their row is the Dirichlet row itself);
//  - a row with share s is the interior row with its off-diagonal entries and right-hand side
//    times (1 - s) and its diagonal kept; share 1 leaves p_i = 0 as the row's only solution;
//  - at share 0 everywhere the system is the unblended one, entry for entry.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cases/case_config.hpp"
#include "cases/scene_builder.hpp"
#include "core/kernel.hpp"
#include "core/neighbour_search.hpp"
#include "physics/conventional_operators.hpp"
#include "physics/free_surface.hpp"
#include "physics/pair_geometry.hpp"
#include "flat_tank.hpp"
#include "physics_helpers.hpp"
#include "pressure/ppe_assembly.hpp"

using namespace isph;

namespace {

// Entry (row of i, column of particle j), 0 if absent.
double entry(const PpeSystem& s, std::size_t i, std::size_t j) {
  const CsrMatrix& a = s.matrix();
  const std::uint32_t r = s.row_of(i), c = s.row_of(j);
  for (std::uint32_t k = a.row_start[r]; k < a.row_start[r + 1]; ++k)
    if (a.col[k] == c) return a.val[k];
  return 0.0;
}

}  // namespace

TEST(SurfaceBlend, ShareRampsFromOneAtTheThresholdToZeroAtTheBandsEnd) {
  Particles P;
  for (int k = 0; k < 6; ++k) P.add(0.1 * k, 0.0, ParticleKind::fluid);
  P.density_ratio = {0.85, 0.9, 0.925, 0.95, 1.0, 0.92};
  P.free_surface = {0, 0, 0, 0, 0, 1};
  std::vector<double> s(P.n_fluid, -1.0);
  surface_dirichlet_share(P, 0.9, 0.05, s.data());
  ASSERT_EQ(s.size(), 6u);
  EXPECT_EQ(s[0], 1.0);
  EXPECT_NEAR(s[1], 1.0, 1e-12);
  EXPECT_NEAR(s[2], 0.5, 1e-12);
  EXPECT_NEAR(s[3], 0.0, 1e-12);
  EXPECT_EQ(s[4], 0.0);
  EXPECT_EQ(s[5], 0.0);  // a free-surface particle: its row is p = 0 already
}

TEST(SurfaceBlend, RowsScaleTheirNeighboursAndSourceByOneMinusTheShare) {
  test::FlatTank t;
  test::build(t);
  PpeSystem plain, zero, blended;
  plain.assemble(test::inputs(t));
  std::vector<double> share(t.P.n_fluid, 0.0);
  PpeInputs in0 = test::inputs(t);
  in0.dirichlet_share = share.data();
  zero.assemble(in0);
  ASSERT_EQ(zero.unknowns(), plain.unknowns());
  for (std::size_t k = 0; k < plain.matrix().nnz(); ++k) EXPECT_EQ(zero.matrix().val[k], plain.matrix().val[k]);
  for (std::size_t r = 0; r < plain.unknowns(); ++r) EXPECT_EQ(zero.rhs()[r], plain.rhs()[r]);

  // Three interior particles in the middle of the tank, at shares 0.25, 0.5 and 1.
  std::vector<std::size_t> picked;
  for (std::size_t i = 0; i < t.P.n_fluid && picked.size() < 3; ++i)
    if (!t.P.free_surface[i] && std::abs(t.P.y[i] - 0.25) < 0.011 && std::abs(t.P.x[i] - 0.3 - 0.2 * picked.size()) < 0.011)
      picked.push_back(i);
  ASSERT_EQ(picked.size(), 3u);
  const double shares[3] = {0.25, 0.5, 1.0};
  for (int k = 0; k < 3; ++k) share[picked[k]] = shares[k];
  PpeInputs in = test::inputs(t);
  in.dirichlet_share = share.data();
  blended.assemble(in);
  ASSERT_EQ(blended.unknowns(), plain.unknowns());
  for (int k = 0; k < 3; ++k) {
    const std::size_t i = picked[k];
    const std::uint32_t r = plain.row_of(i);
    EXPECT_EQ(entry(blended, i, i), entry(plain, i, i));
    EXPECT_GT(entry(plain, i, i), 0.0);
    int off = 0;
    for (std::uint32_t q = plain.matrix().row_start[r]; q < plain.matrix().row_start[r + 1]; ++q) {
      const std::size_t j = plain.particle_of(plain.matrix().col[q]);
      if (j == i) continue;
      EXPECT_NEAR(entry(blended, i, j), (1.0 - shares[k]) * entry(plain, i, j), 1e-12 * std::abs(entry(plain, i, j)));
      ++off;
    }
    EXPECT_GT(off, 8);
    EXPECT_NEAR(blended.rhs()[r], (1.0 - shares[k]) * plain.rhs()[r], 1e-12 * std::abs(plain.rhs()[r]));
    EXPECT_NE(plain.rhs()[r], 0.0);
  }
  // Share 1: the row is diag * p_i = 0.
  const std::uint32_t r = blended.row_of(picked[2]);
  for (std::uint32_t q = blended.matrix().row_start[r]; q < blended.matrix().row_start[r + 1]; ++q)
    if (q != blended.matrix().diag[r]) EXPECT_EQ(blended.matrix().val[q], 0.0);
  EXPECT_EQ(blended.rhs()[r], 0.0);
  // The other rows are untouched (the wall rows' scale, the mean fluid diagonal, included).
  for (std::size_t row = 0; row < plain.unknowns(); ++row) {
    const std::size_t i = plain.particle_of(row);
    if (i < t.P.n_fluid && share[i] > 0.0) continue;
    EXPECT_EQ(blended.rhs()[row], plain.rhs()[row]);
  }
}

// With a surface pressure T (solver.surface_pressure = "layer"), a blended row tends to p = T
// instead of 0: the right-hand side gains s d T (d the kept diagonal), the matrix is the same, and
// at s = 1 the row reads d p_i = d T_i. The layer pressure itself is given to the band's
// particles too: under the flat surface, the row below the surface particles gets rho g dx / 2.
TEST(SurfaceBlend, WithASurfacePressureTheBlendedRowsTendToIt) {
  test::FlatTank t;
  test::build(t);
  const std::size_t nf = t.P.n_fluid;
  std::vector<std::size_t> picked;
  for (std::size_t i = 0; i < nf && picked.size() < 3; ++i)
    if (!t.P.free_surface[i] && std::abs(t.P.y[i] - 0.25) < 0.011 && std::abs(t.P.x[i] - 0.3 - 0.2 * picked.size()) < 0.011)
      picked.push_back(i);
  ASSERT_EQ(picked.size(), 3u);
  std::vector<double> share(nf, 0.0), target(nf, 0.0);
  const double shares[3] = {0.25, 0.5, 1.0}, targets[3] = {40.0, 70.0, 90.0};
  for (int k = 0; k < 3; ++k) { share[picked[k]] = shares[k]; target[picked[k]] = targets[k]; }
  PpeInputs in = test::inputs(t);
  in.dirichlet_share = share.data();
  PpeSystem to_zero, to_target;
  to_zero.assemble(in);
  in.surface_pressure = target.data();
  to_target.assemble(in);
  ASSERT_EQ(to_target.matrix().nnz(), to_zero.matrix().nnz());
  for (std::size_t k = 0; k < to_zero.matrix().nnz(); ++k) EXPECT_EQ(to_target.matrix().val[k], to_zero.matrix().val[k]);
  for (int k = 0; k < 3; ++k) {
    const std::size_t i = picked[k];
    const std::uint32_t r = to_zero.row_of(i);
    const double d = entry(to_zero, i, i);
    EXPECT_NEAR(to_target.rhs()[r], to_zero.rhs()[r] + shares[k] * d * targets[k], 1e-12 * d * targets[k]);
  }
  const std::uint32_t r = to_target.row_of(picked[2]);
  EXPECT_NEAR(to_target.rhs()[r] / entry(to_target, picked[2], picked[2]), targets[2], 1e-12 * targets[2]);

  // The layer pressure on the band: the fluid row just below the surface particles.
  double top = 0.0;
  for (std::size_t i = 0; i < nf; ++i) top = std::max(top, t.P.y[i]);
  const double dx = t.P.dx;
  std::vector<double> band(nf, 0.0), layer(nf, -1.0);
  std::size_t in_band = 0;
  for (std::size_t i = 0; i < nf; ++i)
    if (std::abs(t.P.y[i] - (top - dx)) < 0.1 * dx && t.P.x[i] > 4 * dx && t.P.x[i] < 1.0 - 4 * dx && !t.P.free_surface[i]) {
      band[i] = 0.5;
      ++in_band;
    }
  ASSERT_GT(in_band, 30u);
  surface_layer_pressure(t.P, t.pairs, -9.81, band.data(), layer.data());
  const double expected = t.P.density * 9.81 * 0.5 * dx;
  for (std::size_t i = 0; i < nf; ++i) {
    if (band[i] > 0.0) EXPECT_NEAR(layer[i], expected, 0.01 * expected);
    else if (!t.P.free_surface[i]) EXPECT_EQ(layer[i], 0.0);
  }
}
