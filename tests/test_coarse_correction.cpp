// The Galerkin coarse-grid correction (pressure/coarse_correction.hpp) on a model problem: the
// 5-point Laplacian with a little convection (not symmetric, as the PPE is not) on a grid of
// unit spacing, the rows at the grid points.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "model_problems.hpp"
#include "pressure/coarse_correction.hpp"

namespace {

constexpr int m = 40;  // grid points a side

struct Problem {
  isph::CsrMatrix a = isph::test::convection_diffusion(m);
  std::vector<double> xs, ys, exact, b;
  Problem() {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) xs.push_back(i), ys.push_back(j), exact.push_back(u(rng));
    b.resize(a.rows);
    a.multiply(exact.data(), b.data());
  }
  double max_error(const std::vector<double>& x) const {
    double e = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) e = std::max(e, std::abs(x[i] - exact[i]));
    return e;
  }
};

}  // namespace

// An error that is itself bilinear on the coarse cells lies in the coarse space: the Galerkin
// correction removes it exactly (P (P^T A P)^-1 P^T A P c = P c), whatever the rest of x.
TEST(CoarseCorrection, RemovesAnErrorOfTheCoarseSpaceExactly) {
  Problem p;
  const double cell = 8.0;  // nodes at 0, 8, ..., 40 in x and y
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> node(6 * 6);
  for (double& v : node) v = u(rng);
  std::vector<double> x(p.a.rows);
  for (std::size_t r = 0; r < p.a.rows; ++r) {
    const int ix = int(p.xs[r] / cell), iy = int(p.ys[r] / cell);
    const double fx = p.xs[r] / cell - ix, fy = p.ys[r] / cell - iy;
    const double e = (1 - fx) * (1 - fy) * node[iy * 6 + ix] + fx * (1 - fy) * node[iy * 6 + ix + 1] +
                     (1 - fx) * fy * node[(iy + 1) * 6 + ix] + fx * fy * node[(iy + 1) * 6 + ix + 1];
    x[r] = p.exact[r] + e;
  }
  ASSERT_GT(p.max_error(x), 0.1);
  isph::CoarseCorrection coarse;
  ASSERT_TRUE(coarse.apply(p.a, p.b.data(), p.xs.data(), p.ys.data(), cell, x.data()));
  EXPECT_EQ(coarse.last_nodes(), 36u);
  EXPECT_LT(p.max_error(x), 1e-10);
}

// A smooth error is removed to within the bilinear interpolation's error, which for a mode
// sin(pi x / L) sin(pi y / L) is about H^2 / 8 max|e''| = (pi H / L)^2 / 8 = 5 % of its amplitude
// at H = 8, L = 40; the Galerkin solution is within a small factor of the best approximation, so
// 15 %. A rough (checkerboard) error is left nearly as it was: that part is the sweeps' work.
TEST(CoarseCorrection, RemovesASmoothErrorAndLeavesARoughOne) {
  Problem p;
  const double pi = std::acos(-1.0), length = m;
  std::vector<double> smooth(p.a.rows), rough(p.a.rows);
  for (std::size_t r = 0; r < p.a.rows; ++r) {
    smooth[r] = p.exact[r] + std::sin(pi * (p.xs[r] + 0.5) / length) * std::sin(pi * (p.ys[r] + 0.5) / length);
    rough[r] = p.exact[r] + ((int(p.xs[r]) + int(p.ys[r])) % 2 ? 1.0 : -1.0);
  }
  isph::CoarseCorrection coarse;
  ASSERT_TRUE(coarse.apply(p.a, p.b.data(), p.xs.data(), p.ys.data(), 8.0, smooth.data()));
  ASSERT_TRUE(coarse.apply(p.a, p.b.data(), p.xs.data(), p.ys.data(), 8.0, rough.data()));
  std::printf("largest error left: smooth mode %.4f, checkerboard %.4f (both of amplitude 1)\n", p.max_error(smooth),
              p.max_error(rough));
  EXPECT_LT(p.max_error(smooth), 0.15);
  EXPECT_GT(p.max_error(rough), 0.8);
}

// Rows that extrapolate others, as the PPE's wall rows do (Eq. 20): a column of them left of the
// grid, x_w = 0.6 x(0, j) + 0.4 x(1, j), read by the grid's first column. An error that is
// bilinear on the other rows and extrapolated on these is removed exactly, theirs included.
TEST(CoarseCorrection, CorrectsExtrapolatedRowsByTheirExtrapolation) {
  isph::CsrMatrix a;
  const std::size_t n_grid = std::size_t(m) * m, rows = n_grid + m;
  a.rows = rows;
  a.row_start.push_back(0);
  std::vector<double> xs, ys;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) {
      const auto add = [&](std::uint32_t c, double v) { a.col.push_back(c); a.val.push_back(v); };
      if (j > 0) add(std::uint32_t((j - 1) * m + i), -1.0);
      if (i > 0) add(std::uint32_t(j * m + i - 1), -1.2);
      a.diag.push_back(std::uint32_t(a.col.size()));
      add(std::uint32_t(j * m + i), 4.2);
      if (i + 1 < m) add(std::uint32_t(j * m + i + 1), -1.0);
      if (j + 1 < m) add(std::uint32_t((j + 1) * m + i), -1.0);
      if (i == 0) add(std::uint32_t(n_grid + j), -1.2);
      a.row_start.push_back(std::uint32_t(a.col.size()));
      xs.push_back(i), ys.push_back(j);
    }
  for (int j = 0; j < m; ++j) {  // the extrapolating rows, scaled by 3 as the PPE scales its wall rows
    a.col.push_back(std::uint32_t(j * m)), a.val.push_back(-1.8);
    a.col.push_back(std::uint32_t(j * m + 1)), a.val.push_back(-1.2);
    a.diag.push_back(std::uint32_t(a.col.size()));
    a.col.push_back(std::uint32_t(n_grid + j)), a.val.push_back(3.0);
    a.row_start.push_back(std::uint32_t(a.col.size()));
    xs.push_back(-1.0), ys.push_back(j);
  }
  std::vector<std::uint8_t> slave(rows, 0);
  for (std::size_t r = n_grid; r < rows; ++r) slave[r] = 1;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> exact(rows), b(rows), x(rows), node(7 * 6);  // nodes at x = -1, 7, ..., 47; y = 0, 8, ..., 40
  for (double& v : exact) v = u(rng);
  for (double& v : node) v = u(rng);
  a.multiply(exact.data(), b.data());
  const double cell = 8.0;
  for (std::size_t r = 0; r < n_grid; ++r) {
    const double gx = (xs[r] + 1.0) / cell, gy = ys[r] / cell;
    const int ix = std::min(int(gx), 5), iy = std::min(int(gy), 4);
    const double fx = gx - ix, fy = gy - iy;
    x[r] = exact[r] + (1 - fx) * (1 - fy) * node[iy * 7 + ix] + fx * (1 - fy) * node[iy * 7 + ix + 1] +
           (1 - fx) * fy * node[(iy + 1) * 7 + ix] + fx * fy * node[(iy + 1) * 7 + ix + 1];
  }
  for (int j = 0; j < m; ++j) {
    const std::size_t w = n_grid + j, f0 = std::size_t(j) * m, f1 = f0 + 1;
    x[w] = exact[w] + 0.6 * (x[f0] - exact[f0]) + 0.4 * (x[f1] - exact[f1]);
  }
  double before = 0.0, after = 0.0;
  for (std::size_t r = 0; r < rows; ++r) before = std::max(before, std::abs(x[r] - exact[r]));
  ASSERT_GT(before, 0.1);
  isph::CoarseCorrection coarse;
  ASSERT_TRUE(coarse.apply(a, b.data(), xs.data(), ys.data(), cell, x.data(), slave.data()));
  for (std::size_t r = 0; r < rows; ++r) after = std::max(after, std::abs(x[r] - exact[r]));
  EXPECT_LT(after, 1e-10);
}

TEST(CoarseCorrection, LeavesXAloneWithoutACell) {
  Problem p;
  std::vector<double> x(p.a.rows, 0.0);
  isph::CoarseCorrection coarse;
  EXPECT_FALSE(coarse.apply(p.a, p.b.data(), p.xs.data(), p.ys.data(), 0.0, x.data()));
  for (double v : x) EXPECT_EQ(v, 0.0);
}
