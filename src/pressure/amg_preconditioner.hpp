#pragma once
// Algebraic multigrid preconditioner: one V-cycle on the hierarchy of hypre's BoomerAMG (Debian's
// libhypre-dev) per application, inside the project's BiCGSTAB (the PPE matrix is not symmetric:
// wall rows and the cq operators). hypre builds the hierarchy (coarse grids, interpolation,
// coarse matrices); the V-cycle on it is this project's, because Debian's hypre runs on one thread:
// V(1, 1) with one forward hybrid Gauss-Seidel sweep down and one up (Gauss-Seidel within each of
// a number of blocks of rows fixed by the level's size, Jacobi between them, so that it runs on
// every thread and gives the same result on any number of them), the PPE's wall rows swept after
// the fluid's, and the coarsest level solved exactly (LU), as hypre's own cycle does it with these
// options. The multigrid hierarchy costs several V-cycles to build, so it can be kept
// for a number of steps: a hierarchy built from an earlier step's matrix of the same size is still
// a valid preconditioner of this step's matrix (BiCGSTAB iterates on the current matrix; an older
// hierarchy only costs iterations). The PPE's unknowns change from step to step (free-surface
// particles leave and join the system), so the PPE gives AMG a system in a fixed space, one row
// per particle, the particles outside the system having placeholder rows x = 0, which decouple
// (PpeLayout::every_particle). A change of that space (particles added or renumbered) forces a
// new hierarchy.
//
// hypre's matrix is the caller's matrix itself where each row has its diagonal entry first (hypre's
// layout, and the PPE's every_particle layout): no copy. Other matrices are copied, with the
// diagonal moved to the front. The matrix passed to setup must stay in place, unchanged, until
// the last apply before the next setup.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "pressure/krylov.hpp"

namespace isph {

struct AmgParameters {
  // Solves between two builds of the hierarchy (1: a new hierarchy every solve).
  int setup_interval = 10;
};

class AmgPreconditioner final : public Preconditioner {
 public:
  explicit AmgPreconditioner(AmgParameters params = {});
  ~AmgPreconditioner() override;
  AmgPreconditioner(const AmgPreconditioner&) = delete;
  AmgPreconditioner& operator=(const AmgPreconditioner&) = delete;

  void setup(const CsrMatrix& a) override;
  // The finest level's rows from `first` on are swept after the others in each Gauss-Seidel
  // sweep (the PPE's wall rows; none by default).
  void sweep_last(std::size_t first) { late_rows_ = first; }
  // The particles were renumbered: the next setup builds a new hierarchy.
  void invalidate() { solves_since_setup_ = params_.setup_interval; }
  // The next setup builds a new hierarchy: nothing of the earlier solves carries over to it.
  bool rebuilds_next() const { return setups_ == 0 || solves_since_setup_ >= params_.setup_interval; }
  void apply(const double* r, double* z) const override;

  int setups() const { return setups_; }  // hierarchies built so far

 private:
  struct Hypre;  // hypre's handles, kept out of this header
  AmgParameters params_;
  std::unique_ptr<Hypre> hypre_;
  std::size_t late_rows_ = SIZE_MAX;  // sweep_last()
  int solves_since_setup_ = 0;
  int setups_ = 0;
};

}  // namespace isph
