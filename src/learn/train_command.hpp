#pragma once
// `isph train --data DIR --out MODEL.h5 [--epochs N] [--resume] ...`: trains the pressure network
// on a generated dataset with the wall-weighted loss of Eqs. (19) and (21) (fluid particles only,
// free surface weighted 0), Adam with a step schedule, and writes the model file. Next to it:
// MODEL.training.csv (epoch, train_loss, test_loss, test_rel_l2, persistence_rel_l2, lr, seconds)
// and MODEL.checkpoint (the state after the last epoch, for --resume; removed when training ends).
#include <cstdint>
#include <string>

#include "pressure/gnn/gnn_model.hpp"

namespace isph::learn {

struct TrainOptions {
  std::string data_dir, out;
  int epochs = 40;
  bool resume = false;
  GnnArchitecture arch;
  double learning_rate = 2e-3;
  int lr_step = 0;         // epochs between learning-rate decays (0: epochs / 4)
  double lr_decay = 0.5;
  int batch_frames = 8;    // frames per optimiser step
  int frame_stride = 1;    // train and test on every k-th frame
  std::uint64_t seed = 0;
  bool quiet = false;
  std::string command_line;  // recorded in the model file
};

// Exit codes: 0 done, 1 failed while training, 2 bad input (missing or unfinished dataset, bad options).
int train_command(const TrainOptions& options);

}  // namespace isph::learn
