#pragma once
// Assembly of the pressure Poisson equation, Eq. (9) of the paper, with the wall pressure of
// Eq. (20) as extra rows of the same system (solved implicitly with the fluid pressure):
//   interior fluid i:   -sum_j c_ij (p_j - p_i) = -gamma_i / dt,
//        gamma_i = alpha rho0 (1 - rho*_i/rho0) / dt + (1 - alpha) rho0 div u*_i
//   free-surface fluid: p_i = 0, or the given surface pressure (Dirichlet; not an unknown)
//   fluid i with a Dirichlet share s_i (a band under the surface, optional): the interior row's
//        off-diagonal entries and right-hand side times (1 - s_i), its diagonal d_i kept, and
//        s_i d_i T_i added to the right-hand side, T_i the given surface pressure (0 without)
//   wall particle w with fluid neighbours f:
//        p_w - sum_f W_wf p_f / sum_f W_wf = rho0 (g - a_w) . sum_f (r_w - r_f) W_wf / sum_f W_wf
//        (optionally plus sum_f W_wf [-rho0 d_n (u*_f - u*_w).n / dt] / sum_f W_wf, the normal-velocity
//        term of PpeInputs::u_star below)
//   wall particle without fluid neighbours: p_w = 0 (not an unknown)
// Wall rows are scaled by the mean fluid diagonal so that both kinds of rows weigh alike in the
// residual norm.
//
// A group of unknowns that no Dirichlet value reaches (a droplet of particles that the free-surface
// test calls interior, resting on a wall) makes the system singular. Such groups are found each
// step (no row of the group is strictly diagonally dominant); their fluid particles get p = 0 like
// free-surface particles and are reported by floating_particles().
#include <cstdint>
#include <vector>

#include "core/neighbour_search.hpp"
#include "core/particles.hpp"
#include "physics/conventional_operators.hpp"
#include "physics/pair_geometry.hpp"
#include "pressure/sparse_matrix.hpp"

namespace isph {

struct PpeInputs {
  const Particles& particles;  // free_surface and density_ratio valid at the current positions
  const PairGeometry& pairs;           // the interacting pairs (pairs.neighbours)
  // Per-pair Laplacian coefficients c_ij, indexed like pairs.neighbours (the cq scheme's fits);
  // nullptr: the conventional ones, formed pair by pair by `conventional` as the rows are built.
  const double* laplacian;
  const ConventionalOperators& conventional;
  const double* divergence;              // div u* on fluid particles
  double dt;
  double alpha;
  double gravity_x, gravity_y;
  // Per fluid particle, the density ratio it has at rest (below 1 under a free surface), the
  // reference of the density-error share of the source; nullptr: 1 everywhere.
  const double* density_reference = nullptr;
  // Per fluid particle, the share s in [0, 1] of the Dirichlet row p = T (T the surface pressure
  // below, 0 without one) in a row off the free surface: (1 - s) times the interior row, with the
  // diagonal d kept, plus s d T on the right-hand side, so that s = 1 gives p = T
  // (CaseConfig::surface_blend); nullptr: 0 everywhere.
  const double* dirichlet_share = nullptr;
  // Per fluid particle, the pressure prescribed where it is on the free surface, and the value a
  // blended row tends to; nullptr: 0.
  const double* surface_pressure = nullptr;
  // Where all four are given: u* on every particle, and per wall particle (index i - n_fluid) the
  // unit normal into the fluid. The wall row then adds, per fluid neighbour f, the pressure step
  // -rho0 d_n (u*_f - u*_w).n / dt across d_n = (r_f - r_w).n that the projection needs to bring
  // the normal velocity relative to the wall to zero (the Neumann condition of the projection).
  const double* u_star = nullptr;
  const double* v_star = nullptr;
  const double* wall_normal_x = nullptr;
  const double* wall_normal_y = nullptr;
  double normal_velocity_share = 1.0;  // the share of that step the wall rows carry
};

class PpeSystem {
 public:
  static constexpr std::uint32_t no_row = 0xffffffffu;

  void assemble(const PpeInputs& in);

  const CsrMatrix& matrix() const { return a_; }
  const std::vector<double>& rhs() const { return b_; }
  std::size_t unknowns() const { return a_.rows; }
  // Row of particle i, or no_row where the pressure is prescribed (prescribed(i)).
  std::uint32_t row_of(std::size_t i) const { return row_of_[i]; }
  double prescribed(std::size_t i) const { return prescribed_.empty() ? 0.0 : prescribed_[i]; }
  std::uint32_t particle_of(std::size_t row) const { return particle_of_[row]; }
  const std::vector<std::uint32_t>& particle_map() const { return particle_of_; }  // by row
  // Source term gamma on fluid particles (0 on free-surface particles), Eq. (9).
  const std::vector<double>& gamma() const { return gamma_; }
  // Fluid particles whose pressure no Dirichlet condition reached (set to zero, see above).
  const std::vector<std::uint32_t>& floating_particles() const { return floating_; }

 private:
  CsrMatrix a_;
  std::vector<double> b_, gamma_;
  std::vector<std::uint32_t> row_of_, particle_of_;
  std::vector<double> wall_weight_sum_;  // by wall particle (index i - n_fluid)
  std::vector<double> prescribed_;  // the pressure of the particles without a row; empty: all 0
  std::vector<std::uint32_t> floating_, component_, stack_;
  void pin_floating_groups(std::size_t n_fluid);
};

}  // namespace isph
