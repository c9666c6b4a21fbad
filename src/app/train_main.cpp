// isph-train: the trainer, the only executable that links libtorch. `isph train ARGS` runs it
// (app/trainer_exec.hpp), so that the solver's own commands start without loading libtorch and
// the hundreds of libraries it pulls in (about 0.9 s a start here, against 0.05 s without).
#include <CLI/CLI.hpp>

#include "learn/train_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"isph train: train the GNN pressure model on a generated dataset"};
  app.name("isph train");
  isph::learn::TrainOptions train;
  app.add_option("--data", train.data_dirs, "Dataset directory (isph generate); give several to train on them together")
      ->required()
      ->take_all();
  app.add_option("--out", train.out, "Model file to write (.h5)")->required();
  app.add_option("--epochs", train.epochs, "Epochs (default 40)");
  app.add_flag("--resume", train.resume, "Continue from MODEL.checkpoint");
  app.add_option("--width", train.arch.width, "Node embedding width (default 32)");
  app.add_option("--layers", train.arch.layers, "Message-passing layers (default 2)");
  app.add_option("--r0", train.arch.r0_over_dx, "Graph radius r0 / dx (default 1.7)");
  app.add_flag("--normalised-aggregation", train.arch.normalised_aggregation, "Divide the aggregation by sum_j w_ij (Eq. 15)");
  std::string target = "pressure";
  app.add_option("--target", target, "What the decoder gives: pressure (p - p_s) or increment (its change over the step)")
      ->check(CLI::IsMember({"pressure", "increment"}));
  std::string pressure_scale = "none";
  app.add_option("--pressure-scale", pressure_scale,
                 "none, or frame: gamma and p_previous - p_s in units of each frame's pressure scale (the rms of p_previous - p_s), "
                 "the output multiplied back; for datasets of different pressure scales trained on together")
      ->check(CLI::IsMember({"none", "frame"}));
  app.add_option("--lr", train.learning_rate, "Initial learning rate (default 2e-3)");
  app.add_option("--lr-step", train.lr_step, "Epochs between learning-rate halvings (default epochs / 4)");
  app.add_option("--batch-frames", train.batch_frames, "Frames per optimiser step (default 8)");
  app.add_option("--frame-stride", train.frame_stride, "Use every k-th frame (default 1)");
  app.add_option("--seed", train.seed, "Random seed (default 0)");
  app.add_flag("--quiet", train.quiet, "No progress output");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  // The model file records the command as the user types it.
  train.command_line = "isph train";
  for (int i = 1; i < argc; ++i) train.command_line += " " + std::string(argv[i]);
  train.arch.predict_increment = target == "increment";
  train.arch.frame_pressure_scale = pressure_scale == "frame";
  return isph::learn::train_command(train);
}
