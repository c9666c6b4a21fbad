#pragma once
// The graph the network passes messages on: the fluid particles, an edge i <- j for every j != i
// closer than r0, with weight w_ij = r0 / r_ij - 1 (the paper's Eq. 14), divided by sum_j w_ij
// when the aggregation is normalised (Eq. 15). CSR by rows, columns ascending within a row, so the
// graph and every sum over it are the same on every run and thread count.
#include <cstdint>
#include <vector>

namespace isph {

struct GnnGraph {
  std::size_t nodes = 0;
  std::vector<std::uint32_t> offset;  // nodes + 1
  std::vector<std::uint32_t> column;
  std::vector<float> weight;
  std::size_t edges() const { return column.size(); }

  // build_gnn_graph's work arrays, kept from call to call: the cells' binning, and each thread's
  // rows before they are joined.
  struct Scratch {
    std::vector<std::uint32_t> cell, start, fill, sorted;
    std::vector<std::vector<std::uint32_t>> column;
    std::vector<std::vector<float>> weight;
  } scratch;
};

// Builds the graph of the n points (x, y) with radius r0. Reuses out's storage.
void build_gnn_graph(const double* x, const double* y, std::size_t n, double r0, bool normalised, GnnGraph& out);
// Same from interleaved float coordinates x0 y0 x1 y1 ... (a dataset frame's `position`).
void build_gnn_graph(const float* xy, std::size_t n, double r0, bool normalised, GnnGraph& out);

}  // namespace isph
