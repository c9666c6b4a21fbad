#pragma once
// `isph train --data DIR [--data DIR2 ...] --out MODEL.h5 [--epochs N] [--resume] ...`: trains the
// pressure network on a generated dataset with the wall-weighted loss of Eqs. (19) and (21) (fluid
// particles only, free surface weighted 0), Adam with a step schedule, and writes the model file.
// On several datasets together (e.g. the three families) the normalisation is pooled over their
// training splits, each dataset's squared errors count in units of its own target's standard
// deviation, the record lists the datasets with the test error on each, and the model's dx is
// theirs if they share one, else 0 (the graph radius follows the case's dx). Next to it:
// MODEL.training.csv (epoch, train_loss, test_loss, test_rel_l2, persistence_rel_l2, lr, seconds)
// and MODEL.checkpoint (the state after the last epoch, for --resume; removed when training ends).
#include <cstdint>
#include <string>
#include <vector>

#include "pressure/gnn/gnn_model.hpp"

namespace isph::learn {

struct TrainOptions {
  std::vector<std::string> data_dirs;  // one dataset, or several trained on together
  std::string out;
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
