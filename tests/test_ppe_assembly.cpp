// Groups of unknowns that no Dirichlet value reaches (PpeSystem, "floating" groups). The Sec. 3.2
// tank's water at L/dx = 50 is cut into two bodies by a dry strip 10 dx wide, wider than a
// kernel support on each side, so that no pair and no wall row joins them. With the free-surface
// flags of the left body cleared, the left body is a group without a Dirichlet row: its system
// is singular (every row's diagonal equals the sum of its off-diagonal magnitudes), so each of
// its fluid particles must be reported and get the row p = 0; the right body, whose surface is
// still there, must keep the rows it has without the cut body's change.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "cases/case_config.hpp"
#include "cases/scene_builder.hpp"
#include "core/kernel.hpp"
#include "core/neighbour_search.hpp"
#include "physics/conventional_operators.hpp"
#include "physics/free_surface.hpp"
#include "physics/pair_geometry.hpp"
#include "physics_helpers.hpp"
#include "pressure/ppe_assembly.hpp"

using namespace isph;

namespace {

struct CutTank {
  Particles P;
  PairGeometry pairs;
  CubicSpline2D kernel{1.3 * 0.02};
  ConventionalOperators operators{kernel.h()};
  std::vector<double> divergence;
  double cut_left = 0.0, cut_right = 0.0;  // the dry strip's edges [m]
};

void build(CutTank& t) {
  const CaseConfig c = parse_case(isph::test::sloshing_s32_tank_toml() + "[time]\nend = 1.0\n", "tank.toml", {});
  Particles full;
  const Scene scene = build_scene(c, 0.0, full);
  const double dx = full.dx;
  t.cut_left = 0.5 - 5.0 * dx;
  t.cut_right = 0.5 + 5.0 * dx;
  t.P.dx = dx;
  t.P.density = full.density;
  for (std::size_t i = 0; i < full.size(); ++i) {
    const bool fluid = full.is_fluid(i);
    if (fluid && full.x[i] > t.cut_left && full.x[i] < t.cut_right) continue;
    t.P.add(full.x[i], full.y[i], fluid ? ParticleKind::fluid : ParticleKind::wall);
  }
  const double radius = t.kernel.support() + 0.5 * dx;
  NeighbourSearch search(scene.grid(), radius);
  search.build(t.P, radius);
  t.pairs.compute(t.P, search, t.kernel);
  FreeSurfaceDetector().detect(t.P, t.pairs, t.kernel, lattice_kernel_sum(t.kernel, dx));
  t.divergence.assign(t.P.n_fluid, 0.0);
  for (std::size_t i = 0; i < t.P.n_fluid; ++i) t.divergence[i] = 0.01 * std::sin(37.0 * t.P.x[i] + 11.0 * t.P.y[i]);
}

PpeInputs inputs(const CutTank& t) {
  return PpeInputs{t.P, t.pairs, nullptr, t.operators, t.divergence.data(), 1e-3, 0.1, 0.0, -9.81};
}

}  // namespace

TEST(PpeSystem, PinsTheFluidOfAGroupThatNoDirichletRowReaches) {
  CutTank t;
  build(t);
  const std::size_t nf = t.P.n_fluid;
  // The cut is a free surface too (the detector sees the strip's edges): both bodies are anchored.
  PpeSystem anchored;
  anchored.assemble(inputs(t));
  EXPECT_TRUE(anchored.floating_particles().empty());

  std::set<std::uint32_t> left;
  for (std::size_t i = 0; i < nf; ++i)
    if (t.P.x[i] < t.cut_left) {
      t.P.free_surface[i] = 0;
      left.insert(static_cast<std::uint32_t>(i));
    }
  ASSERT_GT(left.size(), 400u);
  PpeSystem cut;
  cut.assemble(inputs(t));
  const std::vector<std::uint32_t>& floating = cut.floating_particles();
  EXPECT_EQ(std::set<std::uint32_t>(floating.begin(), floating.end()), left);
  EXPECT_EQ(floating.size(), left.size());  // each one once
  const CsrMatrix& a = cut.matrix();
  for (std::uint32_t i : left) {
    const std::uint32_t r = cut.row_of(i);
    ASSERT_NE(r, PpeSystem::no_row);
    for (std::uint32_t k = a.row_start[r]; k < a.row_start[r + 1]; ++k)
      EXPECT_EQ(a.val[k], k == a.diag[r] ? 1.0 : 0.0);
    EXPECT_EQ(cut.rhs()[r], 0.0);
  }
  // The right body's fluid rows are those of the anchored system (same rows, same entries). Its
  // wall rows are scaled by the mean fluid diagonal, which the pinned rows change.
  std::size_t compared = 0;
  for (std::size_t i = 0; i < nf; ++i) {
    if (t.P.x[i] < t.cut_right || t.P.free_surface[i]) continue;
    const std::uint32_t r = cut.row_of(i), q = anchored.row_of(i);
    ASSERT_EQ(a.row_start[r + 1] - a.row_start[r], anchored.matrix().row_start[q + 1] - anchored.matrix().row_start[q]);
    for (std::uint32_t k = 0; k < a.row_start[r + 1] - a.row_start[r]; ++k) {
      const std::uint32_t ka = a.row_start[r] + k, kq = anchored.matrix().row_start[q] + k;
      EXPECT_EQ(cut.particle_of(a.col[ka]), anchored.particle_of(anchored.matrix().col[kq]));
      EXPECT_EQ(a.val[ka], anchored.matrix().val[kq]);
    }
    EXPECT_EQ(cut.rhs()[r], anchored.rhs()[q]);
    ++compared;
  }
  EXPECT_GT(compared, 400u);
}

TEST(PpeSystem, NetworkInputsAreThoseOfTheWholeSystem) {
  // What the network alone takes from the PPE (PpeContents::network_inputs): gamma, which
  // particles are prescribed, the wall rows and the floating groups, the same to the last bit as
  // the whole system's; its fluid rows keep their diagonal alone. On the cut tank with one body's
  // surface cleared (a floating group), with a Dirichlet share on part of the other body, in both
  // layouts of the rows.
  CutTank t;
  build(t);
  const std::size_t nf = t.P.n_fluid, n = t.P.size();
  for (std::size_t i = 0; i < nf; ++i)
    if (t.P.x[i] < t.cut_left) t.P.free_surface[i] = 0;
  std::vector<double> share(nf, 0.0);
  for (std::size_t i = 0; i < nf; ++i)
    if (t.P.x[i] > t.cut_right && t.P.y[i] > 0.4) share[i] = 0.3;
  for (PpeLayout layout : {PpeLayout::unknowns, PpeLayout::every_particle}) {
    SCOPED_TRACE(layout == PpeLayout::unknowns ? "unknowns" : "every particle");
    PpeInputs in = inputs(t);
    in.dirichlet_share = share.data();
    PpeSystem whole, network;
    whole.set_layout(layout);
    network.set_layout(layout);
    whole.assemble(in);
    network.assemble(in, PpeContents::network_inputs);
    EXPECT_TRUE(whole.whole());
    EXPECT_FALSE(network.whole());
    ASSERT_GT(whole.floating_particles().size(), 400u);
    EXPECT_EQ(network.floating_particles(), whole.floating_particles());
    EXPECT_EQ(network.gamma(), whole.gamma());
    ASSERT_EQ(network.rows(), whole.rows());
    EXPECT_EQ(network.unknowns(), whole.unknowns());
    const CsrMatrix &a = whole.matrix(), &b = network.matrix();
    std::size_t wall_rows = 0;
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(network.is_prescribed(i), whole.is_prescribed(i));
      ASSERT_EQ(network.row_of(i), whole.row_of(i));
      const std::uint32_t r = whole.row_of(i);
      if (r == PpeSystem::no_row) continue;
      EXPECT_EQ(b.val[b.diag[r]], a.val[a.diag[r]]);
      EXPECT_EQ(network.rhs()[r], whole.rhs()[r]);
      if (i < nf && !whole.is_prescribed(i)) {
        EXPECT_EQ(b.row_start[r + 1] - b.row_start[r], 1u);
        continue;
      }
      ASSERT_EQ(b.row_start[r + 1] - b.row_start[r], a.row_start[r + 1] - a.row_start[r]);
      for (std::uint32_t k = 0; k < a.row_start[r + 1] - a.row_start[r]; ++k) {
        EXPECT_EQ(b.col[b.row_start[r] + k], a.col[a.row_start[r] + k]);
        EXPECT_EQ(b.val[b.row_start[r] + k], a.val[a.row_start[r] + k]);
      }
      wall_rows += i >= nf;
    }
    EXPECT_GT(wall_rows, 100u);
  }
}
