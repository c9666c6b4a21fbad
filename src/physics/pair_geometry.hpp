#pragma once
// The interacting pairs at the current positions and their kernel data. From the candidate list
// (built with a skin, so that it stays valid for a few steps) compute() keeps, in each row, the
// candidates inside the kernel support, in their order and moved to the front of the row's slots
// (`neighbours`: rows start where the candidates' rows do and end at row_end), and for each pair
// W(r_ij) > 0 and the gradient factor F(r_ij) (grad_i W_ij = F r_ij). Every operator loops over
// `neighbours` and indexes the pair arrays like it: the candidates outside the support, about a
// third with the skin of dx/2, would only add zeros.
//
// r_ij = r_i - r_j itself is not stored: an operator forms it from the positions, x[i] - x[j],
// the same value to the last bit as long as the particles have not moved since compute() (which
// the kernel data need as well). Storing it took 16 bytes a candidate slot, about 500 a particle,
// and reading it back was no faster than the two gathers.
#include <vector>

#include "core/kernel.hpp"
#include "core/neighbour_search.hpp"
#include "core/particles.hpp"

namespace isph {

struct PairGeometry {
  NeighbourList neighbours;  // pairs with W > 0
  std::vector<double> w, f;  // indexed like neighbours.index

  void compute(const Particles& particles, const NeighbourList& candidates, const CubicSpline2D& kernel);
};

}  // namespace isph
