#pragma once
// The pressure network (gnn_model.hpp gives the forward pass) as a libtorch module whose parameter
// names are the model file's: encoder.0.weight, layers.0.norm.weight, ..., decoder.2.bias.
#include <torch/torch.h>

#include "learn/message_passing.hpp"
#include "pressure/gnn/gnn_model.hpp"

namespace isph::learn {

struct MessagePassingImpl : torch::nn::Module {
  explicit MessagePassingImpl(int width);
  torch::Tensor forward(const torch::Tensor& h, const GraphTensors& g);
  torch::nn::LayerNorm norm{nullptr};
  torch::nn::Linear self{nullptr}, neighbour{nullptr}, out{nullptr};
};
TORCH_MODULE(MessagePassing);

struct GnnNetworkImpl : torch::nn::Module {
  explicit GnnNetworkImpl(const GnnArchitecture& arch);
  // x: (nodes, 4) standardised inputs; returns (nodes) standardised p - p_s.
  torch::Tensor forward(const torch::Tensor& x, const GraphTensors& g);
  GnnArchitecture arch;
  torch::nn::Sequential encoder{nullptr}, decoder{nullptr};
  torch::nn::ModuleList layers{nullptr};
};
TORCH_MODULE(GnnNetwork);

torch::Tensor gelu_tanh(const torch::Tensor& x);

// Copies the network's parameters into a model (normalisation left as given) and back.
GnnModel to_model(GnnNetwork& net, const GnnNormalisation& normalisation);
void load_model(GnnNetwork& net, const GnnModel& model);

}  // namespace isph::learn
