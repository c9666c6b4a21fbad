#pragma once
// Cell-linked-list neighbour search. Particles are binned into square cells of side >= the search
// radius (counting sort, stable, so the result does not depend on thread count); the neighbour
// list is a CSR array of candidate pairs within the search radius. Wall-wall pairs are never
// stored: no operator couples two wall particles. Particles outside the grid are clamped into the
// border cells, which keeps the search correct (distances are always checked) if slower.
#include <cstdint>
#include <vector>

#include "core/particles.hpp"
#include "core/work_array.hpp"

namespace isph {

struct NeighbourList {
  // Row i starts at index[offset[i]]; size n + 1, offset[n] the size of the slots (arrays indexed
  // like the list have at least that many entries).
  std::vector<std::uint32_t> offset;
  WorkArray<std::uint32_t> index;
  // Where each row ends: offset[i + 1], or row_end[i] in a list whose rows leave slots unused
  // (PairGeometry). Loop over [begin(i), end(i)).
  std::vector<std::uint32_t> row_end;
  std::uint32_t begin(std::size_t i) const { return offset[i]; }
  std::uint32_t end(std::size_t i) const { return row_end.empty() ? offset[i + 1] : row_end[i]; }
  std::size_t count(std::size_t i) const { return end(i) - begin(i); }
};

struct GridBounds {
  double xmin, ymin, xmax, ymax;
};

class NeighbourSearch {
 public:
  NeighbourSearch(GridBounds bounds, double cell_size);

  // Bins all particles into cells; must precede build() and the queries.
  void bin(const Particles& particles);
  // Builds the candidate list of all pairs closer than `radius` (<= cell size).
  void build(const Particles& particles, double radius, NeighbourList& out);
  // Permutation of [0, n_fluid) that sorts fluid particles by cell (memory locality).
  void fluid_cell_order(std::size_t n_fluid, std::vector<std::uint32_t>& order) const;

  // Calls f(j) for every binned particle j in the cells that can hold points within cell_size of (px, py).
  template <class F>
  void for_each_candidate(double px, double py, F&& f) const {
    const int cx = cell_x(px), cy = cell_y(py);
    for (int b = std::max(cy - 1, 0); b <= std::min(cy + 1, ny_ - 1); ++b)
      for (int a = std::max(cx - 1, 0); a <= std::min(cx + 1, nx_ - 1); ++a) {
        const std::size_t c = static_cast<std::size_t>(b) * nx_ + a;
        for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) f(sorted_[k]);
      }
  }

  double cell_size() const { return cell_size_; }

 private:
  int cell_x(double px) const;
  int cell_y(double py) const;

  GridBounds bounds_;
  double cell_size_;
  int nx_, ny_;
  std::vector<std::uint32_t> cell_of_;     // per particle
  std::vector<std::uint32_t> cell_start_;  // per cell, size ncells+1
  std::vector<std::uint32_t> sorted_;      // particle indices ordered by cell
  std::vector<std::uint32_t> counts_;      // per particle neighbour counts (scratch)
};

}  // namespace isph
