// One flume of the paper's speed study (Sec. 4.2, Table 1, Fig. 25) in the real time loop: the
// solitary-wave case (cases/solitary_wave_zhang_s33.toml) at dx = 0.01 m with the flume length and
// depth given, run from the wavemaker's start. After WARMUP steps (start-up: first touch of the
// buffers, the first solves from the initial pressure), STEPS steps are timed. Prints one JSON
// object: the particle counts, the phases' times per step, the PPE iterations per step, the peak
// resident memory of the process and the fluid particle-steps per second. One flume per process,
// so that the peak memory is the flume's own. tools/scaling_report.py runs the table.
//   build/bench/isph_bench_scaling --length L --depth D --pressure P [--warmup W] [--steps S]
//                                  [--set key=value ...]
// P: bicgstab_jacobi, bicgstab_ilu0, amg (the PPE with that linear solver), gnn (the network
// alone, K = 0, with the solitary-wave family model), gnn_bf16 (the same with its dense layers in
// bfloat16) or gnn_cycle (the network with the main job's sweeps and coarse correction).
#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cases/case_config.hpp"
#include "sim/simulation.hpp"

namespace {

double peak_resident_bytes() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      double kb = 0.0;
      status >> kb;
      return kb * 1024.0;
    }
    status.ignore(1 << 20, '\n');
  }
  return 0.0;
}

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr, "isph_bench_scaling: %s\nusage: isph_bench_scaling --length L --depth D --pressure P "
                       "[--warmup W] [--steps S] [--set key=value ...]\n", why.c_str());
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  double length = 0.0, depth = 0.0;
  std::string pressure;
  int warmup = 10, steps = 20;
  std::vector<std::string> overrides;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (a + 1 >= argc) usage("missing value after " + arg);
    const std::string value = argv[++a];
    if (arg == "--length") length = std::atof(value.c_str());
    else if (arg == "--depth") depth = std::atof(value.c_str());
    else if (arg == "--pressure") pressure = value;
    else if (arg == "--warmup") warmup = std::atoi(value.c_str());
    else if (arg == "--steps") steps = std::atoi(value.c_str());
    else if (arg == "--set") overrides.push_back(value);
    else usage("unknown option " + arg);
  }
  if (!(length > 0.0 && depth > 0.0)) usage("--length and --depth must be positive");
  if (warmup < 0 || steps < 1) usage("--warmup must not be negative and --steps must be positive");
  // Table 1: dx = 0.01 m, the wave height 0.28 d as in the case file, the tank twice the depth.
  std::vector<std::string> set = {fmt::format("geometry.flume_length={}", length),
                                  fmt::format("geometry.water_depth={}", depth),
                                  fmt::format("geometry.tank_height={}", 2.0 * depth),
                                  fmt::format("wave.height={}", 0.28 * depth), "resolution.dx=0.01",
                                  "resolution.max_particles=4000000", "time.end=100"};
  if (pressure == "gnn" || pressure == "gnn_bf16" || pressure == "gnn_cycle") {
    for (const char* s : {"solver.pressure=\"gnn\"", "solver.correction_iterations=0", "solver.gnn_start=0",
                          "solver.model=\"" ISPH_MODELS_DIR "/solitary_wave_s33.h5\""})
      set.push_back(s);
    // The network as the main job runs it: two Jacobi sweeps, the coarse-grid correction, two sweeps.
    if (pressure == "gnn_cycle")
      for (const char* s : {"solver.relaxation_sweeps=4", "solver.coarse_correction=8"}) set.push_back(s);
    // The network's dense layers in bfloat16 (GnnPrecision::bf16).
    if (pressure == "gnn_bf16") set.push_back("solver.gnn_precision=\"bf16\"");
  } else if (pressure == "bicgstab_jacobi" || pressure == "bicgstab_ilu0" || pressure == "amg") {
    set.push_back("solver.linear_solver=\"" + pressure + "\"");
  } else {
    usage("--pressure must be bicgstab_jacobi, bicgstab_ilu0, amg, gnn, gnn_bf16 or gnn_cycle");
  }
  set.insert(set.end(), overrides.begin(), overrides.end());
  try {
    const isph::CaseConfig c = isph::load_case(ISPH_CASES_DIR "/solitary_wave_zhang_s33.toml", set);
    const auto t0 = std::chrono::steady_clock::now();
    isph::Simulation sim(c);
    const double construct = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (int k = 0; k < warmup; ++k) sim.step();
    const isph::StepTimings before = sim.timings();
    long iterations = 0;
    int gnn_steps = 0;
    for (int k = 0; k < steps; ++k) {
      const isph::StepReport r = sim.step();
      iterations += r.ppe_iterations;
      gnn_steps += r.pressure_source == isph::PressureSource::gnn;
    }
    const isph::StepTimings& t = sim.timings();
    const double per = 1.0 / steps;
    const auto phase = [&](double now, double then) { return (now - then) * per; };
    const double total = phase(t.total(), before.total());
    const isph::Particles& P = sim.particles();
    const double peak = peak_resident_bytes();
    fmt::print("{{\"length\": {}, \"depth\": {}, \"pressure\": \"{}\", \"n_fluid\": {}, \"n_total\": {}, "
               "\"threads\": {}, \"warmup\": {}, \"steps\": {}, \"construct_s\": {:.4g}, "
               "\"neighbours_s\": {:.5g}, \"operators_s\": {:.5g}, \"assembly_s\": {:.5g}, \"solve_s\": {:.5g}, "
               "\"gnn_s\": {:.5g}, \"residuals_s\": {:.5g}, \"rest_s\": {:.5g}, \"step_s\": {:.5g}, \"pressure_s\": {:.5g}, "
               "\"ppe_iterations\": {:.4g}, \"gnn_steps\": {}, \"peak_bytes\": {:.6g}, "
               "\"bytes_per_particle\": {:.5g}, \"particle_steps_per_s\": {:.5g}}}\n",
               length, depth, pressure, P.n_fluid, P.size(), omp_get_max_threads(), warmup, steps, construct,
               phase(t.neighbours, before.neighbours), phase(t.operators, before.operators),
               phase(t.assembly, before.assembly), phase(t.solve, before.solve), phase(t.gnn, before.gnn),
               phase(t.residuals, before.residuals), phase(t.rest, before.rest), total, phase(t.pressure(), before.pressure()),
               double(iterations) * per, gnn_steps, peak, peak / double(P.n_fluid), double(P.n_fluid) / total);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isph_bench_scaling: %s\n", e.what());
    return 1;
  }
  return 0;
}
