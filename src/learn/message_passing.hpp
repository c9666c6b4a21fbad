#pragma once
// The aggregation M = A h of a message-passing layer as a custom autograd operation: a CSR
// sparse x dense product forward and the transposed product backward, on the graph's own arrays.
// No per-edge tensors: a gather-multiply-scatter over edges costs ~250x more here (ARCHITECTURE.md).
#include <torch/torch.h>

#include "pressure/gnn/gnn_graph.hpp"

namespace isph::learn {

// A graph as tensors: the CSR of A (rows: receivers) and of its transpose. The graphs here are
// symmetric in structure (r_ij < r0 is), so the transpose has the same offsets and columns and
// only its weights differ (and equal A's when the aggregation is not normalised).
struct GraphTensors {
  torch::Tensor offset;      // int32, nodes + 1
  torch::Tensor column;      // int32, edges
  torch::Tensor weight;      // float32, edges
  torch::Tensor weight_t;    // float32, edges: weight of the transpose at the same positions
  std::int64_t nodes = 0;
};

// Builds the tensors of `g` (which must be structurally symmetric; throws otherwise).
GraphTensors to_tensors(const GnnGraph& g);
// Concatenates graphs into one block-diagonal graph (a batch of frames).
GraphTensors concatenate(const std::vector<const GraphTensors*>& graphs);

// M_i = sum_j w_ij h_j for h of shape (nodes, width), differentiable in h.
torch::Tensor aggregate(const torch::Tensor& h, const GraphTensors& g);
// The same computed edge by edge with index_select and index_add_ (for tests only).
torch::Tensor aggregate_per_edge(const torch::Tensor& h, const GraphTensors& g);

}  // namespace isph::learn
