#pragma once
// `isph model info MODEL.h5`: prints a model file's architecture, normalisation, training data,
// metrics, version and command.
// `isph model predict MODEL.h5 --data DIR [--split test] [--trajectory 00000] [--frame 0] --out F.csv`:
// runs the inference engine on one dataset frame and writes index, prediction, target, previous
// (p - p_s of the fluid particles, Pa); prints the frame's relative L2 error off the free surface.
// `isph model evaluate MODEL.h5 --data DIR [--split test] [--frame-stride 1] [--precision fp32]`: the one-step
// relative L2 error of p - p_s off the free surface over a whole split, summed over its frames as
// the training log does, beside the persistence baseline (the previous pressure as the
// prediction) on the same frames, so that a model can be scored on another dataset than its own.
// --precision: the inference engine's (GnnPrecision; bf16, the dense layers' products in bfloat16).
#include <string>

namespace isph {

struct ModelPredictOptions {
  std::string model, data_dir, split = "test", trajectory = "00000", out;
  int frame = 0;
};

struct ModelEvaluateOptions {
  std::string model, data_dir, split = "test", precision = "fp32";
  int frame_stride = 1;
};

// Exit codes: 0 done, 2 bad input (missing, corrupt or mismatched model or data).
int model_info_command(const std::string& model);
int model_predict_command(const ModelPredictOptions& options);
int model_evaluate_command(const ModelEvaluateOptions& options);

}  // namespace isph
