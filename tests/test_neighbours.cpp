// The cell-linked-list search finds exactly the pairs a brute-force search finds.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "core/neighbour_search.hpp"

TEST(NeighbourSearch, EqualsBruteForceOnRandomParticles) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> ux(0.0, 1.0), uy(0.0, 0.6);
  isph::Particles P;
  P.dx = 0.01;
  P.density = 1000.0;
  for (int i = 0; i < 3000; ++i) P.add(ux(rng), uy(rng), isph::ParticleKind::fluid);
  for (int i = 0; i < 500; ++i) P.add(ux(rng), -0.02 * ux(rng), isph::ParticleKind::wall);
  // A few particles outside the grid, which are clamped into border cells.
  P.x[0] = -0.3; P.y[0] = 0.9; P.x[1] = 1.4; P.y[1] = 0.95;
  const double radius = 0.031;
  isph::NeighbourSearch search({-0.05, -0.05, 1.05, 0.7}, radius);
  isph::NeighbourList list;
  search.bin(P);
  search.build(P, radius, list);
  for (std::size_t i = 0; i < P.size(); ++i) {
    std::set<std::uint32_t> expected, found;
    for (std::size_t j = 0; j < P.size(); ++j) {
      if (j == i || (!P.is_fluid(i) && !P.is_fluid(j))) continue;
      const double dx = P.x[i] - P.x[j], dy = P.y[i] - P.y[j];
      if (dx * dx + dy * dy < radius * radius) expected.insert(static_cast<std::uint32_t>(j));
    }
    for (std::uint32_t k = list.offset[i]; k < list.offset[i + 1]; ++k) {
      EXPECT_TRUE(found.insert(list.index[k]).second) << "duplicate neighbour of " << i;
    }
    ASSERT_EQ(found, expected) << "particle " << i;
  }
}
