#pragma once
// Wall-clock seconds since a steady_clock time point: the timings of the time loop and the commands.
#include <chrono>

namespace isph {

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace isph
