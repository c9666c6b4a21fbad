// Wet and dry wall particles at a contact line (physics/wall_wetness.hpp), in the §3.2 tank at
// L/dx = 50 with the fluid on the lattice under a flat or a tilted surface (y = 0.5 +
// 0.5 (x - 0.5), meeting the left wall a quarter of the tank height lower than the right one):
//  - every wall particle's mirror image lies in the fluid region, as far from the nearest wall
//    face as the particle itself (in a corner, across the corner on the diagonal);
//  - wall particles at or below the top fluid particle of their mirror image's column are wet,
//    those a spacing above it and more are dry;
//  - under a flat surface the top particle next to a wall has the density ratio of the top
//    particles away from the walls, to round-off: the wet wall particles continue the lattice,
//    and nothing stands above the surface. Counting the dry wall particles as fluid
//    (solver.dry_walls = "off") lifts it by 0.054; on the paper's sloshing settings, where the
//    surface falls towards the wall, it reached the detection's 0.9 and the flag flickered.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include "cases/case_config.hpp"
#include "cases/scene_builder.hpp"
#include "core/kernel.hpp"
#include "core/neighbour_search.hpp"
#include "physics/free_surface.hpp"
#include "physics/pair_geometry.hpp"
#include "physics/wall_wetness.hpp"
#include "physics_helpers.hpp"

using namespace isph;

namespace {


struct LatticeTank {
  Scene scene;
  Particles P;
  PairGeometry pairs;
  CubicSpline2D kernel{1.3 * 0.02};
  std::vector<double> wetness;
  double lattice_sum = 0.0, list_radius = 0.0;
  std::unique_ptr<NeighbourSearch> search;
};

// The tank's water under the surface y = 0.5 + slope (x - 0.5).
LatticeTank make_tank(double slope) {
  LatticeTank t;
  const CaseConfig c = parse_case(isph::test::sloshing_s32_tank_toml() + "[time]\nend = 1.0\n", "tank.toml", {});
  Particles full;
  t.scene = build_scene(c, 0.0, full);
  t.P.dx = full.dx;
  t.P.density = full.density;
  const double dx = full.dx;
  for (long j = 0; (j + 0.5) * dx < 1.0; ++j)
    for (long i = 0; (i + 0.5) * dx < 1.0; ++i) {
      const double x = (i + 0.5) * dx, y = (j + 0.5) * dx;
      if (y < 0.5 + slope * (x - 0.5)) t.P.add(x, y, ParticleKind::fluid);
    }
  for (std::size_t i = full.n_fluid; i < full.size(); ++i) t.P.add(full.x[i], full.y[i], ParticleKind::wall);
  t.list_radius = t.kernel.support() + 0.5 * dx;
  t.search = std::make_unique<NeighbourSearch>(t.scene.grid(), t.list_radius);
  t.search->build(t.P, t.list_radius);
  t.pairs.compute(t.P, *t.search, t.kernel);
  compute_wall_wetness(t.P, *t.search, t.scene.wall_mirror_x, t.scene.wall_mirror_y, t.wetness);
  t.lattice_sum = lattice_kernel_sum(t.kernel, dx);
  return t;
}

TEST(WallWetness, MirrorImagesLieInTheFluidRegion) {
  const LatticeTank t = make_tank(0.5);
  const double dx = t.P.dx;
  for (std::size_t k = 0; k < t.scene.wall_mirror_x.size(); ++k) {
    const double x = t.P.x[t.P.n_fluid + k], y = t.P.y[t.P.n_fluid + k];
    const double mx = x + t.scene.wall_mirror_x[k], my = y + t.scene.wall_mirror_y[k];
    double nearest = 1e300, depth = 0.0, beyond = 0.0;
    int inside = 0;
    for (const Solid& s : t.scene.solids) {
      nearest = std::min(nearest, signed_distance(s, mx, my).d);
      const double d = signed_distance(s, x, y).d;
      if (d < 0.0) { ++inside; depth = -d; beyond = signed_distance(s, mx, my).d; }
    }
    EXPECT_GT(nearest, 0.0) << "wall particle at (" << x << ", " << y << ")";
    // Beside one face: as far beyond it as the particle is behind it.
    if (inside == 1) EXPECT_NEAR(beyond, depth, 1e-12) << "wall particle at (" << x << ", " << y << ")";
    // Side-wall particles mirror to their own height: x -> -x at the left wall, 2L - x at the right.
    if (y > 0.0) {
      EXPECT_NEAR(my, y, 1e-12);
      EXPECT_NEAR(mx, x < 0.5 ? -x : 2.0 - x, 1e-12);
    }
  }
}

TEST(WallWetness, WallsAreWetUpToTheContactLineAndDryAbove) {
  const LatticeTank t = make_tank(0.5);
  const double dx = t.P.dx;
  // The top fluid particle of each lattice column.
  std::map<long, double> top_of;
  for (std::size_t i = 0; i < t.P.n_fluid; ++i) {
    const long col = std::lround(t.P.x[i] / dx - 0.5);
    top_of[col] = std::max(top_of.count(col) ? top_of[col] : -1.0, t.P.y[i]);
  }
  int wet = 0, dry = 0;
  for (std::size_t k = 0; k < t.wetness.size(); ++k) {
    const double x = t.P.x[t.P.n_fluid + k], y = t.P.y[t.P.n_fluid + k];
    if (y < 0.0) continue;  // the bottom
    // The column of the mirror image: the fluid the wall particle stands in for.
    const double top = top_of.at(std::lround((x + t.scene.wall_mirror_x[k]) / dx - 0.5));
    if (y <= top + 1e-12) {
      EXPECT_NEAR(t.wetness[k], 1.0, 1e-9) << "wall particle at (" << x << ", " << y << ")";
      ++wet;
    } else if (y >= top + dx - 1e-12) {
      EXPECT_NEAR(t.wetness[k], 0.0, 1e-9) << "wall particle at (" << x << ", " << y << ")";
      ++dry;
    }
  }
  EXPECT_GT(wet, 20);
  EXPECT_GT(dry, 20);
}

TEST(WallWetness, ContactLineParticlesHaveTheDensityRatioOfTheSurface) {
  LatticeTank t = make_tank(0.0);
  const double dx = t.P.dx;
  const auto top_ratios = [&](const double* wetness) {
    compute_density_ratio(t.P, t.pairs, t.kernel, t.lattice_sum, wetness);
    std::map<long, std::pair<double, double>> top;  // column -> (y, ratio)
    for (std::size_t i = 0; i < t.P.n_fluid; ++i) {
      const long col = std::lround(t.P.x[i] / dx - 0.5);
      auto it = top.find(col);
      if (it == top.end() || t.P.y[i] > it->second.first) top[col] = {t.P.y[i], t.P.density_ratio[i]};
    }
    return top;
  };
  const auto summarise = [&](const std::map<long, std::pair<double, double>>& top, double& left, double& right,
                             double& middle) {
    const long last = top.rbegin()->first;
    left = top.at(0).second;
    right = top.at(last).second;
    double s = 0.0;
    int n = 0;
    for (const auto& [col, yr] : top)
      if (col >= 5 && col <= last - 5) { s += yr.second; ++n; }
    middle = s / n;
  };
  double left, right, middle, left_all, right_all, middle_all;
  summarise(top_ratios(t.wetness.data()), left, right, middle);
  summarise(top_ratios(nullptr), left_all, right_all, middle_all);
  std::printf("top-particle density ratio, left wall / right wall / away from the walls: dry walls left out "
              "%.3f / %.3f / %.3f; every wall particle counted %.3f / %.3f / %.3f\n",
              left, right, middle, left_all, right_all, middle_all);
  // On the lattice the wet wall particles are the fluid continued: the same ratio to round-off.
  EXPECT_NEAR(left, middle, 1e-9);
  EXPECT_NEAR(right, middle, 1e-9);
  // The test tells the two apart: counting every wall particle lifts the contact line's ratio.
  EXPECT_GT(std::min(left_all, right_all) - middle_all, 0.05);
}

}  // namespace
