#pragma once
// The Sec. 3.2 tank's water at rest on the lattice at L/dx = 50 under a flat surface, its pairs,
// free-surface flags and conventional Laplacian, and PPE inputs over it (the PPE assembly tests).
#include <cmath>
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

namespace isph::test {

struct FlatTank {
  Scene scene;
  Particles P;
  PairGeometry pairs;
  CubicSpline2D kernel{1.3 * 0.02};
  ConventionalOperators operators{kernel.h()};
  std::vector<double> laplacian, divergence;
};

inline void build(FlatTank& t) {
  const CaseConfig c = parse_case(sloshing_s32_tank_toml() + "[time]\nend = 1.0\n", "tank.toml", {});
  Particles full;
  t.scene = build_scene(c, 0.0, full);
  t.P = full;
  const double radius = t.kernel.support() + 0.5 * full.dx;
  NeighbourSearch search(t.scene.grid(), radius);
  search.build(t.P, radius);
  t.pairs.compute(t.P, search, t.kernel);
  FreeSurfaceDetector().detect(t.P, t.pairs, t.kernel, lattice_kernel_sum(t.kernel, full.dx));
  t.operators.laplacian_coefficients(OperatorContext{t.P, t.pairs}, t.laplacian);
  // A small divergence everywhere, so that the right-hand side is not zero.
  t.divergence.assign(t.P.size(), 0.0);
  for (std::size_t i = 0; i < t.P.n_fluid; ++i) t.divergence[i] = 0.01 * std::sin(37.0 * t.P.x[i] + 11.0 * t.P.y[i]);
}

inline PpeInputs inputs(const FlatTank& t) {
  return PpeInputs{t.P, t.pairs, t.laplacian.data(), t.operators, t.divergence.data(), 1e-3, 0.1, 0.0, -9.81};
}

}  // namespace isph::test
