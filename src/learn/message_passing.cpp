#include "learn/message_passing.hpp"

#include <algorithm>
#include <stdexcept>

namespace isph::learn {
namespace {

// out_i = sum_k w_k h_{col_k}, rows in parallel (each row written by one thread: deterministic).
void spmm(const std::int32_t* offset, const std::int32_t* column, const float* weight, const float* h, std::int64_t nodes,
          std::int64_t width, float* out) {
  torch::parallel_for(0, nodes, 256, [&](std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) {
      float* o = out + i * width;
      std::fill(o, o + width, 0.0f);
      for (std::int32_t k = offset[i]; k < offset[i + 1]; ++k) {
        const float w = weight[k];
        const float* hj = h + static_cast<std::int64_t>(column[k]) * width;
        for (std::int64_t c = 0; c < width; ++c) o[c] += w * hj[c];
      }
    }
  });
}

torch::Tensor csr_product(const torch::Tensor& h, const torch::Tensor& offset, const torch::Tensor& column, const torch::Tensor& weight) {
  const torch::Tensor hc = h.contiguous();
  torch::Tensor out = torch::empty_like(hc);
  spmm(offset.data_ptr<std::int32_t>(), column.data_ptr<std::int32_t>(), weight.data_ptr<float>(), hc.data_ptr<float>(),
       hc.size(0), hc.size(1), out.data_ptr<float>());
  return out;
}

class Aggregate : public torch::autograd::Function<Aggregate> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& h, const torch::Tensor& offset,
                               const torch::Tensor& column, const torch::Tensor& weight, const torch::Tensor& weight_t) {
    ctx->save_for_backward({offset, column, weight_t});
    return csr_product(h, offset, column, weight);
  }
  static torch::autograd::tensor_list backward(torch::autograd::AutogradContext* ctx, torch::autograd::tensor_list grad) {
    const auto saved = ctx->get_saved_variables();
    // dL/dh_j = sum_i w_ij dL/dM_i: the transposed product.
    return {csr_product(grad[0], saved[0], saved[1], saved[2]), torch::Tensor(), torch::Tensor(), torch::Tensor(), torch::Tensor()};
  }
};

}  // namespace

GraphTensors to_tensors(const GnnGraph& g) {
  const auto n = static_cast<std::int64_t>(g.nodes), e = static_cast<std::int64_t>(g.edges());
  GraphTensors t;
  t.nodes = n;
  t.offset = torch::empty({n + 1}, torch::kInt32);
  t.column = torch::empty({e}, torch::kInt32);
  t.weight = torch::empty({e}, torch::kFloat32);
  t.weight_t = torch::empty({e}, torch::kFloat32);
  auto* off = t.offset.data_ptr<std::int32_t>();
  auto* col = t.column.data_ptr<std::int32_t>();
  auto* w = t.weight.data_ptr<float>();
  auto* wt = t.weight_t.data_ptr<float>();
  for (std::int64_t i = 0; i <= n; ++i) off[i] = static_cast<std::int32_t>(g.offset[i]);
  for (std::int64_t k = 0; k < e; ++k) col[k] = static_cast<std::int32_t>(g.column[k]), w[k] = g.weight[k];
  // weight_t at position (j, i) is w at position (i, j).
  for (std::int64_t j = 0; j < n; ++j)
    for (std::uint32_t k = g.offset[j]; k < g.offset[j + 1]; ++k) {
      const std::uint32_t i = g.column[k];
      const auto* b = g.column.data() + g.offset[i];
      const auto* end = g.column.data() + g.offset[i + 1];
      const auto* at = std::lower_bound(b, end, static_cast<std::uint32_t>(j));
      if (at == end || *at != static_cast<std::uint32_t>(j)) throw std::invalid_argument("the graph is not symmetric");
      wt[k] = g.weight[static_cast<std::size_t>(at - g.column.data())];
    }
  return t;
}

GraphTensors concatenate(const std::vector<const GraphTensors*>& graphs) {
  if (graphs.size() == 1) return *graphs[0];
  std::int64_t n = 0, e = 0;
  for (const auto* g : graphs) n += g->nodes, e += g->column.size(0);
  GraphTensors t;
  t.nodes = n;
  t.offset = torch::empty({n + 1}, torch::kInt32);
  t.column = torch::empty({e}, torch::kInt32);
  std::vector<torch::Tensor> w, wt;
  auto* off = t.offset.data_ptr<std::int32_t>();
  auto* col = t.column.data_ptr<std::int32_t>();
  std::int64_t node0 = 0, edge0 = 0;
  off[0] = 0;
  for (const auto* g : graphs) {
    const auto* go = g->offset.data_ptr<std::int32_t>();
    const auto* gc = g->column.data_ptr<std::int32_t>();
    for (std::int64_t i = 1; i <= g->nodes; ++i) off[node0 + i] = static_cast<std::int32_t>(edge0 + go[i]);
    const std::int64_t ge = g->column.size(0);
    for (std::int64_t k = 0; k < ge; ++k) col[edge0 + k] = static_cast<std::int32_t>(gc[k] + node0);
    w.push_back(g->weight);
    wt.push_back(g->weight_t);
    node0 += g->nodes, edge0 += ge;
  }
  t.weight = torch::cat(w);
  t.weight_t = torch::cat(wt);
  return t;
}

torch::Tensor aggregate(const torch::Tensor& h, const GraphTensors& g) {
  return Aggregate::apply(h, g.offset, g.column, g.weight, g.weight_t);
}

torch::Tensor aggregate_per_edge(const torch::Tensor& h, const GraphTensors& g) {
  // Receiver index of each edge, from the offsets.
  const auto counts = g.offset.slice(0, 1) - g.offset.slice(0, 0, g.nodes);
  const auto receiver = torch::repeat_interleave(torch::arange(g.nodes, torch::kInt64), counts.to(torch::kInt64));
  const auto messages = h.index_select(0, g.column.to(torch::kInt64)) * g.weight.unsqueeze(1);
  return torch::zeros_like(h).index_add(0, receiver, messages);
}

}  // namespace isph::learn
