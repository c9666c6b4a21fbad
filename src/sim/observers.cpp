#include "sim/observers.hpp"

#include <algorithm>
#include <cmath>

namespace isph {

double sample_pressure(const Particles& P, const NeighbourSearch& search, const CubicSpline2D& kernel,
                       double x, double y) {
  const double h2 = kernel.support() * kernel.support();
  double sw = 0.0, swp = 0.0, fluid = 0.0;
  search.for_each_candidate(x, y, [&](std::uint32_t j) {
    const double dx = x - P.x[j], dy = y - P.y[j];
    const double r2 = dx * dx + dy * dy;
    if (r2 >= h2) return;
    const double w = kernel.value(std::sqrt(r2));
    sw += w;
    swp += w * P.p[j];
    if (P.is_fluid(j)) fluid += w;
  });
  if (fluid * P.volume() < 0.1 || sw <= 0.0) return 0.0;
  return swp / sw;
}

double sample_elevation(const Particles& P, const NeighbourSearch& search, const CubicSpline2D& kernel,
                        double x, double ymax) {
  const double h2 = kernel.support() * kernel.support();
  const double step = 0.25 * P.dx;
  for (double y = 0.5 * P.dx; y <= ymax; y += step) {
    double fluid = 0.0, wall = 0.0;
    search.for_each_candidate(x, y, [&](std::uint32_t j) {
      const double dx = x - P.x[j], dy = y - P.y[j];
      const double r2 = dx * dx + dy * dy;
      if (r2 >= h2) return;
      (P.is_fluid(j) ? fluid : wall) += kernel.value(std::sqrt(r2)) * P.volume();
    });
    const double open = std::max(1.0 - wall, 0.05);
    if (fluid / open < 0.5) return y;
  }
  return ymax;
}

Diagnostics compute_diagnostics(const Simulation& sim, const StepReport& last) {
  const Particles& P = sim.particles();
  Diagnostics d;
  d.time = sim.time();
  const double V0 = P.volume(), m = P.mass(), g = -sim.gravity_y();
  double front = -1e300, column = 0.0;
  for (std::size_t i = 0; i < P.n_fluid; ++i) {
    d.volume += P.free_surface[i] ? V0 : V0 / P.density_ratio[i];
    d.kinetic_energy += 0.5 * m * (P.u[i] * P.u[i] + P.v[i] * P.v[i]);
    d.potential_energy += m * g * P.y[i];
    front = std::max(front, P.x[i]);
    if (P.x[i] < 2.0 * P.dx) column = std::max(column, P.y[i]);
  }
  d.front_x = front;
  d.column_height = column;
  d.max_speed = last.max_speed;
  d.ppe_iterations = last.ppe_iterations;
  return d;
}

std::vector<double> sample_probes(const Simulation& sim, const NeighbourSearch& search,
                                  const std::vector<ProbeConfig>& probes) {
  std::vector<double> values;
  values.reserve(probes.size());
  const Particles& P = sim.particles();
  for (const ProbeConfig& p : probes) {
    if (p.kind == ProbeKind::pressure) values.push_back(sample_pressure(P, search, sim.kernel(), p.x, p.y));
    else values.push_back(sample_elevation(P, search, sim.kernel(), p.x, 1.5 * sim.tank().height));
  }
  return values;
}

}  // namespace isph
