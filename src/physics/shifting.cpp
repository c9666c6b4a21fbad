#include "physics/shifting.hpp"

#include <algorithm>
#include <cmath>

namespace isph {

ParticleShifting::ParticleShifting(ShiftingParameters params, const CubicSpline2D& kernel, double dx)
    : params_(params), h_(kernel.h()), w_dx_(kernel.value(dx)) {}

void ParticleShifting::apply(Particles& P, const PairGeometry& pg, double dt, Workspace& workspace) const {
  const NeighbourList& list = pg.neighbours;
  if (!params_.enabled) return;
  const std::size_t nf = P.n_fluid;
  const Workspace::Lease shifts = workspace.borrow(2, nf);
  double *const sx = shifts[0], *const sy = shifts[1];
  const double vol = P.volume();
  const double R = params_.tensile, inv_wdx = 1.0 / w_dx_;
  const double cap = params_.max_shift * P.dx, surface_cap = params_.max_surface_shift * P.dx;

  double max_speed2 = 0.0;
  if (params_.speed_floor > 0.0)
    for (std::size_t i = 0; i < nf; ++i) max_speed2 = std::max(max_speed2, P.u[i] * P.u[i] + P.v[i] * P.v[i]);
  const double speed_floor = params_.speed_floor * std::sqrt(max_speed2);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nf; ++i) {
    sx[i] = sy[i] = 0.0;
    if (P.free_surface[i] && !params_.free_surface) continue;
    double cx = 0.0, cy = 0.0, nx = 0.0, ny = 0.0;
    bool near = false;
    for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
      const std::uint32_t j = list.index[k];
      if (j < nf && P.free_surface[j]) near = true;
      const double rx = P.x[i] - P.x[j], ry = P.y[i] - P.y[j];
      const double f = pg.f[k];
      const double q = pg.w(rx, ry) * inv_wdx;
      const double q2 = q * q;
      const double a = (1.0 + R * q2 * q2) * f;
      cx += a * rx; cy += a * ry;
      nx += f * rx; ny += f * ry;
    }
    const double speed = std::max(std::sqrt(P.u[i] * P.u[i] + P.v[i] * P.v[i]), speed_floor);
    const double D = params_.coefficient * h_ * speed * dt + params_.pressure_coefficient * std::max(P.p[i], 0.0) * dt * dt / P.density;
    double dx = -D * vol * cx, dy = -D * vol * cy;
    if (near || P.free_surface[i]) {
      const double nn = std::sqrt(nx * nx + ny * ny);
      if (nn > 0.0) {
        nx /= nn; ny /= nn;
        const double dn = dx * nx + dy * ny;
        dx -= dn * nx; dy -= dn * ny;
      }
    }
    const double len = std::sqrt(dx * dx + dy * dy);
    const double cap_i = P.free_surface[i] ? surface_cap : cap;
    if (len > cap_i) { dx *= cap_i / len; dy *= cap_i / len; }
    sx[i] = dx; sy[i] = dy;
  }

#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nf; ++i) {
    P.x[i] += sx[i]; P.y[i] += sy[i];
  }
}

}  // namespace isph
