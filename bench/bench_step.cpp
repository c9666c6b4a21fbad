// Cost of a time step of the Lobovsky dam break at H/dx = 30 and 60 for each scheme (conventional
// and cq operators) and PPE solver (Jacobi, ILU(0), AMG), split into neighbours, operators, PPE
// assembly, PPE solve and the rest. Not a test: it prints figures.
//   build/bench/isph_bench_step [STEPS]     (default 400 steps from the start of the run)
#include <fmt/format.h>
#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "cases/case_config.hpp"
#include "sim/simulation.hpp"

int main(int argc, char** argv) {
  int steps = 400;
  if (argc > 2 || (argc == 2 && (steps = std::atoi(argv[1])) < 1)) {
    std::fprintf(stderr, "usage: isph_bench_step [STEPS]   (STEPS >= 1 steps from the start; default 400)\n");
    return 2;
  }
  fmt::print("Lobovsky H = 300 mm dam break, first {} steps, {} OpenMP threads\n", steps, omp_get_max_threads());
  fmt::print("{:>6} {:>12} {:>16} {:>8} {:>9} | ms per step: {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} | {:>12}\n",
             "H/dx", "scheme", "solver", "n_fluid", "ppe_iter", "neighbours", "operators", "assembly", "solve", "rest", "total",
             "particle-steps/s");
  for (const double h_over_dx : {30.0, 60.0}) {
    for (const std::string scheme : {"conventional", "cq"})
    for (const std::string solver : {"bicgstab_jacobi", "bicgstab_ilu0", "amg"}) {
      const double dx = 0.3 / h_over_dx;
      isph::CaseConfig c = isph::load_case(ISPH_CASES_DIR "/dam_break_lobovsky_h300.toml",
                                           {fmt::format("resolution.dx={}", dx), "solver.linear_solver=" + solver,
                                            "solver.scheme=\"" + scheme + "\""});
      isph::Simulation sim(c);
      long iterations = 0;
      for (int s = 0; s < steps; ++s) iterations += sim.step().ppe_iterations;
      const isph::StepTimings& t = sim.timings();
      const double ms = 1e3 / steps;
      fmt::print("{:>6.0f} {:>12} {:>16} {:>8} {:>9.1f} | {:>25.2f} {:>10.2f} {:>10.2f} {:>10.2f} {:>10.2f} {:>10.2f} | {:>12.3g}\n",
                 h_over_dx, scheme, solver, sim.particles().n_fluid, double(iterations) / steps, t.neighbours * ms,
                 t.operators * ms, t.assembly * ms, t.solve * ms, t.rest * ms, t.total() * ms,
                 double(sim.particles().n_fluid) * steps / t.total());
    }
  }
  return 0;
}
