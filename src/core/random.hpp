#pragma once
// Uniform numbers from a 64-bit Mersenne Twister, the same on every standard library (the
// library's distributions are not specified bit for bit): sweeps and training shuffles are
// reproducible from their seed everywhere.
#include <random>

namespace isph {

// Uniform in [0, 1) from the top 53 bits.
inline double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace isph
