#include "physics/wall_contact.hpp"

#include <algorithm>

namespace isph {

std::size_t enforce_wall_contact(Particles& P, const std::vector<WallFace>& faces) {
  const std::size_t nf = P.n_fluid;
  const double contact = 0.5 * P.dx, closest = 0.25 * P.dx;
  std::size_t corrected = 0;
#pragma omp parallel for schedule(static) reduction(+ : corrected)
  for (std::size_t i = 0; i < nf; ++i) {
    for (const WallFace& f : faces) {
      const double tx = f.x1 - f.x0, ty = f.y1 - f.y0;
      const double len2 = tx * tx + ty * ty;
      const double s = ((P.x[i] - f.x0) * tx + (P.y[i] - f.y0) * ty) / len2;
      if (s < 0.0 || s > 1.0) continue;
      const double d = (P.x[i] - f.x0) * f.nx + (P.y[i] - f.y0) * f.ny;
      if (d >= contact || d < -contact) continue;  // away from this face (or behind another one)
      const double un = (P.u[i] - f.u) * f.nx + (P.v[i] - f.v) * f.ny;
      bool changed = false;
      if (un < 0.0) {
        P.u[i] -= un * f.nx;
        P.v[i] -= un * f.ny;
        changed = true;
      }
      if (d < closest) {
        P.x[i] += (closest - d) * f.nx;
        P.y[i] += (closest - d) * f.ny;
        changed = true;
      }
      corrected += changed ? 1 : 0;
    }
  }
  return corrected;
}

}  // namespace isph
