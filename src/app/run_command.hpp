#pragma once
// `isph run CASE.toml [--out DIR] [--set section.key=value ...] [--resume]`.
#include <string>
#include <vector>

namespace isph {

struct RunOptions {
  std::string case_file;
  std::string out_dir;  // empty: out/<case file stem>
  std::vector<std::string> overrides;
  bool resume = false;
  bool quiet = false;
};

// Exit codes: 0 completed, 2 bad input (nothing written), 3 the run diverged (frames kept).
int run_command(const RunOptions& options);

}  // namespace isph
