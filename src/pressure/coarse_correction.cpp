#include "pressure/coarse_correction.hpp"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace isph {

bool CoarseCorrection::apply(const CsrMatrix& a, const double* b, const double* xs, const double* ys, double cell,
                             double* x, const std::uint8_t* slave) {
  const std::size_t rows = a.rows;
  nodes_ = 0;
  if (rows == 0 || !(cell > 0.0)) return false;
  const auto is_slave = [&](std::size_t i) { return slave != nullptr && slave[i] != 0; };
  long nx = 0;  // grid nodes a row, set below
  // Grid node of corner c (0-3: x then y) of row i's cell.
  const auto corner = [&](std::size_t i, int c) { return (cell_[2 * i + 1] + c / 2) * nx + cell_[2 * i] + c % 2; };
  // Row i's cell, numbered x first over the (nx - 1) (ny - 1) cells.
  const auto cell_index = [&](std::size_t i) { return static_cast<std::size_t>(cell_[2 * i + 1] * (nx - 1) + cell_[2 * i]); };
  // Adds f times row j's four hats to a block of node values, `at` its entry for the first
  // corner of j's cell, the block's rows `stride` apart.
  const auto add_hats = [&](double* at, long stride, double f, std::uint32_t j) {
    at[0] += f * weight_[4 * j];
    at[1] += f * weight_[4 * j + 1];
    at[stride] += f * weight_[4 * j + 2];
    at[stride + 1] += f * weight_[4 * j + 3];
  };
  double x0 = xs[0], y0 = ys[0], x1 = xs[0], y1 = ys[0];
  for (std::size_t i = 1; i < rows; ++i) {
    x0 = std::min(x0, xs[i]), x1 = std::max(x1, xs[i]);
    y0 = std::min(y0, ys[i]), y1 = std::max(y1, ys[i]);
  }
  nx = static_cast<long>((x1 - x0) / cell) + 2;
  const long ny = static_cast<long>((y1 - y0) / cell) + 2;
  // Each row's cell and the four hats of its cell's corners (bilinear values).
  cell_.resize(2 * rows);
  weight_.resize(4 * rows);
  for (std::size_t i = 0; i < rows; ++i) {
    const double u = (xs[i] - x0) / cell, v = (ys[i] - y0) / cell;
    const long ix = std::min(static_cast<long>(u), nx - 2), iy = std::min(static_cast<long>(v), ny - 2);
    const double fu = u - static_cast<double>(ix), fv = v - static_cast<double>(iy);
    cell_[2 * i] = static_cast<std::int32_t>(ix);
    cell_[2 * i + 1] = static_cast<std::int32_t>(iy);
    weight_[4 * i] = (1 - fu) * (1 - fv);
    weight_[4 * i + 1] = fu * (1 - fv);
    weight_[4 * i + 2] = (1 - fu) * fv;
    weight_[4 * i + 3] = fu * fv;
  }
  // d: the largest cell distance of a matrix entry's two rows; m: the same over the slave rows'
  // entries (maxima: the same on any number of threads).
  long d = 0, m = 0;
  const long n_rows = static_cast<long>(rows);
#pragma omp parallel for schedule(static) reduction(max : d, m)
  for (long i = 0; i < n_rows; ++i)
    for (std::uint32_t e = a.row_start[i]; e < a.row_start[i + 1]; ++e) {
      const std::uint32_t j = a.col[e];
      const long dist = std::max(std::labs(cell_[2 * j] - cell_[2 * i]), std::labs(cell_[2 * j + 1] - cell_[2 * i + 1]));
      d = std::max(d, dist);
      if (is_slave(static_cast<std::size_t>(i))) m = std::max(m, dist);
    }
  // A slave row's correction is its row's extrapolation of the correction of the rows it reads,
  // x_i = -sum_j a_ij x_j / a_ii: weights on the nodes of a block of side 2 m + 2 about its cell,
  // kept for the slave rows only (slot_ by row).
  const long side = 2 * m + 2;
  const std::size_t block = static_cast<std::size_t>(side * side);
  slot_.assign(slave ? rows : 0, -1);
  std::size_t slaves = 0;
  if (slave)
    for (std::size_t i = 0; i < rows; ++i)
      if (is_slave(i)) slot_[i] = static_cast<std::int32_t>(slaves++);
  slave_weight_.assign(slaves * block, 0.0);
  if (slave)
    for (std::size_t i = 0; i < rows; ++i) {
      if (!is_slave(i)) continue;
      double* w = &slave_weight_[static_cast<std::size_t>(slot_[i]) * block];
      const double diag = a.val[a.diag[i]];
      for (std::uint32_t e = a.row_start[i]; e < a.row_start[i + 1]; ++e) {
        const std::uint32_t j = a.col[e];
        if (e == a.diag[i] || is_slave(j)) continue;  // slaves extrapolate from the other rows only
        const double f = -a.val[e] / diag;
        const long ox = cell_[2 * j] - cell_[2 * i] + m, oy = cell_[2 * j + 1] - cell_[2 * i + 1] + m;
        add_hats(w + oy * side + ox, side, f, j);
      }
    }
  // The coarse matrix couples a node to the nodes within `reach` cells.
  const long reach = d + (slave ? m : 0) + 1, width = 2 * reach + 1;
  const std::size_t grid = static_cast<std::size_t>(nx * ny);
  if (grid * static_cast<std::size_t>(width * width) > max_stencil_entries) return false;
  // Nodes whose hats hold too little weight of the independent rows are left out.
  node_weight_.assign(grid, 0.0);
  for (std::size_t i = 0; i < rows; ++i)
    if (!is_slave(i))
      for (int c = 0; c < 4; ++c) node_weight_[corner(i, c)] += weight_[4 * i + c];
  compressed_.assign(grid, -1);
  for (std::size_t k = 0; k < grid; ++k)
    if (node_weight_[k] >= min_weight) compressed_[k] = static_cast<std::int32_t>(nodes_++);
  if (nodes_ == 0) return false;
  // Residual; its restriction P^T r and the Galerkin matrix P^T A P over the independent rows'
  // equations (a slave row's equation holds for any correction of this form), by node and offset.
  residual_.resize(rows);
  a.multiply(x, residual_.data());
  restricted_.assign(grid, 0.0);
  stencil_.assign(grid * static_cast<std::size_t>(width * width), 0.0);
  // The independent rows by cell (stable: in row order within a cell).
  const std::size_t cells = static_cast<std::size_t>((nx - 1) * (ny - 1));
  cell_start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < rows; ++i)
    if (!is_slave(i)) ++cell_start_[cell_index(i) + 1];
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  by_cell_.resize(cell_start_[cells]);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < rows; ++i)
      if (!is_slave(i)) by_cell_[fill[cell_index(i)]++] = static_cast<std::uint32_t>(i);
  }
  // Row i's part of A P, its entries' hats summed on the nodes within reach - 1 of its cell (a
  // block of side 2 reach), then added, times each of its four hats, to the rows of P^T A P of
  // its cell's corners. The cells are taken in four colours (the parities of their ix and iy):
  // cells of one colour share no corner, so each colour's cells run in parallel, and every node
  // adds its four cells' parts in the same order on any number of threads.
  const long lside = 2 * reach, inner = reach - 1;
  for (int colour = 0; colour < 4; ++colour) {
    const long px = colour % 2, py = colour / 2;
    const long cols = (nx - px) / 2, lines = (ny - py) / 2;  // this colour's cells a line, lines
#pragma omp parallel
    {
      std::vector<double> local(static_cast<std::size_t>(lside * lside));
#pragma omp for schedule(dynamic, 16)
      for (long q = 0; q < cols * lines; ++q) {
        const long cx = px + 2 * (q % cols), cy = py + 2 * (q / cols);
        const std::size_t c = static_cast<std::size_t>(cy * (nx - 1) + cx);
        for (std::uint32_t t = cell_start_[c]; t < cell_start_[c + 1]; ++t) {
          const std::uint32_t i = by_cell_[t];
          std::fill(local.begin(), local.end(), 0.0);
          // Without a slave among its entries the row's part lies in the block's middle, the
          // nodes within d of its cell's corners.
          long lo = inner - d, hi = inner + d + 2;
          for (std::uint32_t e = a.row_start[i]; e < a.row_start[i + 1]; ++e) {
            const std::uint32_t j = a.col[e];
            const double v = a.val[e];
            // The node (cell of j + corner) relative to the block's first node (cell of i - inner).
            const long ox = cell_[2 * j] - cx + inner, oy = cell_[2 * j + 1] - cy + inner;
            if (!is_slave(j)) {
              add_hats(&local[static_cast<std::size_t>(oy * lside + ox)], lside, v, j);
            } else {
              const double* w = &slave_weight_[static_cast<std::size_t>(slot_[j]) * block];
              double* at = &local[static_cast<std::size_t>((oy - m) * lside + ox - m)];
              lo = 0;
              hi = lside;
              for (long by = 0; by < side; ++by)
                for (long bx = 0; bx < side; ++bx) at[by * lside + bx] += v * w[by * side + bx];
            }
          }
          const double r = b[i] - residual_[i];
          for (int k = 0; k < 4; ++k) {
            const long node = corner(i, k);
            const double h = weight_[4 * i + k];
            restricted_[static_cast<std::size_t>(node)] += h * r;
            // The block's first node, (cx - inner, cy - inner), lies at the offset
            // (-inner - k % 2, -inner - k / 2) from this corner: column 1 - k % 2 and row 1 - k / 2
            // of the corner's stencil, whose offsets start at -reach = -inner - 1.
            double* row = &stencil_[static_cast<std::size_t>(node) * static_cast<std::size_t>(width * width)];
            const long r0 = 1 - k / 2, c0 = 1 - k % 2;
            for (long by = lo; by < hi; ++by)
              for (long bx = lo; bx < hi; ++bx) row[(by + r0) * width + bx + c0] += h * local[static_cast<std::size_t>(by * lside + bx)];
          }
        }
      }
    }
  }
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(nodes_ * static_cast<std::size_t>(width * width));
  Eigen::VectorXd rc(static_cast<Eigen::Index>(nodes_));
  for (std::size_t k = 0; k < grid; ++k) {
    const std::int32_t ck = compressed_[k];
    if (ck < 0) continue;
    rc[ck] = restricted_[k];
    const long kx = static_cast<long>(k) % nx, ky = static_cast<long>(k) / nx;
    for (long oy = -reach; oy <= reach; ++oy)
      for (long ox = -reach; ox <= reach; ++ox) {
        const long lx = kx + ox, ly = ky + oy;
        if (lx < 0 || lx >= nx || ly < 0 || ly >= ny) continue;
        const std::int32_t cl = compressed_[ly * nx + lx];
        const double v = stencil_[k * static_cast<std::size_t>(width * width) + static_cast<std::size_t>((oy + reach) * width + ox + reach)];
        if (cl >= 0 && v != 0.0) entries.emplace_back(ck, cl, v);
      }
  }
  Eigen::SparseMatrix<double> ac(static_cast<Eigen::Index>(nodes_), static_cast<Eigen::Index>(nodes_));
  ac.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(ac);
  if (lu.info() != Eigen::Success) return false;
  const Eigen::VectorXd e = lu.solve(rc);
  if (lu.info() != Eigen::Success || !e.allFinite()) return false;
  const auto coarse = [&](long gx, long gy) {
    if (gx < 0 || gx >= nx || gy < 0 || gy >= ny) return 0.0;
    const std::int32_t k = compressed_[gy * nx + gx];
    return k < 0 ? 0.0 : e[k];
  };
  for (std::size_t i = 0; i < rows; ++i) {
    const long cx = cell_[2 * i], cy = cell_[2 * i + 1];
    if (!is_slave(i)) {
      for (int c = 0; c < 4; ++c)
        if (const std::int32_t k = compressed_[corner(i, c)]; k >= 0) x[i] += weight_[4 * i + c] * e[k];
    } else {
      const double* w = &slave_weight_[static_cast<std::size_t>(slot_[i]) * block];
      for (long by = 0; by < side; ++by)
        for (long bx = 0; bx < side; ++bx)
          if (w[by * side + bx] != 0.0) x[i] += w[by * side + bx] * coarse(cx - m + bx, cy - m + by);
    }
  }
  return true;
}

}  // namespace isph
