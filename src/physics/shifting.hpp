#pragma once
// Particle shifting of the Fickian type (Lind et al. 2012, with the diffusion coefficient of
// Skillen et al. 2013): delta r_i = -D_i grad C_i, D_i = A h |u_i| dt, with the anti-clustering
// term grad C_i = sum_j V_j (1 + R (W_ij / W(dx))^4) grad_i W_ij, R = 0.2. On free-surface
// particles and their neighbours only the component tangential to the surface is kept (Lind et
// al. 2012; the normal is the direction of sum_j V_j grad_i W_ij, which the truncated support
// dominates). Shifting the surface particles is what keeps the surface ordered: without it the
// surface row of a swaying tank scattered into a band several dx thick within a few periods and
// the wall pressure grew spikes (README, "Clean pressure"). The shift is capped at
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
  bool free_surface = true;  // shift free-surface particles along the surface
  double tensile = 0.2;      // R
  double max_shift = 0.2;    // in units of dx
  // The cap on a free-surface particle's shift, in units of dx: a limiter, named as such in the
  // README. At a dam-break front tip the tangential shift reaches the 0.2 dx cap every step and
  // carried the tip forward (the Martin-Moyce front led the experiment by 20 % instead of 9-19 %);
  // 0.02 dx keeps the surface of the swaying tank ordered (its shifts are smaller) and the front
  // where it was.
  double max_surface_shift = 0.02;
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
