#pragma once
// Cell-linked-list neighbour search. Particles are binned into square cells of side >= the search
// radius (counting sort, stable, so the result does not depend on thread count). Particles outside
// the grid are clamped into the border cells, which keeps the search correct (distances are always
// checked) if slower.
//
// A build (build()) bins the particles, keeps the positions it binned them at and counts each
// particle's candidates: the particles in its cell and the eight around it that lay closer than the
// search radius then, in the order of the cells and, within a cell, of their indices. Wall-wall
// pairs are never candidates: no operator couples two wall particles. The candidates are kept as
// one bit for each particle of the nine cells (about 16 bytes a particle), not as a list of
// indices (4 bytes a candidate, about 120 a particle): for_each_candidate_of() finds them again in
// the bins, in the same order. The time loop builds with a skin, so that the candidates hold
// every pair inside the kernel support until some particle has moved half the skin.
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

  // Bins all particles into cells, for the point queries (for_each_candidate).
  void bin(const Particles& particles);
  // Bins the particles, keeps their positions and counts the candidates of each (the pairs closer
  // than `radius`, <= cell size); for_each_candidate_of() then lists them.
  void build(const Particles& particles, double radius);
  // Permutation of [0, n_fluid) that sorts fluid particles by cell (memory locality).
  void fluid_cell_order(std::size_t n_fluid, std::vector<std::uint32_t>& order) const;

  // Calls f(j) for every binned particle j in the cells that can hold points within cell_size of (px, py).
  template <class F>
  void for_each_candidate(double px, double py, F&& f) const {
    Scan scan;
    scan_of(cell_of(px, py), scan);
    for (int r = 0; r < 3; ++r)
      for (std::uint32_t k = scan.start[r]; k < scan.start[r] + scan.length[r]; ++k) f(sorted_[k]);
  }

  // Whether the bins are the last build's (bin() since makes them a point query's).
  bool built() const { return built_; }
  // Since the last build(): row i's candidate slots begin at candidate_offset()[i] (size n + 1).
  const std::vector<std::uint32_t>& candidate_offset() const { return offset_; }
  // The positions the particles had at the last build.
  const std::vector<double>& build_x() const { return x_build_; }
  const std::vector<double>& build_y() const { return y_build_; }
  // Calls f(j, r2) for every candidate j of particle i at the last build, in the build's order,
  // with r2 = |r_i - r_j|^2 at the positions (x, y) given, which `keep` (a predicate on r2) must
  // accept.
  template <class Keep, class F>
  void for_each_candidate_of(std::size_t i, const double* x, const double* y, Keep&& keep, F&& f) const {
    Scan scan;
    scan_of(cell_of_[i], scan);
    const double xi = x[i], yi = y[i];
    const std::uint64_t* word = mask_.data() + mask_offset_[i];
    const std::uint32_t words = mask_offset_[i + 1] - mask_offset_[i];
    int r = 0;
    std::uint32_t base = 0;  // the scan position where range r begins
    for (std::uint32_t w = 0; w < words; ++w)
      for (std::uint64_t bits = word[w]; bits != 0; bits &= bits - 1) {
        const std::uint32_t p = 64 * w + static_cast<std::uint32_t>(__builtin_ctzll(bits));
        while (p >= base + scan.length[r]) base += scan.length[r++];
        const std::uint32_t j = sorted_[scan.start[r] + (p - base)];
        const double dx = xi - x[j], dy = yi - y[j];
        const double r2 = dx * dx + dy * dy;
        if (keep(r2)) f(j, r2);
      }
  }

  double cell_size() const { return cell_size_; }

 private:
  int cell_x(double px) const;
  int cell_y(double py) const;
  std::uint32_t cell_of(double px, double py) const { return static_cast<std::uint32_t>(cell_y(py) * nx_ + cell_x(px)); }
  // The particles in a cell and the eight around it, in the cells' order: up to three rows of
  // cells, each a range of `sorted_`; a particle's scan position counts through them.
  struct Scan {
    std::uint32_t start[3] = {0, 0, 0}, length[3] = {0, 0, 0};
    std::uint32_t size() const { return length[0] + length[1] + length[2]; }
  };
  void scan_of(std::uint32_t cell, Scan& scan) const {
    const int cx = static_cast<int>(cell % nx_), cy = static_cast<int>(cell / nx_);
    const int a0 = std::max(cx - 1, 0), a1 = std::min(cx + 1, nx_ - 1);
    int r = 0;
    for (int b = std::max(cy - 1, 0); b <= std::min(cy + 1, ny_ - 1); ++b, ++r) {
      const std::size_t row = static_cast<std::size_t>(b) * nx_;
      scan.start[r] = cell_start_[row + a0];
      scan.length[r] = cell_start_[row + a1 + 1] - scan.start[r];
    }
  }

  GridBounds bounds_;
  double cell_size_;
  int nx_, ny_;
  std::vector<std::uint32_t> cell_of_;     // per particle
  std::vector<std::uint32_t> cell_start_;  // per cell, size ncells+1
  std::vector<std::uint32_t> sorted_;      // particle indices ordered by cell
  std::vector<std::uint32_t> fill_;        // per cell (scratch)
  // The last build's: the candidates' slots, and for each particle a bit for each position of its
  // scan, set where the candidate test passed (words mask_offset_[i] to mask_offset_[i + 1]).
  std::vector<std::uint32_t> offset_, mask_offset_;
  std::vector<std::uint64_t> mask_;
  std::vector<double> x_build_, y_build_;
  bool built_ = false;
};

}  // namespace isph
