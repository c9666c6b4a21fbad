#include "physics/conventional_operators.hpp"

#include <algorithm>
#include <cmath>

namespace isph {
namespace {
// The correction is applied where the smallest eigenvalue of M exceeds this: a half-space
// support (a flat free surface) has 1/2, a quarter space (a corner) about 1/4; a particle with
// a few neighbours in a line has nearly 0 and would get a wildly amplified gradient.
constexpr double kMinEigenvalue = 0.2;
}  // namespace

void ConventionalOperators::laplacian_coefficients(const OperatorContext& ctx, std::vector<double>& c) const {
  const std::size_t n = ctx.particles.size();
  const NeighbourList& list = ctx.list;
  if (c.size() < list.offset[n]) c.resize(list.index.size());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) c[k] = laplacian_coefficient(ctx, i, k);
}

void ConventionalOperators::prepare_gradient(const OperatorContext& ctx) {
  const std::size_t nf = ctx.particles.n_fluid;
  const NeighbourList& list = ctx.list;
  const PairGeometry& pg = ctx.pairs;
  const double vol = ctx.particles.volume();
  l_xx_.resize(nf); l_xy_.resize(nf); l_yy_.resize(nf);
  const double* x = ctx.particles.x.data();
  const double* y = ctx.particles.y.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nf; ++i) {
    // M = sum_j V_j (r_j - r_i) (x) grad_i W_ij = -sum_j V_j F_ij r_ij (x) r_ij
    double mxx = 0.0, mxy = 0.0, myy = 0.0;
    for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
      const std::uint32_t j = list.index[k];
      const double rx = x[i] - x[j], ry = y[i] - y[j];
      const double a = -vol * pg.f[k];
      mxx += a * rx * rx;
      mxy += a * rx * ry;
      myy += a * ry * ry;
    }
    const double det = mxx * myy - mxy * mxy;
    const double half_trace = 0.5 * (mxx + myy);
    const double lambda_min = half_trace - std::sqrt(std::max(half_trace * half_trace - det, 0.0));
    if (lambda_min < kMinEigenvalue) {
      l_xx_[i] = 1.0; l_xy_[i] = 0.0; l_yy_[i] = 1.0;
    } else {
      l_xx_[i] = myy / det; l_xy_[i] = -mxy / det; l_yy_[i] = mxx / det;
    }
  }
}

void ConventionalOperators::gradient(const OperatorContext& ctx, const double* f, double* gx, double* gy) const {
  const std::size_t nf = ctx.particles.n_fluid;
  const NeighbourList& list = ctx.list;
  const PairGeometry& pg = ctx.pairs;
  const double vol = ctx.particles.volume();
  const double* x = ctx.particles.x.data();
  const double* y = ctx.particles.y.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nf; ++i) {
    double sx = 0.0, sy = 0.0;
    const double fi = f[i];
    for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
      const std::uint32_t j = list.index[k];
      const double d = (f[j] - fi) * pg.f[k];
      sx += d * (x[i] - x[j]);
      sy += d * (y[i] - y[j]);
    }
    gx[i] = vol * (l_xx_[i] * sx + l_xy_[i] * sy);
    gy[i] = vol * (l_xy_[i] * sx + l_yy_[i] * sy);
  }
}

void ConventionalOperators::divergence(const OperatorContext& ctx, const double* u, const double* v,
                                       double* div) const {
  const std::size_t nf = ctx.particles.n_fluid;
  const NeighbourList& list = ctx.list;
  const PairGeometry& pg = ctx.pairs;
  const double vol = ctx.particles.volume();
  const double* x = ctx.particles.x.data();
  const double* y = ctx.particles.y.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nf; ++i) {
    double s = 0.0;
    for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
      const std::uint32_t j = list.index[k];
      s += pg.f[k] * ((u[j] - u[i]) * (x[i] - x[j]) + (v[j] - v[i]) * (y[i] - y[j]));
    }
    div[i] = vol * s;
  }
}

void ConventionalOperators::gradient_weights(const OperatorContext& ctx, std::size_t i, double* gx, double* gy) const {
  const NeighbourList& list = ctx.list;
  for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
    const std::size_t o = k - list.begin(i);
    double ax, ay;
    divergence_weight(ctx, i, k, ax, ay);
    gx[o] = l_xx_[i] * ax + l_xy_[i] * ay;
    gy[o] = l_xy_[i] * ax + l_yy_[i] * ay;
  }
}

}  // namespace isph
