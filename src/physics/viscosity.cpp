#include "physics/viscosity.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace isph {

TurbulenceModel parse_turbulence_model(const std::string& name) {
  if (name == "none") return TurbulenceModel::laminar;
  if (name == "sps") return TurbulenceModel::sps;
  throw std::invalid_argument("unknown turbulence model '" + name + "' (expected \"none\" or \"sps\")");
}

void ViscousAcceleration::compute(const OperatorContext& ctx, const ConventionalOperators& ops, double* ax, double* ay,
                                  Workspace& workspace) const {
  const Particles& P = ctx.particles;
  const NeighbourList& list = ctx.list;
  const std::size_t nf = P.n_fluid;
  const bool sps = params_.model == TurbulenceModel::sps;
  // The eddy viscosity of the fluid particles (wall particles take their partner's), then the
  // velocity gradients it is formed from.
  const Workspace::Lease work = workspace.borrow(sps ? 5 : 1, nf);
  double* const nu_t = work[0];
  if (sps) {
    double *const gux = work[1], *const guy = work[2], *const gvx = work[3], *const gvy = work[4];
    ops.gradient(ctx, P.u.data(), gux, guy);
    ops.gradient(ctx, P.v.data(), gvx, gvy);
    const double l2 = std::pow(params_.smagorinsky * P.dx, 2);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < nf; ++i) {
      const double sxx = gux[i], syy = gvy[i], sxy = 0.5 * (guy[i] + gvx[i]);
      nu_t[i] = l2 * std::sqrt(2.0 * (sxx * sxx + syy * syy + 2.0 * sxy * sxy));
    }
  } else {
    std::fill(nu_t, nu_t + nf, 0.0);
  }
  const double nu = params_.nu;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nf; ++i) {
    double su = 0.0, sv = 0.0;
    for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
      const std::uint32_t j = list.index[k];
      const double nu_ij = nu + 0.5 * (nu_t[i] + (j < nf ? nu_t[j] : nu_t[i]));
      const double c = ops.laplacian_coefficient(ctx, i, k);
      su += nu_ij * c * (P.u[j] - P.u[i]);
      sv += nu_ij * c * (P.v[j] - P.v[i]);
    }
    ax[i] = su;
    ay[i] = sv;
  }
}

}  // namespace isph
