#include "app/generate_command.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/stopwatch.hpp"
#include "dataset/dataset_file.hpp"
#include "dataset/sweep_spec.hpp"
#include "dataset/trajectory.hpp"
#include "io/atomic_file.hpp"
#include "io/text_file.hpp"

namespace fs = std::filesystem;

namespace isph {
namespace {

using clock_type = std::chrono::steady_clock;

std::string duration(double seconds) {
  const auto s = static_cast<long long>(std::llround(seconds));
  if (s < 60) return fmt::format("{} s", s);
  if (s < 3600) return fmt::format("{} min {:02d} s", s / 60, static_cast<int>(s % 60));
  return fmt::format("{} h {:02d} min", s / 3600, static_cast<int>(s / 60 % 60));
}

// Progress of the sweep: a line when a case finishes, and every 30 s the frames done overall.
class SweepProgress {
 public:
  SweepProgress(std::size_t total_frames, std::size_t done_frames, bool quiet)
      : total_(total_frames), done_(done_frames), first_(done_frames), quiet_(quiet), start_(clock_type::now()), last_(start_) {}
  void frame() {
    std::lock_guard lock(mutex_);
    ++done_;
    if (clock_type::now() - last_ > std::chrono::seconds(30)) print_overall();
  }
  void case_failed(const std::string& name, const std::string& why) {
    std::lock_guard lock(mutex_);
    fmt::print(stderr, "warning: {} {}\n", name, why);
  }
  void case_done(const std::string& name, std::size_t particles, double seconds) {
    std::lock_guard lock(mutex_);
    if (quiet_) return;
    fmt::print(stderr, "{} done: {} particles, {}\n", name, particles, duration(seconds));
    print_overall();
  }

 private:
  void print_overall() {
    last_ = clock_type::now();
    if (quiet_) return;
    const double elapsed = std::chrono::duration<double>(last_ - start_).count();
    const double rate = elapsed > 0 ? double(done_ - first_) / elapsed : 0.0;
    fmt::print(stderr, "  overall {}/{} frames ({:.0f} %), elapsed {}, ETA {}\n", done_, total_, 100.0 * done_ / total_,
               duration(elapsed), rate > 0 ? duration(double(total_ - done_) / rate) : "?");
  }
  std::mutex mutex_;
  std::size_t total_, done_, first_;
  bool quiet_;
  clock_type::time_point start_, last_;
};

std::string case_name(const SweepCase& c) { return fmt::format("{}_{:05d}", c.split, c.index); }

// What identifies the sweep: a DIR written for another sweep is not resumed.
nlohmann::ordered_json sweep_record(const SweepSpec& spec, const std::vector<SweepCase>& cases, const std::vector<std::string>& overrides) {
  nlohmann::ordered_json j;
  j["spec"] = read_text_file(spec.path);
  j["base_case"] = read_text_file(spec.base_case);
  j["overrides"] = overrides;
  j["program_version"] = ISPH_VERSION;
  auto& list = j["cases"] = nlohmann::ordered_json::array();
  for (const auto& c : cases) list.push_back({{"name", case_name(c)}, {"overrides", c.overrides}});
  return j;
}

}  // namespace

int generate_command(const GenerateOptions& o) {
  SweepSpec spec;
  std::vector<SweepCase> cases;
  try {
    if (o.jobs < 1) throw CaseError("--jobs must be at least 1");
    spec = load_sweep_spec(o.spec, o.overrides);
    cases = draw_sweep_cases(spec);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  const fs::path out = o.out_dir;
  const fs::path traj_dir = out / "trajectories";
  const std::string record = sweep_record(spec, cases, o.overrides).dump(1);
  try {
    fs::create_directories(traj_dir);
    const fs::path sweep_file = out / "sweep.json";
    if (fs::exists(sweep_file)) {
      if (read_text_file(sweep_file) != record) {
        fmt::print(stderr, "error: {} holds another sweep (its sweep.json differs from this spec, base case or --set values); "
                           "choose another --out or remove the folder\n", out.string());
        return 2;
      }
    } else {
      write_atomically(sweep_file, [&](std::ostream& s) { s << record; });
    }
    if (dataset_complete(out)) {
      if (!o.quiet) fmt::print(stderr, "{}: the dataset is complete; nothing to do\n", out.string());
      return 0;
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }

  std::vector<const SweepCase*> pending;
  std::size_t done_frames = 0;
  for (const auto& c : cases) {
    if (fs::exists(traj_dir / (case_name(c) + ".h5")) || fs::exists(diverged_marker(out, c))) done_frames += spec.frames;
    else pending.push_back(&c);
  }
  if (!o.quiet) {
    fmt::print(stderr, "{}: {} train + {} test trajectories of {} frames, {} scheme, dx = {:g} m; {} to run{}\n", spec.path,
               spec.train_cases, spec.test_cases, spec.frames, spec.scheme, spec.dx, pending.size(),
               pending.size() < cases.size() ? fmt::format(" ({} finished earlier)", cases.size() - pending.size()) : "");
  }
  SweepProgress progress(cases.size() * spec.frames, done_frames, o.quiet);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  std::string error;
  const int jobs = std::min<int>(o.jobs, static_cast<int>(std::max<std::size_t>(pending.size(), 1)));
  const int threads_each = std::max(1, omp_get_max_threads() / jobs);
  auto worker = [&]() {
    omp_set_num_threads(threads_each);
    while (!failed) {
      const std::size_t k = next++;
      if (k >= pending.size()) return;
      const SweepCase& c = *pending[k];
      const auto t0 = clock_type::now();
      try {
        const CaseConfig config = load_case(spec.base_case, c.overrides);
        Trajectory t = record_trajectory(config, spec.frames, spec.frame_interval, [&](int) { progress.frame(); });
        nlohmann::ordered_json params(c.parameters);
        t.parameters_json = params.dump();
        const fs::path file = traj_dir / (case_name(c) + ".h5");
        const fs::path tmp = file.string() + ".tmp";
        {
          Hdf5Location f = create_hdf5_file(tmp.string());
          write_trajectory(f, t);
        }
        fs::rename(tmp, file);
        progress.case_done(case_name(c), t.particles, seconds_since(t0));
      } catch (const TrajectoryDiverged& e) {
        // A case whose simulation diverges is left out (and listed in metadata.json), so that one
        // unstable draw does not stop the sweep; a rerun does not retry it.
        write_atomically(diverged_marker(out, c), [&](std::ostream& s) { s << e.what(); });
        progress.case_failed(case_name(c), fmt::format("{} ({}); left out of the dataset", e.what(),
                                                       nlohmann::ordered_json(c.parameters).dump()));
      } catch (const std::exception& e) {
        std::lock_guard lock(error_mutex);
        if (!failed) error = fmt::format("{} ({}): {}", case_name(c), nlohmann::ordered_json(c.parameters).dump(), e.what());
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (auto& th : pool) th.join();
  if (failed) {
    fmt::print(stderr, "error: {}\nfinished trajectories are kept in {}; rerun the same command to continue\n", error, traj_dir.string());
    return 1;
  }
  try {
    assemble_dataset(spec, cases, out, o.quiet);
    fs::remove_all(traj_dir);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: assembling the dataset: {}\n", e.what());
    return 1;
  }
  if (!o.quiet) fmt::print(stderr, "wrote {}, {} and {}\n", (out / "train.h5").string(), (out / "test.h5").string(), (out / "metadata.json").string());
  return 0;
}

}  // namespace isph
