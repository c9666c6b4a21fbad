#pragma once
// The message-passing pressure network of the paper's section 2.2, as plain arrays (no libtorch):
//   encoder   h = W2 gelu(W1 f + b1) + b2                       f: the standardised inputs
//   layer l   y = LayerNorm(h); M = A y (aggregation over the graph, gnn_graph.hpp)
//             h = h + C gelu(S y + b_S + B M) + b_C            (B has no bias)
//   decoder   q = D2 gelu(D1 h + d1) + d2                       the standardised output
// gelu is the tanh form. Inputs per fluid particle: u*, v*, gamma (Eq. 9 source), p_previous - p_s;
// output: p - p_s. Standardisation: f_k = (raw_k - mean_k) / std_k, raw out = q std + mean
// (plus p_previous - p_s where the architecture predicts the increment).
// Weight matrices are stored row-major as (out, in), the layout of torch.nn.Linear.weight.
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace isph {

inline constexpr int kGnnInputs = 4;
inline constexpr std::array<const char*, kGnnInputs> kGnnInputNames = {"u_star", "v_star", "gamma", "p_previous_dynamic"};
inline constexpr const char* kGnnOutputName = "p_dynamic";

struct GnnArchitecture {
  int width = 32;           // node embedding size
  int layers = 2;           // message-passing layers
  int decoder_width = 8;    // hidden size of the decoder
  double r0_over_dx = 1.7;  // graph radius r0 / dx; edge weight r0 / r - 1 for r < r0
  bool normalised_aggregation = false;  // divide M_i by sum_j w_ij (Eq. 15) or not
  // The decoded value is the change of p - p_s over the step, added to the input p_previous - p_s
  // (raw out = p_previous_dynamic + q std + mean): the network starts from the persistence
  // prediction instead of having to carry p_previous through every layer.
  bool predict_increment = false;
  // The frame's pressure scale taken out (gnn_pressure_scale below): the inputs gamma and
  // p_previous - p_s are divided by the scale s of the frame they come from, with gamma made a
  // pressure by dx^2, and the output is multiplied by s. Datasets of different pressure scales (a
  // dam break's kPa, a solitary wave's tens of Pa) then meet the network in the same units.
  bool frame_pressure_scale = false;
};

struct DenseLayer {
  int in = 0, out = 0;
  std::vector<float> weight;  // out x in, row-major
  std::vector<float> bias;    // out (empty: no bias)
};

struct LayerNormParameters {
  std::vector<float> gamma, beta;  // width
  float eps = 1e-5f;
};

struct MessagePassingLayer {
  LayerNormParameters norm;
  DenseLayer self;       // S, with bias
  DenseLayer neighbour;  // B, no bias
  DenseLayer out;        // C, with bias
};

struct GnnNormalisation {
  std::array<float, kGnnInputs> input_mean{}, input_std{};
  float output_mean = 0.0f, output_std = 1.0f;
};

struct GnnModel {
  GnnArchitecture arch;
  DenseLayer encoder1, encoder2;
  std::vector<MessagePassingLayer> layers;
  DenseLayer decoder1, decoder2;
  GnnNormalisation normalisation;
};

// A pressure the network should neither learn, be judged on nor take its scale from:
// |p - p_s| above kOutlierHeads times the frame's largest hydrostatic pressure. The PPE solve now
// and then leaves an isolated particle at an impact with 10^6 to 10^9 Pa (seen in the dam-break
// sweep at dx = 0.02 m, one particle in ~10^6); such values are artefacts of a nearly empty
// neighbourhood, not flow, and one of them outweighs every other error of a frame.
inline constexpr double kOutlierHeads = 20.0;
inline bool is_pressure_outlier(double p_dynamic, double frame_max_p_s) {
  return std::abs(p_dynamic) > kOutlierHeads * frame_max_p_s;
}

// The pressure scale of a frame for a model with frame_pressure_scale: s = the rms of
// p_previous - p_s (inputs channel 3) over the frame's fluid particles, outliers left out, summed
// in their order; at least kGnnPressureScaleFloor times the frame's largest p_s (frames near
// rest, whose p_previous - p_s is round-off); 1 Pa where both are zero.
inline constexpr double kGnnPressureScaleFloor = 1e-3;
double gnn_pressure_scale(const float* raw_inputs, std::size_t nodes, double p_s_max);
// For a model with frame_pressure_scale: rewrites the raw inputs of a frame in place, gamma to
// gamma dx^2 / s and p_previous - p_s to (p_previous - p_s) / s, and returns s, the factor of the
// network's output in Pa. Returns 1 and leaves the inputs alone for other models. dx: the frame's
// particle spacing.
double apply_gnn_pressure_scale(const GnnArchitecture& arch, float* raw_inputs, std::size_t nodes, double dx, double p_s_max);

// A model of the given architecture with all weights zero and unit normalisation (the shapes set).
GnnModel make_gnn_model_shapes(const GnnArchitecture& arch);
// Throws std::invalid_argument naming the first array whose size does not match the architecture.
void check_gnn_model(const GnnModel& model);

}  // namespace isph
