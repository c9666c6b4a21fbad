#include "core/neighbour_search.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace isph {

NeighbourSearch::NeighbourSearch(GridBounds bounds, double cell_size)
    : bounds_(bounds), cell_size_(cell_size) {
  if (!(cell_size > 0.0)) throw std::invalid_argument("cell size must be positive");
  nx_ = std::max(1, static_cast<int>(std::ceil((bounds.xmax - bounds.xmin) / cell_size)));
  ny_ = std::max(1, static_cast<int>(std::ceil((bounds.ymax - bounds.ymin) / cell_size)));
  cell_start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
}

int NeighbourSearch::cell_x(double px) const {
  const double c = std::floor((px - bounds_.xmin) / cell_size_);
  return static_cast<int>(std::clamp(c, 0.0, double(nx_ - 1)));
}
int NeighbourSearch::cell_y(double py) const {
  const double c = std::floor((py - bounds_.ymin) / cell_size_);
  return static_cast<int>(std::clamp(c, 0.0, double(ny_ - 1)));
}

void NeighbourSearch::bin(const Particles& particles) {
  const std::size_t n = particles.size();
  cell_of_.resize(n);
  sorted_.resize(n);
  std::fill(cell_start_.begin(), cell_start_.end(), 0u);
  for (std::size_t i = 0; i < n; ++i) {
    // NaN positions clamp to cell 0; the simulation checks for them separately.
    const std::uint32_t c = static_cast<std::uint32_t>(cell_y(particles.y[i]) * nx_ + cell_x(particles.x[i]));
    cell_of_[i] = c;
    ++cell_start_[c + 1];
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  // Stable placement: particles of a cell keep increasing index order.
  std::vector<std::uint32_t>& fill = counts_;
  fill.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) sorted_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
}

void NeighbourSearch::build(const Particles& particles, double radius, NeighbourList& out) {
  if (radius > cell_size_ * (1.0 + 1e-12)) throw std::invalid_argument("search radius exceeds cell size");
  const std::size_t n = particles.size();
  const std::size_t nf = particles.n_fluid;
  const double r2max = radius * radius;
  const double* x = particles.x.data();
  const double* y = particles.y.data();
  counts_.resize(n);
  out.offset.resize(n + 1);

  auto visit = [&](std::size_t i, auto&& emit) {
    const bool i_fluid = i < nf;
    for_each_candidate(x[i], y[i], [&](std::uint32_t j) {
      if (j == i || (!i_fluid && j >= nf)) return;
      const double dx = x[i] - x[j], dy = y[i] - y[j];
      if (dx * dx + dy * dy < r2max) emit(j);
    });
  };

#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t c = 0;
    visit(i, [&](std::uint32_t) { ++c; });
    counts_[i] = c;
  }
  out.offset[0] = 0;
  for (std::size_t i = 0; i < n; ++i) out.offset[i + 1] = out.offset[i] + counts_[i];
  resize_for_overwrite(out.index, out.offset[n]);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t k = out.offset[i];
    visit(i, [&](std::uint32_t j) { out.index[k++] = j; });
  }
}

void NeighbourSearch::fluid_cell_order(std::size_t n_fluid, std::vector<std::uint32_t>& order) const {
  order.clear();
  for (std::uint32_t k : sorted_)
    if (k < n_fluid) order.push_back(k);
}

}  // namespace isph
