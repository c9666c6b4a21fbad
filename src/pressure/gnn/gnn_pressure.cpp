#include "pressure/gnn/gnn_pressure.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

namespace isph {

GnnPressure::GnnPressure(const std::string& model_path, double dx, GnnPrecision precision)
    : record_(read_model_file(model_path)),
      dx_(dx),
      r0_(record_.model.arch.r0_over_dx * dx),
      engine_(record_.model, best_gnn_kernels(), precision) {}

void GnnPressure::predict(Particles& P, const double* u_star, const double* v_star, const std::vector<double>& gamma) {
  const std::size_t nf = P.n_fluid;
  build_gnn_graph(P.x.data(), P.y.data(), nf, r0_, record_.model.arch.normalised_aggregation, graph_);
  inputs_.resize(nf * kGnnInputs);
  outputs_.resize(nf);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nf; ++i) {
    float* f = &inputs_[i * kGnnInputs];
    f[0] = static_cast<float>(u_star[i]);
    f[1] = static_cast<float>(v_star[i]);
    f[2] = static_cast<float>(i < gamma.size() ? gamma[i] : 0.0);
    f[3] = static_cast<float>(P.p[i] - P.p_s[i]);
  }
  double p_s_max = 0.0;
  if (record_.model.arch.frame_pressure_scale)
    for (std::size_t i = 0; i < nf; ++i) p_s_max = std::max(p_s_max, P.p_s[i]);
  const double scale = apply_gnn_pressure_scale(record_.model.arch, inputs_.data(), nf, dx_, p_s_max);
  engine_.run(inputs_.data(), graph_, outputs_.data());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nf; ++i) P.p[i] = static_cast<double>(outputs_[i]) * scale + P.p_s[i];
}

std::string gnn_spacing_warning(const ModelRecord& record, const std::string& model_path, double dx) {
  const std::vector<double> spacings = training_spacings(record);
  if (spacings.empty()) return "";
  for (double s : spacings)
    if (std::abs(s - dx) <= 1e-3 * dx) return "";
  return fmt::format("{} was trained at dx = {} m and this run has dx = {} m: its inputs (u*, gamma, p - p_s) "
                     "and the graph it was trained on differ at another spacing, so expect larger errors",
                     model_path, fmt::join(spacings, ", "), dx);
}

}  // namespace isph
