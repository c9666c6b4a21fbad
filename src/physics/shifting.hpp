#pragma once
// Particle shifting of the Fickian type (Lind et al. 2012, with the diffusion coefficient of
// Skillen et al. 2013): delta r_i = -D_i grad C_i, D_i = A h |u_i| dt, with the anti-clustering
// term grad C_i = sum_j V_j (1 + R (W_ij / W(dx))^4) grad_i W_ij, R = 0.2. Free-surface
// particles are not shifted (their kernel support is truncated, so grad C is dominated by the
// missing neighbours; shifting them along the surface with a noisy velocity gradient injected
// energy in thin dam-break fronts); on their neighbours the component normal to the surface is
// removed (the normal is the direction of -sum_j V_j grad_i W_ij). The shift is capped at
// max_shift * dx. Velocities are not re-interpolated to the shifted positions: the first-order
// Taylor correction of Lind et al. was tried and injected energy at dam-break impacts (the
// Lobovsky run at H/dx = 30 blew up with it and completes without it).
#include <vector>

#include "core/kernel.hpp"
#include "core/neighbour_search.hpp"
#include "core/particles.hpp"
#include "physics/pair_geometry.hpp"

namespace isph {

struct ShiftingParameters {
  bool enabled = true;
  double coefficient = 2.0;  // A
  double tensile = 0.2;      // R
  double max_shift = 0.2;    // in units of dx
};

class ParticleShifting {
 public:
  ParticleShifting(ShiftingParameters params, const CubicSpline2D& kernel, double dx);

  // Shifts fluid particles of ctx.particles (positions and velocities are modified in place).
  void apply(Particles& particles, const NeighbourList& list, const PairGeometry& pairs, double dt);

 private:
  ShiftingParameters params_;
  double h_, w_dx_;
  std::vector<double> sx_, sy_;
};

}  // namespace isph
