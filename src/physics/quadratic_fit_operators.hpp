#pragma once
// Second-order consistent operators on scattered particles, for the ISPH_CQ scheme: at each fluid
// particle i a weighted least-squares fit of the Taylor expansion
//   f_j - f_i = a . d_ij + (1/2) d_ij^T H d_ij (+ cubic terms),   d_ij = r_j - r_i,
// over its neighbours (fluid and wall), weighted by the kernel W(r_ij). It is exact for any
// quadratic field wherever the neighbourhood determines a quadratic, which is what the QSFDI
// scheme of Ma and co-workers (Yan, Ma & Wang 2020) guarantees; the least-squares form needs no
// choice of stencil and reuses the neighbour lists and kernel values of the conventional scheme.
// Per pair it stores the weights of the gradient, the divergence and the Laplacian:
//   grad f_i = sum_j (gx_ij, gy_ij) (f_j - f_i),   lap f_i = sum_j l_ij (f_j - f_i).
//
// - Gradient and divergence: the quadratic fit (5 unknowns), second-order accurate.
// - Laplacian: the fit with the third-order terms as well (9 unknowns), exact for cubics, which
//   makes it second-order accurate on irregular sets (a quadratic fit's Laplacian is first order
//   there; both measured in tests/test_operators.cpp). Where the cubic fit is not determined, the
//   quadratic fit's Laplacian.
// - The surface band: free-surface particles and those within kSurfaceBandHops neighbour hops of
//   one keep the conventional operators (the corrected kernel gradient, exact for linear fields;
//   the kernel divergence; the Shao-Lo Laplacian). A fit over the one-sided neighbourhood there
//   has large weights of both signs that amplify particle noise; measured on the sloshing tank at L/dx = 50, fits up to the surface diverged within
//   0.6 s, a corrected divergence in the band within 5 s, a band of one hop within 3.6 s.
// - A fit is rejected where the neighbourhood does not determine it (fewer than 7 neighbours
//   with W > 0 for the quadratic fit, 13 for the cubic, or a normal matrix whose smallest pivot is
//   below 1e-6 of its largest, in coordinates scaled by h), and where its Laplacian row is far from
//   an M-matrix: negative pair weights summing to more than a quarter of the positive ones (on
//   lattices jittered by 30 % of dx no interior fit comes near that; without the test a sloshing
//   run at L/dx = 50 blew up within one step at t = 4.54 s). A rejected cubic fit leaves the
//   quadratic one's Laplacian; a rejected quadratic fit gives the particle the band's operators.
//   (A linear fit in the band instead let a splash particle with three neighbours fly off at
//   15 m/s in the Lobovsky dam break; the conventional gradient has its own safeguard.)
#include <cstdint>
#include <vector>

#include "core/work_array.hpp"
#include "physics/conventional_operators.hpp"

namespace isph {

class QuadraticFitOperators {
 public:
  // Neighbour hops from the free surface that keep the first-order operators.
  static constexpr int kSurfaceBandHops = 2;
  enum class Fit : std::uint8_t { second_order, surface_band, ill_conditioned };

  explicit QuadraticFitOperators(double h) : h_(h) {}

  // Fits every fluid particle at the current pair geometry and free-surface flags. The surface
  // band and the particles whose fit is rejected take the conventional operators: `conventional`
  // with its gradient prepared.
  void prepare(const OperatorContext& ctx, const ConventionalOperators& conventional);

  const WorkArray<double>& laplacian_coefficients() const { return lap_; }
  void gradient(const OperatorContext& ctx, const double* f, double* gx, double* gy) const;
  void divergence(const OperatorContext& ctx, const double* u, const double* v, double* div) const;
  void laplacian(const OperatorContext& ctx, const double* f, double* lap) const;
  // Fluid particles whose fit was ill-conditioned in the last prepare().
  std::size_t fallback_count() const { return fallbacks_; }
  Fit fit(std::size_t i) const { return fit_[i]; }

 private:
  void mark_surface_band(const OperatorContext& ctx);

  double h_;
  WorkArray<double> gx_, gy_, lap_;  // per pair: gradient (and a fitted row's divergence), Laplacian
  const ConventionalOperators* conventional_ = nullptr;  // the last prepare()'s, for the unfitted rows
  std::vector<Fit> fit_;
  std::vector<std::uint8_t> band_, next_band_;
  std::size_t fallbacks_ = 0;
};

}  // namespace isph
