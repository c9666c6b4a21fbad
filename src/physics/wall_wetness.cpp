#include "physics/wall_wetness.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace isph {

void compute_wall_wetness(const Particles& P, const NeighbourSearch& search, const std::vector<double>& mirror_x,
                          const std::vector<double>& mirror_y, std::vector<double>& wetness) {
  const std::size_t nf = P.n_fluid, n = P.size();
  wetness.resize(n - nf);
  const double inv_dx2 = 1.0 / (P.dx * P.dx);
#pragma omp parallel for schedule(static)
  for (std::size_t i = nf; i < n; ++i) {
    const std::size_t k = i - nf;
    const double mx = P.x[i] + mirror_x[k], my = P.y[i] + mirror_y[k];
    double nearest2 = std::numeric_limits<double>::max();
    search.for_each_candidate(mx, my, [&](std::uint32_t j) {
      if (j >= nf) return;
      const double ex = P.x[j] - mx, ey = P.y[j] - my;
      nearest2 = std::min(nearest2, (ex * ex + ey * ey) * inv_dx2);
    });
    wetness[k] = std::clamp(2.0 * (1.0 - std::sqrt(nearest2)), 0.0, 1.0);
  }
}

}  // namespace isph
