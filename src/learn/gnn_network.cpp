#include "learn/gnn_network.hpp"

#include <stdexcept>

#include "io/model_file.hpp"

namespace isph::learn {

torch::Tensor gelu_tanh(const torch::Tensor& x) { return torch::gelu(x, "tanh"); }

MessagePassingImpl::MessagePassingImpl(int width) {
  norm = register_module("norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({width}).eps(1e-5)));
  self = register_module("self", torch::nn::Linear(width, width));
  neighbour = register_module("neighbour", torch::nn::Linear(torch::nn::LinearOptions(width, width).bias(false)));
  out = register_module("out", torch::nn::Linear(width, width));
}

torch::Tensor MessagePassingImpl::forward(const torch::Tensor& h, const GraphTensors& g) {
  const torch::Tensor y = norm(h);
  const torch::Tensor m = aggregate(y, g);
  return h + out(gelu_tanh(self(y) + neighbour(m)));
}

GnnNetworkImpl::GnnNetworkImpl(const GnnArchitecture& a) : arch(a) {
  const auto gelu = torch::nn::Functional(gelu_tanh);
  encoder = register_module("encoder", torch::nn::Sequential(torch::nn::Linear(kGnnInputs, a.width), gelu, torch::nn::Linear(a.width, a.width)));
  layers = register_module("layers", torch::nn::ModuleList());
  for (int l = 0; l < a.layers; ++l) layers->push_back(MessagePassing(a.width));
  decoder = register_module("decoder", torch::nn::Sequential(torch::nn::Linear(a.width, a.decoder_width), gelu, torch::nn::Linear(a.decoder_width, 1)));
}

torch::Tensor GnnNetworkImpl::forward(const torch::Tensor& x, const GraphTensors& g) {
  torch::Tensor h = encoder->forward(x);
  for (const auto& layer : *layers) h = layer->as<MessagePassing>()->forward(h, g);
  return decoder->forward(h).squeeze(1);
}

GnnModel to_model(GnnNetwork& net, const GnnNormalisation& normalisation) {
  GnnModel m = make_gnn_model_shapes(net->arch);
  m.normalisation = normalisation;
  const auto params = net->named_parameters();
  for (const auto& [name, values, shape] : model_parameters(m)) {
    const torch::Tensor* t = params.find(name);
    if (!t) throw std::logic_error("the network has no parameter " + name);
    const torch::Tensor c = t->detach().contiguous().to(torch::kFloat32);
    if (static_cast<std::size_t>(c.numel()) != values->size()) throw std::logic_error("parameter " + name + " has the wrong size");
    std::copy(c.data_ptr<float>(), c.data_ptr<float>() + c.numel(), values->begin());
  }
  return m;
}

void load_model(GnnNetwork& net, const GnnModel& model) {
  GnnModel m = model;
  torch::NoGradGuard no_grad;
  auto params = net->named_parameters();
  for (const auto& [name, values, shape] : model_parameters(m)) {
    torch::Tensor* t = params.find(name);
    if (!t || static_cast<std::size_t>(t->numel()) != values->size()) throw std::invalid_argument("parameter " + name + " does not fit the network");
    t->copy_(torch::from_blob(values->data(), t->sizes(), torch::kFloat32));
  }
}

}  // namespace isph::learn
