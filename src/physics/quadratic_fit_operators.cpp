#include "physics/quadratic_fit_operators.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

namespace isph {
namespace {

constexpr double kMinPivotRatio = 1e-6;
// The largest sum of negative Laplacian pair weights, relative to the sum of the positive ones.
constexpr double kMaxNegativeWeightRatio = 0.25;

// The Taylor basis in coordinates scaled by h: x, y and the second derivatives' terms (N = 5),
// then the third-order terms (N = 9).
template <int N>
Eigen::Matrix<double, N, 1> basis(double x, double y) {
  static_assert(N == 5 || N == 9);
  Eigen::Matrix<double, N, 1> p;
  p(0) = x; p(1) = y; p(2) = 0.5 * x * x; p(3) = x * y; p(4) = 0.5 * y * y;
  if constexpr (N == 9) {
    p(5) = x * x * x / 6.0; p(6) = 0.5 * x * x * y; p(7) = 0.5 * x * y * y; p(8) = y * y * y / 6.0;
  }
  return p;
}

using Vec9 = Eigen::Matrix<double, 9, 1>;

// What both fits of particle i need: the cubic basis at each pair (the quadratic basis is its
// first five entries) and the lower triangle of sum_k w_k p_k p_k^T (the quadratic fit's moments
// are its top-left 5 x 5 block), summed in the pairs' order.
struct RowMoments {
  std::vector<Vec9, Eigen::aligned_allocator<Vec9>> basis;  // per pair of the row
  std::vector<double> w;                                     // the pairs' kernel values
  Eigen::Matrix<double, 9, 9> a;
};

void row_moments(const Particles& P, const NeighbourList& list, const PairGeometry& pg, std::size_t i, double h,
                 RowMoments& m) {
  const std::uint32_t b = list.begin(i), e = list.end(i);
  m.basis.resize(e - b);
  m.w.resize(e - b);
  m.a.setZero();
  for (std::uint32_t k = b; k < e; ++k) {
    const std::uint32_t j = list.index[k];
    // d_ij = r_j - r_i, written as -(r_i - r_j): the same value to the last bit.
    const double rx = P.x[i] - P.x[j], ry = P.y[i] - P.y[j];
    const Vec9& p = m.basis[k - b] = basis<9>(-rx / h, -ry / h);
    const double w = m.w[k - b] = pg.w(rx, ry);
    const Vec9 wp = w * p;
    // a += w p p^T, its lower triangle only: the LDLT reads nothing else.
    for (int c = 0; c < 9; ++c)
      for (int r = c; r < 9; ++r) m.a(r, c) += wp(r) * p(c);
  }
}

// Weighted least-squares fit with N unknowns at particle i, from its row moments. The weight of
// pair k in derivative m is (A^-1 p_k w_k)_m = (A^-1 e_m) . p_k w_k (A is symmetric), so one solve
// per derivative wanted gives all its pair weights. Writes the gradient (if gx) and the Laplacian
// (if lap) weights; false, writing nothing, if the neighbourhood does not determine the N unknowns
// or if the Laplacian's negative pair weights sum to more than kMaxNegativeWeightRatio of its
// positive ones.
template <int N>
bool taylor_fit(const NeighbourList& list, std::size_t i, double h, const RowMoments& m,
                double* gx, double* gy, double* lap) {
  using Vec = Eigen::Matrix<double, N, 1>;
  const std::uint32_t b = list.begin(i), e = list.end(i);
  if (m.basis.size() < std::size_t(N + N / 3 + 1)) return false;  // 7 for the quadratic fit, 13 for the cubic
  const Eigen::Matrix<double, N, N> a = m.a.template topLeftCorner<N, N>();
  const Eigen::LDLT<Eigen::Matrix<double, N, N>> ldlt(a);
  const auto d = ldlt.vectorD().cwiseAbs();
  if (ldlt.info() != Eigen::Success || !(d.minCoeff() > kMinPivotRatio * d.maxCoeff())) return false;
  Vec zx = Vec::Zero(), zy = Vec::Zero(), zl = Vec::Zero();
  if (gx) {
    zx = ldlt.solve(Vec::Unit(0)) / h;
    zy = ldlt.solve(Vec::Unit(1)) / h;
  }
  if (lap) zl = ldlt.solve(Vec::Unit(2) + Vec::Unit(4)) / (h * h);
  if (lap) {  // a row far from an M-matrix lets the PPE amplify particle noise
    double positive = 0.0, negative = 0.0;
    for (std::uint32_t k = b; k < e; ++k) {
      const Vec p = m.basis[k - b].template head<N>();
      const double c = zl.dot(p) * m.w[k - b];
      (c > 0.0 ? positive : negative) += std::abs(c);
    }
    if (negative > kMaxNegativeWeightRatio * positive) return false;
  }
  for (std::uint32_t k = b; k < e; ++k) {
    const std::size_t o = k - b;
    const Vec p = Vec(m.basis[o].template head<N>()) * m.w[o];
    if (gx) { gx[o] = zx.dot(p); gy[o] = zy.dot(p); }
    if (lap) lap[o] = zl.dot(p);
  }
  return true;
}

}  // namespace

void QuadraticFitOperators::mark_surface_band(const OperatorContext& ctx) {
  const Particles& P = ctx.particles;
  const NeighbourList& list = ctx.list;
  const std::size_t nf = P.n_fluid;
  band_.assign(P.free_surface.begin(), P.free_surface.begin() + static_cast<std::ptrdiff_t>(nf));
  for (int hop = 0; hop < kSurfaceBandHops; ++hop) {
    next_band_ = band_;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < nf; ++i) {
      if (band_[i]) continue;
      for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
        const std::uint32_t j = list.index[k];
        if (j < nf && band_[j]) { next_band_[i] = 1; break; }
      }
    }
    band_.swap(next_band_);
  }
}

void QuadraticFitOperators::prepare(const OperatorContext& ctx, const ConventionalOperators& conventional) {
  const Particles& P = ctx.particles;
  const NeighbourList& list = ctx.list;
  const PairGeometry& pg = ctx.pairs;
  const std::size_t nf = P.n_fluid, pairs = list.offset[P.size()];
  // Every fluid row's pairs are written below, and nothing reads the wall rows' slots or those
  // past a row's end.
  for (auto* a : {&gx_, &gy_, &lap_}) resize_for_overwrite(*a, pairs);
  fit_.assign(nf, Fit::second_order);
  conventional_ = &conventional;
  mark_surface_band(ctx);
  const double h = h_;
  std::size_t fallbacks = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : fallbacks)
  for (std::size_t i = 0; i < nf; ++i) {
    const std::uint32_t b = list.begin(i), e = list.end(i);
    double* gx = gx_.data() + b;
    double* gy = gy_.data() + b;
    double* lap = lap_.data() + b;
    if (!band_[i]) {
      thread_local RowMoments moments;
      row_moments(P, list, pg, i, h, moments);
      if (taylor_fit<5>(list, i, h, moments, gx, gy, lap)) {
        taylor_fit<9>(list, i, h, moments, nullptr, nullptr, lap);  // keeps the quadratic one if undetermined
        continue;
      }
    }
    fit_[i] = band_[i] ? Fit::surface_band : Fit::ill_conditioned;
    if (!band_[i]) ++fallbacks;
    conventional.gradient_weights(ctx, i, gx, gy);
    for (std::uint32_t k = b; k < e; ++k) lap[k - b] = conventional.laplacian_coefficient(ctx, i, k);
  }
  fallbacks_ = fallbacks;
}

void QuadraticFitOperators::gradient(const OperatorContext& ctx, const double* f, double* gx, double* gy) const {
  const NeighbourList& list = ctx.list;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < ctx.particles.n_fluid; ++i) {
    double sx = 0.0, sy = 0.0;
    for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
      const double d = f[list.index[k]] - f[i];
      sx += gx_[k] * d;
      sy += gy_[k] * d;
    }
    gx[i] = sx;
    gy[i] = sy;
  }
}

void QuadraticFitOperators::divergence(const OperatorContext& ctx, const double* u, const double* v, double* div) const {
  const NeighbourList& list = ctx.list;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < ctx.particles.n_fluid; ++i) {
    double s = 0.0;
    // A fitted row's divergence weights are its gradient weights; the others take the
    // conventional divergence (uncorrected), formed pair by pair rather than stored.
    if (fit_[i] == Fit::second_order) {
      for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
        const std::uint32_t j = list.index[k];
        s += gx_[k] * (u[j] - u[i]) + gy_[k] * (v[j] - v[i]);
      }
    } else {
      const ConventionalOperators& conventional = *conventional_;
      for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
        const std::uint32_t j = list.index[k];
        double dx, dy;
        conventional.divergence_weight(ctx, i, k, dx, dy);
        s += dx * (u[j] - u[i]) + dy * (v[j] - v[i]);
      }
    }
    div[i] = s;
  }
}

void QuadraticFitOperators::laplacian(const OperatorContext& ctx, const double* f, double* lap) const {
  const NeighbourList& list = ctx.list;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < ctx.particles.n_fluid; ++i) {
    double s = 0.0;
    for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) s += lap_[k] * (f[list.index[k]] - f[i]);
    lap[i] = s;
  }
}

}  // namespace isph
