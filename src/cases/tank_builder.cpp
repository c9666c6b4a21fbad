#include "cases/tank_builder.hpp"

#include <cmath>

namespace isph {

GridBounds TankGeometry::domain() const {
  const double m = wall_thickness;
  return {-m, -m, length + m, 4.0 * height + m};
}

GridBounds TankGeometry::grid() const {
  const double m = wall_thickness + 1e-9;
  return {-m, -m, length + m, 1.5 * height + m};
}

std::vector<WallFace> TankGeometry::faces() const {
  return {{0.0, 0.0, length, 0.0, 0.0, 1.0},
          {0.0, 0.0, 0.0, height, 1.0, 0.0},
          {length, 0.0, length, height, -1.0, 0.0}};
}

TankGeometry build_dam_break(const CaseConfig& c, Particles& P) {
  const double dx = c.dx;
  const int layers = c.wall_layers();
  P = Particles{};
  P.dx = dx;
  P.density = c.density;
  const std::size_t estimate = c.estimated_particles();
  for (auto* a : {&P.x, &P.y}) a->reserve(estimate);

  const long nw = std::lround(c.column_width / dx), nh = std::lround(c.column_height / dx);
  for (long j = 0; j < nh; ++j)
    for (long i = 0; i < nw; ++i) P.add((i + 0.5) * dx, (j + 0.5) * dx, ParticleKind::fluid);

  const double L = c.tank_length, H = c.tank_height;
  // Bottom, corners included: x from -(layers - 1/2) dx to beyond L + (layers - 1/2) dx.
  const long nb = static_cast<long>(std::floor((L + layers * dx) / dx + 1e-9)) + layers;
  for (int k = 0; k < layers; ++k)
    for (long i = 0; i < nb; ++i) {
      const double x = (i - layers + 0.5) * dx;
      if (x > L + layers * dx) break;
      P.add(x, -(k + 0.5) * dx, ParticleKind::wall);
    }
  // Side walls.
  const long ns = static_cast<long>(std::floor(H / dx + 1e-9));
  for (int k = 0; k < layers; ++k)
    for (long j = 0; j < ns; ++j) {
      P.add(-(k + 0.5) * dx, (j + 0.5) * dx, ParticleKind::wall);
      P.add(L + (k + 0.5) * dx, (j + 0.5) * dx, ParticleKind::wall);
    }
  TankGeometry g;
  g.length = L;
  g.height = H;
  g.wall_thickness = layers * dx;
  return g;
}

}  // namespace isph
