#pragma once
// The conventional SPH operators of the projection method, evaluated on fluid particles with all
// their neighbours (fluid and wall). With V_j = dx^2, r_ij = r_i - r_j, grad_i W_ij = F_ij r_ij:
//   gradient    grad f_i = L_i sum_j V_j (f_j - f_i) grad_i W_ij,
//               L_i = (sum_j V_j (r_j - r_i) (x) grad_i W_ij)^-1  (the kernel-gradient correction of
//               Bonet & Lok 1999, which makes the gradient exact for linear fields even where the
//               support is truncated, as on the free surface; where the smallest eigenvalue of L_i^-1 is
//               below 0.2, too few neighbours for a reliable inverse, L_i = I)
//   divergence  div u_i  = sum_j V_j (u_j - u_i) . grad_i W_ij
//   Laplacian   lap f_i  = sum_j c_ij (f_j - f_i),  c_ij = -2 V_j F_ij r_ij^2 / (r_ij^2 + eta^2)
// The Laplacian is the Shao & Lo (2003) / Cummins & Rudman (1999) form for constant density;
// eta^2 = 0.01 h^2 keeps it finite when two particles meet.
#include <vector>

#include "core/kernel.hpp"
#include "core/neighbour_search.hpp"
#include "core/particles.hpp"
#include "physics/pair_geometry.hpp"

namespace isph {

// The particles and their interacting pairs; `list` is pairs.neighbours, which the pair arrays
// are indexed like.
struct OperatorContext {
  OperatorContext(const Particles& p, const PairGeometry& g) : particles(p), list(g.neighbours), pairs(g) {}
  const Particles& particles;
  const NeighbourList& list;
  const PairGeometry& pairs;
};

class ConventionalOperators {
 public:
  explicit ConventionalOperators(double h) : eta2_(0.01 * h * h) {}

  // The Laplacian coefficient c_ij of pair k (of row i) at the current pair geometry. The time
  // loop forms it where it is used rather than storing it (8 bytes a candidate slot).
  double laplacian_coefficient(const OperatorContext& ctx, std::size_t i, std::uint32_t k) const {
    const std::uint32_t j = ctx.list.index[k];
    const double rx = ctx.particles.x[i] - ctx.particles.x[j], ry = ctx.particles.y[i] - ctx.particles.y[j];
    const double r2 = rx * rx + ry * ry;
    return -2.0 * ctx.particles.volume() * ctx.pairs.f[k] * r2 / (r2 + eta2_);
  }
  // All of them, indexed like the neighbour list (>= 0).
  void laplacian_coefficients(const OperatorContext& ctx, std::vector<double>& c) const;
  // Computes the gradient correction matrices at the current pair geometry; gradient() uses them.
  void prepare_gradient(const OperatorContext& ctx);
  // Gradient of f on fluid particles.
  void gradient(const OperatorContext& ctx, const double* f, double* gx, double* gy) const;
  // Divergence of (u, v) on fluid particles.
  void divergence(const OperatorContext& ctx, const double* u, const double* v, double* div) const;
  // The gradient as weights per pair of fluid particle i (grad f_i = sum_k (gx_k, gy_k) (f_j - f_i),
  // k over i's neighbour list), for schemes that mix it with others; needs prepare_gradient().
  void gradient_weights(const OperatorContext& ctx, std::size_t i, double* gx, double* gy) const;
  // The divergence's weight of pair k of row i (div u_i = sum_k (dx_k, dy_k) . (u_j - u_i)).
  void divergence_weight(const OperatorContext& ctx, std::size_t i, std::uint32_t k, double& dx, double& dy) const {
    const std::uint32_t j = ctx.list.index[k];
    const double vol = ctx.particles.volume();
    dx = vol * ctx.pairs.f[k] * (ctx.particles.x[i] - ctx.particles.x[j]);
    dy = vol * ctx.pairs.f[k] * (ctx.particles.y[i] - ctx.particles.y[j]);
  }

 private:
  double eta2_;
  std::vector<double> l_xx_, l_xy_, l_yy_;  // symmetric correction matrix per fluid particle
};

}  // namespace isph
