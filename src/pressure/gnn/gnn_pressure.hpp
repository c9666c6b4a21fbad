#pragma once
// The GNN in place of the pressure solve (the paper's section 2.3, Fig. 2): the network's inputs
// gathered from the solver's state at r*, the graph of the fluid particles built, the forward pass
// run, and p = prediction + p_s written to the fluid particles. The caller then sets the free
// surface and the walls (PpeSolver::complete_from_fluid): the network sees and predicts the fluid.
#include <string>
#include <vector>

#include "core/particles.hpp"
#include "io/model_file.hpp"
#include "pressure/gnn/gnn_graph.hpp"
#include "pressure/gnn/gnn_inference.hpp"

namespace isph {

class GnnPressure {
 public:
  // Reads the model file (ModelFileError naming the file and the problem). `dx` is the run's
  // particle spacing: the graph radius is r0/dx of the model times it.
  GnnPressure(const std::string& model_path, double dx, GnnPrecision precision = GnnPrecision::fp32);

  // particles.p holds the previous pressure and particles.p_s the hydrostatic reference at r*;
  // u*, v* and gamma (Eq. 9, zero on the free surface) are given per particle. Overwrites the
  // fluid particles' p with the network's p - p_s plus p_s.
  void predict(Particles& particles, const double* u_star, const double* v_star, const std::vector<double>& gamma);

  const ModelRecord& record() const { return record_; }

 private:
  ModelRecord record_;
  double dx_, r0_;
  GnnInference engine_;
  GnnGraph graph_;
  std::vector<float> inputs_, outputs_;
};

// A warning where the model was trained at another particle spacing than the run's (empty if not).
std::string gnn_spacing_warning(const ModelRecord& record, const std::string& model_path, double dx);

}  // namespace isph
