// isph: incompressible SPH for free-surface flows.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstring>

#include "app/generate_command.hpp"
#include "app/model_command.hpp"
#include "app/run_command.hpp"
#include "app/trainer_exec.hpp"

int main(int argc, char** argv) {
  CLI::App app{"isph: incompressible SPH (projection method) for free-surface flows"};
  app.set_version_flag("--version", std::string("isph ") + ISPH_VERSION);
  app.require_subcommand(1);
  if (argc >= 2 && std::strcmp(argv[1], "train") == 0) return isph::exec_trainer(argc, argv);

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

  // Run by the trainer executable (app/trainer_exec.hpp), before this parser sees its options.
  app.add_subcommand("train", "Train the GNN pressure model on a generated dataset (isph train --help for its options)")
      ->allow_extras();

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
  evaluate_cmd->add_option("--precision", evaluate.precision, "The inference engine's precision: fp32 (default) or bf16");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (*run_cmd) return isph::run_command(run);
  if (*gen_cmd) return isph::generate_command(gen);
  if (*info_cmd) return isph::model_info_command(info_model);
  if (*predict_cmd) return isph::model_predict_command(predict);
  if (*evaluate_cmd) return isph::model_evaluate_command(evaluate);
  return 2;
}
