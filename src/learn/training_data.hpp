#pragma once
// A dataset split loaded for training: per frame, the fluid particles' standardised inputs and
// target, the loss weights of Eq. (21), the raw values the metrics need, and the graph.
#include <torch/torch.h>

#include <functional>
#include <string>
#include <vector>

#include "dataset/dataset_file.hpp"
#include "learn/message_passing.hpp"

namespace isph::learn {

struct FrameSample {
  int dataset = 0, trajectory = 0, frame = 0, frames_in_trajectory = 0;
  torch::Tensor inputs;        // (n, 4) standardised
  torch::Tensor target;        // (n) standardised p - p_s
  torch::Tensor loss_weight;   // (n) Eq. (21): 0 on the free surface, 3 within 3 dx of a wall, 2 within 6 dx, else 1
  // (n) the squared error's factor, (pooled target std / the dataset's)^2, so that each dataset of
  // several trained on together is scored in its own pressure scale; undefined (1) for one dataset.
  torch::Tensor loss_scale;
  torch::Tensor target_raw;    // (n) p - p_s [Pa]
  torch::Tensor previous_raw;  // (n) previous p - p_s [Pa] (the persistence baseline)
  torch::Tensor interior;      // (n) float 1 off the free surface (and not an outlier)
  std::size_t outliers = 0;    // particles left out as pressure outliers (gnn_model.hpp)
  // The frame's pressure scale s [Pa] for a model with frame_pressure_scale (the inputs gamma and
  // p_previous - p_s and the target are in units of it, the output is multiplied by it); 1 otherwise.
  double pressure_scale = 1.0;
  GraphTensors graph;
};

// A model with frame_pressure_scale is standardised over its scaled training frames: the sums
// of gamma dx^2 / s and (p_previous - p_s) / s over the fluid particles, and of the target over
// those off the free surface, outliers left out of all three, as the dataset's statistics are
// taken (dataset_file.hpp).
struct ScaledMoments {
  RunningMoments gamma, p_previous, target;
  // z with the scaled channels' and the output's statistics set from these sums (no sums: mean 0,
  // standard deviation 1).
  GnnNormalisation normalisation(GnnNormalisation z) const;
};

// Eq. (21)'s weight of a fluid particle.
float wall_loss_weight(bool free_surface, double wall_distance, double dx);

// Loads `groups` of DIR/<split>.h5, every `stride`-th frame, standardised with `z`;
// `progress(done, total)` per trajectory. The frames carry `dataset` as their dataset's index and,
// where loss_scale > 0, that factor on every particle (0: no factor, a dataset trained on alone).
// With arch.frame_pressure_scale the inputs and target are scaled by each frame's pressure scale
// before z is applied; `scaled` (if given) receives the sums of the scaled values.
std::vector<FrameSample> load_split(const DatasetInfo& info, const std::string& split, const std::vector<std::string>& groups,
                                    const GnnArchitecture& arch, const GnnNormalisation& z, int stride, int dataset = 0,
                                    float loss_scale = 0.0f, const std::function<void(std::size_t, std::size_t)>& progress = {},
                                    ScaledMoments* scaled = nullptr);
// Standardises the scaled channels and the target of frames loaded with unit statistics for them
// (ScaledMoments{}.normalisation) with z's.
void standardise_scaled(std::vector<FrameSample>& frames, const GnnNormalisation& z);

// Several frames as one batch (block-diagonal graph).
FrameSample concatenate(const std::vector<const FrameSample*>& frames);

}  // namespace isph::learn
