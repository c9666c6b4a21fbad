#pragma once
// Checkpoints: the full state of a run (particles, clock, output bookkeeping, running statistics)
// in one binary file, written atomically. A run resumed from it continues bit for bit.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/particles.hpp"
#include "io/vtk_writer.hpp"
#include "sim/simulation.hpp"

namespace isph {

struct RunStatistics {
  std::int64_t ppe_iterations_sum = 0;
  std::int64_t ppe_unconverged_steps = 0;
  double volume_error_max = 0.0;
  std::int64_t wall_crossings = 0;
  double cfl_max = 0.0;
  double wall_penetration_max = 0.0;  // m, before the wall contact correction
  double wall_seconds = 0.0;  // spent before the checkpoint
  // Pressure modes: steps whose pressure the network gave, steps the PPE solved (before
  // gnn_start, warm-started, guard fallbacks), guard fallbacks alone, seconds of the pressure stage.
  std::int64_t gnn_steps = 0, ppe_steps = 0, guard_fallbacks = 0;
  double pressure_seconds = 0.0;
  // Checkpoints written so far (a checkpoint's own count includes it) and the wall-clock seconds
  // they took (its own not yet).
  std::int64_t checkpoints_written = 0;
  double checkpoint_seconds = 0.0;
};

struct Checkpoint {
  std::string case_fingerprint;  // the case as run (file and overrides): resume refuses another
  SimulationClock clock;
  Particles particles;
  NeighbourBuildPositions neighbours;
  std::vector<FrameEntry> frames;
  std::uint64_t probes_bytes = 0, diagnostics_bytes = 0;
  double initial_volume = 0.0;
  RunStatistics stats;
};

void save_checkpoint(const std::filesystem::path& path, const Checkpoint& c);
// Throws std::runtime_error naming the file if it is missing, truncated or not a checkpoint.
Checkpoint load_checkpoint(const std::filesystem::path& path);

}  // namespace isph
