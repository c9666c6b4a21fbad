#pragma once
// `isph generate SPEC.toml --out DIR [--jobs N] [--set sweep.key=value ...]`: runs the sweep's
// cases with the PPE and writes DIR/train.h5, DIR/test.h5 and DIR/metadata.json (dataset_file.hpp).
// Each finished trajectory is first written to DIR/trajectories/<split>_<index>.h5 (through a
// .tmp file and a rename), so an interrupted sweep rerun with the same command skips the finished
// ones; the split files are assembled from them at the end, then the folder is removed.
#include <string>
#include <vector>

namespace isph {

struct GenerateOptions {
  std::string spec;
  std::string out_dir;
  int jobs = 1;  // trajectories run at once (each with nproc / jobs threads)
  std::vector<std::string> overrides;
  bool quiet = false;
};

// Exit codes: 0 done, 1 a case failed (finished trajectories kept), 2 bad input.
int generate_command(const GenerateOptions& options);

}  // namespace isph
