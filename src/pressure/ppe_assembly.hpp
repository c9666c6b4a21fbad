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
//
// Two layouts of the rows (PpeLayout): one row per unknown, or one row per particle, the particles
// whose pressure is prescribed then having the placeholder row x = 0 (their pressure is
// prescribed(i)). The second is a space that stays the same from step to step, as a multigrid
// hierarchy kept over several steps needs, with the diagonal entry first in each row, which is
// hypre's layout: hypre works on the matrix itself (amg_preconditioner.hpp).
//
// Two contents (PpeContents): the whole system, or what the network alone needs (pressure = "gnn"
// with no correction after the prediction): gamma, which particles are prescribed, the wall rows
// of Eq. (20), which give the walls their pressure from the fluid's, and the floating groups. The
// fluid rows are then formed one at a time, for the floating test and the wall rows' scale, and
// not kept: only their diagonal is stored, and the system cannot be solved or its residual taken.
#include <cstdint>
#include <vector>

#include "core/neighbour_search.hpp"
#include "core/particles.hpp"
#include "physics/conventional_operators.hpp"
#include "physics/pair_geometry.hpp"
#include "physics/wall_mirror.hpp"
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
  // Given (all three): a wall row takes the fluid pressure at the wall particle's mirror image,
  // r_w + o with o = (wall_mirror_x, wall_mirror_y)[i - n_fluid], continued across the face along
  // the normal, p_w = sum_j s_j p_j - rho0 (g - a_w).o (physics/wall_mirror.hpp), where its
  // stencil applies; Eq. (20) over the wall particle's own neighbours where not, and everywhere
  // when nullptr. The normal-velocity term above comes from the own neighbours either way.
  const WallMirrorStencils* wall_mirror = nullptr;
  const double* wall_mirror_x = nullptr;
  const double* wall_mirror_y = nullptr;
};

enum class PpeContents {
  whole,          // every row
  network_inputs  // gamma, the prescribed particles, the wall rows and the floating groups (above)
};

enum class PpeLayout {
  unknowns,       // a row per unknown; columns in increasing order
  every_particle  // a row per particle, in particle order; the diagonal entry first, then the
                  // other columns in increasing order; placeholder rows x = 0 where prescribed
};

class PpeSystem {
 public:
  static constexpr std::uint32_t no_row = 0xffffffffu;

  void set_layout(PpeLayout layout) { layout_ = layout; }  // from the next assembly on
  void assemble(const PpeInputs& in, PpeContents contents = PpeContents::whole);
  // Whether the last assembly holds the whole system (it can be solved and its residual taken).
  bool whole() const { return contents_ == PpeContents::whole; }

  const CsrMatrix& matrix() const { return a_; }
  const std::vector<double>& rhs() const { return b_; }
  std::size_t rows() const { return a_.rows; }
  std::size_t unknowns() const { return unknowns_; }  // the rows that are not placeholders
  // Row of particle i: no_row where the pressure is prescribed (prescribed(i)), except in the
  // every_particle layout, where it is i.
  std::uint32_t row_of(std::size_t i) const { return row_of_[i]; }
  // Whether particle i's pressure is prescribed (not an unknown), and its value then.
  bool is_prescribed(std::size_t i) const { return !unknown_[i]; }
  double prescribed(std::size_t i) const { return prescribed_.empty() ? 0.0 : prescribed_[i]; }
  std::uint32_t particle_of(std::size_t row) const { return particle_of_[row]; }
  // Source term gamma on fluid particles (0 on free-surface particles), Eq. (9).
  const std::vector<double>& gamma() const { return gamma_; }
  // Fluid particles whose pressure no Dirichlet condition reached (set to zero, see above).
  const std::vector<std::uint32_t>& floating_particles() const { return floating_; }

 private:
  PpeLayout layout_ = PpeLayout::unknowns;
  PpeContents contents_ = PpeContents::whole;
  CsrMatrix a_;
  std::vector<double> b_, gamma_;
  std::vector<std::uint32_t> row_of_, particle_of_;
  std::vector<std::uint8_t> unknown_;  // by particle
  std::size_t unknowns_ = 0;
  std::vector<double> wall_weight_sum_;  // by wall particle (index i - n_fluid)
  std::vector<double> prescribed_;  // the pressure of the particles without a row; empty: all 0
  std::vector<std::uint32_t> floating_;
  std::vector<std::uint8_t> reached_;  // by row, pin_floating_groups's search
  // Whether particle i's row is stored with all its entries: every row of the whole system; of
  // the network's inputs, the wall and placeholder rows (a fluid row keeps its diagonal alone).
  bool row_stored(std::size_t i, std::size_t n_fluid) const { return whole() || i >= n_fluid || !unknown_[i]; }
  // Finds the floating groups from the rows marked anchored in reached_, and pins their fluid rows.
  void pin_floating_groups(const NeighbourList& list, std::size_t n_fluid);
};

}  // namespace isph
