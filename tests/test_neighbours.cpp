// The searches find what a brute-force search finds: the cell-linked-list search its candidate
// pairs, the pair geometry the pairs inside the kernel support after the particles have moved
// (less than half the skin), and the hydrostatic reference each particle's nearest free-surface
// particle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>

#include <omp.h>

#include "core/kernel.hpp"
#include "core/neighbour_search.hpp"
#include "core/workspace.hpp"
#include "physics/free_surface.hpp"
#include "physics/pair_geometry.hpp"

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
  search.build(P, radius);
  ASSERT_TRUE(search.built());
  const auto any = [](double) { return true; };
  for (std::size_t i = 0; i < P.size(); ++i) {
    std::set<std::uint32_t> expected, found;
    for (std::size_t j = 0; j < P.size(); ++j) {
      if (j == i || (!P.is_fluid(i) && !P.is_fluid(j))) continue;
      const double dx = P.x[i] - P.x[j], dy = P.y[i] - P.y[j];
      if (dx * dx + dy * dy < radius * radius) expected.insert(static_cast<std::uint32_t>(j));
    }
    search.for_each_candidate_of(i, P.x.data(), P.y.data(), any, [&](std::uint32_t j, double) {
      EXPECT_TRUE(found.insert(j).second) << "duplicate neighbour of " << i;
    });
    ASSERT_EQ(found, expected) << "particle " << i;
    ASSERT_EQ(search.candidate_offset()[i + 1] - search.candidate_offset()[i], expected.size()) << "particle " << i;
  }
  search.bin(P);  // a point query's bins are not a build's
  EXPECT_FALSE(search.built());
}

TEST(PairGeometry, KeepsTheCandidatesInsideTheSupportInTheirOrderOnEveryThreadCount) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  isph::Particles P;
  P.dx = 0.01;
  P.density = 1000.0;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 60; ++i) P.add((i + 0.5 + u(rng)) * 0.01, (j + 0.5 + u(rng)) * 0.01, isph::ParticleKind::fluid);
  for (int i = 0; i < 60; ++i) P.add((i + 0.5) * 0.01, -0.005, isph::ParticleKind::wall);
  const isph::CubicSpline2D kernel(0.013);
  const double skin = 0.005;
  const double radius = kernel.support() + skin;  // with a skin, as in the time loop
  isph::NeighbourSearch search({-0.02, -0.02, 0.62, 0.42}, radius);
  search.build(P, radius);
  // The candidates at the build, in the build's order (the cells', then the indices').
  std::vector<std::vector<std::uint32_t>> candidates(P.size());
  const auto any = [](double) { return true; };
  for (std::size_t i = 0; i < P.size(); ++i)
    search.for_each_candidate_of(i, P.x.data(), P.y.data(), any,
                                 [&](std::uint32_t j, double) { candidates[i].push_back(j); });
  // The fluid then moves by up to just under half the skin, as it may between two builds.
  std::uniform_real_distribution<double> angle(0.0, 6.283185307179586);
  for (std::size_t i = 0; i < P.n_fluid; ++i) {
    const double a = angle(rng);
    P.x[i] += 0.499 * skin * std::cos(a);
    P.y[i] += 0.499 * skin * std::sin(a);
  }
  // Each thread packs its block of rows: the layout changes with the thread count, the rows not.
  const int saved_threads = omp_get_max_threads();
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    isph::PairGeometry pairs;
    pairs.compute(P, search, kernel);
    std::size_t skipped = 0;
    for (std::size_t i = 0; i < P.size(); ++i) {
      std::vector<std::uint32_t> expected;
      for (const std::uint32_t j : candidates[i]) {
        const double r = std::hypot(P.x[i] - P.x[j], P.y[i] - P.y[j]);
        if (kernel.value(r) > 0.0) expected.push_back(j);
        else ++skipped;
      }
      // Every pair inside the support at the moved positions is among the build's candidates.
      std::size_t inside = 0;
      for (std::size_t j = 0; j < P.size(); ++j)
        if (j != i && (P.is_fluid(i) || P.is_fluid(j)) && kernel.value(std::hypot(P.x[i] - P.x[j], P.y[i] - P.y[j])) > 0.0)
          ++inside;
      ASSERT_EQ(inside, expected.size()) << "particle " << i;
      const isph::NeighbourList& list = pairs.neighbours;
      ASSERT_EQ(list.count(i), expected.size()) << "particle " << i;
      for (std::uint32_t k = list.begin(i), e = 0; k < list.end(i); ++k, ++e) {
        const std::uint32_t j = list.index[k];
        ASSERT_EQ(j, expected[e]);
        const double rx = P.x[i] - P.x[j], ry = P.y[i] - P.y[j], r = std::sqrt(rx * rx + ry * ry);
        ASSERT_EQ(pairs.w(rx, ry), kernel.value(r));
        ASSERT_EQ(pairs.f[k], r > 0.0 ? kernel.gradient_factor(r) : 0.0);
      }
      if (i > 0) ASSERT_GE(list.begin(i), list.end(i - 1)) << "rows overlap, " << threads << " threads";
      ASSERT_LE(list.end(i), list.offset[P.size()]);
    }
    EXPECT_GT(skipped, 0u);  // the skin did bring candidates outside the support
    // F given back and formed again is the same to the last bit.
    const std::vector<double> f(pairs.f.begin(), pairs.f.end());
    pairs.release_gradient_factors();
    EXPECT_EQ(pairs.f.capacity(), 0u);
    pairs.restore_gradient_factors(P);
    for (std::size_t i = 0; i < P.size(); ++i)
      for (std::uint32_t k = pairs.neighbours.begin(i); k < pairs.neighbours.end(i); ++k)
        ASSERT_EQ(pairs.f[k], f[k]) << "particle " << i << ", " << threads << " threads";
  }
  omp_set_num_threads(saved_threads);
  search.bin(P);
  isph::PairGeometry pairs;
  EXPECT_THROW(pairs.compute(P, search, kernel), std::logic_error);  // bins without a build
}

TEST(WorkArray, GrowsWithHeadroomAndWithoutCopyingWithinIt) {
  isph::WorkArray<double> v;
  isph::resize_for_overwrite(v, 1000);
  ASSERT_EQ(v.size(), 1000u);
  EXPECT_EQ(v.capacity(), 1250u);  // a quarter more than asked
  v[999] = 1.0;
  const double* data = v.data();
  isph::resize_for_overwrite(v, 1200);  // within the headroom: the same storage
  EXPECT_EQ(v.data(), data);
  EXPECT_EQ(v[999], 1.0);
  isph::resize_for_overwrite(v, 800);
  EXPECT_EQ(v.data(), data);
  isph::resize_for_overwrite(v, 2000);  // beyond it: fresh storage with a new headroom
  EXPECT_EQ(v.size(), 2000u);
  EXPECT_EQ(v.capacity(), 2500u);
}

TEST(Workspace, LendsDistinctArraysToNestedLeasesAndTheSameOnesAgainAfterwards) {
  isph::Workspace ws;
  const double *first0 = nullptr, *first1 = nullptr;
  {
    const isph::Workspace::Lease outer = ws.borrow(2, 100);
    first0 = outer[0];
    first1 = outer[1];
    EXPECT_NE(first0, first1);
    for (int k = 0; k < 100; ++k) outer[0][k] = outer[1][k] = 1.0;  // the whole size is usable
    {
      const isph::Workspace::Lease inner = ws.borrow(3, 50);
      EXPECT_EQ(ws.in_use(), 5u);
      for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_NE(inner[k], first0);
        EXPECT_NE(inner[k], first1);
        for (int m = 0; m < 50; ++m) inner[k][m] = 2.0;
      }
    }
    EXPECT_EQ(ws.in_use(), 2u);
    EXPECT_EQ(outer[0][99], 1.0);  // the inner lease wrote its own arrays only
    EXPECT_EQ(outer[1][0], 1.0);
  }
  EXPECT_EQ(ws.in_use(), 0u);
  EXPECT_EQ(ws.arrays(), 5u);  // the deepest nesting
  // A later stage gets the same storage (its pages already resident), grown where it asks more.
  const isph::Workspace::Lease again = ws.borrow(1, 80);
  EXPECT_EQ(again[0], first0);
  const isph::Workspace::Lease larger = ws.borrow(1, 1000);
  larger[0][999] = 3.0;
  EXPECT_EQ(ws.arrays(), 5u);
}

TEST(HydrostaticReference, FindsTheNearestSurfaceParticleAsABruteForceSearch) {
  // A lattice (so that distances tie, and the tie goes to the lowest index) under a wavy surface,
  // deep enough that the nearest surface particle lies many search cells away, and a few
  // scattered surface particles inside (droplets, a bubble).
  isph::Particles P;
  P.dx = 0.01;
  P.density = 1000.0;
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> pick(0, 99);
  for (int j = 0; j < 80; ++j)
    for (int i = 0; i < 120; ++i) {
      const double x = (i + 0.5) * 0.01, y = (j + 0.5) * 0.01;
      const double surface = 0.6 + 0.15 * std::sin(6.0 * x);
      if (y > surface) continue;
      P.add(x, y, isph::ParticleKind::fluid);
      P.free_surface.back() = (y > surface - 0.01 || pick(rng) == 0) ? 1 : 0;
    }
  isph::HydrostaticReference reference;
  const double gravity = -9.81;
  reference.compute(P, gravity);
  std::size_t checked = 0;
  for (std::size_t i = 0; i < P.n_fluid; ++i) {
    if (P.free_surface[i]) {
      ASSERT_EQ(reference.surface_distance()[i], 0.0);
      ASSERT_EQ(P.p_s[i], 0.0);
      continue;
    }
    double best = std::numeric_limits<double>::max();
    std::size_t best_j = 0;
    for (std::size_t j = 0; j < P.n_fluid; ++j) {
      if (!P.free_surface[j]) continue;
      const double dx = P.x[j] - P.x[i], dy = P.y[j] - P.y[i], d2 = dx * dx + dy * dy;
      if (d2 < best) { best = d2; best_j = j; }  // ascending j: a tie keeps the lowest index
    }
    ASSERT_EQ(reference.surface_distance()[i], std::sqrt(best)) << "particle " << i;
    ASSERT_EQ(P.p_s[i], P.density * -gravity * std::max(P.y[best_j] - P.y[i], 0.0)) << "particle " << i;
    ++checked;
  }
  EXPECT_GT(checked, 3000u);
}
