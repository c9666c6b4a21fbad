// Operators on scattered particles: the quadratic-fit (cq) operators are exact for quadratic
// fields on lattices jittered by 0, 10 and 30 % of dx, and converge at second order on a smooth
// field; the conventional operators' orders are printed beside them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "core/kernel.hpp"
#include "core/neighbour_search.hpp"
#include "physics/conventional_operators.hpp"
#include "physics/pair_geometry.hpp"
#include "physics/quadratic_fit_operators.hpp"

using namespace isph;

namespace {

struct Cloud {
  Particles P;
  PairGeometry pairs;
  std::vector<char> interior;  // at least one kernel support from the edge of the unit square
  double h = 0.0;
};

// A jittered lattice on the unit square, every particle fluid.
Cloud make_cloud(int n, double jitter, unsigned seed) {
  Cloud c;
  const double dx = 1.0 / n;
  c.h = 1.3 * dx;
  c.P.dx = dx;
  c.P.density = 1000.0;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) c.P.add((i + 0.5) * dx + jitter * dx * u(rng), (j + 0.5) * dx + jitter * dx * u(rng),
                                        ParticleKind::fluid);
  const CubicSpline2D kernel(c.h);
  NeighbourSearch search({-dx, -dx, 1.0 + dx, 1.0 + dx}, kernel.support());
  search.build(c.P, kernel.support());
  c.pairs.compute(c.P, search, kernel);
  const double m = kernel.support();
  for (std::size_t i = 0; i < c.P.size(); ++i)
    c.interior.push_back(c.P.x[i] > m && c.P.x[i] < 1 - m && c.P.y[i] > m && c.P.y[i] < 1 - m);
  return c;
}

// Both schemes' operators at the cloud's current geometry and free-surface flags.
struct Operators {
  ConventionalOperators conv;
  QuadraticFitOperators cq;
  std::vector<double> coeff;  // conventional Laplacian per pair
  Operators(const OperatorContext& ctx, double h) : conv(h), cq(h) {
    conv.laplacian_coefficients(ctx, coeff);
    conv.prepare_gradient(ctx);
    cq.prepare(ctx, conv);
  }
};

struct Errors {
  double gradient = 0.0, laplacian = 0.0;  // largest over interior particles
};

template <class F, class Fx, class Fy, class L>
std::pair<Errors, Errors> errors(Cloud& c, F f, Fx fx, Fy fy, L lap) {
  const std::size_t n = c.P.size();
  std::vector<double> v(n), gx(n), gy(n), l(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = f(c.P.x[i], c.P.y[i]);
  const OperatorContext ctx{c.P, c.pairs};
  const Operators ops(ctx, c.h);
  const ConventionalOperators& conv = ops.conv;
  const QuadraticFitOperators& cq = ops.cq;
  const std::vector<double>& coeff = ops.coeff;
  Errors e_cq, e_conv;
  auto measure = [&](Errors& e) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!c.interior[i]) continue;
      const double x = c.P.x[i], y = c.P.y[i];
      e.gradient = std::max({e.gradient, std::abs(gx[i] - fx(x, y)), std::abs(gy[i] - fy(x, y))});
      e.laplacian = std::max(e.laplacian, std::abs(l[i] - lap(x, y)));
    }
  };
  cq.gradient(ctx, v.data(), gx.data(), gy.data());
  cq.laplacian(ctx, v.data(), l.data());
  measure(e_cq);
  conv.gradient(ctx, v.data(), gx.data(), gy.data());
  for (std::size_t i = 0; i < n; ++i) {
    double s = 0.0;
    const NeighbourList& list = c.pairs.neighbours;
    for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) s += coeff[k] * (v[list.index[k]] - v[i]);
    l[i] = s;
  }
  measure(e_conv);
  return {e_cq, e_conv};
}

}  // namespace

TEST(QuadraticFitOperators, ExactForQuadraticFieldsOnJitteredLattices) {
  auto f = [](double x, double y) { return 1.0 + 2.0 * x - 3.0 * y + 0.5 * x * x + 0.7 * x * y - 1.1 * y * y; };
  auto fx = [](double x, double y) { return 2.0 + x + 0.7 * y; };
  auto fy = [](double x, double y) { return -3.0 + 0.7 * x - 2.2 * y; };
  auto lap = [](double, double) { return 1.0 - 2.2; };
  for (double jitter : {0.0, 0.1, 0.3}) {
    Cloud c = make_cloud(30, jitter, 7);
    const auto [cq, conv] = errors(c, f, fx, fy, lap);
    std::printf("jitter %3.0f %% of dx: cq max error gradient %.2e, Laplacian %.2e; conventional %.2e, %.2e\n",
                100 * jitter, cq.gradient, cq.laplacian, conv.gradient, conv.laplacian);
    // Round-off: the fit solves a 5 x 5 system in coordinates scaled by h; its pivots stay within a
    // few orders of magnitude, so errors of 1e-9 of the field's derivatives (order 1) are round-off.
    EXPECT_LT(cq.gradient, 1e-9);
    EXPECT_LT(cq.laplacian, 1e-9);
  }
}

TEST(QuadraticFitOperators, DivergenceExactForQuadraticVelocityFields) {
  Cloud c = make_cloud(30, 0.3, 5);
  const std::size_t n = c.P.size();
  std::vector<double> u(n), v(n), div(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = c.P.x[i], y = c.P.y[i];
    u[i] = 0.3 + x * x - 2.0 * x * y;  // div = (2x - 2y) + (2y + 3) = 2x + 3
    v[i] = -0.1 + y * y + 3.0 * y;
  }
  const OperatorContext ctx{c.P, c.pairs};
  Operators(ctx, c.h).cq.divergence(ctx, u.data(), v.data(), div.data());
  double err = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (c.interior[i]) err = std::max(err, std::abs(div[i] - (2.0 * c.P.x[i] + 3.0)));
  std::printf("cq divergence of a quadratic velocity field, 30 %% jitter: max error %.2e\n", err);
  EXPECT_LT(err, 1e-9);  // round-off, as for the gradient
}

TEST(QuadraticFitOperators, SurfaceBandKeepsTheConventionalOperators) {
  // The top row is the free surface: it and every particle within two neighbour hops of it take
  // the conventional operators; particles farther down keep the fit.
  Cloud c = make_cloud(30, 0.1, 3);
  const std::size_t n = c.P.size();
  const double dx = c.P.dx;
  for (std::size_t i = 0; i < n; ++i) c.P.free_surface[i] = c.P.y[i] > 1.0 - dx;
  const OperatorContext ctx{c.P, c.pairs};
  const Operators ops(ctx, c.h);
  const ConventionalOperators& conv = ops.conv;
  const QuadraticFitOperators& cq = ops.cq;
  const std::vector<double>& coeff = ops.coeff;
  std::vector<double> f(n), gx(n), gy(n), hx(n), hy(n), l(n);
  for (std::size_t i = 0; i < n; ++i) f[i] = std::sin(3.0 * c.P.x[i]) * std::exp(c.P.y[i]);
  cq.gradient(ctx, f.data(), gx.data(), gy.data());
  conv.gradient(ctx, f.data(), hx.data(), hy.data());
  cq.laplacian(ctx, f.data(), l.data());
  const double support = 2.0 * c.h, hops = QuadraticFitOperators::kSurfaceBandHops;
  int band = 0, fitted = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double depth = 1.0 - c.P.y[i];
    if (depth < hops * support - 0.5 * dx && c.P.x[i] > support && c.P.x[i] < 1.0 - support) {
      // Within reach of the surface in two hops (a vertical chain of neighbours reaches it).
      if (depth < hops * (support - dx)) {
        ASSERT_EQ(cq.fit(i), QuadraticFitOperators::Fit::surface_band) << "depth " << depth / dx << " dx";
        EXPECT_NEAR(gx[i], hx[i], 1e-12 * (1.0 + std::abs(hx[i])));
        EXPECT_NEAR(gy[i], hy[i], 1e-12 * (1.0 + std::abs(hy[i])));
        double s = 0.0;
        const NeighbourList& list = c.pairs.neighbours;
        for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) s += coeff[k] * (f[list.index[k]] - f[i]);
        EXPECT_NEAR(l[i], s, 1e-9 * (1.0 + std::abs(s)));
        ++band;
      }
    } else if (depth > hops * support + dx && c.interior[i]) {
      EXPECT_EQ(cq.fit(i), QuadraticFitOperators::Fit::second_order) << "depth " << depth / dx << " dx";
      ++fitted;
    }
  }
  EXPECT_GT(band, 50);
  EXPECT_GT(fitted, 50);
  // Rejected fits only where the square's edge truncates the support (no free surface there).
  for (std::size_t i = 0; i < n; ++i)
    if (cq.fit(i) == QuadraticFitOperators::Fit::ill_conditioned) EXPECT_FALSE(c.interior[i]);
}

TEST(QuadraticFitOperators, ConvergeAtSecondOrderOnASmoothField) {
  auto f = [](double x, double y) { return std::sin(2.0 * x) * std::cos(3.0 * y); };
  auto fx = [](double x, double y) { return 2.0 * std::cos(2.0 * x) * std::cos(3.0 * y); };
  auto fy = [](double x, double y) { return -3.0 * std::sin(2.0 * x) * std::sin(3.0 * y); };
  auto lap = [&](double x, double y) { return -13.0 * f(x, y); };
  for (double jitter : {0.0, 0.1, 0.3}) {
    std::vector<std::pair<Errors, Errors>> e;
    for (int n : {20, 40, 80}) {
      Cloud c = make_cloud(n, jitter, 11);
      e.push_back(errors(c, f, fx, fy, lap));
    }
    auto order = [](double a, double b) { return std::log2(a / b); };
    const double og1 = order(e[0].first.gradient, e[1].first.gradient), og2 = order(e[1].first.gradient, e[2].first.gradient);
    const double ol1 = order(e[0].first.laplacian, e[1].first.laplacian), ol2 = order(e[1].first.laplacian, e[2].first.laplacian);
    std::printf("jitter %3.0f %%: cq order gradient %.2f, %.2f, Laplacian %.2f, %.2f | conventional gradient %.2f, %.2f, "
                "Laplacian %.2f, %.2f\n", 100 * jitter, og1, og2, ol1, ol2,
                order(e[0].second.gradient, e[1].second.gradient), order(e[1].second.gradient, e[2].second.gradient),
                order(e[0].second.laplacian, e[1].second.laplacian), order(e[1].second.laplacian, e[2].second.laplacian));
    // The fit is exact for quadratics, so its gradient error is O(dx^2) and its Laplacian error
    // O(dx) in general but O(dx^2) on a symmetric lattice; the issue asks for order >= 1.8.
    EXPECT_GE(og1, 1.8);
    EXPECT_GE(og2, 1.8);
    EXPECT_GE(ol1, 1.8);
    EXPECT_GE(ol2, 1.8);
  }
}
