#include "learn/train_command.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <numeric>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "core/random.hpp"
#include "core/stopwatch.hpp"
#include "io/atomic_file.hpp"
#include "io/model_file.hpp"
#include "io/text_file.hpp"
#include "learn/gnn_network.hpp"
#include "learn/training_data.hpp"

namespace fs = std::filesystem;

namespace isph::learn {
namespace {

using clock_type = std::chrono::steady_clock;

torch::Tensor weighted_loss(const torch::Tensor& prediction, const FrameSample& s) {
  const torch::Tensor w = s.loss_scale.defined() ? s.loss_weight * s.loss_scale : s.loss_weight;
  return (w * (prediction - s.target).square()).sum() / s.loss_weight.sum().clamp_min(1e-12);
}

struct Errors {
  double loss = 0.0;            // Eq. (19) with Eq. (21) weights, standardised units, averaged over frames
  double rel_l2 = 0.0;          // ||p^ - p|| / ||p|| off the free surface, p = p - p_s [Pa]
  double persistence_rel_l2 = 0.0;  // the same for p^ = the previous step's p - p_s
  std::array<double, 4> rel_l2_by_quarter{}, persistence_by_quarter{};  // by frame range within the trajectories
  std::vector<double> rel_l2_by_dataset, persistence_by_dataset;         // by dataset, where several are trained on
};

Errors evaluate(GnnNetwork& net, const std::vector<FrameSample>& frames, const GnnNormalisation& z, std::size_t datasets) {
  torch::NoGradGuard no_grad;
  net->eval();
  Errors e;
  double err2 = 0, ref2 = 0, pers2 = 0;
  std::array<double, 4> qe{}, qr{}, qp{};
  std::vector<double> de2(datasets), dr2(datasets), dp2(datasets);
  for (const auto& s : frames) {
    const torch::Tensor q = net->forward(s.inputs, s.graph);
    e.loss += weighted_loss(q, s).item<double>();
    torch::Tensor p = q * z.output_std + z.output_mean;
    if (net->arch.frame_pressure_scale) p = p * s.pressure_scale;
    if (net->arch.predict_increment) p = p + s.previous_raw;
    const double de = ((p - s.target_raw).square() * s.interior).sum().item<double>();
    const double dr = (s.target_raw.square() * s.interior).sum().item<double>();
    const double dp = ((s.previous_raw - s.target_raw).square() * s.interior).sum().item<double>();
    err2 += de, ref2 += dr, pers2 += dp;
    const int quarter = std::min(3, 4 * s.frame / std::max(s.frames_in_trajectory, 1));
    qe[quarter] += de, qr[quarter] += dr, qp[quarter] += dp;
    de2[s.dataset] += de, dr2[s.dataset] += dr, dp2[s.dataset] += dp;
  }
  net->train();
  e.loss /= std::max<std::size_t>(frames.size(), 1);
  auto ratio = [](double a, double b) { return b > 0 ? std::sqrt(a / b) : 0.0; };
  e.rel_l2 = ratio(err2, ref2);
  e.persistence_rel_l2 = ratio(pers2, ref2);
  for (int k = 0; k < 4; ++k) e.rel_l2_by_quarter[k] = ratio(qe[k], qr[k]), e.persistence_by_quarter[k] = ratio(qp[k], qr[k]);
  if (datasets > 1)
    for (std::size_t d = 0; d < datasets; ++d)
      e.rel_l2_by_dataset.push_back(ratio(de2[d], dr2[d])), e.persistence_by_dataset.push_back(ratio(dp2[d], dr2[d]));
  return e;
}

// What a checkpoint must match to be resumed.
std::string fingerprint(const TrainOptions& o, const std::vector<DatasetInfo>& infos) {
  std::string metadata;
  for (std::size_t d = 0; d < infos.size(); ++d) {
    if (d > 0) metadata += '+';
    metadata += read_text_file(infos[d].dir / "metadata.json");
  }
  return fmt::format("{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}|{}", metadata, o.epochs, o.arch.width, o.arch.layers, o.arch.decoder_width,
                     o.arch.r0_over_dx, o.arch.normalised_aggregation + 2 * o.arch.predict_increment + 4 * o.arch.frame_pressure_scale, o.learning_rate, o.lr_step, o.lr_decay, o.batch_frames,
                     o.frame_stride) + fmt::format("|{}", o.seed);
}

std::string path_with(const std::string& model, const std::string& suffix) {
  fs::path p(model);
  return (p.parent_path() / (p.stem().string() + suffix)).string();
}

void shuffle(std::vector<std::size_t>& v, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (std::size_t i = v.size(); i > 1; --i) {
    const std::size_t j = static_cast<std::size_t>(uniform01(rng) * static_cast<double>(i));
    std::swap(v[i - 1], v[j]);
  }
}

// A dataset's folder name, also where its path is given with a trailing slash or as ".".
std::string dataset_name(const DatasetInfo& info) { return fs::weakly_canonical(info.dir).filename().string(); }

int train(const TrainOptions& o, const std::vector<DatasetInfo>& infos) {
  const auto t_load = clock_type::now();
  GnnNormalisation z = training_normalisation(infos, o.arch);
  const bool several = infos.size() > 1, scaled = o.arch.frame_pressure_scale;
  // A model with the frame's pressure scale is standardised over its scaled training frames: they
  // are loaded with unit statistics for the scaled values, then standardised once all the
  // training frames' sums are in, before the test frames are loaded.
  if (scaled) z = ScaledMoments{}.normalisation(z);
  ScaledMoments scaled_moments;
  std::vector<FrameSample> train_frames, test_frames;
  std::vector<std::size_t> train_counts, test_counts;
  for (const std::string split : {"train", "test"}) {
    if (split == "test" && scaled) {
      z = scaled_moments.normalisation(z);
      standardise_scaled(train_frames, z);
    }
    for (std::size_t d = 0; d < infos.size(); ++d) {
      const DatasetInfo& info = infos[d];
      auto loading = [&](std::size_t done, std::size_t total) {
        if (!o.quiet && (done == total || done % 10 == 0))
          fmt::print(stderr, "loading {}{}: {}/{} trajectories\n", several ? dataset_name(info) + " " : "", split, done, total);
      };
      // Several datasets, unscaled: each one's squared error in units of its own target's standard
      // deviation. (The frame's pressure scale already brings them to the same units.)
      const float scale =
          several && !scaled ? std::pow(z.output_std / training_normalisation(info, o.arch).output_std, 2.0f) : 0.0f;
      const bool train = split == "train";
      auto part = load_split(info, split, train ? info.train_groups : info.test_groups, o.arch, z, o.frame_stride,
                             static_cast<int>(d), scale, loading, train && scaled ? &scaled_moments : nullptr);
      if (part.empty()) throw std::runtime_error(info.dir.string() + ": the dataset has no " + split + " frames");
      (train ? train_counts : test_counts).push_back(part.size());
      for (auto& f : part) (train ? train_frames : test_frames).push_back(std::move(f));
    }
  }
  std::size_t outliers = 0;
  for (const auto* set : {&train_frames, &test_frames})
    for (const auto& s : *set) outliers += s.outliers;
  if (!o.quiet)
    fmt::print(stderr, "{} train and {} test frames loaded in {:.1f} s; {} particle values left out as pressure outliers\n", train_frames.size(),
               test_frames.size(), seconds_since(t_load), outliers);

  torch::manual_seed(o.seed);
  GnnNetwork net(o.arch);
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(o.learning_rate));
  const int lr_step = o.lr_step > 0 ? o.lr_step : std::max(1, o.epochs / 4);
  const std::string log_path = path_with(o.out, ".training.csv"), ckpt_path = path_with(o.out, ".checkpoint");
  const std::string fp = fingerprint(o, infos);
  int first_epoch = 1;
  std::vector<std::string> log_lines;
  if (o.resume && fs::exists(ckpt_path)) {
    torch::serialize::InputArchive a;
    a.load_from(ckpt_path);
    torch::Tensor epoch, fp_bytes;
    a.read("epoch", epoch);
    a.read("fingerprint", fp_bytes);
    const std::string saved(static_cast<const char*>(fp_bytes.data_ptr()), static_cast<std::size_t>(fp_bytes.numel()));
    if (saved != fp) throw std::invalid_argument(ckpt_path + " was written for another dataset or other training options");
    torch::serialize::InputArchive m, opt;
    a.read("model", m);
    a.read("optimizer", opt);
    net->load(m);
    adam.load(opt);
    first_epoch = static_cast<int>(epoch.item<std::int64_t>()) + 1;
    std::ifstream in(log_path);
    for (std::string line; std::getline(in, line);) log_lines.push_back(line);
    log_lines.resize(std::min<std::size_t>(log_lines.size(), static_cast<std::size_t>(first_epoch)));  // header + done epochs
    if (!o.quiet) fmt::print(stderr, "resuming after epoch {}\n", first_epoch - 1);
  } else if (o.resume) {
    if (!o.quiet) fmt::print(stderr, "no checkpoint at {}; starting from epoch 1\n", ckpt_path);
  }
  if (log_lines.empty()) log_lines.push_back("epoch,train_loss,test_loss,test_rel_l2,persistence_rel_l2,learning_rate,seconds");

  std::vector<std::size_t> order(train_frames.size());
  Errors test{};
  double train_loss = 0.0;
  for (int epoch = first_epoch; epoch <= o.epochs; ++epoch) {
    const auto t0 = clock_type::now();
    const double lr = o.learning_rate * std::pow(o.lr_decay, (epoch - 1) / lr_step);
    for (auto& g : adam.param_groups()) static_cast<torch::optim::AdamOptions&>(g.options()).lr(lr);
    std::iota(order.begin(), order.end(), 0);
    shuffle(order, o.seed * 1000003u + static_cast<std::uint64_t>(epoch));
    double sum = 0.0;
    std::size_t batches = 0;
    for (std::size_t b = 0; b < order.size(); b += o.batch_frames) {
      std::vector<const FrameSample*> batch;
      for (std::size_t k = b; k < std::min(order.size(), b + o.batch_frames); ++k) batch.push_back(&train_frames[order[k]]);
      const FrameSample s = concatenate(batch);
      adam.zero_grad();
      const torch::Tensor loss = weighted_loss(net->forward(s.inputs, s.graph), s);
      loss.backward();
      adam.step();
      sum += loss.item<double>();
      ++batches;
    }
    train_loss = sum / std::max<std::size_t>(batches, 1);
    if (!std::isfinite(train_loss)) throw std::runtime_error(fmt::format("the training loss is not finite at epoch {}", epoch));
    test = evaluate(net, test_frames, z, infos.size());
    const double seconds = seconds_since(t0);
    log_lines.push_back(fmt::format("{},{:.6e},{:.6e},{:.6e},{:.6e},{:.3e},{:.2f}", epoch, train_loss, test.loss, test.rel_l2,
                                    test.persistence_rel_l2, lr, seconds));
    write_atomically(log_path, [&](std::ostream& s) { for (const auto& l : log_lines) s << l << "\n"; });
    {
      torch::serialize::OutputArchive a, m, opt;
      net->save(m);
      adam.save(opt);
      a.write("model", m);
      a.write("optimizer", opt);
      a.write("epoch", torch::tensor(static_cast<std::int64_t>(epoch)));
      a.write("fingerprint", torch::from_blob(const_cast<char*>(fp.data()), {static_cast<std::int64_t>(fp.size())}, torch::kInt8).clone());
      a.save_to(ckpt_path + ".tmp");
      fs::rename(ckpt_path + ".tmp", ckpt_path);
    }
    if (!o.quiet) {
      fmt::print(stderr, "epoch {}/{}: train loss {:.4e}, test loss {:.4e}, test rel L2 {:.4f} (persistence {:.4f}), lr {:.1e}, {:.1f} s\n",
                 epoch, o.epochs, train_loss, test.loss, test.rel_l2, test.persistence_rel_l2, lr, seconds);
      for (std::size_t d = 0; d < test.rel_l2_by_dataset.size(); ++d)
        fmt::print(stderr, "  {}: test rel L2 {:.4f} (persistence {:.4f})\n", dataset_name(infos[d]), test.rel_l2_by_dataset[d],
                   test.persistence_by_dataset[d]);
    }
  }
  if (first_epoch > o.epochs) test = evaluate(net, test_frames, z, infos.size());
  const Errors train_errors = evaluate(net, train_frames, z, infos.size());

  nlohmann::ordered_json metrics;
  metrics["epochs"] = o.epochs;
  metrics["train_loss"] = train_errors.loss;
  metrics["train_rel_l2"] = train_errors.rel_l2;
  metrics["test_loss"] = test.loss;
  metrics["test_rel_l2"] = test.rel_l2;
  metrics["test_persistence_rel_l2"] = test.persistence_rel_l2;
  metrics["test_zero_rel_l2"] = 1.0;
  metrics["test_rel_l2_by_frame_quarter"] = test.rel_l2_by_quarter;
  metrics["test_persistence_rel_l2_by_frame_quarter"] = test.persistence_by_quarter;
  if (several) {
    nlohmann::ordered_json by, pers;
    for (std::size_t d = 0; d < infos.size(); ++d)
      by[dataset_name(infos[d])] = test.rel_l2_by_dataset[d], pers[dataset_name(infos[d])] = test.persistence_by_dataset[d];
    metrics["test_rel_l2_by_dataset"] = by;
    metrics["test_persistence_rel_l2_by_dataset"] = pers;
  }
  metrics["note"] = "relative L2 of p - p_s over fluid particles off the free surface; quarters: frames [0, T/4), ..., [3T/4, T)";
  nlohmann::ordered_json data;
  if (!several) {
    const DatasetInfo& info = infos.front();
    data["dataset"] = dataset_name(info);
    data["description"] = info.description;
    data["dx"] = info.dx;
    data["dt"] = info.dt;
    data["frame_interval"] = info.frame_interval;
  } else {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (std::size_t d = 0; d < infos.size(); ++d)
      list.push_back({{"dataset", dataset_name(infos[d])}, {"description", infos[d].description}, {"dx", infos[d].dx},
                      {"dt", infos[d].dt}, {"frame_interval", infos[d].frame_interval}, {"train_frames", train_counts[d]},
                      {"test_frames", test_counts[d]}});
    data["datasets"] = list;
    data["loss"] = scaled ? "each frame in units of its own pressure scale; normalisation over the scaled training frames of all the datasets"
                          : "each dataset's squared errors in units of its own target's standard deviation; normalisation pooled over the datasets";
  }
  data["frame_stride"] = o.frame_stride;
  data["train_frames"] = train_frames.size();
  data["test_frames"] = test_frames.size();
  data["outliers_left_out"] = outliers;
  // One spacing for the model, or 0 where the datasets' differ: the graph radius then follows the
  // spacing of the case it runs in (r0 is given in dx, the inputs carry no length scale of the graph).
  double dx = infos.front().dx;
  for (const auto& info : infos)
    if (std::abs(info.dx - dx) > 1e-9 * dx) dx = 0.0;
  ModelRecord record;
  record.model = to_model(net, z);
  record.dx = dx;
  record.training_data = data.dump();
  record.metrics = metrics.dump();
  record.command = o.command_line;
  write_model_file(o.out, record);
  fs::remove(ckpt_path);
  if (!o.quiet)
    fmt::print(stderr, "wrote {}: test rel L2 {:.4f} (persistence {:.4f}, zero 1), by frame quarter {:.4f} {:.4f} {:.4f} {:.4f}\n", o.out,
               test.rel_l2, test.persistence_rel_l2, test.rel_l2_by_quarter[0], test.rel_l2_by_quarter[1], test.rel_l2_by_quarter[2],
               test.rel_l2_by_quarter[3]);
  return 0;
}

}  // namespace

int train_command(const TrainOptions& o) {
  std::vector<DatasetInfo> infos;
  try {
    if (o.epochs < 1 || o.batch_frames < 1 || o.frame_stride < 1) throw std::invalid_argument("--epochs, --batch-frames and --frame-stride must be at least 1");
    (void)make_gnn_model_shapes(o.arch);
    if (o.out.empty()) throw std::invalid_argument("--out MODEL.h5 is required");
    if (o.data_dirs.empty()) throw std::invalid_argument("--data DIR is required");
    for (const auto& dir : o.data_dirs) {
      infos.push_back(read_dataset_info(dir));
      // The record names each dataset by its folder's name.
      for (std::size_t d = 0; d + 1 < infos.size(); ++d)
        if (dataset_name(infos[d]) == dataset_name(infos.back()))
          throw std::invalid_argument(fmt::format("--data {} and --data {}: two datasets of the same name ({}); the model's record names "
                                                  "each dataset by its folder", infos[d].dir.string(), dir, dataset_name(infos.back())));
    }
    if (const auto parent = fs::path(o.out).parent_path(); !parent.empty()) fs::create_directories(parent);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  try {
    return train(o, infos);
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: training failed: {}\n", e.what());
    return 1;
  }
}

}  // namespace isph::learn
