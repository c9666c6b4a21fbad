#include "app/model_command.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "dataset/dataset_file.hpp"
#include "dataset/trajectory.hpp"
#include "io/atomic_file.hpp"
#include "io/hdf5_file.hpp"
#include "io/model_file.hpp"
#include "pressure/gnn/gnn_inference.hpp"

namespace isph {
namespace {

std::size_t parameter_count(GnnModel m) {
  std::size_t n = 0;
  for (const auto& param : model_parameters(m)) n += param.values->size();
  return n;
}

void print_json_block(const char* title, const std::string& text) {
  fmt::print("{}:\n", title);
  try {
    const auto j = nlohmann::ordered_json::parse(text);
    for (const auto& [k, v] : j.items()) fmt::print("  {}: {}\n", k, v.is_string() ? v.get<std::string>() : v.dump());
  } catch (const std::exception&) {
    fmt::print("  {}\n", text);
  }
}

// Loads the model and checks it fits the dataset's spacing (runtime_error naming both otherwise); a
// model trained on several spacings (dx 0) fits every dataset.
ModelRecord read_model_for(const std::string& model, const DatasetInfo& info) {
  ModelRecord r = read_model_file(model);
  if (r.dx > 0.0 && std::abs(info.dx - r.dx) > 1e-9 * r.dx)
    throw std::runtime_error(fmt::format("{}: the model was trained at dx = {:g} m, the dataset has dx = {:g} m", model, r.dx, info.dx));
  return r;
}

// The network's p - p_s on one frame of a trajectory: its inputs and graph as the solver builds
// them, through the inference engine. The buffers are reused from call to call.
struct FramePredictor {
  // dx: the dataset's spacing, which the graph radius r0 is given in.
  FramePredictor(const ModelRecord& r, double dx, GnnPrecision precision = GnnPrecision::fp32)
      : record(r), dx(dx), engine(r.model, best_gnn_kernels(), precision) {}
  const ModelRecord& record;
  double dx;
  GnnInference engine;
  std::vector<float> inputs, out;
  GnnGraph graph;

  const std::vector<float>& run(const Trajectory& t, std::size_t frame) {
    const std::size_t n = t.n_fluid;
    t.gnn_inputs(frame, inputs);
    out.resize(n);
    const GnnArchitecture& a = record.model.arch;
    build_gnn_graph(t.position.data() + t.at(frame, 0) * 2, n, a.r0_over_dx * dx, a.normalised_aggregation, graph);
    const double scale = apply_gnn_pressure_scale(a, inputs.data(), n, dx, frame_max_hydrostatic(t, frame));
    engine.run(inputs.data(), graph, out.data());
    if (scale != 1.0)
      for (float& v : out) v = static_cast<float>(v * scale);
    return out;
  }
};

}  // namespace

int model_info_command(const std::string& path) {
  ModelRecord r;
  try {
    r = read_model_file(path);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  const auto& a = r.model.arch;
  const auto& z = r.model.normalisation;
  fmt::print("model: {} (format version {}, written by isph {})\n", path, kModelFormatVersion, r.program_version);
  fmt::print("architecture: encoder {} -> {} -> {}; {} message-passing layers of width {} (LayerNorm, aggregation, GELU, residual); "
             "decoder {} -> {} -> 1; GELU (tanh form); {} parameters\n",
             kGnnInputs, a.width, a.width, a.layers, a.width, a.width, a.decoder_width, parameter_count(r.model));
  const char* aggregation = a.normalised_aggregation ? "normalised by sum_j w_ij (Eq. 15)" : "not normalised";
  if (r.dx > 0.0)
    fmt::print("graph: r0 = {:g} dx = {:g} m (dx = {:g} m), edge weight r0/r - 1, aggregation {}\n", a.r0_over_dx, a.r0_over_dx * r.dx, r.dx,
               aggregation);
  else
    fmt::print("graph: r0 = {:g} dx (trained on several spacings: dx of the case), edge weight r0/r - 1, aggregation {}\n", a.r0_over_dx,
               aggregation);
  fmt::print("inputs (mean, std):\n");
  for (int k = 0; k < kGnnInputs; ++k) fmt::print("  {}: {:.6g}, {:.6g}\n", kGnnInputNames[k], z.input_mean[k], z.input_std[k]);
  if (a.predict_increment)
    fmt::print("output: {} = p_previous_dynamic + its change over the step (change: mean {:.6g}, std {:.6g})\n", kGnnOutputName,
               z.output_mean, z.output_std);
  else
    fmt::print("output: {} (mean {:.6g}, std {:.6g})\n", kGnnOutputName, z.output_mean, z.output_std);
  if (a.frame_pressure_scale)
    fmt::print("pressure scale: the frame's, s = rms of p_previous_dynamic over the fluid, outliers left out (at least {:g} of the largest p_s); "
               "inputs gamma dx^2 / s and p_previous_dynamic / s, output times s (the statistics above are of these)\n",
               kGnnPressureScaleFloor);
  print_json_block("training data", r.training_data);
  print_json_block("metrics", r.metrics);
  fmt::print("command: {}\n", r.command);
  return 0;
}

int model_predict_command(const ModelPredictOptions& o) {
  ModelRecord r;
  Trajectory t;
  DatasetInfo info;
  try {
    info = read_dataset_info(o.data_dir);
    r = read_model_for(o.model, info);
    const Hdf5Location f = open_hdf5_file((std::filesystem::path(o.data_dir) / (o.split + ".h5")).string());
    t = read_trajectory(f.open_group(o.trajectory));
    if (o.frame < 0 || static_cast<std::size_t>(o.frame) >= t.frames)
      throw std::runtime_error(fmt::format("--frame {}: the trajectory has frames 0..{}", o.frame, t.frames - 1));
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  const std::size_t n = t.n_fluid, f = static_cast<std::size_t>(o.frame);
  FramePredictor predictor(r, info.dx);
  const std::vector<float>& out = predictor.run(t, f);
  double e2 = 0, r2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = t.at(f, i);
    if (t.free_surface[k]) continue;
    e2 += std::pow(double(out[i]) - t.p_dynamic[k], 2);
    r2 += std::pow(double(t.p_dynamic[k]), 2);
  }
  try {
    write_atomically(o.out, [&](std::ostream& s) {
      s << "index,free_surface,prediction,target,previous\n";
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t k = t.at(f, i);
        s << fmt::format("{},{},{:.9g},{:.9g},{:.9g}\n", i, int(t.free_surface[k]), out[i], t.p_dynamic[k], t.p_previous_dynamic[k]);
      }
    });
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  fmt::print("{} {} frame {}: {} fluid particles, {} edges, relative L2 error of p - p_s off the free surface {:.4f}\n", o.split, o.trajectory,
             o.frame, n, predictor.graph.edges(), r2 > 0 ? std::sqrt(e2 / r2) : 0.0);
  return 0;
}

int model_evaluate_command(const ModelEvaluateOptions& o) {
  try {
    const DatasetInfo info = read_dataset_info(o.data_dir);
    const ModelRecord r = read_model_for(o.model, info);
    if (o.split != "train" && o.split != "test") throw std::runtime_error("--split must be train or test (got " + o.split + ")");
    GnnPrecision precision;
    if (!parse_gnn_precision(o.precision, precision))
      throw std::runtime_error(fmt::format("--precision must be {} (got {})", gnn_precision_names(), o.precision));
    const std::vector<std::string>& groups = o.split == "train" ? info.train_groups : info.test_groups;
    const Hdf5Location f = open_hdf5_file((std::filesystem::path(o.data_dir) / (o.split + ".h5")).string());
    FramePredictor predictor(r, info.dx, precision);
    double e2 = 0, r2 = 0, q2 = 0;
    std::size_t frames = 0;
    for (const std::string& g : groups) {
      const Trajectory t = read_trajectory(f.open_group(g));
      const std::size_t n = t.n_fluid;
      for (std::size_t fr = 0; fr < t.frames; fr += static_cast<std::size_t>(o.frame_stride)) {
        const std::vector<float>& out = predictor.run(t, fr);
        const double ps_max = frame_max_hydrostatic(t, fr);
        for (std::size_t i = 0; i < n; ++i) {
          const std::size_t k = t.at(fr, i);
          if (t.free_surface[k] || is_outlier_particle(t, fr, i, ps_max)) continue;  // as the training log scores
          e2 += std::pow(double(out[i]) - t.p_dynamic[k], 2);
          q2 += std::pow(double(t.p_previous_dynamic[k]) - t.p_dynamic[k], 2);
          r2 += std::pow(double(t.p_dynamic[k]), 2);
        }
        ++frames;
      }
    }
    const auto ratio = [&](double a) { return r2 > 0 ? std::sqrt(a / r2) : 0.0; };
    fmt::print("{} on {} {} ({} trajectories, {} frames, {}): relative L2 of p - p_s off the free surface {:.6f}, persistence {:.6f}\n",
               o.model, o.data_dir, o.split, groups.size(), frames, to_string(precision), ratio(e2), ratio(q2));
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace isph
