#pragma once
// Progress of a run on stderr: a bar redrawn in place on a terminal, plain lines (every 10 % of
// the run or every 30 s) otherwise.
#include <chrono>
#include <cstdint>

namespace isph {

class Progress {
 public:
  Progress(double end_time, std::int64_t total_steps, std::int64_t first_step, bool quiet);
  void update(double time, std::int64_t step);
  void finish();

 private:
  double end_time_;
  std::int64_t total_steps_, first_step_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_, last_print_;
  int last_decile_ = -1;
  bool drawn_ = false;
};

}  // namespace isph
