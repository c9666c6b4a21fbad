// The PPE's two row layouts (PpeLayout) hold the same equations. The every_particle layout, which
// AMG works on, has a row per particle in particle order: an unknown's row is the unknowns
// layout's row with the diagonal first and the columns renamed to particles; a prescribed
// particle's row is the placeholder x = 0, and its pressure is prescribed(i) as before. Checked
// entry by entry (the same arithmetic, so exactly) on the Sec. 3.2 tank's water at rest, with a
// surface pressure so that the prescribed values are not all zero.
#include <gtest/gtest.h>

#include <map>
#include <vector>

#include "flat_tank.hpp"

using namespace isph;

TEST(PpeLayout, EveryParticleRowsAreTheUnknownsRowsWithPlaceholders) {
  test::FlatTank t;
  test::build(t);
  std::vector<double> surface(t.P.n_fluid);
  for (std::size_t i = 0; i < t.P.n_fluid; ++i) surface[i] = 50.0 + 10.0 * t.P.x[i];
  PpeInputs in = test::inputs(t);
  in.surface_pressure = surface.data();
  PpeSystem unknowns, every;
  every.set_layout(PpeLayout::every_particle);
  unknowns.assemble(in);
  every.assemble(in);

  const std::size_t n = t.P.size();
  const CsrMatrix &a = unknowns.matrix(), &f = every.matrix();
  ASSERT_EQ(every.rows(), n);
  ASSERT_EQ(every.unknowns(), unknowns.unknowns());
  ASSERT_EQ(unknowns.rows(), unknowns.unknowns());
  std::size_t prescribed = 0, prescribed_nonzero = 0;
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(every.row_of(i), i);
    ASSERT_EQ(every.is_prescribed(i), unknowns.is_prescribed(i)) << i;
    ASSERT_EQ(every.prescribed(i), unknowns.prescribed(i)) << i;
    ASSERT_EQ(f.diag[i], f.row_start[i]) << "diagonal first, row " << i;
    if (every.is_prescribed(i)) {
      ++prescribed;
      prescribed_nonzero += every.prescribed(i) != 0.0;
      ASSERT_EQ(unknowns.row_of(i), PpeSystem::no_row);
      ASSERT_EQ(f.row_start[i + 1] - f.row_start[i], 1u) << "placeholder row " << i;
      EXPECT_EQ(f.val[f.diag[i]], 1.0);
      EXPECT_EQ(every.rhs()[i], 0.0);
      continue;
    }
    const std::uint32_t r = unknowns.row_of(i);
    ASSERT_NE(r, PpeSystem::no_row);
    EXPECT_EQ(every.rhs()[i], unknowns.rhs()[r]) << i;
    std::map<std::uint32_t, double> expected, got;
    for (std::uint32_t e = a.row_start[r]; e < a.row_start[r + 1]; ++e) expected[unknowns.particle_of(a.col[e])] = a.val[e];
    for (std::uint32_t e = f.row_start[i]; e < f.row_start[i + 1]; ++e) {
      ASSERT_FALSE(every.is_prescribed(f.col[e]) && f.col[e] != i) << "row " << i << " reads a placeholder";
      got[f.col[e]] = f.val[e];
    }
    EXPECT_EQ(got, expected) << "row of particle " << i;
    for (std::uint32_t e = f.row_start[i] + 2; e < f.row_start[i + 1]; ++e) EXPECT_LT(f.col[e - 1], f.col[e]) << i;
  }
  EXPECT_GT(prescribed, 0u);  // the free surface
  EXPECT_GT(prescribed_nonzero, 0u);
}
