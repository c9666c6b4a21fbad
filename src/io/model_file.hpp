#pragma once
// GNN pressure-model files (HDF5, no pickles). Layout, format version 1:
//   /                 attrs format = "isph-gnn-pressure-model", format_version, program_version,
//                           inputs (comma-separated names), output, activation = "gelu_tanh"
//   /architecture     attrs width, layers, decoder_width, r0_over_dx, normalised_aggregation, dx,
//                           target ("pressure": the network gives p - p_s; "increment": its change
//                           over the step, added to the input p_previous - p_s),
//                           pressure_scale ("none", or "frame": gamma and p_previous - p_s divided
//                           by the frame's pressure scale, the output multiplied by it,
//                           gnn_model.hpp; absent: none)
//   /normalisation    datasets input_mean (4), input_std (4), output_mean (1), output_std (1)
//   /weights          one dataset per tensor, named as the PyTorch module's parameters:
//                     encoder.0.weight (width x 4), encoder.0.bias, encoder.2.*, layers.L.norm.weight,
//                     layers.L.norm.bias, layers.L.self.{weight,bias}, layers.L.neighbour.weight,
//                     layers.L.out.{weight,bias}, decoder.0.*, decoder.2.*  (weights are (out, in))
//   /training         attrs data (JSON: what it was trained on), metrics (JSON), command
// A file that is missing, not HDF5, of another format or version, or whose inputs are not the
// solver's gets a ModelFileError naming the file and the problem.
#include <stdexcept>
#include <string>
#include <vector>

#include "pressure/gnn/gnn_model.hpp"

namespace isph {

inline constexpr int kModelFormatVersion = 1;

class ModelFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ModelRecord {
  GnnModel model;
  double dx = 0.0;                 // particle spacing of the training data [m]; 0: datasets of several (training_data lists them)
  std::string training_data = "{}";  // JSON
  std::string metrics = "{}";        // JSON
  std::string command;               // how it was trained
  std::string program_version;       // filled on reading; written as this program's version
};

// Writes PATH atomically (PATH.tmp, then renamed).
void write_model_file(const std::string& path, const ModelRecord& record);
ModelRecord read_model_file(const std::string& path);
// The spacings a model was trained at: its dx, or for a model of several datasets (dx 0) the dx of
// each dataset that its training record lists (none where the record lists none).
std::vector<double> training_spacings(const ModelRecord& record);
// A parameter of the model: its name in the file (and the PyTorch module), its array, its shape.
struct ModelParameter {
  std::string name;
  std::vector<float>* values;
  std::vector<std::size_t> shape;  // (out, in) for a weight matrix, (size) otherwise
};
// The parameters in the PyTorch module's order.
std::vector<ModelParameter> model_parameters(GnnModel& model);

}  // namespace isph
