#include "physics/free_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace isph {

void compute_density_ratio(Particles& particles, const PairGeometry& pairs,
                           const CubicSpline2D& kernel, double lattice_sum, const double* wall_wetness) {
  const NeighbourList& list = pairs.neighbours;
  const std::size_t nf = particles.n_fluid;
  const double w0 = kernel.value(0.0);
  const double* x = particles.x.data();
  const double* y = particles.y.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nf; ++i) {
    const double xi = x[i], yi = y[i];
    double s = w0;
    for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
      const std::uint32_t j = list.index[k];
      const double w = pairs.w(xi - x[j], yi - y[j]);
      s += (wall_wetness && j >= nf) ? w * wall_wetness[j - nf] : w;
    }
    particles.density_ratio[i] = s / lattice_sum;
  }
}

void FreeSurfaceDetector::detect(Particles& particles, const PairGeometry& pairs, const CubicSpline2D& kernel,
                                 double lattice_sum, const double* wall_wetness) {
  const std::size_t nf = particles.n_fluid;
  const NeighbourList& list = pairs.neighbours;
  compute_density_ratio(particles, pairs, kernel, lattice_sum, wall_wetness);
  const double threshold = params_.density_ratio_threshold;
  const double quadrant_max = params_.quadrant_density_ratio_max > 0.0 ? params_.quadrant_density_ratio_max
                                                                       : std::numeric_limits<double>::infinity();
  candidate_.resize(nf);
  // Free-surface particles for the fs_pa test: those of the previous detection, and those whose
  // density ratio makes them candidates now.
  for (std::size_t i = 0; i < nf; ++i)
    candidate_[i] = particles.free_surface[i] != 0 || particles.density_ratio[i] <= threshold;

#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nf; ++i) {
    int n_inside = 0, n_candidates = 0;
    unsigned axis_quadrants = 0, diagonal_quadrants = 0;
    for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
      const std::uint32_t j = list.index[k];
      if (wall_wetness && j >= nf && wall_wetness[j - nf] < 0.5) continue;  // a dry wall particle
      ++n_inside;
      if (j < nf && candidate_[j]) ++n_candidates;
      // Direction from i to j.
      const double dx = -(particles.x[i] - particles.x[j]), dy = -(particles.y[i] - particles.y[j]);
      // Quadrants of the local x/y axes: [0,90), [90,180), [180,270), [270,360) degrees.
      const unsigned qa = dy >= 0.0 ? (dx > 0.0 ? 0u : 1u) : (dx < 0.0 ? 2u : 3u);
      // Quadrants bounded by y = x and y = -x: right, up, left, down.
      unsigned qd;
      if (std::abs(dx) > std::abs(dy)) qd = dx > 0.0 ? 0u : 2u;
      else qd = dy > 0.0 ? 1u : 3u;
      axis_quadrants |= 1u << qa;
      diagonal_quadrants |= 1u << qd;
    }
    const bool fs_pa = n_candidates > 1;
    const int count_axis = __builtin_popcount(axis_quadrants);
    const int count_diagonal = __builtin_popcount(diagonal_quadrants);
    const bool fs_pb = count_axis == 4, fs_pc = count_diagonal == 4;
    bool surface;
    if (n_inside == 0) {
      surface = true;  // an isolated particle (a droplet)
    } else if (particles.density_ratio[i] <= threshold) {
      surface = fs_pa || (count_axis <= 2 && count_diagonal <= 2);
    } else {
      surface = fs_pa && (!fs_pb || !fs_pc) && particles.density_ratio[i] <= quadrant_max;
    }
    particles.free_surface[i] = surface ? 1 : 0;
  }
  std::fill(particles.free_surface.begin() + nf, particles.free_surface.end(), 0);
}

void HydrostaticReference::compute(Particles& particles, double gravity_y) {
  const std::size_t nf = particles.n_fluid;
  const double g = -gravity_y;
  const double rho = particles.density;
  surface_.clear();
  for (std::size_t i = 0; i < nf; ++i)
    if (particles.free_surface[i]) surface_.push_back(static_cast<std::uint32_t>(i));
  std::fill(particles.p_s.begin(), particles.p_s.end(), 0.0);
  // No free surface: every particle is infinitely deep (a surface particle's distance stays 0).
  surface_distance_.assign(nf, surface_.empty() ? std::numeric_limits<double>::infinity() : 0.0);
  if (surface_.empty() || nf == 0) return;

  // A coarse grid over the free-surface particles, searched ring by ring from the query cell.
  double xmin = std::numeric_limits<double>::max(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  for (std::size_t i = 0; i < nf; ++i) {
    xmin = std::min(xmin, particles.x[i]); xmax = std::max(xmax, particles.x[i]);
    ymin = std::min(ymin, particles.y[i]); ymax = std::max(ymax, particles.y[i]);
  }
  const double cell = 4.0 * particles.dx;
  const int nx = std::max(1, int((xmax - xmin) / cell) + 1);
  const int ny = std::max(1, int((ymax - ymin) / cell) + 1);
  auto cx_of = [&](double px) { return std::clamp(int((px - xmin) / cell), 0, nx - 1); };
  auto cy_of = [&](double py) { return std::clamp(int((py - ymin) / cell), 0, ny - 1); };
  auto cell_of = [&](std::size_t i) { return std::size_t(cy_of(particles.y[i])) * nx + cx_of(particles.x[i]); };
  cell_start_.assign(std::size_t(nx) * ny + 1, 0);
  cell_of_.resize(surface_.size());
  for (std::size_t s = 0; s < surface_.size(); ++s) {
    const std::uint32_t j = surface_[s];
    cell_of_[s] = std::uint32_t(cell_of(j));
    ++cell_start_[cell_of_[s] + 1];
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  cell_fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  sorted_.resize(surface_.size());
  for (std::size_t s = 0; s < surface_.size(); ++s) sorted_[cell_fill_[cell_of_[s]]++] = surface_[s];
  const std::vector<std::uint32_t>& sorted = sorted_;

  // Calls f(j) for the surface particles ring of cells by ring of cells around (px, py)'s cell,
  // until beyond(d) says that a ring whose points are all at least d away is out of reach.
  auto walk_rings = [&](double px, double py, auto&& beyond, auto&& f) {
    const int cx = cx_of(px), cy = cy_of(py);
    const int max_ring = std::max(nx, ny);
    for (int ring = 0; ring <= max_ring; ++ring) {
      if (ring > 0 && beyond((ring - 1) * cell)) break;
      for (int b = cy - ring; b <= cy + ring; ++b) {
        if (b < 0 || b >= ny) continue;
        const bool edge_row = (b == cy - ring || b == cy + ring);
        for (int a = cx - ring; a <= cx + ring; a += (edge_row ? 1 : 2 * ring)) {
          if (a < 0 || a >= nx) continue;
          const std::size_t c = std::size_t(b) * nx + a;
          for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) f(sorted[k]);
        }
      }
    }
  };
  // The distance squared from (px, py) to its nearest surface particle.
  auto nearest_squared = [&](double px, double py) {
    double best = std::numeric_limits<double>::max();
    walk_rings(px, py, [&](double ring_distance) { return ring_distance > 0.0 && ring_distance * ring_distance > best; }, [&](std::uint32_t j) {
      const double dx = particles.x[j] - px, dy = particles.y[j] - py;
      best = std::min(best, dx * dx + dy * dy);
    });
    return best;
  };

  // The particles below the surface by cell: a cell's candidates are found once for all of them.
  // A particle lies within half a cell diagonal of its cell's centre, so its nearest surface
  // particle lies within d + one diagonal of the centre, d the centre's nearest distance; the
  // nearest among those candidates (ties to the lowest index) is the nearest of all.
  const std::size_t cells = std::size_t(nx) * ny;
  query_start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < nf; ++i)
    if (!particles.free_surface[i]) ++query_start_[cell_of(i) + 1];
  for (std::size_t c = 1; c <= cells; ++c) query_start_[c] += query_start_[c - 1];
  cell_fill_.assign(query_start_.begin(), query_start_.end() - 1);
  query_sorted_.resize(query_start_[cells]);
  for (std::size_t i = 0; i < nf; ++i)
    if (!particles.free_surface[i])
      query_sorted_[cell_fill_[cell_of(i)]++] = std::uint32_t(i);

  const double diagonal = cell * std::sqrt(2.0);
#pragma omp parallel
  {
    std::vector<std::uint32_t> near;
#pragma omp for schedule(dynamic, 16)
    for (std::size_t c = 0; c < cells; ++c) {
      if (query_start_[c] == query_start_[c + 1]) continue;
      const double ccx = xmin + (double(c % nx) + 0.5) * cell, ccy = ymin + (double(c / nx) + 0.5) * cell;
      const double d = std::sqrt(nearest_squared(ccx, ccy));
      const double radius = (d + diagonal) * (1.0 + 1e-9) + 1e-9 * cell;  // margin for rounding
      near.clear();
      walk_rings(ccx, ccy, [&](double ring_distance) { return ring_distance > radius; }, [&](std::uint32_t j) {
        const double dx = particles.x[j] - ccx, dy = particles.y[j] - ccy;
        if (dx * dx + dy * dy <= radius * radius) near.push_back(j);
      });
      for (std::uint32_t q = query_start_[c]; q < query_start_[c + 1]; ++q) {
        const std::uint32_t i = query_sorted_[q];
        const double px = particles.x[i], py = particles.y[i];
        double best = std::numeric_limits<double>::max();
        std::uint32_t best_j = 0;
        for (std::uint32_t j : near) {
          const double dx = particles.x[j] - px, dy = particles.y[j] - py;
          const double d2 = dx * dx + dy * dy;
          if (d2 < best || (d2 == best && j < best_j)) { best = d2; best_j = j; }
        }
        const double z = particles.y[best_j] - py;
        particles.p_s[i] = rho * g * std::max(z, 0.0);
        surface_distance_[i] = std::sqrt(best);
      }
    }
  }
}

void surface_layer_pressure(const Particles& particles, const PairGeometry& pairs, double gravity_y,
                            const double* dirichlet_share, double* pressure) {
  const NeighbourList& list = pairs.neighbours;
  const std::size_t nf = particles.n_fluid;
  const double layer = particles.density * (-gravity_y) * 0.5 * particles.dx;
  const double* x = particles.x.data();
  const double* y = particles.y.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nf; ++i) {
    pressure[i] = 0.0;
    if (!particles.free_surface[i] && !(dirichlet_share && dirichlet_share[i] > 0.0)) continue;
    double nx = 0.0, ny = 0.0;
    for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
      const std::uint32_t j = list.index[k];
      nx -= pairs.f[k] * (x[i] - x[j]);
      ny -= pairs.f[k] * (y[i] - y[j]);
    }
    const double norm = std::sqrt(nx * nx + ny * ny);
    if (norm > 0.0) pressure[i] = layer * std::max(0.0, ny / norm);
  }
}

void surface_dirichlet_share(const Particles& P, double threshold, double band, double* share) {
  const std::size_t nf = P.n_fluid;
  const double pi = std::acos(-1.0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nf; ++i) {
    const double t = (P.density_ratio[i] - threshold) / band;
    share[i] = P.free_surface[i] || t >= 1.0 ? 0.0 : t <= 0.0 ? 1.0 : 0.5 * (1.0 + std::cos(pi * t));
  }
}

}  // namespace isph
