#include "pressure/gnn/gnn_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace isph {
namespace {

DenseLayer dense(int in, int out, bool bias) {
  DenseLayer d;
  d.in = in, d.out = out;
  d.weight.assign(static_cast<std::size_t>(in) * out, 0.0f);
  if (bias) d.bias.assign(out, 0.0f);
  return d;
}

void check(const DenseLayer& d, int in, int out, bool bias, const std::string& name) {
  if (d.in != in || d.out != out || d.weight.size() != static_cast<std::size_t>(in) * out)
    throw std::invalid_argument(name + ".weight: expected " + std::to_string(out) + " x " + std::to_string(in));
  if (d.bias.size() != (bias ? static_cast<std::size_t>(out) : 0u))
    throw std::invalid_argument(name + ".bias: expected " + std::to_string(bias ? out : 0) + " values");
}

}  // namespace

double gnn_pressure_scale(const float* raw_inputs, std::size_t nodes, double p_s_max) {
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < nodes; ++i) {
    const double p = raw_inputs[i * kGnnInputs + 3];
    if (is_pressure_outlier(p, p_s_max)) continue;
    sum += p * p;
    ++count;
  }
  const double rms = count > 0 ? std::sqrt(sum / static_cast<double>(count)) : 0.0;
  const double s = std::max(rms, kGnnPressureScaleFloor * p_s_max);
  return s > 0.0 ? s : 1.0;
}

double apply_gnn_pressure_scale(const GnnArchitecture& arch, float* raw_inputs, std::size_t nodes, double dx, double p_s_max) {
  if (!arch.frame_pressure_scale) return 1.0;
  const double s = gnn_pressure_scale(raw_inputs, nodes, p_s_max);
  const double gamma_factor = dx * dx / s, p_factor = 1.0 / s;
  for (std::size_t i = 0; i < nodes; ++i) {
    float* f = raw_inputs + i * kGnnInputs;
    f[2] = static_cast<float>(f[2] * gamma_factor);
    f[3] = static_cast<float>(f[3] * p_factor);
  }
  return s;
}

GnnModel make_gnn_model_shapes(const GnnArchitecture& a) {
  if (a.width < 1 || a.layers < 0 || a.decoder_width < 1 || !(a.r0_over_dx > 0.0))
    throw std::invalid_argument("invalid architecture (width, layers, decoder width, r0/dx)");
  GnnModel m;
  m.arch = a;
  m.encoder1 = dense(kGnnInputs, a.width, true);
  m.encoder2 = dense(a.width, a.width, true);
  for (int l = 0; l < a.layers; ++l) {
    MessagePassingLayer mp;
    mp.norm.gamma.assign(a.width, 1.0f);
    mp.norm.beta.assign(a.width, 0.0f);
    mp.self = dense(a.width, a.width, true);
    mp.neighbour = dense(a.width, a.width, false);
    mp.out = dense(a.width, a.width, true);
    m.layers.push_back(std::move(mp));
  }
  m.decoder1 = dense(a.width, a.decoder_width, true);
  m.decoder2 = dense(a.decoder_width, 1, true);
  m.normalisation.input_std.fill(1.0f);
  return m;
}

void check_gnn_model(const GnnModel& m) {
  const auto& a = m.arch;
  check(m.encoder1, kGnnInputs, a.width, true, "encoder.0");
  check(m.encoder2, a.width, a.width, true, "encoder.2");
  if (m.layers.size() != static_cast<std::size_t>(a.layers))
    throw std::invalid_argument("layers: expected " + std::to_string(a.layers) + " message-passing layers");
  for (int l = 0; l < a.layers; ++l) {
    const auto& mp = m.layers[l];
    const std::string p = "layers." + std::to_string(l);
    if (mp.norm.gamma.size() != static_cast<std::size_t>(a.width) || mp.norm.beta.size() != static_cast<std::size_t>(a.width))
      throw std::invalid_argument(p + ".norm: expected " + std::to_string(a.width) + " values");
    check(mp.self, a.width, a.width, true, p + ".self");
    check(mp.neighbour, a.width, a.width, false, p + ".neighbour");
    check(mp.out, a.width, a.width, true, p + ".out");
  }
  check(m.decoder1, a.width, a.decoder_width, true, "decoder.0");
  check(m.decoder2, a.decoder_width, 1, true, "decoder.2");
  for (int k = 0; k < kGnnInputs; ++k)
    if (!(m.normalisation.input_std[k] > 0.0f))
      throw std::invalid_argument(std::string("normalisation: the standard deviation of ") + kGnnInputNames[k] + " is not positive");
  if (!(m.normalisation.output_std > 0.0f))
    throw std::invalid_argument("normalisation: the output standard deviation is not positive");
}

}  // namespace isph
