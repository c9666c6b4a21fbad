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
  built_ = false;
  const std::size_t n = particles.size();
  cell_of_.resize(n);
  sorted_.resize(n);
  std::fill(cell_start_.begin(), cell_start_.end(), 0u);
  for (std::size_t i = 0; i < n; ++i) {
    // NaN positions clamp to cell 0; the simulation checks for them separately.
    const std::uint32_t c = cell_of(particles.x[i], particles.y[i]);
    cell_of_[i] = c;
    ++cell_start_[c + 1];
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  // Stable placement: particles of a cell keep increasing index order.
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) sorted_[fill_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
}

void NeighbourSearch::build(const Particles& particles, double radius) {
  if (radius > cell_size_ * (1.0 + 1e-12)) throw std::invalid_argument("search radius exceeds cell size");
  bin(particles);
  const std::size_t n = particles.size(), nf = particles.n_fluid;
  x_build_.assign(particles.x.begin(), particles.x.end());
  y_build_.assign(particles.y.begin(), particles.y.end());
  built_ = true;
  const double r2max = radius * radius;
  const double* x = x_build_.data();
  const double* y = y_build_.data();
  mask_offset_.resize(n + 1);
  mask_offset_[0] = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Scan scan;
    scan_of(cell_of_[i], scan);
    mask_offset_[i + 1] = mask_offset_[i] + (scan.size() + 63) / 64;
  }
  mask_.resize(mask_offset_[n]);
  offset_.resize(n + 1);
  offset_[0] = 0;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const bool i_fluid = i < nf;
    std::uint64_t* word = mask_.data() + mask_offset_[i];
    std::fill(word, mask_.data() + mask_offset_[i + 1], std::uint64_t{0});
    Scan scan;
    scan_of(cell_of_[i], scan);
    std::uint32_t p = 0, count = 0;
    for (int r = 0; r < 3; ++r)
      for (std::uint32_t k = scan.start[r]; k < scan.start[r] + scan.length[r]; ++k, ++p) {
        const std::uint32_t j = sorted_[k];
        if (j == i || (!i_fluid && j >= nf)) continue;
        const double dx = x[i] - x[j], dy = y[i] - y[j];
        if (dx * dx + dy * dy >= r2max) continue;
        word[p / 64] |= std::uint64_t{1} << (p % 64);
        ++count;
      }
    offset_[i + 1] = count;
  }
  for (std::size_t i = 0; i < n; ++i) offset_[i + 1] += offset_[i];
}

void NeighbourSearch::fluid_cell_order(std::size_t n_fluid, std::vector<std::uint32_t>& order) const {
  order.clear();
  for (std::uint32_t k : sorted_)
    if (k < n_fluid) order.push_back(k);
}

}  // namespace isph
