#pragma once
// Particle shifting of the Fickian type (Lind et al. 2012, with the diffusion coefficient of
// Skillen et al. 2013): delta r_i = -D_i grad C_i,
//   D_i = A h max(|u_i|, f U_max) dt + B max(p_i, 0) dt^2 / rho,
// with the floor f U_max a fraction of the largest fluid speed (Xu et al. 2009 scale the shift
// with U_max alone). Skillen's |u_i| vanishes at stagnation points, where particles cluster: after
// a dam break's impact the fluid pressed against the wall under the sensors held density ratios of
// 1.1-1.35, whose PPE sources shifted the whole wall pressure from one step to the next. The
// pressure term is the displacement over one step of the part that the symmetric pressure gradient
// -(1/rho) sum_j V_j (p_i + p_j) grad W_ij adds to the difference form this solver uses,
// -(2 p_i / rho) sum_j V_j grad W_ij (B = 2), a repulsion where particles crowd, strongest where
// the pressure is high and nothing at the free surface; it acts as a shift and not as a force, so
// the projection stays the one of the difference form (the symmetric form as the solver's gradient
// diverged on the Lobovsky case). Off by default (B = 0); the Lobovsky case file sets B = 20
// (README, "Clean pressure"). The floor is off by default (f = 0)
// and set by the sloshing and solitary-wave case files, where it was measured to help: on the
// Lobovsky dam break it also smoothed sensor 1, but the cq run's volume error rose to 1.24 % and
// a freshly trained network's guarded hybrid gained 7.5 % energy (README). The anti-clustering
// term grad C_i = sum_j V_j (1 + R (W_ij / W(dx))^4) grad_i W_ij, R = 0.2. On free-surface
// particles and their neighbours only the component tangential to the surface is kept (Lind et
// al. 2012; the normal is the direction of sum_j V_j grad_i W_ij, which the truncated support
// dominates). Shifting the surface particles is what keeps the surface ordered: without it the
// surface row of a swaying tank scattered into a band several dx thick within a few periods and
// the wall pressure grew spikes (README, "Clean pressure"). The shift is capped at
// max_shift * dx. Velocities are not re-interpolated to the shifted positions: the first-order
// Taylor correction of Lind et al. was tried and injected energy at dam-break impacts (the
// Lobovsky run at H/dx = 30 blew up with it and completes without it).
#include "core/kernel.hpp"
#include "core/neighbour_search.hpp"
#include "core/particles.hpp"
#include "core/workspace.hpp"
#include "physics/pair_geometry.hpp"

namespace isph {

struct ShiftingParameters {
  bool enabled = true;
  double coefficient = 2.0;  // A
  double speed_floor = 0.0;  // f
  double pressure_coefficient = 0.0;  // B (2: one step of the symmetric gradient's repulsion)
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

  // Shifts fluid particles of ctx.particles (positions and velocities are modified in place); the
  // shifts are borrowed from `workspace` until they are applied.
  void apply(Particles& particles, const PairGeometry& pairs, double dt, Workspace& workspace) const;

 private:
  ShiftingParameters params_;
  double h_, w_dx_;
};

}  // namespace isph
