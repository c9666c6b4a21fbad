#pragma once
// Kernel data of every candidate pair at the current positions: r_ij = r_i - r_j, W(r_ij) and the
// gradient factor F(r_ij) (grad_i W_ij = F r_ij). Pairs farther apart than the kernel support get
// W = F = 0, so candidate lists built with a skin stay valid for a few steps.
#include <vector>

#include "core/kernel.hpp"
#include "core/neighbour_search.hpp"
#include "core/particles.hpp"

namespace isph {

struct PairGeometry {
  std::vector<double> rx, ry, w, f;  // indexed like NeighbourList::index

  void compute(const Particles& particles, const NeighbourList& list, const CubicSpline2D& kernel);
};

}  // namespace isph
