#include "dataset/dataset_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "dataset/trajectory.hpp"
#include "io/atomic_file.hpp"
#include "io/hdf5_file.hpp"
#include "io/text_file.hpp"

namespace fs = std::filesystem;

namespace isph {
namespace {

using Moments = RunningMoments;
nlohmann::ordered_json to_json(const Moments& m) { return {{"mean", m.mean()}, {"std", m.std()}, {"count", m.n}}; }

struct Statistics {
  std::array<Moments, kGnnInputs> in;
  Moments out, increment;
  double outliers = 0;
  // Inputs over every fluid particle (the network sees them all); the output over the fluid
  // particles off the free surface, where the loss is taken; outliers (either pressure) in neither.
  void add(const Trajectory& t) {
    for (std::size_t f = 0; f < t.frames; ++f) {
      const double ps_max = frame_max_hydrostatic(t, f);
      for (std::size_t i = 0; i < t.n_fluid; ++i) {
        if (is_outlier_particle(t, f, i, ps_max)) {
          outliers += 1;
          continue;
        }
        const std::size_t k = t.at(f, i);
        const auto x = t.gnn_inputs(f, i);
        for (int c = 0; c < kGnnInputs; ++c) in[c].add(x[c]);
        if (!t.free_surface[k]) out.add(t.p_dynamic[k]), increment.add(t.p_dynamic[k] - t.p_previous_dynamic[k]);
      }
    }
  }
};

nlohmann::ordered_json field_table() {
  auto f = [](const char* shape, const char* type, const char* units, const char* what) {
    return nlohmann::ordered_json{{"shape", shape}, {"type", type}, {"units", units}, {"description", what}};
  };
  nlohmann::ordered_json j;
  j["time"] = f("T", "float64", "s", "time of the pressure solve");
  j["particle_type"] = f("N", "int32", "", "0 fluid, 1 wall; fluid particles are the columns [0, n_fluid)");
  j["position"] = f("T,N,2", "float32", "m", "r*, where the pressure is solved");
  j["free_surface"] = f("T,N", "uint8", "", "1 on free-surface particles (p = 0)");
  j["wall_distance"] = f("T,N", "float32", "m", "distance to the nearest solid surface (0 on walls)");
  j["u_star"] = f("T,N,2", "float32", "m/s", "intermediate velocity u*");
  j["gamma"] = f("T,N", "float32", "Pa/m^2", "the PPE source of Eq. (9), rho/dt div u* blended with the density error (0 on walls)");
  j["p_previous_dynamic"] = f("T,N", "float32", "Pa", "previous pressure minus p_s");
  j["p_dynamic"] = f("T,N", "float32", "Pa", "solved pressure minus p_s (the target)");
  j["p_s"] = f("T,N", "float32", "Pa", "hydrostatic reference rho g z, z below the nearest free-surface particle");
  return j;
}

}  // namespace

double frame_max_hydrostatic(const Trajectory& t, std::size_t frame) {
  double m = 0.0;
  for (std::size_t i = 0; i < t.n_fluid; ++i) m = std::max(m, static_cast<double>(t.p_s[t.at(frame, i)]));
  return m;
}

fs::path diverged_marker(const fs::path& dir, const SweepCase& c) {
  return dir / "trajectories" / fmt::format("{}_{:05d}.diverged", c.split, c.index);
}

bool dataset_complete(const fs::path& dir) {
  return fs::exists(dir / "metadata.json") && fs::exists(dir / "train.h5") && fs::exists(dir / "test.h5");
}

void assemble_dataset(const SweepSpec& spec, const std::vector<SweepCase>& cases, const fs::path& dir, bool quiet) {
  Statistics stats;
  nlohmann::ordered_json splits, diverged = nlohmann::ordered_json::array();
  double dt = 0.0;
  for (const char* split : {"train", "test"}) {
    const fs::path file = dir / (std::string(split) + ".h5"), tmp = file.string() + ".tmp";
    auto& list = splits[split] = nlohmann::ordered_json::array();
    {
      Hdf5Location f = create_hdf5_file(tmp.string());
      for (const auto& c : cases) {
        if (c.split != split) continue;
        const std::string name = fmt::format("{:05d}", c.index);
        const fs::path src = dir / "trajectories" / fmt::format("{}_{}.h5", split, name);
        const fs::path marker = diverged_marker(dir, c);
        if (fs::exists(marker)) {
          diverged.push_back({{"split", split}, {"group", name}, {"parameters", c.parameters}, {"reason", read_text_file(marker)}});
          continue;
        }
        const Trajectory t = read_trajectory(open_hdf5_file(src.string()));
        write_trajectory(f.create_group(name), t);
        if (std::string(split) == "train") stats.add(t);
        dt = t.dt;
        list.push_back({{"group", name}, {"n_particles", t.particles}, {"n_fluid", t.n_fluid},
                        {"parameters", nlohmann::ordered_json::parse(t.parameters_json)}});
      }
    }
    fs::rename(tmp, file);
    if (!quiet) fmt::print(stderr, "assembled {} ({} trajectories)\n", file.string(), list.size());
  }
  nlohmann::ordered_json m;
  m["format"] = kDatasetFormat;
  m["format_version"] = kDatasetFormatVersion;
  m["program_version"] = ISPH_VERSION;
  m["spec"] = fs::path(spec.path).filename().string();
  m["base_case"] = fs::path(spec.base_case).filename().string();
  m["seed"] = spec.seed;
  m["scheme"] = spec.scheme;
  m["dx"] = spec.dx;
  m["dx_source"] = spec.dx_source;
  m["dt"] = dt;
  m["frames"] = spec.frames;
  m["frame_interval"] = spec.frame_interval;
  m["fields"] = field_table();
  m["normalisation"] = {{"over", "training split; inputs: fluid particles; output: fluid particles off the free surface; "
                                 "both without outliers"},
                        {"outlier_rule", fmt::format("|p - p_s| or |p_previous - p_s| above {:g} times the frame's largest p_s", kOutlierHeads)},
                        {"outliers", stats.outliers},
                        {"u_star", to_json(stats.in[0])}, {"v_star", to_json(stats.in[1])}, {"gamma", to_json(stats.in[2])},
                        {"p_previous_dynamic", to_json(stats.in[3])}, {"p_dynamic", to_json(stats.out)},
                        {"p_dynamic_increment", to_json(stats.increment)}};
  m["trajectories"] = splits;
  m["diverged"] = diverged;  // cases whose simulation diverged, left out of the dataset
  write_atomically(dir / "metadata.json", [&](std::ostream& s) { s << m.dump(1) << "\n"; });
}

namespace {

// The network's float normalisation from the statistics (a standard deviation of zero taken as 1e-12).
GnnNormalisation to_normalisation(const std::array<MomentSummary, kGnnInputs>& in, const MomentSummary& out) {
  GnnNormalisation z;
  for (int k = 0; k < kGnnInputs; ++k)
    z.input_mean[k] = static_cast<float>(in[k].mean), z.input_std[k] = std::max(static_cast<float>(in[k].std), 1e-12f);
  z.output_mean = static_cast<float>(out.mean), z.output_std = std::max(static_cast<float>(out.std), 1e-12f);
  return z;
}

MomentSummary pooled(const std::vector<MomentSummary>& parts) {
  MomentSummary p;
  p.count = 0.0;
  double sum = 0.0;
  for (const auto& m : parts) {
    if (m.count <= 0.0)
      throw std::invalid_argument("a dataset's normalisation statistics have no count to pool them by (metadata.json without \"count\")");
    p.count += m.count, sum += m.count * m.mean;
  }
  p.mean = sum / p.count;
  double var = 0.0;
  for (const auto& m : parts) var += m.count * (m.std * m.std + (m.mean - p.mean) * (m.mean - p.mean));
  p.std = std::sqrt(var / p.count);
  return p;
}

}  // namespace

GnnNormalisation training_normalisation(const DatasetInfo& info, const GnnArchitecture& arch) {
  return to_normalisation(info.input_moments, arch.predict_increment ? info.increment_moments : info.output_moments);
}

GnnNormalisation training_normalisation(const std::vector<DatasetInfo>& infos, const GnnArchitecture& arch) {
  if (infos.empty()) throw std::invalid_argument("no dataset to take the normalisation from");
  if (infos.size() == 1) return training_normalisation(infos.front(), arch);
  auto gather = [&](auto&& pick) {
    std::vector<MomentSummary> parts;
    for (const auto& info : infos) parts.push_back(pick(info));
    return pooled(parts);
  };
  std::array<MomentSummary, kGnnInputs> in;
  for (int k = 0; k < kGnnInputs; ++k) in[k] = gather([k](const DatasetInfo& i) { return i.input_moments[k]; });
  return to_normalisation(in, gather([&](const DatasetInfo& i) { return arch.predict_increment ? i.increment_moments : i.output_moments; }));
}

DatasetInfo read_dataset_info(const fs::path& dir) {
  if (!dataset_complete(dir))
    throw std::runtime_error(dir.string() + ": not a finished dataset (train.h5, test.h5 and metadata.json are needed; run isph generate)");
  nlohmann::json m;
  try {
    std::ifstream in(dir / "metadata.json");
    m = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw std::runtime_error((dir / "metadata.json").string() + ": " + e.what());
  }
  if (m.value("format", "") != kDatasetFormat || m.value("format_version", 0) != kDatasetFormatVersion)
    throw std::runtime_error((dir / "metadata.json").string() + ": not a dataset of format " + kDatasetFormat + " version " +
                             std::to_string(kDatasetFormatVersion));
  DatasetInfo info;
  info.dir = dir;
  info.dx = m.at("dx");
  info.dt = m.at("dt");
  info.frame_interval = m.at("frame_interval");
  info.description = fmt::format("{} sweep of {} ({} scheme, dx = {:g} m, seed {}, {} train / {} test trajectories of {} frames)",
                                 m.at("spec").get<std::string>(), m.at("base_case").get<std::string>(),
                                 m.at("scheme").get<std::string>(), info.dx, m.at("seed").get<std::uint64_t>(),
                                 m["trajectories"]["train"].size(), m["trajectories"]["test"].size(), m.at("frames").get<int>());
  const auto& n = m.at("normalisation");
  auto moments = [&](const char* key) {
    const auto& q = n.at(key);
    return MomentSummary{q.value("count", 0.0), q.at("mean").get<double>(), q.at("std").get<double>()};
  };
  for (int k = 0; k < kGnnInputs; ++k) info.input_moments[k] = moments(kGnnInputNames[k]);
  info.output_moments = moments("p_dynamic");
  info.increment_moments = moments("p_dynamic_increment");
  for (const auto& t : m["trajectories"]["train"]) info.train_groups.push_back(t.at("group"));
  for (const auto& t : m["trajectories"]["test"]) info.test_groups.push_back(t.at("group"));
  return info;
}

}  // namespace isph
