// isph: incompressible SPH for free-surface flows.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "app/generate_command.hpp"
#include "app/model_command.hpp"
#include "app/run_command.hpp"
#include "learn/train_command.hpp"

namespace {
std::string joined(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(i == 0 ? "isph" : argv[i]);
  return s;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"isph: incompressible SPH (projection method) for free-surface flows"};
  app.set_version_flag("--version", std::string("isph ") + ISPH_VERSION);
  app.require_subcommand(1);

  isph::RunOptions run;
  CLI::App* run_cmd = app.add_subcommand("run", "Run a case file; writes frames, probes, diagnostics and a summary");
  run_cmd->add_option("case", run.case_file, "Case file (TOML)")->required();
  run_cmd->add_option("--out", run.out_dir, "Output directory (default: out/<case file name>)");
  run_cmd->add_option("--set", run.overrides, "Override a case-file value: section.key=value (repeatable)");
  run_cmd->add_flag("--resume", run.resume, "Continue an interrupted run from DIR/checkpoint.bin");
  run_cmd->add_flag("--quiet", run.quiet, "No progress output");

  isph::GenerateOptions gen;
  CLI::App* gen_cmd = app.add_subcommand("generate", "Run a training-data sweep; writes DIR/train.h5, test.h5 and metadata.json");
  gen_cmd->add_option("spec", gen.spec, "Sweep spec (TOML)")->required();
  gen_cmd->add_option("--out", gen.out_dir, "Output directory")->required();
  gen_cmd->add_option("--jobs", gen.jobs, "Trajectories run at once (default 1)");
  gen_cmd->add_option("--set", gen.overrides, "Override a spec value: sweep.key=value or sweep.set.section.key=value (repeatable)");
  gen_cmd->add_flag("--quiet", gen.quiet, "No progress output");

  isph::learn::TrainOptions train;
  CLI::App* train_cmd = app.add_subcommand("train", "Train the GNN pressure model on a generated dataset");
  train_cmd->add_option("--data", train.data_dir, "Dataset directory (isph generate)")->required();
  train_cmd->add_option("--out", train.out, "Model file to write (.h5)")->required();
  train_cmd->add_option("--epochs", train.epochs, "Epochs (default 40)");
  train_cmd->add_flag("--resume", train.resume, "Continue from MODEL.checkpoint");
  train_cmd->add_option("--width", train.arch.width, "Node embedding width (default 32)");
  train_cmd->add_option("--layers", train.arch.layers, "Message-passing layers (default 2)");
  train_cmd->add_option("--r0", train.arch.r0_over_dx, "Graph radius r0 / dx (default 1.7)");
  train_cmd->add_flag("--normalised-aggregation", train.arch.normalised_aggregation, "Divide the aggregation by sum_j w_ij (Eq. 15)");
  std::string target = "pressure";
  train_cmd->add_option("--target", target, "What the decoder gives: pressure (p - p_s) or increment (its change over the step)")
      ->check(CLI::IsMember({"pressure", "increment"}));
  train_cmd->add_option("--lr", train.learning_rate, "Initial learning rate (default 2e-3)");
  train_cmd->add_option("--lr-step", train.lr_step, "Epochs between learning-rate halvings (default epochs / 4)");
  train_cmd->add_option("--batch-frames", train.batch_frames, "Frames per optimiser step (default 8)");
  train_cmd->add_option("--frame-stride", train.frame_stride, "Use every k-th frame (default 1)");
  train_cmd->add_option("--seed", train.seed, "Random seed (default 0)");
  train_cmd->add_flag("--quiet", train.quiet, "No progress output");

  CLI::App* model_cmd = app.add_subcommand("model", "Inspect or apply a model file");
  model_cmd->require_subcommand(1);
  std::string info_model;
  CLI::App* info_cmd = model_cmd->add_subcommand("info", "Print a model file's architecture, training record and metrics");
  info_cmd->add_option("model", info_model, "Model file (.h5)")->required();
  isph::ModelPredictOptions predict;
  CLI::App* predict_cmd = model_cmd->add_subcommand("predict", "Run the inference engine on one dataset frame; writes a CSV");
  predict_cmd->add_option("model", predict.model, "Model file (.h5)")->required();
  predict_cmd->add_option("--data", predict.data_dir, "Dataset directory")->required();
  predict_cmd->add_option("--split", predict.split, "train or test (default test)");
  predict_cmd->add_option("--trajectory", predict.trajectory, "Trajectory group (default 00000)");
  predict_cmd->add_option("--frame", predict.frame, "Frame index (default 0)");
  predict_cmd->add_option("--out", predict.out, "CSV file to write")->required();
  isph::ModelEvaluateOptions evaluate;
  CLI::App* evaluate_cmd =
      model_cmd->add_subcommand("evaluate", "One-step error of p - p_s over a dataset split, beside the persistence baseline");
  evaluate_cmd->add_option("model", evaluate.model, "Model file (.h5)")->required();
  evaluate_cmd->add_option("--data", evaluate.data_dir, "Dataset directory")->required();
  evaluate_cmd->add_option("--split", evaluate.split, "train or test (default test)");
  evaluate_cmd->add_option("--frame-stride", evaluate.frame_stride, "Use every k-th frame (default 1)")->check(CLI::PositiveNumber);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (*run_cmd) return isph::run_command(run);
  if (*gen_cmd) return isph::generate_command(gen);
  if (*train_cmd) {
    train.command_line = joined(argc, argv);
    train.arch.predict_increment = target == "increment";
    return isph::learn::train_command(train);
  }
  if (*info_cmd) return isph::model_info_command(info_model);
  if (*predict_cmd) return isph::model_predict_command(predict);
  if (*evaluate_cmd) return isph::model_evaluate_command(evaluate);
  return 2;
}
