// isph: incompressible SPH for free-surface flows.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "app/run_command.hpp"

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

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (*run_cmd) return isph::run_command(run);
  return 2;
}
