#include "physics/free_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace isph {

void compute_density_ratio(Particles& particles, const NeighbourList& list, const PairGeometry& pairs,
                           const CubicSpline2D& kernel, double lattice_sum, const double* wall_wetness) {
  const std::size_t nf = particles.n_fluid;
  const double w0 = kernel.value(0.0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nf; ++i) {
    double s = w0;
    for (std::uint32_t k = list.offset[i]; k < list.offset[i + 1]; ++k) {
      const std::uint32_t j = list.index[k];
      s += (wall_wetness && j >= nf) ? pairs.w[k] * wall_wetness[j - nf] : pairs.w[k];
    }
    particles.density_ratio[i] = s / lattice_sum;
  }
}

void FreeSurfaceDetector::detect(Particles& particles, const NeighbourList& list,
                                 const PairGeometry& pairs, const CubicSpline2D& kernel,
                                 double lattice_sum, const double* wall_wetness) {
  const std::size_t nf = particles.n_fluid;
  compute_density_ratio(particles, list, pairs, kernel, lattice_sum, wall_wetness);
  const double threshold = params_.density_ratio_threshold;
  candidate_.resize(nf);
  // Free-surface particles for the fs_pa test: those of the previous detection, and those whose
  // density ratio makes them candidates now.
  for (std::size_t i = 0; i < nf; ++i)
    candidate_[i] = particles.free_surface[i] != 0 || particles.density_ratio[i] <= threshold;

#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nf; ++i) {
    int n_inside = 0, n_candidates = 0;
    unsigned axis_quadrants = 0, diagonal_quadrants = 0;
    for (std::uint32_t k = list.offset[i]; k < list.offset[i + 1]; ++k) {
      if (pairs.w[k] <= 0.0) continue;
      const std::uint32_t j = list.index[k];
      if (wall_wetness && j >= nf && wall_wetness[j - nf] < 0.5) continue;  // a dry wall particle
      ++n_inside;
      if (j < nf && candidate_[j]) ++n_candidates;
      // Direction from i to j.
      const double dx = -pairs.rx[k], dy = -pairs.ry[k];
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
      surface = fs_pa && (!fs_pb || !fs_pc);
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
  cell_start_.assign(std::size_t(nx) * ny + 1, 0);
  cell_of_.resize(surface_.size());
  for (std::size_t s = 0; s < surface_.size(); ++s) {
    const std::uint32_t j = surface_[s];
    cell_of_[s] = std::uint32_t(cy_of(particles.y[j]) * nx + cx_of(particles.x[j]));
    ++cell_start_[cell_of_[s] + 1];
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  cell_fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  sorted_.resize(surface_.size());
  for (std::size_t s = 0; s < surface_.size(); ++s) sorted_[cell_fill_[cell_of_[s]]++] = surface_[s];
  const std::vector<std::uint32_t>& sorted = sorted_;

#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nf; ++i) {
    if (particles.free_surface[i]) continue;
    const double px = particles.x[i], py = particles.y[i];
    const int cx = cx_of(px), cy = cy_of(py);
    double best = std::numeric_limits<double>::max();
    std::uint32_t best_j = 0;
    const int max_ring = std::max(nx, ny);
    for (int ring = 0; ring <= max_ring; ++ring) {
      // Every point in ring `ring` is at least (ring - 1) cells away.
      const double reach = (ring - 1) * cell;
      if (ring > 0 && reach > 0.0 && reach * reach > best) break;
      for (int b = cy - ring; b <= cy + ring; ++b) {
        if (b < 0 || b >= ny) continue;
        const bool edge_row = (b == cy - ring || b == cy + ring);
        for (int a = cx - ring; a <= cx + ring; a += (edge_row ? 1 : 2 * ring)) {
          if (a >= 0 && a < nx) {
            const std::size_t c = std::size_t(b) * nx + a;
            for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
              const std::uint32_t j = sorted[k];
              const double dx = particles.x[j] - px, dy = particles.y[j] - py;
              const double d2 = dx * dx + dy * dy;
              if (d2 < best || (d2 == best && j < best_j)) { best = d2; best_j = j; }
            }
          }
          if (ring == 0) break;
        }
      }
    }
    const double z = particles.y[best_j] - py;
    particles.p_s[i] = rho * g * std::max(z, 0.0);
    surface_distance_[i] = std::sqrt(best);
  }
}

}  // namespace isph
