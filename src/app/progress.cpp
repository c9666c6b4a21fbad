#include "app/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <string>

namespace isph {

Progress::Progress(double end_time, std::int64_t total_steps, std::int64_t first_step, bool quiet)
    : end_time_(end_time), total_steps_(total_steps), first_step_(first_step), quiet_(quiet),
      tty_(isatty(fileno(stderr)) != 0), start_(std::chrono::steady_clock::now()), last_print_(start_) {}

void Progress::update(double time, std::int64_t step) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since_print = std::chrono::duration<double>(now - last_print_).count();
  const double fraction = total_steps_ > 0 ? double(step) / double(total_steps_) : 1.0;
  const int decile = static_cast<int>(fraction * 10.0);
  if (tty_) {
    if (since_print < 0.2 && step < total_steps_) return;
  } else if (decile == last_decile_ && since_print < 30.0) {
    return;
  }
  last_print_ = now;
  last_decile_ = decile;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0.0 ? double(step - first_step_) / elapsed : 0.0;
  const double eta = rate > 0.0 ? double(total_steps_ - step) / rate : 0.0;
  const std::string stats = fmt::format("t = {:.4f} / {:.4f} s  step {} / {}  {:.1f} steps/s  ETA {:.0f} s",
                                        time, end_time_, step, total_steps_, rate, eta);
  if (tty_) {
    constexpr int width = 30;
    const int filled = static_cast<int>(fraction * width);
    fmt::print(stderr, "\r[{}{}] {:3.0f}%  {}   ", std::string(filled, '#'), std::string(width - filled, '.'),
               100.0 * fraction, stats);
    drawn_ = true;
  } else {
    fmt::print(stderr, "progress {:3.0f}%  {}\n", 100.0 * fraction, stats);
  }
  std::fflush(stderr);
}

void Progress::finish() {
  if (drawn_) fmt::print(stderr, "\n");
  drawn_ = false;
}

}  // namespace isph
