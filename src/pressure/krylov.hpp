#pragma once
// Preconditioned BiCGSTAB (van der Vorst 1992) with right preconditioning, for the
// non-symmetric PPE, and its preconditioners: Jacobi (the paper's baseline) and ILU(0).
// No allocation once warm: the preconditioners keep their arrays, the solver borrows its own.
#include <vector>

#include "core/workspace.hpp"
#include "pressure/sparse_matrix.hpp"

namespace isph {

class Preconditioner {
 public:
  virtual ~Preconditioner() = default;
  virtual void setup(const CsrMatrix& a) = 0;
  virtual void apply(const double* r, double* z) const = 0;
};

class JacobiPreconditioner final : public Preconditioner {
 public:
  void setup(const CsrMatrix& a) override;
  void apply(const double* r, double* z) const override;

 private:
  std::vector<double> inv_diag_;
};

// Incomplete LU factorisation with the sparsity pattern of A (no fill-in).
class Ilu0Preconditioner final : public Preconditioner {
 public:
  void setup(const CsrMatrix& a) override;
  void apply(const double* r, double* z) const override;

 private:
  const CsrMatrix* a_ = nullptr;
  std::vector<double> lu_;
  std::vector<std::uint32_t> position_;
};

struct SolveStats {
  int iterations = 0;
  double relative_residual = 0.0;
  bool converged = false;
};

// Solves A x = b to ||b - A x|| <= tolerance ||b||, starting from the x given. Its seven work
// vectors of a.rows are borrowed from `workspace` for the solve.
SolveStats bicgstab(const CsrMatrix& a, const Preconditioner& m, const double* b, double* x, double tolerance,
                    int max_iterations, Workspace& workspace);

}  // namespace isph
