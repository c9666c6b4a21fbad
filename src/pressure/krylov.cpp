#include "pressure/krylov.hpp"

#include <cmath>
#include <limits>

namespace isph {

void JacobiPreconditioner::setup(const CsrMatrix& a) {
  inv_diag_.resize(a.rows);
  for (std::size_t i = 0; i < a.rows; ++i) {
    const double d = a.val[a.diag[i]];
    inv_diag_[i] = d != 0.0 ? 1.0 / d : 1.0;
  }
}

void JacobiPreconditioner::apply(const double* r, double* z) const {
  const std::size_t n = inv_diag_.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) z[i] = inv_diag_[i] * r[i];
}

void Ilu0Preconditioner::setup(const CsrMatrix& a) {
  a_ = &a;
  const std::size_t n = a.rows;
  lu_.assign(a.val.begin(), a.val.begin() + a.nnz());
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  position_.assign(n, none);
  const std::uint32_t* rs = a.row_start.data();
  const std::uint32_t* col = a.col.data();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = rs[i]; k < rs[i + 1]; ++k) position_[col[k]] = k;
    for (std::uint32_t kk = rs[i]; kk < a.diag[i]; ++kk) {
      const std::uint32_t kc = col[kk];
      const double pivot = lu_[a.diag[kc]];
      const double factor = lu_[kk] / pivot;
      lu_[kk] = factor;
      for (std::uint32_t jj = a.diag[kc] + 1; jj < rs[kc + 1]; ++jj) {
        const std::uint32_t pos = position_[col[jj]];
        if (pos != none) lu_[pos] -= factor * lu_[jj];
      }
    }
    if (std::abs(lu_[a.diag[i]]) < 1e-300) lu_[a.diag[i]] = 1.0;
    for (std::uint32_t k = rs[i]; k < rs[i + 1]; ++k) position_[col[k]] = none;
  }
}

void Ilu0Preconditioner::apply(const double* r, double* z) const {
  const CsrMatrix& a = *a_;
  const std::size_t n = a.rows;
  const std::uint32_t* rs = a.row_start.data();
  const std::uint32_t* col = a.col.data();
  for (std::size_t i = 0; i < n; ++i) {
    double s = r[i];
    for (std::uint32_t k = rs[i]; k < a.diag[i]; ++k) s -= lu_[k] * z[col[k]];
    z[i] = s;
  }
  for (std::size_t i = n; i-- > 0;) {
    double s = z[i];
    for (std::uint32_t k = a.diag[i] + 1; k < rs[i + 1]; ++k) s -= lu_[k] * z[col[k]];
    z[i] = s / lu_[a.diag[i]];
  }
}

namespace {
void axpby(std::size_t n, double* y, const double* a, double alpha, const double* b, double beta) {
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) y[i] = alpha * a[i] + beta * b[i];
}
}  // namespace

SolveStats bicgstab(const CsrMatrix& a, const Preconditioner& m, const double* b, double* x, double tolerance,
                    int max_iterations, Workspace& workspace) {
  const std::size_t n = a.rows;
  // s = r - alpha v is formed in r's place: r is not read again before r = s - omega t.
  const Workspace::Lease work = workspace.borrow(7, n);
  double *const r = work[0], *const rhat = work[1], *const p = work[2], *const v = work[3], *const t = work[4],
                *const phat = work[5], *const shat = work[6];
  double* const s = r;
  SolveStats stats;
  const double bnorm = std::sqrt(dot(b, b, n));
  if (n == 0 || bnorm == 0.0) {
    for (std::size_t i = 0; i < n; ++i) x[i] = 0.0;
    stats.converged = true;
    return stats;
  }
  a.multiply(x, r);
  axpby(n, r, b, 1.0, r, -1.0);
  double rnorm = std::sqrt(dot(r, r, n));
  stats.relative_residual = rnorm / bnorm;
  if (stats.relative_residual <= tolerance) { stats.converged = true; return stats; }

  auto restart = [&] {
    for (std::size_t i = 0; i < n; ++i) { rhat[i] = r[i]; p[i] = 0.0; v[i] = 0.0; }
  };
  restart();
  double rho = 1.0, alpha = 1.0, omega = 1.0;
  for (int it = 1; it <= max_iterations; ++it) {
    double rho_new = dot(rhat, r, n);
    if (std::abs(rho_new) < 1e-300 * bnorm) {  // breakdown: restart from the current residual
      restart();
      rho = alpha = omega = 1.0;
      rho_new = dot(rhat, r, n);
    }
    const double beta = (rho_new / rho) * (alpha / omega);
    rho = rho_new;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) p[i] = r[i] + beta * (p[i] - omega * v[i]);
    m.apply(p, phat);
    a.multiply(phat, v);
    alpha = rho / dot(rhat, v, n);
    axpby(n, s, r, 1.0, v, -alpha);
    const double snorm = std::sqrt(dot(s, s, n));
    stats.iterations = it;
    if (snorm <= tolerance * bnorm) {
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) x[i] += alpha * phat[i];
      stats.relative_residual = snorm / bnorm;
      stats.converged = true;
      return stats;
    }
    m.apply(s, shat);
    a.multiply(shat, t);
    const double tt = dot(t, t, n);
    omega = tt > 0.0 ? dot(t, s, n) / tt : 0.0;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      x[i] += alpha * phat[i] + omega * shat[i];
      r[i] = s[i] - omega * t[i];
    }
    rnorm = std::sqrt(dot(r, r, n));
    stats.relative_residual = rnorm / bnorm;
    if (!std::isfinite(rnorm)) return stats;
    if (stats.relative_residual <= tolerance) { stats.converged = true; return stats; }
    if (omega == 0.0) { restart(); rho = alpha = omega = 1.0; }
  }
  return stats;
}

}  // namespace isph
