#include "physics/viscosity.hpp"

#include <cmath>
#include <stdexcept>

namespace isph {

TurbulenceModel parse_turbulence_model(const std::string& name) {
  if (name == "none") return TurbulenceModel::laminar;
  if (name == "sps") return TurbulenceModel::sps;
  throw std::invalid_argument("unknown turbulence model '" + name + "' (expected \"none\" or \"sps\")");
}

void ViscousAcceleration::compute(const OperatorContext& ctx, const ConventionalOperators& ops, double* ax,
                                  double* ay) {
  const Particles& P = ctx.particles;
  const NeighbourList& list = ctx.list;
  const std::size_t nf = P.n_fluid;
  nu_t_.assign(P.size(), 0.0);
  if (params_.model == TurbulenceModel::sps) {
    for (auto* a : {&gux_, &guy_, &gvx_, &gvy_}) a->resize(nf);
    ops.gradient(ctx, P.u.data(), gux_.data(), guy_.data());
    ops.gradient(ctx, P.v.data(), gvx_.data(), gvy_.data());
    const double l2 = std::pow(params_.smagorinsky * P.dx, 2);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < nf; ++i) {
      const double sxx = gux_[i], syy = gvy_[i], sxy = 0.5 * (guy_[i] + gvx_[i]);
      nu_t_[i] = l2 * std::sqrt(2.0 * (sxx * sxx + syy * syy + 2.0 * sxy * sxy));
    }
  }
  const double nu = params_.nu;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nf; ++i) {
    double su = 0.0, sv = 0.0;
    for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
      const std::uint32_t j = list.index[k];
      const double nu_ij = nu + 0.5 * (nu_t_[i] + (j < nf ? nu_t_[j] : nu_t_[i]));
      const double c = ops.laplacian_coefficient(ctx, i, k);
      su += nu_ij * c * (P.u[j] - P.u[i]);
      sv += nu_ij * c * (P.v[j] - P.v[i]);
    }
    ax[i] = su;
    ay[i] = sv;
  }
}

}  // namespace isph
