#pragma once
// `isph model info MODEL.h5`: prints a model file's architecture, normalisation, training data,
// metrics, version and command.
// `isph model predict MODEL.h5 --data DIR [--split test] [--trajectory 00000] [--frame 0] --out F.csv`:
// runs the inference engine on one dataset frame and writes index, prediction, target, previous
// (p - p_s of the fluid particles, Pa); prints the frame's relative L2 error off the free surface.
#include <string>

namespace isph {

struct ModelPredictOptions {
  std::string model, data_dir, split = "test", trajectory = "00000", out;
  int frame = 0;
};

// Exit codes: 0 done, 2 bad input (missing, corrupt or mismatched model or data).
int model_info_command(const std::string& model);
int model_predict_command(const ModelPredictOptions& options);

}  // namespace isph
