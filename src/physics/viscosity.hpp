#pragma once
// The viscous acceleration of the predictor, div(nu_eff grad u), with the Laplacian of
// conventional_operators.hpp and a viscosity per pair nu_ij = nu + (nu_t,i + nu_t,j) / 2.
// nu_t is zero for laminar flow; with the sub-particle-scale (SPS) turbulence closure of
// Shao & Gotoh (2005) it is the Smagorinsky eddy viscosity nu_t = (C_s dx)^2 |S|,
// |S| = sqrt(2 S_ab S_ab), C_s = 0.12 unless the case sets fluid.smagorinsky. Wall particles move
// with the wall (no slip) and take the eddy viscosity of their fluid partner.
#include <string>

#include "core/workspace.hpp"
#include "physics/conventional_operators.hpp"

namespace isph {

enum class TurbulenceModel { laminar, sps };

TurbulenceModel parse_turbulence_model(const std::string& name);  // throws std::invalid_argument

struct ViscosityParameters {
  double nu = 1e-6;  // kinematic viscosity [m^2/s]
  TurbulenceModel model = TurbulenceModel::laminar;
  double smagorinsky = 0.12;
};

class ViscousAcceleration {
 public:
  explicit ViscousAcceleration(ViscosityParameters params) : params_(params) {}

  // Writes the viscous acceleration of every fluid particle into (ax, ay), with the conventional
  // Laplacian's coefficients of the current pairs; for the SPS model the gradient correction
  // must be prepared. Its eddy viscosity and velocity gradients are borrowed from `workspace`.
  void compute(const OperatorContext& ctx, const ConventionalOperators& ops, double* ax, double* ay,
               Workspace& workspace) const;
  bool active() const { return params_.nu > 0.0 || params_.model != TurbulenceModel::laminar; }
  bool needs_gradient() const { return params_.model == TurbulenceModel::sps; }

 private:
  ViscosityParameters params_;
};

}  // namespace isph
