// The bound on the density ratio of the free-surface detection's quadrant test
// (solver.surface_quadrant_density_max; physics/free_surface.hpp). A block of fluid compressed
// on a lattice of 0.75 dx (density ratios near 1.8 inside) with a round air pocket of radius 6
// spacings in its middle, the pocket's edge flagged at the previous detection (as it is when
// the pocket opens): without the bound the edge particles with an empty quadrant towards the
// pocket are flagged whatever their density ratio (the test that finds the surface particles of
// compressed fronts); with the bound at 1.0 none denser than that is, and every particle at or
// below it is flagged as before (the block's corners, below the detection's 0.9, among them).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/kernel.hpp"
#include "core/neighbour_search.hpp"
#include "core/particles.hpp"
#include "physics/free_surface.hpp"
#include "physics/pair_geometry.hpp"

using namespace isph;

namespace {

struct Block {
  Particles P;
  PairGeometry pairs;
  CubicSpline2D kernel{1.3 * 0.02};
  double lattice_sum = 0.0;
};

constexpr double kDx = 0.02, kSpacing = 0.75 * kDx, kCentre = 30 * kSpacing, kPocket = 6 * kSpacing;

void build(Block& b) {
  b.P.dx = kDx;
  b.P.density = 1000.0;
  for (int j = 0; j <= 60; ++j)
    for (int i = 0; i <= 60; ++i) {
      const double x = i * kSpacing, y = j * kSpacing;
      if (std::hypot(x - kCentre, y - kCentre) < kPocket) continue;
      b.P.add(x, y, ParticleKind::fluid);
    }
  const double radius = b.kernel.support() + 0.5 * kDx;
  NeighbourSearch search(GridBounds{-0.1, -0.1, 1.0, 1.0}, radius);
  search.build(b.P, radius);
  b.pairs.compute(b.P, search, b.kernel);
  b.lattice_sum = lattice_kernel_sum(b.kernel, kDx);
  // The previous detection: the pocket's edge.
  for (std::size_t i = 0; i < b.P.n_fluid; ++i)
    b.P.free_surface[i] = std::hypot(b.P.x[i] - kCentre, b.P.y[i] - kCentre) < kPocket + 1.5 * kSpacing ? 1 : 0;
}

bool at_pocket(const Particles& P, std::size_t i) {
  return std::hypot(P.x[i] - kCentre, P.y[i] - kCentre) < kPocket + 3.0 * kSpacing;
}

}  // namespace

TEST(FreeSurfaceQuadrants, TheBoundLeavesDenseParticlesBesideAPocketOut) {
  Block unbounded, bounded;
  build(unbounded);
  build(bounded);
  FreeSurfaceDetector().detect(unbounded.P, unbounded.pairs, unbounded.kernel, unbounded.lattice_sum);
  FreeSurfaceDetector(FreeSurfaceParameters{.quadrant_density_ratio_max = 1.0}).detect(bounded.P, bounded.pairs, bounded.kernel, bounded.lattice_sum);
  const std::size_t n = unbounded.P.n_fluid;
  std::size_t dense_flagged = 0, kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ratio = unbounded.P.density_ratio[i];
    ASSERT_EQ(ratio, bounded.P.density_ratio[i]);
    if (ratio > 1.0) {
      EXPECT_EQ(bounded.P.free_surface[i], 0) << "particle " << i << " at density ratio " << ratio;
      if (unbounded.P.free_surface[i] && at_pocket(unbounded.P, i)) ++dense_flagged;
    } else {  // at or below the bound nothing changes
      EXPECT_EQ(bounded.P.free_surface[i], unbounded.P.free_surface[i]) << "particle " << i << " at density ratio " << ratio;
      kept += bounded.P.free_surface[i];
    }
  }
  EXPECT_GT(dense_flagged, 10u);  // the pocket's edge, about 2 pi 6 spacings around
  EXPECT_GT(kept, 0u);  // flagged particles at or below the bound (the block's corners): the equality is not vacuous
}
