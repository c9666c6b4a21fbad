#pragma once
// A Galerkin coarse-grid correction of a pressure on the PPE's rows: x <- x + P (P^T A P)^-1 P^T
// (b - A x), with P the bilinear hats of a square grid of a given cell size laid over the rows'
// positions. It removes the smooth, field-wide part of the error that Jacobi sweeps leave (a sweep
// multiplies a smooth mode by nearly 1) and a network of local inputs cannot see; one sparse LU
// solve on the grid's nodes. Between Jacobi sweeps it makes one cycle of a two-grid solver.
#include <cstdint>
#include <vector>

#include "pressure/sparse_matrix.hpp"

namespace isph {

class CoarseCorrection {
 public:
  // x and b by row; xs, ys the rows' positions; cell the grid's cell size (> 0). Rows flagged in
  // `slave` (may be null) are extrapolations of the others (the PPE's wall rows, Eq. 20): their
  // correction is their row's extrapolation of the others' (x_i = -sum_j a_ij x_j / a_ii), and
  // their equations, which every such correction keeps, are not in the coarse system. Grid
  // nodes whose hats hold less than `min_weight` of the other rows (the sum of their hat values)
  // are left out, so that the coarse system stays well conditioned where few rows are. Returns
  // false, leaving x as it was, where the coarse system is singular or its grid too large
  // (max_stencil_entries).
  bool apply(const CsrMatrix& a, const double* b, const double* xs, const double* ys, double cell, double* x,
             const std::uint8_t* slave = nullptr);

  std::size_t last_nodes() const { return nodes_; }
  static constexpr std::size_t max_stencil_entries = std::size_t{1} << 26;
  static constexpr double min_weight = 1.0;

 private:
  std::vector<std::int32_t> cell_;  // 2 a row: the grid cell (ix, iy) of the row's position
  std::vector<double> weight_;      // 4 a row: its hats' values at the cell's corners
  std::vector<double> residual_, node_weight_, restricted_, stencil_;
  std::vector<double> slave_weight_;  // a block of node weights a slave row
  std::vector<std::int32_t> slot_;    // by row: its block in slave_weight_, or -1
  std::vector<std::uint32_t> cell_start_, by_cell_;  // the independent rows by cell
  std::vector<std::int32_t> compressed_;  // by grid node: its coarse unknown, or -1
  std::size_t nodes_ = 0;
};

}  // namespace isph
