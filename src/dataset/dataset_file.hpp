#pragma once
// A generated dataset folder: train.h5 and test.h5 (one group per trajectory, "00000", ...;
// trajectory.hpp lists its datasets) and metadata.json: the sweep (seed, spec, base case), dx,
// dt, frame interval, the fields with their shapes and units, each trajectory's parameters, the
// normalisation statistics of the network's inputs and output over the training split, and the
// program version. metadata.json is written last: a folder without it is not a finished dataset.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "dataset/sweep_spec.hpp"
#include "dataset/trajectory.hpp"
#include "pressure/gnn/gnn_model.hpp"

namespace isph {

inline constexpr const char* kDatasetFormat = "isph-pressure-dataset";
inline constexpr int kDatasetFormatVersion = 1;

// The pressure outliers (is_pressure_outlier, gnn_model.hpp) are neither learnt nor scored.
// The largest p_s over the fluid particles of a frame.
double frame_max_hydrostatic(const Trajectory& t, std::size_t frame);
// Whether either pressure of particle i in a frame is an outlier (frame_max_p_s: of that frame).
inline bool is_outlier_particle(const Trajectory& t, std::size_t frame, std::size_t i, double frame_max_p_s) {
  const std::size_t k = t.at(frame, i);
  return is_pressure_outlier(t.p_dynamic[k], frame_max_p_s) || is_pressure_outlier(t.p_previous_dynamic[k], frame_max_p_s);
}

bool dataset_complete(const std::filesystem::path& dir);
// DIR/trajectories/<split>_<index>.diverged: written (with the reason) where a case's simulation
// diverged; the case is then left out of the dataset and listed under "diverged" in metadata.json.
std::filesystem::path diverged_marker(const std::filesystem::path& dir, const SweepCase& c);
// Writes DIR/train.h5, DIR/test.h5 (each via .tmp and a rename) from DIR/trajectories/*.h5, then
// DIR/metadata.json.
void assemble_dataset(const SweepSpec& spec, const std::vector<SweepCase>& cases, const std::filesystem::path& dir, bool quiet);

// Count, mean and standard deviation of one quantity over a dataset's training split, as
// metadata.json holds them: what the statistics of several datasets pooled together need.
struct MomentSummary {
  double count = 0.0, mean = 0.0, std = 1.0;
};

// Running sums in double over a fixed order of values: the same statistics on every run.
struct RunningMoments {
  double n = 0, sum = 0, sum2 = 0;
  void add(double v) { n += 1, sum += v, sum2 += v * v; }
  double mean() const { return n > 0 ? sum / n : 0.0; }
  double std() const { return n > 1 ? std::sqrt(std::max(sum2 / n - mean() * mean(), 0.0)) : 1.0; }
};

struct DatasetInfo {
  std::filesystem::path dir;
  double dx = 0.0, dt = 0.0, frame_interval = 0.0;
  std::string description;  // base case and spec, for the model's record
  // The normalisation statistics: of the inputs, of p - p_s, and of p - p_previous over a step (the
  // increment target).
  std::array<MomentSummary, kGnnInputs> input_moments;
  MomentSummary output_moments, increment_moments;
  std::vector<std::string> train_groups, test_groups;
};
// Reads DIR/metadata.json; a missing or unfinished dataset throws std::runtime_error naming it.
DatasetInfo read_dataset_info(const std::filesystem::path& dir);
// The normalisation a network of `arch` trains with: the output statistics are those of its target.
GnnNormalisation training_normalisation(const DatasetInfo& info, const GnnArchitecture& arch);
// The same over several datasets trained on together: each statistic pooled over their training
// splits (count-weighted mean; variance the counts' mean of each variance plus the spread of the
// means). One dataset gives that dataset's own normalisation, to the bit.
GnnNormalisation training_normalisation(const std::vector<DatasetInfo>& infos, const GnnArchitecture& arch);

}  // namespace isph
