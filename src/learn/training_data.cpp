#include "learn/training_data.hpp"

#include <algorithm>

#include "dataset/trajectory.hpp"
#include "io/hdf5_file.hpp"

namespace isph::learn {

float wall_loss_weight(bool free_surface, double wall_distance, double dx) {
  if (free_surface) return 0.0f;
  if (wall_distance < 3.0 * dx) return 3.0f;
  if (wall_distance < 6.0 * dx) return 2.0f;
  return 1.0f;
}

GnnNormalisation ScaledMoments::normalisation(GnnNormalisation z) const {
  auto set = [](const RunningMoments& m, float& mean, float& sd) {
    mean = static_cast<float>(m.mean()), sd = std::max(static_cast<float>(m.std()), 1e-12f);
  };
  set(gamma, z.input_mean[2], z.input_std[2]);
  set(p_previous, z.input_mean[3], z.input_std[3]);
  set(target, z.output_mean, z.output_std);
  return z;
}

std::vector<FrameSample> load_split(const DatasetInfo& info, const std::string& split, const std::vector<std::string>& groups,
                                    const GnnArchitecture& arch, const GnnNormalisation& z, int stride, int dataset, float loss_scale,
                                    const std::function<void(std::size_t, std::size_t)>& progress, ScaledMoments* scaled) {
  const Hdf5Location file = open_hdf5_file((info.dir / (split + ".h5")).string());
  const double r0 = arch.r0_over_dx * info.dx;
  std::vector<FrameSample> out;
  GnnGraph graph;
  std::vector<float> raw;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const Trajectory t = read_trajectory(file.open_group(groups[g]));
    const auto n = static_cast<std::int64_t>(t.n_fluid);
    for (std::size_t f = 0; f < t.frames; f += static_cast<std::size_t>(std::max(stride, 1))) {
      FrameSample s;
      s.dataset = dataset, s.trajectory = static_cast<int>(g), s.frame = static_cast<int>(f), s.frames_in_trajectory = static_cast<int>(t.frames);
      s.inputs = torch::empty({n, kGnnInputs});
      s.target = torch::empty({n});
      s.loss_weight = torch::empty({n});
      s.target_raw = torch::empty({n});
      s.previous_raw = torch::empty({n});
      s.interior = torch::empty({n});
      float* in = s.inputs.data_ptr<float>();
      const double ps_max = frame_max_hydrostatic(t, f);
      // The raw inputs, scaled as the solver scales them (the identity for other models).
      t.gnn_inputs(f, raw);
      s.pressure_scale = apply_gnn_pressure_scale(arch, raw.data(), static_cast<std::size_t>(n), info.dx, ps_max);
      const double to_scaled = 1.0 / s.pressure_scale;
      for (std::int64_t i = 0; i < n; ++i) {
        const std::size_t k = t.at(f, static_cast<std::size_t>(i));
        for (int c = 0; c < kGnnInputs; ++c) in[i * kGnnInputs + c] = (raw[i * kGnnInputs + c] - z.input_mean[c]) / z.input_std[c];
        const float base = arch.predict_increment ? t.p_previous_dynamic[k] : 0.0f;
        const float target = arch.frame_pressure_scale ? static_cast<float>((t.p_dynamic[k] - base) * to_scaled) : t.p_dynamic[k] - base;
        s.target.data_ptr<float>()[i] = (target - z.output_mean) / z.output_std;
        s.target_raw.data_ptr<float>()[i] = t.p_dynamic[k];
        s.previous_raw.data_ptr<float>()[i] = t.p_previous_dynamic[k];
        // Outliers (gnn_model.hpp) are neither learnt nor scored.
        const bool outlier = is_outlier_particle(t, f, static_cast<std::size_t>(i), ps_max);
        s.loss_weight.data_ptr<float>()[i] = outlier ? 0.0f : wall_loss_weight(t.free_surface[k] != 0, t.wall_distance[k], info.dx);
        s.interior.data_ptr<float>()[i] = t.free_surface[k] || outlier ? 0.0f : 1.0f;
        s.outliers += outlier ? 1 : 0;
        if (scaled && !outlier) {
          scaled->gamma.add(raw[i * kGnnInputs + 2]), scaled->p_previous.add(raw[i * kGnnInputs + 3]);
          if (!t.free_surface[k]) scaled->target.add(target);
        }
      }
      if (loss_scale > 0.0f) s.loss_scale = torch::full({n}, loss_scale);
      build_gnn_graph(t.position.data() + t.at(f, 0) * 2, t.n_fluid, r0, arch.normalised_aggregation, graph);
      s.graph = to_tensors(graph);
      out.push_back(std::move(s));
    }
    if (progress) progress(g + 1, groups.size());
  }
  return out;
}

void standardise_scaled(std::vector<FrameSample>& frames, const GnnNormalisation& z) {
  for (auto& s : frames) {
    float* in = s.inputs.data_ptr<float>();
    float* target = s.target.data_ptr<float>();
    const std::int64_t n = s.inputs.size(0);
    for (std::int64_t i = 0; i < n; ++i) {
      for (int c = 2; c < 4; ++c) {
        float& v = in[i * kGnnInputs + c];
        v = (v - z.input_mean[c]) / z.input_std[c];
      }
      target[i] = (target[i] - z.output_mean) / z.output_std;
    }
  }
}

FrameSample concatenate(const std::vector<const FrameSample*>& frames) {
  if (frames.size() == 1) return *frames[0];
  FrameSample s;
  std::vector<torch::Tensor> in, tg, w, tr, pr, it;
  std::vector<const GraphTensors*> graphs;
  for (const auto* f : frames) {
    in.push_back(f->inputs), tg.push_back(f->target), w.push_back(f->loss_weight);
    tr.push_back(f->target_raw), pr.push_back(f->previous_raw), it.push_back(f->interior);
    graphs.push_back(&f->graph);
  }
  s.inputs = torch::cat(in), s.target = torch::cat(tg), s.loss_weight = torch::cat(w);
  if (frames[0]->loss_scale.defined()) {
    std::vector<torch::Tensor> scale;
    for (const auto* f : frames) scale.push_back(f->loss_scale);
    s.loss_scale = torch::cat(scale);
  }
  s.target_raw = torch::cat(tr), s.previous_raw = torch::cat(pr), s.interior = torch::cat(it);
  s.graph = learn::concatenate(graphs);
  return s;
}

}  // namespace isph::learn
