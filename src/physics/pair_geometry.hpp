#pragma once
// The interacting pairs at the current positions and their kernel gradients. From a neighbour
// build (with a skin, so that it stays valid for a few steps) compute() keeps, in each row, the
// candidates inside the kernel support, in their order (`neighbours`, rows packed one after
// the other within each thread's block of rows, so that a block leaves its unused slots at its
// end), and for each pair the gradient factor F(r_ij) (grad_i W_ij = F r_ij). Every operator loops
// over `neighbours` and indexes `f` like it: the candidates outside the support, about a third
// with the skin of dx/2, would only add zeros. The layout depends on the thread count, a row's
// pairs and their order do not.
//
// r_ij = r_i - r_j itself is not stored, nor W(r_ij): an operator forms r_ij from the positions,
// x[i] - x[j], and W with w(), the same values to the last bit as long as the particles have not
// moved since compute() (which F needs as well). Storing r_ij took 16 bytes a candidate slot and
// W 8 (about 500 and 280 bytes a particle); the gathers and W's square root and polynomial, in the
// few passes that use W, cost about what reading them back did. F, used in every pass of the
// conventional operators, stays stored: forming it there (a square root and a division a pair)
// made those operators 15-40 % slower.
#include <cmath>
#include <vector>

#include "core/kernel.hpp"
#include "core/neighbour_search.hpp"
#include "core/particles.hpp"

namespace isph {

struct PairGeometry {
  NeighbourList neighbours;  // pairs with W > 0
  WorkArray<double> f;       // indexed like neighbours.index

  void compute(const Particles& particles, const NeighbourSearch& built, const CubicSpline2D& kernel);

  // Frees F's storage for a stage that reads no F and needs the memory (the AMG hierarchy's
  // build), and forms F again, the same values to the last bit, while the particles have not
  // moved since compute().
  void release_gradient_factors() { WorkArray<double>().swap(f); }
  void restore_gradient_factors(const Particles& particles);

  // W of the pair with r_ij = (rx, ry), a pair of `neighbours`.
  double w(double rx, double ry) const { return kernel_->value_inside_support(std::sqrt(rx * rx + ry * ry)); }

 private:
  const CubicSpline2D* kernel_ = nullptr;  // compute()'s
};

}  // namespace isph
