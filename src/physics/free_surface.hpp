#pragma once
// Free-surface detection (the paper's Appendix A, after Zheng et al.): the kernel density ratio
// plus two quadrant tests, and the hydrostatic reference p_s = rho g z, z being the vertical
// distance from a fluid particle to its nearest free-surface particle.
//
// A particle i is on the free surface if (1) it has no neighbour in its kernel support; or (2) its
// density ratio is at most 0.9 and either fs_pa = 1 or its neighbours fill at most 2 quadrants in
// both the axis-aligned and the diagonal partitions; or (3) its density ratio exceeds 0.9,
// fs_pa = 1 and a quadrant is empty in either partition. fs_pa = 1 where more than one neighbour
// is a free-surface particle: one of the previous detection, or one whose density ratio is at
// most 0.9 now (compressed fronts have free-surface particles with high density ratios, which
// the density test alone would miss). A bound on the density ratio of test (3), where given,
// leaves out the particles denser than it: beside an air pocket under a spacing across, a
// particle in a compressed cluster (density ratios 1.2-1.3) with one empty quadrant flips its
// flag from step to step, and its row between the interior one and p = 0 (docs/clean_pressure.md,
// "Kept: the Lobovsky file's surface particles at the pressure of their half spacing").
#include <cstdint>
#include <vector>

#include "core/kernel.hpp"
#include "core/neighbour_search.hpp"
#include "core/particles.hpp"
#include "physics/pair_geometry.hpp"

namespace isph {

struct FreeSurfaceParameters {
  double density_ratio_threshold = 0.9;
  // Test (3) flags only particles whose density ratio is at most this (CaseConfig::
  // surface_quadrant_density_max); 0: no bound.
  double quadrant_density_ratio_max = 0.0;
};

class FreeSurfaceDetector {
 public:
  explicit FreeSurfaceDetector(FreeSurfaceParameters params = {}) : params_(params) {}
  double density_ratio_threshold() const { return params_.density_ratio_threshold; }

  // Writes particles.density_ratio (fluid) and particles.free_surface (1 = free surface, walls 0).
  // lattice_sum is the full-neighbourhood kernel sum (lattice_kernel_sum). wall_wetness (per
  // wall particle, physics/wall_wetness.hpp; null: all wet) weighs the wall particles in the
  // density ratio, and only wall particles at least half wet fill a quadrant.
  void detect(Particles& particles, const PairGeometry& pairs,
              const CubicSpline2D& kernel, double lattice_sum, const double* wall_wetness = nullptr);

 private:
  FreeSurfaceParameters params_;
  std::vector<std::uint8_t> candidate_;
};

// Computes density ratios only (used where the free surface is not re-detected).
void compute_density_ratio(Particles& particles, const PairGeometry& pairs,
                           const CubicSpline2D& kernel, double lattice_sum, const double* wall_wetness = nullptr);

// Per fluid particle off the free surface, the share of the Dirichlet row p = 0 in its PPE row:
// 1 at a density ratio (particles.density_ratio, the one the source uses) at or below the
// detection threshold, 0 from threshold + band up, a cosine ramp between (0 on free-surface
// particles, whose row is the Dirichlet row itself). `share` has particles.n_fluid entries.
void surface_dirichlet_share(const Particles& particles, double threshold, double band, double* share);

// Per fluid particle, the pressure of the layer between a free-surface particle's centre and the
// surface dx/2 beyond it: rho g (dx / 2) max(0, n_y), n = -sum_j F_ij r_ij / |...| the outward
// normal (gravity along -y, g = -gravity_y); 0 off the free surface and where n is undefined.
// Where a Dirichlet share is given (surface_dirichlet_share; nullable), the particles of the band
// under the surface with a share above 0 get it too: the value their blended rows tend to.
// `pressure` has particles.n_fluid entries.
void surface_layer_pressure(const Particles& particles, const PairGeometry& pairs, double gravity_y,
                            const double* dirichlet_share, double* pressure);

// p_s = rho * g * z on fluid particles (0 on free-surface and wall particles), with g = -gravity_y.
class HydrostaticReference {
 public:
  void compute(Particles& particles, double gravity_y);
  // Per fluid particle, the distance to its nearest free-surface particle (0 on the surface;
  // infinite everywhere when there is no free surface), from the last compute().
  const std::vector<double>& surface_distance() const { return surface_distance_; }

 private:
  std::vector<std::uint32_t> surface_, cell_start_, cell_fill_;
  std::vector<std::uint32_t> cell_of_, sorted_;
  std::vector<std::uint32_t> query_start_, query_sorted_;  // particles below the surface, by cell
  std::vector<double> surface_distance_;
};

}  // namespace isph
